//! Sweeps (issue 3): output independent of the thread count, warm starts, and the
//! tolerance independence of what the figures report.

use bearing_campaign::report::SweepReport;
use bearing_core::config::Params;
use bearing_core::dynamics::classify::Regime;
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::steady::{analyse, SteadySpec};
use bearing_core::dynamics::sweep::{
    cold_start, run_sweep, sweep_point, Direction, SweepParameter, SweepSpec,
};

fn small_speed_sweep() -> SweepSpec {
    SweepSpec {
        parameter: SweepParameter::SPEED,
        from: 2800.0,
        to: 3200.0,
        step: 50.0,
        direction: Direction::Both,
        transient_s: 0.05,
        samples: 100,
        section: SectionPeriod::Vc,
        block_size: 3,
        load_follows_weight: false,
    }
}

#[test]
fn sweep_output_is_byte_identical_for_any_threads_and_lanes() {
    let params = Params::paper();
    let spec = small_speed_sweep();
    let run = |threads, lanes| {
        crate::util::on_threads(threads, || {
            run_sweep(&params, &spec, lanes, &|_, _| {}).unwrap()
        })
    };
    let one = run(1, 1);
    assert_eq!(one.points.len(), 18);
    // and the provenance differs only in wall time and thread count
    let strip = |mut v: serde_json::Value| {
        v["wall_s"] = serde_json::Value::Null;
        v["threads"] = serde_json::Value::Null;
        v["solver"]["statistics"]["wall_s"] = serde_json::Value::Null;
        v
    };
    for (threads, lanes) in [(2, 1), (1, 4), (2, 4), (1, 8), (2, 8), (2, 2)] {
        let other = run(threads, lanes);
        let case = format!("{threads} threads, {lanes} lanes");
        assert_eq!(one.samples_csv(), other.samples_csv(), "{case}");
        assert_eq!(one.table_csv(), other.table_csv(), "{case}");
        assert_eq!(
            strip(one.provenance_json()),
            strip(other.provenance_json()),
            "{case}"
        );
    }
}

#[test]
fn sweep_csv_headers_state_units_and_rows_are_complete() {
    let params = Params::paper();
    let spec = SweepSpec {
        direction: Direction::Up,
        from: 900.0,
        to: 1000.0,
        ..small_speed_sweep()
    };
    let r = run_sweep(&params, &spec, 4, &|_, _| {}).unwrap();
    let samples = r.samples_csv();
    assert!(samples.starts_with("speed_rpm,direction,sample,y_m\n"));
    assert_eq!(samples.lines().count(), 1 + 3 * 100);
    let table = r.table_csv();
    assert!(
        table.starts_with(
            "speed_rpm,direction,class,period,k01,lyapunov_per_s,lyapunov_2_per_s,y_min_m,y_max_m,q_max_m,flag\n"
        ),
        "{table}"
    );
    // 900-1000 rpm at gap 10 µm is periodic (the paper's Fig. 5j, 900 rpm): one
    // point per forcing period, seven per VC section.
    for p in &r.points {
        assert_eq!(
            p.obs.regime,
            Regime::Periodic { period: 1 },
            "{} rpm",
            p.value
        );
        assert!(p.obs.lyapunov < 0.0);
    }
}

