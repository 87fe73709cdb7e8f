//! The simulator against independent answers (issue 2). Each test states where its
//! reference comes from and why its tolerance is what it is.

use bearing_core::config::{ContactModel, Params};
use bearing_core::dynamics::run::Simulation;
use bearing_core::dynamics::steady::{analyse, SteadySpec};
use bearing_core::model::RotorBearing;

fn paper() -> Params {
    Params::paper()
}

/// Vertical bearing force on a rotor at (0, v) with the cage standing at angle 0,
/// written here from docs/DESIGN.md §1 independently of `crates/bearing-core/src/model`: ball i at
/// theta_i = 2 pi i / N; traditional delta = v sin(theta) - c/2 along e_i; improved
/// delta = |R_c| - r_mean - c/2 along R_c / |R_c|, R_c = (0, v) + r_mean e_i.
fn reference_vertical_force(p: &Params, kind: ContactModel, v: f64) -> f64 {
    let n = p.bearing.balls as usize;
    let r = p.bearing.pitch_diameter_mm * 1e-3 / 2.0;
    let c = p.bearing.gap_um * 1e-6;
    let cb = p.bearing.hertz_constant.unwrap();
    let mut fy = 0.0;
    for i in 0..n {
        let th = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        let (ex, ey) = (th.cos(), th.sin());
        let (delta, dir_y) = match kind {
            ContactModel::Traditional => (v * ey - c / 2.0, ey),
            ContactModel::Improved => {
                let (rx, ry) = (r * ex, v + r * ey);
                let norm = (rx * rx + ry * ry).sqrt();
                // long double would be nicer; (norm - r) loses ~1e-17 m, far below the
                // micrometre deflections here.
                (norm - r - c / 2.0, ry / norm)
            }
        };
        if delta > 0.0 {
            fy -= cb * delta.powf(1.5) * dir_y;
        }
    }
    fy
}

