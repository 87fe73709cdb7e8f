//! The claims evaluator on cases with known answers, and bad input to `bearing claims`.
//!
//! Known answers: a small claims file with cheap runs is evaluated once for the
//! paper's parameter set to read each statistic's measured value. A claim whose target
//! is that value holds; moving one target past its tolerance fails exactly that claim,
//! and its distance grows as the target moves further. The runs are made once and
//! judged many times ([`claims::judge_all`]).

use crate::util::bearing;
use bearing_core::dynamics::lanes::default_lanes;

use bearing_core::config::Params;
use bearing_paper::claims::{self, ClaimSet, Evaluation, Outputs, Profile, Readings};

use std::sync::OnceLock;

/// Cheap runs: about a second of CPU together.
const RUNS: &str = r#"
[runs.point]
kind = "point"
speed_rpm = 1200.0
transient_s = 0.2
duration_s = 0.5
sample_rate_hz = 2000.0
section_samples = 20

[runs.compare]
kind = "compare"
speed_rpm = 840.0
transient_s = 0.3
duration_s = 0.5
sample_rate_hz = 2000.0
section_samples = 20

[runs.sweep]
kind = "sweep"
parameter = "speed"
from = 0.0
to = 6000.0
step = 500.0
direction = "both"
transient_s = 0.1
samples = 20
"#;

/// One claim: id, run and the body of its `[claim.check]` table.
fn claim(id: &str, run: &str, check: &str) -> String {
    format!(
        "[[claim]]\nid = \"{id}\"\ngroup = \"g\"\nfigure = \"-\"\npaper = \"-\"\nquote = \"-\"\nrun = \"{run}\"\n[claim.check]\n{check}\n"
    )
}

fn set_of(claims: &[String]) -> ClaimSet {
    ClaimSet::parse(&format!("{RUNS}\n{}", claims.concat()), "test").unwrap()
}

/// The runs, made once for all tests of this file.
fn outputs() -> &'static Outputs {
    static OUT: OnceLock<Outputs> = OnceLock::new();
    OUT.get_or_init(|| {
        // Any claim per run makes the run needed.
        let probe = set_of(&[
            claim(
                "p",
                "point",
                "measure = \"strongest_line\"\nline = \"f_vc\"",
            ),
            claim(
                "c",
                "compare",
                "measure = \"phase_difference\"\nmin_degrees = 1.0",
            ),
            claim("s", "sweep", "measure = \"jumps\"\ndirection = \"up\"\nfrom = 0.0\nto = 6000.0\nmin_jumps = 1\nmin_ratio = 1.5\nmin_step = 0.1"),
        ]);
        claims::run_all(&probe, &Params::paper(), Profile::Quick, default_lanes()).unwrap()
    })
}

fn judge(claims: &[String]) -> Evaluation {
    claims::judge_all(
        &set_of(claims),
        outputs(),
        Profile::Quick,
        Readings::default(),
    )
}

/// The measured value of one check (its `value`).
fn measured(run: &str, check: &str) -> f64 {
    let e = judge(&[claim("x", run, check)]);
    let v = e.claims[0].outcome.value;
    assert!(v.is_finite(), "{check}: {:?}", e.claims[0].outcome);
    v
}

/// A claim whose target is its measured value, and how to move the target by a
/// step `k` = 1, 2 past its tolerance.
struct Case {
    id: &'static str,
    run: &'static str,
    check: Box<dyn Fn(f64) -> String>,
    /// The target that the measured value meets exactly.
    at: f64,
    /// The target moved past the tolerance, further for larger `k`.
    moved: Box<dyn Fn(u32) -> f64>,
}