#[test]
fn warm_start_continues_from_the_previous_value() {
    // Inside a block each value must start from the previous value's hand-over
    // state: the sweep equals a chain of sweep_point calls fed by hand, bit for bit.
    // 2800-3000 rpm is chaotic at places, so a start state that was ignored or
    // replaced (a cold start) gives different sections, which the last assertion
    // checks, so this test can fail.
    let params = Params::paper();
    let spec = SweepSpec {
        direction: Direction::Up,
        from: 2800.0,
        to: 3000.0,
        block_size: 8,
        ..small_speed_sweep()
    };
    let swept = run_sweep(&params, &spec, 4, &|_, _| {}).unwrap();
    let mut state = cold_start(&params, &spec, 2800.0).unwrap();
    let mut chained = vec![];
    for v in spec.values() {
        let point = sweep_point(&params, &spec, v, Direction::Up, state).unwrap();
        state = point.handover;
        chained.push(point);
    }
    for (a, b) in swept.points.iter().zip(&chained) {
        assert_eq!(a.value, b.value);
        assert_eq!(a.obs.section, b.obs.section, "{} rpm", a.value);
    }
    let last = spec.values()[4];
    let cold = sweep_point(
        &params,
        &spec,
        last,
        Direction::Up,
        cold_start(&params, &spec, last).unwrap(),
    )
    .unwrap();
    assert_ne!(
        cold.obs.section, chained[4].obs.section,
        "the start state must matter"
    );
}

#[test]
fn paper_tolerance_resolves_the_spectrum() {
    // The tolerance the paper set uses (rel 1e-6, abs 1e-3 nm) against one ten times
    // tighter: at 1200 rpm (periodic) the labelled peaks must agree in frequency
    // within a tenth of a bin (the interpolated peak position moves with the
    // amplitudes of the neighbouring bins) and in amplitude within 1%; at 3000 rpm (chaotic, so the
    // trajectories separate) the forced lines f_vc and f_r must agree within 10% and
    // the regime must be the same.
    for (rpm, amp_tol) in [("1200", 0.01), ("3000", 0.10)] {
        let spec = SteadySpec {
            transient_s: 0.2,
            duration_s: 1.0,
            ..SteadySpec::default()
        };
        let base = Params::paper().set("speed_rpm", rpm).unwrap();
        let tight = base
            .with_overrides(&["rel_tol=1e-7", "abs_tol_nm=1e-4"])
            .unwrap();
        let (a, b) = (
            analyse(&base, &spec).unwrap(),
            analyse(&tight, &spec).unwrap(),
        );
        assert_eq!(a.obs.regime, b.obs.regime, "{rpm} rpm");
        let n = if rpm == "1200" { 4 } else { 2 };
        let forced: Vec<_> = a
            .peaks
            .iter()
            .filter(|p| p.label.is_some())
            .take(n)
            .collect();
        for pa in forced {
            let pb = b
                .peaks
                .iter()
                .find(|p| p.label == pa.label)
                .unwrap_or_else(|| panic!("{rpm} rpm: {:?} missing when tightened", pa.label));
            assert!(
                (pa.freq_hz - pb.freq_hz).abs() < 0.1 * a.spectrum.df,
                "{rpm} rpm {:?}: {} vs {} Hz",
                pa.label,
                pa.freq_hz,
                pb.freq_hz
            );
            let rel = (pa.amplitude - pb.amplitude).abs() / pa.amplitude;
            assert!(rel < amp_tol, "{rpm} rpm {:?}: {rel}", pa.label);
        }
    }
}

#[test]
fn a_mass_sweep_can_carry_the_weight_as_load() {
    // With the flag each mass m gets W = m g; without it W stays the set's 5.886 N.
    // Other parameters refuse the flag.
    let params = Params::paper();
    let spec = SweepSpec {
        parameter: SweepParameter::MASS,
        from: 0.4,
        to: 1.2,
        step: 0.4,
        load_follows_weight: true,
        ..small_speed_sweep()
    };
    let heavy = spec.params_at(&params, 1.2).unwrap();
    assert!((heavy.operating.radial_load_n - 1.2 * 9.806_65).abs() < 1e-9);
    let fixed = SweepSpec {
        load_follows_weight: false,
        ..spec.clone()
    };
    assert_eq!(
        fixed
            .params_at(&params, 1.2)
            .unwrap()
            .operating
            .radial_load_n,
        5.886
    );
    let speed = SweepSpec {
        load_follows_weight: true,
        ..small_speed_sweep()
    };
    let err = speed.validate(&params).unwrap_err().to_string();
    assert!(
        err.contains("load_follows_weight") && err.contains("mass"),
        "{err}"
    );
}
