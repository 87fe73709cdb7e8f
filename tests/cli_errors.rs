//! Bad input through the real binary: each kind is refused with a message naming the
//! parameter, its value and the allowed range, exit code 2, and no output file is
//! created or touched.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bearing(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bearing"))
        .args(args)
        .output()
        .expect("run bearing")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bd-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn paper_toml() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("paper/params.toml"))
        .unwrap()
}

/// Run `simulate` with a parameter file; expect exit 2, every `needles` in stderr,
/// and neither output file present afterwards.
fn refused_file(name: &str, toml: &str, needles: &[&str]) {
    let dir = scratch(name);
    let params = dir.join("p.toml");
    std::fs::write(&params, toml).unwrap();
    let (csv, json) = (dir.join("run.csv"), dir.join("run.json"));
    let out = bearing(&[
        "simulate",
        "--params",
        params.to_str().unwrap(),
        "--duration-s",
        "0.05",
        "--out",
        csv.to_str().unwrap(),
        "--summary",
        json.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{name}: {err}");
    for n in needles {
        assert!(err.contains(n), "{name}: `{n}` not in: {err}");
    }
    assert!(!csv.exists() && !json.exists(), "{name}: output written");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn unknown_key_is_named() {
    let toml = paper_toml().replace("gap_um = 10.0", "gap_um = 10.0\ngap_mm = 0.01");
    refused_file("unknown", &toml, &["gap_mm", "unknown field"]);
}

#[test]
fn missing_key_is_named() {
    let toml = paper_toml().replace("mass_kg = 0.6", "");
    refused_file("missing", &toml, &["mass_kg", "missing"]);
}

#[test]
fn non_finite_value_is_refused() {
    let toml = paper_toml().replace("gap_um = 10.0", "gap_um = nan");
    refused_file("nan", &toml, &["gap_um", "NaN", "not a number"]);
}

#[test]
fn zero_mass_is_refused_with_range() {
    let toml = paper_toml().replace("mass_kg = 0.6", "mass_kg = 0.0");
    refused_file("mass", &toml, &["mass_kg", "= 0", "0.001 ≤ mass_kg"]);
}

#[test]
fn damping_too_stiff_for_the_solver_is_refused() {
    let toml = paper_toml().replace("damping_ns_per_m = 250.0", "damping_ns_per_m = 1e6");
    refused_file(
        "stiff",
        &toml,
        &["damping_ns_per_m", "= 1e6", "≤ 600000 N s/m"],
    );
}

#[test]
fn too_few_balls_are_refused() {
    let toml = paper_toml().replace("balls = 8", "balls = 2");
    refused_file("balls", &toml, &["balls", "= 2", "3 ≤ balls ≤ 64"]);
}

#[test]
fn ball_as_big_as_pitch_is_refused() {
    let toml = paper_toml().replace("ball_diameter_mm = 6.35", "ball_diameter_mm = 50.8");
    refused_file(
        "ball",
        &toml,
        &["ball_diameter_mm", "50.8", "pitch_diameter_mm"],
    );
}

#[test]
fn negative_gap_is_refused() {
    let toml = paper_toml().replace("gap_um = 10.0", "gap_um = -3.0");
    refused_file("gap", &toml, &["gap_um", "-3", "0 ≤ gap_um"]);
}

#[test]
fn bad_override_is_refused_and_existing_output_untouched() {
    let dir = scratch("override");
    let csv = dir.join("run.csv");
    std::fs::write(&csv, "precious").unwrap();
    for (set, needles) in [
        ("gap_um=-1", vec!["gap_um", "-1"]),
        ("speed_rpm=fast", vec!["speed_rpm"]),
        ("nosuch=1", vec!["nosuch", "known keys"]),
        ("gap_um", vec!["KEY=VALUE"]),
    ] {
        let out = bearing(&["simulate", "--set", set, "--out", csv.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        for n in needles {
            assert!(err.contains(n), "{set}: `{n}` not in: {err}");
        }
        assert_eq!(std::fs::read_to_string(&csv).unwrap(), "precious");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_sweep_ranges_are_refused_before_work() {
    let dir = scratch("sweep");
    let csv = dir.join("s.csv");
    for (args, needle) in [
        (vec!["--from", "100", "--to", "50", "--step", "10"], "--to"),
        (vec!["--from", "0", "--to", "50", "--step", "0"], "--step"),
        (
            vec!["--from", "-10", "--to", "50", "--step", "10"],
            "speed_rpm",
        ),
    ] {
        let mut all = vec!["sweep", "speed"];
        all.extend(args.iter());
        all.extend(["--out", csv.to_str().unwrap()]);
        let out = bearing(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: `{needle}` not in {err}");
        assert!(!csv.exists());
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn simulate_writes_csv_and_summary() {
    let dir = scratch("ok");
    let (csv, json) = (dir.join("run.csv"), dir.join("run.json"));
    let out = bearing(&[
        "simulate",
        "--set",
        "speed_rpm=1200",
        "--transient-s",
        "0.2",
        "--duration-s",
        "0.2",
        "--out",
        csv.to_str().unwrap(),
        "--summary",
        json.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("t_s,u_m,v_m,du_m_per_s,dv_m_per_s\n"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!((summary["f_r_hz"].as_f64().unwrap() - 20.0).abs() < 1e-9);
    assert!((summary["f_vc_hz"].as_f64().unwrap() - 70.0).abs() < 1e-9);
    assert!(summary["peaks"].as_array().unwrap().len() >= 2);
    assert!(summary["solver"]["rhs_evals"].as_u64().unwrap() > 0);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn unknown_figure_and_profile_are_bad_input() {
    let dir = scratch("figs");
    for args in [["--only", "fig99"], ["--profile", "nope"]] {
        let out = bearing(&["figures", args[0], args[1], "--out", dir.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(args[1]), "{err}");
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn an_unwritable_output_is_refused_before_the_run_and_nothing_is_written() {
    // `afile/x.json` cannot be created (its directory is a file): the command must
    // say so before simulating, exit 2, and leave the other output unwritten too.
    let dir = scratch("partial");
    std::fs::write(dir.join("afile"), "x").unwrap();
    let csv = dir.join("ok.csv");
    let bad = dir.join("afile").join("x.json");
    let out = bearing(&[
        "simulate",
        "--out",
        csv.to_str().unwrap(),
        "--summary",
        bad.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("cannot write") && err.contains("x.json"),
        "{err}"
    );
    assert!(!csv.exists());
    let sweep = bearing(&[
        "sweep",
        "speed",
        "--from",
        "100",
        "--to",
        "200",
        "--step",
        "50",
        "--out",
        csv.to_str().unwrap(),
        "--table",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(sweep.status.code(), Some(2));
    assert!(!csv.exists());
    std::fs::remove_dir_all(dir).unwrap();
}