fn cases() -> Vec<Case> {
    let mut out = vec![];
    // A boundary: the first speed that is self-excited (torus) or chaotic, ± 100 rpm
    // (at the quick profile's short records the paper's set shows a torus before any
    // chaos). Moved by 150 and 300 rpm.
    let chaos = |t: f64| {
        format!(
            "measure = \"first_class\"\ndirection = \"up\"\nclasses = [\"chaotic\", \"torus\"]\ntarget = {t:?}\ntolerance = 100.0"
        )
    };
    let v = measured("sweep", &chaos(0.0));
    out.push(Case {
        id: "boundary",
        run: "sweep",
        check: Box::new(chaos),
        at: v,
        moved: Box::new(move |k| v + 150.0 * f64::from(k)),
    });
    // The stable fraction over the whole sweep: raised towards 1.
    let stable = |m: f64| {
        format!(
            "measure = \"fraction\"\ndirection = \"up\"\nfrom = 0.0\nto = 6000.0\nclasses = [\"equilibrium\", \"periodic\"]\nmin_fraction = {m:?}"
        )
    };
    let v = measured("sweep", &stable(1e-9));
    assert!(
        v > 0.0 && v < 1.0,
        "the sweep should mix stable and unstable values: {v}"
    );
    out.push(Case {
        id: "fraction",
        run: "sweep",
        check: Box::new(stable),
        at: v,
        moved: Box::new(move |k| v + (1.0 - v) * f64::from(k) / 2.0),
    });
    // The response over the upper half against the lower half: raised 1.5 and 3 times.
    let ratio = |m: f64| {
        format!(
            "measure = \"response_ratio\"\ndirection = \"up\"\nband = [3000.0, 6000.0]\nreference = [0.0, 2500.0]\nmin_ratio = {m:?}"
        )
    };
    let v = measured("sweep", &ratio(1e-9));
    out.push(Case {
        id: "ratio",
        run: "sweep",
        check: Box::new(ratio),
        at: v,
        moved: Box::new(move |k| v * 1.5 * f64::from(k)),
    });
    // The harmonics of f_vc at 1200 rpm: their weakest share, raised 1.5 and 3 times.
    let present = |m: f64| {
        format!("measure = \"lines_present\"\nlines = [\"2f_vc\", \"3f_vc\"]\nmin_relative = {m:?}")
    };
    let v = measured("point", &present(1e-9));
    out.push(Case {
        id: "present",
        run: "point",
        check: Box::new(present),
        at: v,
        moved: Box::new(move |k| (v * 1.5 * f64::from(k)).min(1.0)),
    });
    // f_r at 1200 rpm as a line that should be absent: its share, lowered.
    let absent =
        |m: f64| format!("measure = \"line_absent\"\nline = \"f_r\"\nmax_relative = {m:?}");
    let v = measured("point", &absent(1.0));
    out.push(Case {
        id: "absent",
        run: "point",
        check: Box::new(absent),
        at: v,
        moved: Box::new(move |k| v / (1.5 * f64::from(k))),
    });
    // The phase difference of the two models: raised 2 and 4 times.
    let phase = |m: f64| format!("measure = \"phase_difference\"\nmin_degrees = {m:?}");
    let v = measured("compare", &phase(1e-9)).abs();
    out.push(Case {
        id: "phase",
        run: "compare",
        check: Box::new(phase),
        at: v,
        moved: Box::new(move |k| v * 2.0 * f64::from(k)),
    });
    // The amplitude difference of the two models: raised 2 and 4 times.
    let amp = |m: f64| format!("measure = \"amplitude_difference\"\nmin_relative = {m:?}");
    let v = measured("compare", &amp(1e-9));
    out.push(Case {
        id: "amplitude",
        run: "compare",
        check: Box::new(amp),
        at: v,
        moved: Box::new(move |k| v * 2.0 * f64::from(k)),
    });
    out
}

#[test]
fn targets_at_the_measured_values_pass_and_moved_targets_fail_alone() {
    let cases = cases();
    let at: Vec<String> = cases
        .iter()
        .map(|c| claim(c.id, c.run, &(c.check)(c.at)))
        .collect();
    let e = judge(&at);
    for j in &e.claims {
        assert!(j.outcome.pass, "{}: {:?}", j.id, j.outcome);
        assert_eq!(j.outcome.distance, 0.0);
    }
    for (i, case) in cases.iter().enumerate() {
        let mut last = 0.0;
        for k in 1..=2 {
            let mut moved = at.clone();
            moved[i] = claim(case.id, case.run, &(case.check)((case.moved)(k)));
            let e = judge(&moved);
            let failed: Vec<&str> = e
                .claims
                .iter()
                .filter(|c| !c.outcome.pass)
                .map(|c| c.id.as_str())
                .collect();
            assert_eq!(failed, vec![case.id], "moved {} by step {k}", case.id);
            let d = e.claims[i].outcome.distance;
            assert!(
                d > last,
                "{}: distance {d} after {last} at step {k}",
                case.id
            );
            last = d;
        }
    }
}

