//! The defect model as a user reaches it (issue 12): the `[defect]` table and its
//! `--set` keys, bad input refused with exit code 2, a zero-depth spall that changes
//! nothing, `bearing simulate`'s defect report, `bearing envelope` on a simulated
//! and on a "measured" CSV, and results that do not depend on the thread count.
//! The physics of the lines is tested in tests/it/defects.rs.

use crate::util::{bearing, stderr, Scratch};

use bearing_core::config::{DefectKind, Params};
use bearing_core::dynamics::defect_scan::{self, RecordSpec};
use bearing_core::dynamics::steady::{self, SteadySpec};

#[test]
fn bad_defect_input_is_refused_naming_key_value_and_range() {
    for (set, needles) in [
        (
            "defect_depth_um=-1",
            &["defect_depth_um", "-1", "0 ≤ defect_depth_um"][..],
        ),
        (
            "defect_width_deg=50",
            &["defect_width_deg", "50", "360° / 8 = 45°"],
        ),
        (
            "defect_kind=cracked",
            &["defect_kind", "cracked", "none", "ball"],
        ),
        (
            "defect_slip_percent=11",
            &["defect_slip_percent", "11", "≤ 10 %"],
        ),
        (
            "defect_slip_percent=-0.5",
            &["defect_slip_percent", "-0.5", "0 ≤"],
        ),
        (
            "defect_position_deg=361",
            &["defect_position_deg", "361", "≤ 360"],
        ),
    ] {
        let o = bearing(&["simulate", "--set", set, "--duration-s", "0.1"]);
        assert_eq!(o.status.code(), Some(2), "{set}: {}", stderr(&o));
        let e = stderr(&o);
        for n in needles {
            assert!(e.contains(n), "{set}: `{n}` not in {e}");
        }
    }
    // The width is checked against the file's own ball count: 12 balls, 30°.
    let o = bearing(&[
        "params",
        "--set",
        "balls=12",
        "--set",
        "defect_width_deg=31",
        "--set",
        "ball_diameter_mm=5",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("360° / 12 = 30°"), "{}", stderr(&o));
}

#[test]
fn the_defect_table_is_read_from_a_file_and_written_only_when_there_is_one() {
    let paper = bearing(&["params"]);
    assert!(paper.status.success());
    let text = String::from_utf8(paper.stdout).unwrap();
    assert!(!text.contains("[defect]"), "no defect, no table:\n{text}");

    let o = bearing(&[
        "params",
        "--set",
        "defect_kind=inner",
        "--set",
        "defect_depth_um=20",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let with = String::from_utf8(o.stdout).unwrap();
    assert!(
        with.contains("[defect]") && with.contains("defect_kind = \"inner\""),
        "{with}"
    );
    // What is written reads back as the same set.
    let dir = Scratch::new("defects", "table");
    let file = dir.join("p.toml");
    std::fs::write(&file, &with).unwrap();
    let p = Params::load(&file).unwrap();
    assert_eq!(p.defect.defect_kind, DefectKind::Inner);
    assert_eq!(p.defect.defect_depth_um, 20.0);
    // An unknown kind or key in the file's table is bad input too.
    for (bad, needle) in [
        ("[defect]\ndefect_kind = \"cracked\"\n", "cracked"),
        ("[defect]\ndefect_dept_um = 3.0\n", "defect_dept_um"),
    ] {
        std::fs::write(&file, text.clone() + "\n" + bad).unwrap();
        let o = bearing(&["params", "--params", file.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{bad}: {}", stderr(&o));
    }
}

#[test]
fn a_zero_depth_spall_set_by_keys_changes_no_bit_of_a_run() {
    // Through the parameter table and steady::analyse (what `simulate` runs); the
    // model-level check is in tests/it/defects.rs.
    let spec = SteadySpec {
        transient_s: 0.05,
        duration_s: 0.05,
        ..SteadySpec::default()
    };
    let none = Params::paper();
    let bits = |p: &Params| -> Vec<u64> {
        let r = steady::analyse(p, &spec).unwrap();
        r.steady
            .states
            .iter()
            .flatten()
            .chain(&r.spectrum.amp)
            .map(|x| x.to_bits())
            .collect()
    };
    let want = bits(&none);
    for kind in ["outer", "inner", "ball"] {
        let p = none
            .with_overrides(&[
                format!("defect_kind={kind}"),
                "defect_depth_um=0".into(),
                "defect_slip_percent=3".into(),
            ])
            .unwrap();
        assert_eq!(bits(&p), want, "{kind}");
    }
    // And a depth that is not 0 does change it (the check can fail).
    let p = none
        .with_overrides(&["defect_kind=outer", "defect_depth_um=1"])
        .unwrap();
    assert_ne!(bits(&p), want);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let p = Params::paper()
        .with_overrides(&["gap_um=0", "defect_kind=inner", "defect_depth_um=20"])
        .unwrap();
    let spec = RecordSpec {
        transient_s: 0.1,
        revolutions: 8.0,
        sample_rate_hz: 20_000.0,
    };
    let speeds = [2000.0, 3000.0, 4000.0, 5000.0, 6000.0];
    let run = |threads: usize| {
        crate::util::on_threads(threads, || {
            defect_scan::line_vs_speed(&p, DefectKind::Inner, &speeds, &spec)
        })
        .unwrap()
    };
    let one = run(1);
    let bits = |v: &[defect_scan::LinePoint]| -> Vec<(u64, u64)> {
        v.iter()
            .map(|q| (q.amplitude.to_bits(), q.rhs_evals))
            .collect()
    };
    assert_eq!(one.len(), speeds.len());
    assert!(
        one.iter().zip(speeds).all(|(q, s)| q.speed_rpm == s),
        "speed order"
    );
    assert_eq!(bits(&one), bits(&run(2)));
    assert_eq!(bits(&one), bits(&run(4)));
}

#[test]
fn simulate_reports_the_frequencies_and_the_envelope_and_envelope_reads_its_csv() {
    // The inner-race spall of tests/it/defects.rs under a rotating load (unbalance
    // 100 µm at the spall), where its envelope's strongest line is BPFI.
    let dir = Scratch::new("defects", "simulate");
    let (csv, json) = (dir.join("run.csv"), dir.join("run.json"));
    let o = bearing(&[
        "simulate",
        "--set",
        "speed_rpm=6000",
        "--set",
        "gap_um=0",
        "--set",
        "eccentricity_um=100",
        "--set",
        "defect_kind=inner",
        "--set",
        "defect_depth_um=50",
        "--set",
        "defect_position_deg=0",
        "--transient-s",
        "0.32",
        "--duration-s",
        "0.32",
        "--sample-rate-hz",
        "25600",
        "--out",
        csv.to_str().unwrap(),
        "--summary",
        json.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert!(o.status.success(), "{e}");
    for n in [
        "FTF = 43.7500 Hz",
        "BPFO = 350.0000 Hz (= f_vc",
        "BPFI = 450.0000 Hz",
    ] {
        assert!(e.contains(n), "`{n}` not in {e}");
    }
    assert!(e.contains("diagnosis: inner"), "{e}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(
        s["characteristic_frequencies"]["bpfi_hz"].as_f64(),
        Some(450.0)
    );
    assert_eq!(
        s["characteristic_frequencies"]["bsf_hz"].as_f64(),
        Some(393.75)
    );
    let env = &s["envelope_ddv"];
    assert_eq!(env["diagnosis"]["points_to"], "inner");
    let top = env["peaks"][0]["freq_hz"].as_f64().unwrap();
    assert!((top / 450.0 - 1.0).abs() < 0.01, "{top}");
    assert_eq!(env["peaks"][0]["labels"][0], "BPFI");

    // The CSV, analysed again by `bearing envelope`: the same lines.
    let out = dir.join("env.json");
    let o = bearing(&[
        "envelope",
        "--in",
        csv.to_str().unwrap(),
        "--params",
        "paper/params.toml",
        "--set",
        "speed_rpm=6000",
        "--summary",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stderr);
    assert!(
        text.contains("column `ddv_m_per_s2` against `t_s`"),
        "{text}"
    );
    let again: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(again["envelope"]["diagnosis"]["points_to"], "inner");
    assert_eq!(again["envelope"]["peaks"][0]["labels"][0], "BPFI");
    let f0 = again["envelope"]["peaks"][0]["freq_hz"].as_f64().unwrap();
    assert!((f0 / 450.0 - 1.0).abs() < 0.01, "{f0}");
    // The signal the time column and the file name are checked: an output over
    // the input, a missing column.
    let o = bearing(&[
        "envelope",
        "--in",
        csv.to_str().unwrap(),
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = bearing(&["envelope", "--in", csv.to_str().unwrap(), "--column", "acc"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("ddv_m_per_s2"), "{}", stderr(&o));
}

#[test]
fn envelope_reads_a_measured_style_csv_by_its_column_names() {
    // A logger's file: time in `time`, acceleration in g in `acc_g`, an extra
    // column, a comment line. The signal: a 3 kHz resonance struck at BPFO of the
    // paper's bearing at 3000 rpm (175 Hz) with 20 % modulation: the envelope's
    // strongest line is BPFO, on a bin (1 s record, 1 Hz bins).
    let dir = Scratch::new("defects", "measured");
    let file = dir.join("log.csv");
    let fs = 20_000.0;
    let mut text = String::from("# accelerometer log\ntemp_c,time,acc_g\n");
    for k in 0..20_000 {
        let t = f64::from(k) / fs;
        let w = 2.0 * std::f64::consts::PI;
        let x = (1.0 + 0.2 * (w * 175.0 * t).cos()) * (w * 3000.0 * t).cos();
        text += &format!("21.5,{t:.6},{x:.9}\n");
    }
    std::fs::write(&file, &text).unwrap();
    let o = bearing(&[
        "envelope",
        "--in",
        file.to_str().unwrap(),
        "--column",
        "acc_g",
        "--params",
        "paper/params.toml",
        "--set",
        "speed_rpm=3000",
        "--band",
        "2500:3500",
    ]);
    let out = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.contains("column `acc_g` against `time`"), "{out}");
    assert!(
        out.contains("175.000 Hz") && out.contains("BPFO = f_vc"),
        "{out}"
    );
    assert!(out.contains("diagnosis: outer"), "{out}");
    // A gap in the times is refused, naming the row.
    let gapped = text.replacen("21.5,0.500000,", "21.5,0.500100,", 1);
    std::fs::write(&file, gapped).unwrap();
    let o = bearing(&[
        "envelope",
        "--in",
        file.to_str().unwrap(),
        "--column",
        "acc_g",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("not uniformly sampled"),
        "{}",
        stderr(&o)
    );
}
