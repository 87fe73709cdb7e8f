//! The sweep grid: `SweepSpec::values` from `--from`, `--to`, `--step`, and the
//! validation of a sweep before any work. The grid must never pass `--to` (it once
//! generated 10000.001 kg for a sweep to 10000 kg, and failed on its own value),
//! must reach `--to` when `--to` is on the grid up to floating-point error, and
//! every value must be a valid parameter set.

use bearing_core::config::Params;
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::sweep::{Direction, SpecError, SweepParameter, SweepSpec};
use proptest::prelude::*;

fn spec(parameter: SweepParameter, from: f64, to: f64, step: f64) -> SweepSpec {
    SweepSpec {
        parameter,
        from,
        to,
        step,
        direction: Direction::Up,
        transient_s: 0.1,
        samples: 20,
        section: SectionPeriod::Vc,
        block_size: 4,
        load_follows_weight: false,
    }
}

#[test]
fn mass_grid_to_ten_tonnes_stops_below_to() {
    let s = spec(SweepParameter::MASS, 0.001, 10_000.0, 2500.0);
    assert_eq!(s.values(), vec![0.001, 2500.001, 5000.001, 7500.001]);
    s.validate(&Params::paper()).unwrap();
}

#[test]
fn grids_whose_end_is_on_the_step_reach_it() {
    let v = spec(SweepParameter::SPEED, 0.0, 6000.0, 50.0).values();
    assert_eq!((v.len(), v[120]), (121, 6000.0));
    // 0.3 / 0.1 = 2.9999999999999996 in floating point; the grid still ends at 0.3.
    let gap: SweepParameter = "gap".parse().unwrap();
    assert_eq!(spec(gap, 0.0, 0.3, 0.1).values(), vec![0.0, 0.1, 0.2, 0.3]);
    // fig13's grid: 113 masses from 0.2 to 3.0.
    let v = spec(SweepParameter::MASS, 0.2, 3.0, 0.025).values();
    assert_eq!((v.len(), v[112]), (113, 3.0));
}

#[test]
fn a_value_out_of_range_names_the_key_once() {
    let err = spec(SweepParameter::SPEED, -10.0, 50.0, 10.0)
        .validate(&Params::paper())
        .unwrap_err();
    assert!(matches!(err, SpecError::Value { .. }));
    let text = err.to_string();
    assert_eq!(
        text.matches("speed_rpm").count(),
        2,
        "key and range: {text}"
    );
    assert!(std::error::Error::source(&err).is_none(), "printed once");
}

#[test]
fn the_first_value_the_solver_cannot_take_is_named_up_front() {
    // Damping 0..1e6 N s/m is within its range, but at 0.6 kg every value above
    // 6e5 N s/m is too stiff for the solver. Every value is validated in order, so
    // the message names the first refused one (7e5), not the last (1e6).
    let damping: SweepParameter = "damping".parse().unwrap();
    let err = spec(damping, 0.0, 1.0e6, 1.0e5)
        .validate(&Params::paper())
        .unwrap_err()
        .to_string();
    assert!(err.contains("700000") && err.contains("too stiff"), "{err}");
}

proptest! {
    /// Any accepted grid increases, stays within [from, to], and would pass `to`
    /// with one more step (beyond rounding).
    #[test]
    fn the_grid_stays_within_from_and_to(
        from in -1.0e4f64..1.0e4,
        span in 0.0f64..1.0e4,
        step in 1.0e-3f64..1.0e3,
    ) {
        let to = from + span;
        prop_assume!(span / step < 10_000.0);
        let v = spec(SweepParameter::SPEED, from, to, step).values();
        prop_assert!(!v.is_empty());
        prop_assert!(v.windows(2).all(|w| w[0] < w[1]), "{v:?}");
        prop_assert!(v.iter().all(|&x| x <= to), "past to = {to}: {:?}", v.last());
        prop_assert!((v[0] - from).abs() <= 1e-12 * from.abs().max(1.0) + 1e-12);
        let last = *v.last().unwrap();
        prop_assert!(last + step > to - 1e-6 * step, "a value is missing before {to}");
    }
}