#[test]
fn evaluate_is_run_all_then_judge_all() {
    let set = set_of(&[claim(
        "p",
        "point",
        "measure = \"lines_present\"\nlines = [\"f_r\"]\nmin_relative = 0.05",
    )]);
    let whole = claims::evaluate(
        &set,
        &Params::paper(),
        Profile::Quick,
        Readings::default(),
        default_lanes(),
    )
    .unwrap();
    let parts = judge(&[claim(
        "p",
        "point",
        "measure = \"lines_present\"\nlines = [\"f_r\"]\nmin_relative = 0.05",
    )]);
    assert_eq!(
        whole.claims[0].outcome.measured,
        parts.claims[0].outcome.measured
    );
}

#[test]
fn the_committed_claims_file_reads() {
    let set = ClaimSet::embedded();
    assert!(set.claims.len() >= 20);
    // One speed sweep serves every Fig. 4 claim and the jumping phenomenon.
    let sweeps = set
        .claims
        .iter()
        .filter(|c| c.group == "fig04" || c.group == "jumping")
        .map(|c| c.run.as_str())
        .collect::<std::collections::BTreeSet<_>>();
    assert_eq!(sweeps.len(), 1, "{sweeps:?}");
}

#[test]
fn a_claim_without_the_papers_words_is_refused() {
    let text = format!(
        "{RUNS}\n{}",
        claim(
            "x",
            "point",
            "measure = \"strongest_line\"\nline = \"f_vc\""
        )
    )
    .replace("quote = \"-\"", "quote = \"  \"");
    let err = ClaimSet::parse(&text, "test").unwrap_err().to_string();
    assert!(
        err.contains("claim `x`") && err.contains("`quote`"),
        "{err}"
    );
    let without = text.replace("quote = \"  \"\n", "");
    let err = ClaimSet::parse(&without, "test").unwrap_err().to_string();
    assert!(err.contains("quote"), "{err}");
}

#[test]
fn a_check_on_the_wrong_kind_of_run_is_refused() {
    let err = ClaimSet::parse(
        &format!(
            "{RUNS}\n{}",
            claim("x", "point", "measure = \"jumps\"\ndirection = \"up\"\nfrom = 0.0\nto = 6000.0\nmin_jumps = 1\nmin_ratio = 1.5\nmin_step = 0.1")
        ),
        "test",
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("claim `x`") && err.contains("Point run"),
        "{err}"
    );
    let err = ClaimSet::parse(
        &format!(
            "{RUNS}\n{}",
            claim("x", "nosuch", "measure = \"jumps\"\ndirection = \"up\"\nfrom = 0.0\nto = 6000.0\nmin_jumps = 1\nmin_ratio = 1.5\nmin_step = 0.1")
        ),
        "test",
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("nosuch"), "{err}");
}

