//! `bearing modes` end to end, and the reading keys `angle_reading` and
//! `traditional_clearance` through the binary (issue 18, parts 3 and 4).

use crate::util::{bearing, stderr};

fn json_of(args: &[&str]) -> serde_json::Value {
    let out = bearing(args);
    assert!(out.status.success(), "{}", stderr(&out));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn without_contact_the_modes_are_sqrt_k_over_m() {
    // A gap of 1 mm against a static deflection W/k = 5.886 N / 2e5 N/m = 29 µm:
    // no ball touches, and both modes are the support's.
    let (k, m) = (2.0e5_f64, 0.8_f64);
    let j = json_of(&[
        "modes",
        "--set",
        "gap_um=1000",
        "--set",
        &format!("stiffness_n_per_m={k}"),
        "--set",
        &format!("mass_kg={m}"),
        "--no-floquet",
        "--json",
        "/dev/stdout",
    ]);
    let want = (k / m).sqrt() / (2.0 * std::f64::consts::PI);
    let zeta = 250.0 / (2.0 * (k * m).sqrt());
    let lin = &j["linearisation"];
    assert_eq!(lin["balls_in_contact"], serde_json::json!([0, 0]));
    for mode in lin["modes"].as_array().unwrap() {
        let f = mode["natural_hz"].as_f64().unwrap();
        let z = mode["damping_ratio"].as_f64().unwrap();
        eprintln!("natural {f} Hz, sqrt(k/m)/2pi = {want} Hz; zeta {z} vs {zeta}");
        assert!((f - want).abs() < 1e-9 * want, "{f} vs {want}");
        assert!((z - zeta).abs() < 1e-9, "{z} vs {zeta}");
    }
    // With contact (the paper's gap) the bearing adds its stiffness: both modes
    // lie above the support's.
    let j = json_of(&[
        "modes",
        "--set",
        &format!("stiffness_n_per_m={k}"),
        "--set",
        &format!("mass_kg={m}"),
        "--no-floquet",
        "--json",
        "/dev/stdout",
    ]);
    for mode in j["linearisation"]["modes"].as_array().unwrap() {
        assert!(mode["natural_hz"].as_f64().unwrap() > 1.01 * want, "{mode}");
    }
}

#[test]
fn modes_reports_on_stderr_and_floquet_multipliers_where_bn_is_rational() {
    let out = bearing(&["modes", "--set", "speed_rpm=1200"]);
    assert!(out.status.success());
    assert!(out.stdout.is_empty(), "data only to files");
    let err = stderr(&out);
    assert!(
        err.contains("natural Hz") && err.contains("Floquet multipliers over T_F"),
        "{err}"
    );
    let j = json_of(&[
        "modes",
        "--set",
        "speed_rpm=1200",
        "--set",
        "ball_diameter_mm=6.3",
        "--json",
        "/dev/stdout",
    ]);
    assert!(j["floquet"].is_null(), "Bn irrational: no multipliers");
    let help = bearing(&["modes", "--help"]);
    let h = String::from_utf8_lossy(&help.stdout);
    assert!(h.contains("VC period") && h.contains("Floquet"), "{h}");
}

#[test]
fn the_reading_keys_are_shown_set_and_change_the_response() {
    let out = bearing(&["params"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("angle_reading = \"atan2\"")
            && text.contains("traditional_clearance = \"half\""),
        "{text}"
    );
    let out = bearing(&[
        "params",
        "--set",
        "angle_reading=atan",
        "--set",
        "traditional_clearance=full",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("angle_reading = \"atan\"")
            && text.contains("traditional_clearance = \"full\""),
        "{text}"
    );
    let bad = bearing(&["params", "--set", "angle_reading=tan"]);
    assert_eq!(bad.status.code(), Some(2));
    // The responses differ: the Y range of a short run at 1200 rpm.
    let summary = |sets: &[&str]| -> serde_json::Value {
        let mut args = vec![
            "simulate",
            "--transient-s",
            "0.2",
            "--duration-s",
            "0.2",
            "--summary",
            "/dev/stdout",
            "--set",
            "speed_rpm=1200",
            "--set",
            "stiffness_n_per_m=1e6",
        ];
        for s in sets {
            args.push("--set");
            args.push(s);
        }
        json_of(&args)
    };
    let y = |j: &serde_json::Value| (j["y_min_m"].clone(), j["y_max_m"].clone());
    let base = summary(&[]);
    assert_eq!(
        y(&base),
        y(&summary(&["angle_reading=atan2"])),
        "default = today"
    );
    assert_ne!(y(&base), y(&summary(&["angle_reading=atan"])));
    let trad = summary(&["model=traditional"]);
    assert_ne!(
        y(&trad),
        y(&summary(&[
            "model=traditional",
            "traditional_clearance=full"
        ]))
    );
}