#[test]
fn rest_position_under_load_is_the_root_of_the_static_force_balance() {
    // With the cage still (n = 0) at angle 0 a ball sits straight below the centre
    // and the ball set is symmetric about the y axis, so u = 0 and the rest position
    // is the root of F_y(0, v) = W, found here by bisection on the reference force.
    // The simulation starts 2 µm above it, at rest, and must settle onto it: damping
    // 250 N s/m on 0.6 kg decays as exp(-208 t), so after 0.2 s the start error has
    // shrunk by exp(-42); what remains is the solver's error at rel_tol 1e-10,
    // abs_tol 1e-6 nm (measured 1.3e-14 m) and the bisection's 1e-16 m. We allow
    // 1e-13 m. (At the paper tolerance, abs 1e-3 nm, the error is 2e-12 m.)
    for kind in [ContactModel::Traditional, ContactModel::Improved] {
        let p = paper()
            .with_overrides(&["speed_rpm=0", "rel_tol=1e-10", "abs_tol_nm=1e-6"])
            .unwrap()
            .set("model", kind.name())
            .unwrap();
        let w = p.operating.radial_load_n;
        let (mut lo, mut hi) = (-20e-6, 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if reference_vertical_force(&p, kind, mid) > w {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let v_ref = 0.5 * (lo + hi);
        let mut sim = Simulation::from_state(&p, 0.0, [0.0, v_ref + 2e-6, 0.0, 0.0]);
        let y = sim.advance_to(0.2).unwrap();
        assert!(y[0].abs() < 1e-13, "{kind}: u = {:e}", y[0]);
        assert!(
            (y[1] - v_ref).abs() < 1e-13,
            "{kind}: v = {:e}, root {:e}",
            y[1],
            v_ref
        );
    }
}

#[test]
fn at_280_rpm_the_response_is_pure_vc_vibration() {
    // The paper (Fig. 6): f_vc = Bn f_r = 3.5 x 4.667 Hz = 16.33 Hz dominates, with
    // 2 f_vc and 3 f_vc present and no shaft line. Dominant within one FFT bin.
    let p = paper().set("speed_rpm", "280").unwrap();
    let spec = SteadySpec {
        transient_s: 0.5,
        duration_s: 4.0,
        ..SteadySpec::default()
    };
    let run = analyse(&p, &spec).unwrap();
    let f_vc = 3.5 * 280.0 / 60.0;
    let dom = run.dominant().unwrap();
    assert!(
        (dom.freq_hz - f_vc).abs() <= run.spectrum.df,
        "dominant {} Hz, f_vc {f_vc} Hz, bin {} Hz",
        dom.freq_hz,
        run.spectrum.df
    );
    // No shaft line: the unbalance force m e w^2 = 0.5 mN at 280 rpm against a 5.9 N
    // load; the peak list keeps lines down to 1% of the strongest, and none may sit
    // at f_r above 3% of f_vc.
    let f_r = 280.0 / 60.0;
    assert!(
        !run.peaks
            .iter()
            .any(|pk| (pk.freq_hz - f_r).abs() <= run.spectrum.df
                && pk.amplitude > 0.03 * dom.amplitude),
        "a shaft line at {f_r} Hz: {:?}",
        run.peaks
    );
    for harmonic in [2.0, 3.0] {
        let f = harmonic * f_vc;
        assert!(
            run.peaks
                .iter()
                .any(|pk| (pk.freq_hz - f).abs() <= run.spectrum.df),
            "{harmonic} f_vc = {f} Hz missing from {:?}",
            run.peaks
        );
    }
}

#[test]
fn improved_and_traditional_forces_differ_at_second_order() {
    // The improved deformation is the exact distance |R_c| - r_mean - c/2; expanding
    // in |q|/r_mean, delta_imp - delta_trad = |q_perp|^2 / (2 r_mean) + O(|q|^3/r^2),
    // q_perp the part of q across the ball direction. So (i) the deformation
    // difference over that term tends to 1 as |q| shrinks, and (ii) the force
    // difference, relative to the force, shrinks like |q| / r_mean (its direction
    // turns by |q_perp| / r_mean): |dF| ~ |q|^2.5 with c = 0, a log-log slope of 2.5.
    let p = paper().set("gap_um", "0").unwrap();
    let mut trad = RotorBearing::from_params(&p);
    trad.model = ContactModel::Traditional;
    let mut imp = trad.clone();
    imp.model = ContactModel::Improved;
    let r = imp.bearing.r_mean;
    let dir = [0.6, -0.8];
    let mut force_diff = vec![];
    for s in [1e-5, 1e-6, 1e-7] {
        let q = [s * dir[0], s * dir[1]];
        let (bt, bi) = (trad.ball_contacts(0.0, q), imp.ball_contacts(0.0, q));
        for (a, b) in bt.iter().zip(&bi) {
            let e = [a.theta.cos(), a.theta.sin()];
            let qe = q[0] * e[0] + q[1] * e[1];
            let q_perp2 = s * s - qe * qe;
            let expected = q_perp2 / (2.0 * r);
            if expected > 1e-3 * s * s / r {
                let ratio = (b.deformation - a.deformation) / expected;
                // next term is O(|q|/r) relative: 4e-4 at s = 1e-5
                assert!((ratio - 1.0).abs() < 1e-3, "s {s}: ratio {ratio}");
            }
        }
        let ft = trad.bearing_force(0.0, q);
        let fi = imp.bearing_force(0.0, q);
        force_diff.push(((fi[0] - ft[0]).powi(2) + (fi[1] - ft[1]).powi(2)).sqrt());
    }
    for w in force_diff.windows(2) {
        let slope = (w[0] / w[1]).log10();
        // exact 2.5 up to the O(|q|/r) correction, < 1e-3 here
        assert!((slope - 2.5).abs() < 0.01, "slope {slope}, {force_diff:?}");
    }
}

#[test]
fn undamped_unforced_motion_conserves_energy() {
    // n = 0 (cage held still, no unbalance), c = 0, W = 0: the rotor flies through
    // the clearance and bounces off the balls. Kinetic energy plus the Hertz
    // potential 0.4 C_b delta^2.5 per loaded ball is conserved exactly by the ODE, so
    // the numerical drift must vanish as the tolerance does. At each contact onset
    // delta^1.5 has an unbounded second derivative, so every one of the ~200 impacts
    // in 0.2 s costs a local error near the tolerance: the drift measures about
    // 1e5 x rel_tol (8.6e-6 at 1e-10, 1.0e-7 at 1e-12). We require drift < 1e-6 at
    // rel_tol 1e-12, and a fall by at least 30 from 1e-10 to 1e-12 (convergence).
    for kind in [ContactModel::Traditional, ContactModel::Improved] {
        let drift = |rel_tol: &str, abs_tol_nm: &str| {
            let p = paper()
                .with_overrides(&[
                    "speed_rpm=0",
                    "damping_ns_per_m=0",
                    "radial_load_n=0",
                    "eccentricity_um=0",
                    &format!("rel_tol={rel_tol}"),
                    &format!("abs_tol_nm={abs_tol_nm}"),
                ])
                .unwrap()
                .set("model", kind.name())
                .unwrap();
            let model = RotorBearing::from_params(&p);
            let energy = |y: &[f64; 4]| {
                0.5 * model.mass * (y[2] * y[2] + y[3] * y[3])
                    + model.potential_energy(0.0, [y[0], y[1]])
            };
            let y0 = [0.0, 0.0, 0.013, -0.021];
            let e0 = energy(&y0);
            let mut sim = Simulation::from_state(&p, 0.0, y0);
            let mut contacts = 0;
            let mut worst: f64 = 0.0;
            for k in 1..=2000 {
                let y = sim.advance_to(f64::from(k) * 1e-4).unwrap();
                if model.potential_energy(0.0, [y[0], y[1]]) > 0.0 {
                    contacts += 1;
                }
                worst = worst.max((energy(&y) - e0).abs() / e0);
            }
            assert!(
                contacts > 50,
                "{kind}: the rotor must hit the balls ({contacts})"
            );
            worst
        };
        let loose = drift("1e-10", "1e-6");
        let tight = drift("1e-12", "1e-8");
        assert!(tight < 1e-6, "{kind}: relative energy drift {tight:e}");
        assert!(loose / tight > 30.0, "{kind}: drift {loose:e} -> {tight:e}");
    }
}

#[test]
fn a_run_stops_when_its_callback_says_so() {
    // At 10 rpm the 100 VC periods of the section are 171 s of rotor time: the
    // callback refuses at its third report, and the run must end there,
    // Interrupted, which is not an error (the dashboard drops stale runs this way),
    // having reported progress in [0, 1] only.
    use bearing_core::dynamics::steady::analyse_with_progress;
    use bearing_core::dynamics::Outcome;
    use std::cell::Cell;
    let p = paper().set("speed_rpm", "10").unwrap();
    let calls = Cell::new(0);
    let r = analyse_with_progress(&p, &SteadySpec::default(), &|f| {
        assert!((0.0..=1.0).contains(&f));
        calls.set(calls.get() + 1);
        calls.get() < 3
    });
    // The third report is the third sample of the history before t_0 = 12 s (two
    // shaft turns), 2/1999 of the way: t = 0.012 s.
    match r {
        Ok(Outcome::Interrupted { t_s }) => assert!((t_s - 24.0 / 1999.0).abs() < 1e-12, "{t_s}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(calls.get(), 3);
}