/// `bearing claims ARGS --out FILE`: exit 2, every needle in stderr, FILE not written.
fn refused(name: &str, args: &[&str], needles: &[&str]) {
    let dir = std::env::temp_dir().join(format!("bd-claims-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out_file = dir.join("claims.json");
    let mut all = vec!["claims", "--out", out_file.to_str().unwrap()];
    all.extend_from_slice(args);
    let out = bearing(&all);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{name}: {err}");
    for n in needles {
        assert!(err.contains(n), "{name}: `{n}` not in: {err}");
    }
    assert!(!out_file.exists(), "{name}: output written");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn unknown_claim_id_is_named() {
    refused(
        "id",
        &[
            "--profile",
            "quick",
            "--only",
            "fig04-chaos-onset,fig99-nothing",
        ],
        &["fig99-nothing", "not known", "fig04-chaos-onset"],
    );
}

#[test]
fn bad_reading_is_named() {
    refused(
        "reading-value",
        &["--profile", "quick", "--reading", "regime=fuzzy"],
        &["regime=fuzzy", "fuzzy", "strict", "visual"],
    );
    refused(
        "reading-name",
        &["--profile", "quick", "--reading", "mood=calm"],
        &["mood", "known: regime"],
    );
    refused(
        "reading-form",
        &["--profile", "quick", "--reading", "visual"],
        &["visual", "NAME=VALUE"],
    );
}

#[test]
fn bad_profile_is_named() {
    refused(
        "profile",
        &["--profile", "fast"],
        &["fast", "quick", "paper"],
    );
}

#[test]
fn a_report_without_markers_is_refused_and_left_alone() {
    let dir = std::env::temp_dir().join(format!("bd-claims-{}-report", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let report = dir.join("REPORT.md");
    std::fs::write(&report, "# no markers here\n").unwrap();
    let out = bearing(&[
        "claims",
        "--profile",
        "quick",
        "--update-report",
        report.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("REPORT.md") && err.contains("markers"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&report).unwrap(),
        "# no markers here\n"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// A cheap speed sweep of 16 warm-start blocks (64 values each way in blocks of 8)
/// and a point: enough chains that 8 lanes on one thread, and 8 on each of two
/// threads, are filled.
pub const LANES_CLAIMS: &str = r#"
[runs.wide]
kind = "sweep"
parameter = "speed"
from = 3000.0
to = 3630.0
step = 10.0
direction = "both"
transient_s = 0.01
samples = 16

[runs.point]
kind = "point"
speed_rpm = 1200.0
transient_s = 0.2
duration_s = 0.2
sample_rate_hz = 2000.0
section_samples = 20

[[claim]]
id = "jumps"
group = "g"
figure = "-"
paper = "-"
quote = "-"
run = "wide"
[claim.check]
measure = "jumps"
direction = "up"
from = 3000.0
to = 3630.0
min_jumps = 1
min_ratio = 1.5
min_step = 0.1

[[claim]]
id = "strongest"
group = "g"
figure = "-"
paper = "-"
quote = "-"
run = "point"
[claim.check]
measure = "strongest_line"
line = "f_vc"
"#;

/// `text` without the fields that say how it was run (`wall: 1.2ms`, `threads: 2`).
fn without_run_fields(text: &str) -> String {
    let mut out = text.to_string();
    for key in ["wall: ", "threads: "] {
        let mut kept = String::with_capacity(out.len());
        let mut rest = out.as_str();
        while let Some(i) = rest.find(key) {
            kept.push_str(&rest[..i]);
            rest = &rest[i..];
            rest = &rest[rest.find([',', '}']).unwrap_or(rest.len())..];
        }
        kept.push_str(rest);
        out = kept;
    }
    out
}

#[test]
fn runs_and_verdicts_are_the_same_bits_at_any_lanes_and_threads() {
    let set = ClaimSet::parse(LANES_CLAIMS, "test").unwrap();
    let params = Params::paper();
    // Every number of every run (Debug prints each f64 exactly) and the report.
    let at = |threads: usize, lanes: usize| {
        crate::util::on_threads(threads, || {
            let outputs = claims::run_all(&set, &params, Profile::Quick, lanes).unwrap();
            let e = claims::judge_all(&set, &outputs, Profile::Quick, Readings::default());
            let json = claims::report::json(&e, &params);
            (
                without_run_fields(&format!("{outputs:?}")),
                json.to_string(),
            )
        })
    };
    let (runs, report) = at(1, 1);
    assert!(runs.len() > 100_000, "the runs hold the samples");
    for threads in [1, 2] {
        for lanes in [1, 4, 8] {
            let (r, j) = at(threads, lanes);
            assert!(r == runs, "{threads} threads, {lanes} lanes: other runs");
            assert!(
                j == report,
                "{threads} threads, {lanes} lanes: other report"
            );
        }
    }
}
