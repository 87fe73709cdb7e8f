//! `bearing plot`: each of the four kinds drawn from what the commands write today,
//! compared with a golden image (`tests/golden/plot-<kind>.png`, by the comparison
//! of `figures_golden.rs`: rasterised at half scale, fewer than 0.5 % of the pixels
//! off by more than 32 counts); and every file it must refuse, refused with exit
//! code 2 and what it expected.
//!
//! The inputs are made by the binary at a small size (a 13-value sweep both ways, a
//! 13 x 3 map, 0.2 s runs), about a second in all. After an intended change to the
//! drawing, `BLESS=1 cargo test --release --test it plot_` rewrites the goldens.

use crate::util::{bearing_in, stderr, Scratch};
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;

fn ok(dir: &Path, args: &[&str]) -> Output {
    let o = bearing_in(dir, args);
    assert!(
        o.status.success(),
        "bearing {}: {}",
        args.join(" "),
        stderr(&o)
    );
    o
}

/// Run `args` and expect bad input (exit 2); returns stderr.
fn refused(dir: &Path, args: &[&str]) -> String {
    let o = bearing_in(dir, args);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "bearing {}: {err}",
        args.join(" ")
    );
    err
}

/// The inputs, made once for every test of this module (a static is never dropped:
/// the next run removes the directory).
fn inputs() -> &'static Path {
    static DIR: OnceLock<Scratch> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = Scratch::new("plot", "inputs");
        let small = ["--transient-s", "0.1", "--samples", "20"];
        let sweep = [
            "sweep",
            "speed",
            "--from",
            "0",
            "--to",
            "3000",
            "--step",
            "250",
            "--direction",
            "both",
            "--out",
            "sweep.csv",
        ];
        ok(&d, &[&sweep[..], &small[..]].concat());
        let map = [
            "map", "speed", "gap", "--x-from", "0", "--x-to", "3000", "--x-step", "250",
            "--y-from", "10", "--y-to", "30", "--y-step", "10", "--out", "map.csv",
        ];
        ok(&d, &[&map[..], &small[..]].concat());
        ok(
            &d,
            &[
                "simulate",
                "--set",
                "speed_rpm=1200",
                "--transient-s",
                "0.2",
                "--duration-s",
                "0.2",
                "--out",
                "run.csv",
                "--summary",
                "run.json",
            ],
        );
        ok(
            &d,
            &[
                "simulate",
                "--set",
                "speed_rpm=6000",
                "--set",
                "gap_um=0",
                "--set",
                "defect_kind=outer",
                "--set",
                "defect_depth_um=20",
                "--sample-rate-hz",
                "25600",
                "--transient-s",
                "0.05",
                "--duration-s",
                "0.2",
                "--out",
                "spall.csv",
            ],
        );
        ok(
            &d,
            &[
                "envelope",
                "--in",
                "spall.csv",
                "--params",
                concat!(env!("CARGO_MANIFEST_DIR"), "/paper/params.toml"),
                "--set",
                "speed_rpm=6000",
                "--out",
                "envelope.csv",
                "--summary",
                "envelope.json",
            ],
        );
        d
    })
}

/// Draw `file` with `bearing plot` into `name` and return the SVG and the report.
fn plot(file: &str, name: &str, extra: &[&str]) -> (String, String) {
    let d = inputs();
    let o = ok(d, &[&["plot", file, "--out", name][..], extra].concat());
    let svg = std::fs::read_to_string(d.join(name)).unwrap();
    (svg, stderr(&o))
}

/// Whether some `<text>` of `svg` contains `text` (no-break spaces read as spaces).
fn has_text(svg: &str, text: &str) -> bool {
    svg.split("<text ")
        .skip(1)
        .filter_map(|t| t.split_once('>').and_then(|(_, b)| b.split_once("</text>")))
        .any(|(body, _)| body.replace('\u{a0}', " ").contains(text))
}

fn golden(id: &str, svg: &str) {
    let bless = std::env::var_os("BLESS").is_some_and(|v| v != "0");
    if let Err(e) = crate::figures_golden::check(id, svg, bless) {
        panic!("{e}");
    }
}

#[test]
fn plot_draws_a_sweep_shaded_by_class_with_the_classes_in_the_legend() {
    let (svg, report) = plot("sweep.csv", "sweep.svg", &[]);
    assert!(
        report.contains("sweep-table.csv") && report.contains("sweep.json"),
        "{report}"
    );
    for text in [
        "sweep up",
        "sweep down",
        "E: equilibrium",
        "Pk: periodic (7k dots per value, VC section, Bn = 3.5)",
        "T: torus",
    ] {
        assert!(has_text(&svg, text), "legend lacks {text:?}");
    }
    golden("plot-sweep", &svg);
    // The golden comparison sees the shading: the samples alone (no table beside
    // them) draw unshaded, and that is not the golden.
    let d = inputs();
    std::fs::copy(d.join("sweep.csv"), d.join("bare.csv")).unwrap();
    let (bare, report) = plot("bare.csv", "bare.svg", &[]);
    assert!(report.contains("not shaded"), "{report}");
    assert!(crate::figures_golden::check("plot-sweep", &bare, false).is_err());
    // The table or the record given instead of the samples: the same figure.
    assert_eq!(plot("sweep-table.csv", "sweep-t.svg", &[]).0, svg);
    assert_eq!(plot("sweep.json", "sweep-j.svg", &[]).0, svg);
}

#[test]
fn plot_draws_a_map_a_run_and_an_envelope() {
    let (svg, _) = plot("map.csv", "map.svg", &[]);
    assert!(has_text(&svg, "Pk: periodic"));
    golden("plot-map", &svg);
    let (svg, report) = plot("run.csv", "run.svg", &[]);
    assert!(
        report.contains("1200 rpm") && report.contains("run.json"),
        "{report}"
    );
    assert!(has_text(&svg, "vc"), "the spectrum's f_vc is labelled");
    assert!(has_text(&svg, "clearance c/2 = 5 µm"));
    assert!(has_text(
        &svg,
        "VC section: 7 points per forcing period (Bn = 3.5)"
    ));
    golden("plot-run", &svg);
    let (svg, report) = plot("envelope.csv", "envelope.svg", &[]);
    assert!(report.contains("points to: outer"), "{report}");
    assert!(has_text(&svg, "BPFO = "), "BPFO named");
    golden("plot-envelope", &svg);
    assert_eq!(plot("envelope.json", "envelope-j.svg", &[]).0, svg);
    // A newer writer's extra keys are ignored: the same figure.
    let d = inputs();
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("envelope.json")).unwrap()).unwrap();
    v["diagnosis_benchmark"] = serde_json::json!({"new": true});
    v["envelope"]["peaks"][0]["confidence"] = serde_json::json!(0.9);
    std::fs::write(d.join("newer.json"), v.to_string()).unwrap();
    std::fs::copy(d.join("envelope.csv"), d.join("newer.csv")).unwrap();
    assert_eq!(plot("newer.csv", "newer.svg", &[]).0, svg);
    assert_eq!(
        plot("map.json", "map-j.svg", &[]).0,
        std::fs::read_to_string(d.join("map.svg")).unwrap()
    );
}

#[test]
fn plot_of_the_committed_map_is_fig24_byte_for_byte() {
    // One drawing code: the user's map is drawn by fig24's generator's code, so
    // `bearing plot` of fig24's data is the committed figure itself.
    let out = inputs().join("fig24.svg");
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("figures/data/fig24-map.csv");
    ok(
        inputs(),
        &[
            "plot",
            data.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let committed = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("figures/fig24.svg");
    assert!(
        std::fs::read(&out).unwrap() == std::fs::read(committed).unwrap(),
        "bearing plot draws fig24's data unlike fig24"
    );
}

#[test]
fn plot_writes_a_png_when_asked_or_named_so() {
    let d = inputs();
    for args in [
        &["plot", "map.csv", "--out", "map.png"][..],
        &[
            "plot",
            "map.csv",
            "--png",
            "--out",
            "map-2.png",
            "--scale",
            "0.5",
        ][..],
    ] {
        ok(d, args);
        let name = args[args.iter().position(|a| *a == "--out").unwrap() + 1];
        let bytes = std::fs::read(d.join(name)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}");
    }
    let err = refused(d, &["plot", "map.csv", "--png", "--out", "map.svg"]);
    assert!(err.contains("--png"), "{err}");
}

#[test]
fn plot_refuses_a_file_it_does_not_know_naming_what_it_expected() {
    let d = inputs();
    std::fs::write(d.join("stranger.csv"), "a,b,c\n1,2,3\n").unwrap();
    let err = refused(d, &["plot", "stranger.csv"]);
    for kind in ["a,b,c", "sweep", "map", "simulate", "envelope"] {
        assert!(err.contains(kind), "{kind}: {err}");
    }
    std::fs::write(d.join("stranger.json"), "{\"hello\": 1}").unwrap();
    let err = refused(d, &["plot", "stranger.json"]);
    assert!(err.contains("hello") && err.contains("expected"), "{err}");
    // The run log is bearing's, but not a result.
    let err = refused(d, &["plot", "sweep.run.json"]);
    assert!(err.contains("expected"), "{err}");
    let err = refused(d, &["plot", "missing.csv"]);
    assert!(err.contains("missing.csv"), "{err}");
    assert!(!d.join("stranger.svg").exists());
}

#[test]
fn plot_refuses_a_run_or_envelope_without_its_summary_or_with_another_s() {
    let d = inputs();
    std::fs::copy(d.join("run.csv"), d.join("alone.csv")).unwrap();
    let err = refused(d, &["plot", "alone.csv"]);
    assert!(
        err.contains("alone.json") && err.contains("--summary"),
        "{err}"
    );
    // The summary of another run (0.1 s, not 0.2 s) is not this one's.
    ok(
        d,
        &[
            "simulate",
            "--set",
            "speed_rpm=1200",
            "--transient-s",
            "0.2",
            "--duration-s",
            "0.1",
            "--summary",
            "short.json",
        ],
    );
    let err = refused(d, &["plot", "run.csv", "--summary", "short.json"]);
    assert!(err.contains("not its summary"), "{err}");
    // An envelope summary is no run summary, and the other way round.
    let err = refused(d, &["plot", "run.csv", "--summary", "envelope.json"]);
    assert!(err.contains("not the summary"), "{err}");
    let err = refused(d, &["plot", "envelope.csv", "--summary", "run.json"]);
    assert!(err.contains("envelope"), "{err}");
    // A table whose samples are not beside it.
    std::fs::copy(d.join("sweep-table.csv"), d.join("lonely-table.csv")).unwrap();
    let err = refused(d, &["plot", "lonely-table.csv"]);
    assert!(
        err.contains("lonely.csv") && err.contains("--table"),
        "{err}"
    );
}

#[test]
fn plot_never_overwrites_what_it_reads() {
    let d = inputs();
    let before = std::fs::read(d.join("sweep-table.csv")).unwrap();
    let err = refused(d, &["plot", "sweep.csv", "--out", "sweep-table.csv"]);
    assert!(err.contains("input"), "{err}");
    assert_eq!(std::fs::read(d.join("sweep-table.csv")).unwrap(), before);
}
