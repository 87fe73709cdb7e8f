//! One simulation of the rotor: the model of [`crate::model`] integrated by
//! [`crate::solver::Dopri5`] from the static rest position, a transient dropped, then
//! sampled through dense output (uniformly for time series and spectra, or at the
//! instants of a Poincaré section). Memory is what the caller keeps of the samples,
//! never the steps.

use crate::config::Params;
use crate::dynamics::lanes::{now, Seat, Steps};
use crate::model::{RotorBearing, State};
use crate::solver::{Dopri5, Dopri5Params, SolverError, Stats};
use nalgebra::{Matrix2, Vector2};

/// A model together with its integrator, positioned at some `(t, y)`: its own
/// integrator, or a lane of an executor ([`crate::dynamics::lanes`]), where the
/// exponents' tangent system of the run sits too.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The model being integrated, built from the run's parameter set.
    pub model: RotorBearing,
    solver: Steps<4>,
    seat: Option<Seat>,
}

/// Uniform samples of a run: `t` in s, `states` `[u, v, u', v']` in m and m/s.
#[derive(Debug, Clone, Default)]
pub struct TimeSeries {
    /// The sample instants, s, evenly spaced.
    pub t: Vec<f64>,
    /// The state `[u, v, u', v']` at each instant.
    pub states: Vec<State>,
}

impl TimeSeries {
    /// Y = v, the vertical displacement the paper plots, m.
    pub fn y(&self) -> Vec<f64> {
        self.states.iter().map(|s| s[1]).collect()
    }

    /// Samples per second, Hz, from the first and last instants (0 with fewer than
    /// two samples).
    pub fn sample_rate(&self) -> f64 {
        if self.t.len() < 2 {
            return 0.0;
        }
        (self.t.len() - 1) as f64 / (self.t[self.t.len() - 1] - self.t[0])
    }
}

/// Largest step in units of the contact mode's period over 2 pi: h w_contact at most
/// 1.5 keeps the mode's eigenvalues well inside DOPRI5's stability region. Without
/// it, a settled state (n = 0, or a response following the forcing slowly) lets the
/// step grow to the stability boundary, where the integrator sustains a spurious
/// ringing at the contact mode (measured 2e-11 m at n = 0) that reads as motion.
pub const MAX_STEP_CONTACT_RADIANS: f64 = 1.5;

/// The Dormand-Prince settings a parameter set asks for. Displacements get
/// `abs_tol_nm`; velocities that times the contact-mode angular frequency, their
/// natural scale; the step is bounded by [`MAX_STEP_CONTACT_RADIANS`].
pub fn solver_params(model: &RotorBearing, params: &Params) -> Dopri5Params<4> {
    let omega = model.contact_mode_omega();
    let a_pos = params.solver.abs_tol_nm * 1e-9;
    let a_vel = a_pos * omega;
    Dopri5Params::new(params.solver.rel_tol, [a_pos, a_pos, a_vel, a_vel])
        .expect("validated tolerances are positive and finite")
        .with_h_max(MAX_STEP_CONTACT_RADIANS / omega)
}

/// Static rest position under the radial load with the cage at time `t` (no
/// unbalance, no motion): Newton on `F_b(q) - k q + (0, -W) = 0` with a
/// finite-difference Jacobian, started below the centre by half the gap plus the
/// single-ball Hertz deflection. Returns the centre when nothing loads the rotor.
pub fn static_equilibrium(model: &RotorBearing, t: f64) -> [f64; 2] {
    if model.load <= 0.0 {
        return [0.0, 0.0];
    }
    let residual = |q: Vector2<f64>| {
        let f = model.bearing_force(t, [q.x, q.y]);
        Vector2::new(
            f[0] - model.stiffness * q.x,
            f[1] - model.stiffness * q.y - model.load,
        )
    };
    let hertz = (model.load / model.bearing.c_b).powf(2.0 / 3.0);
    let mut q = Vector2::new(0.0, -(0.5 * model.bearing.gap + hertz));
    let h = 1e-3 * hertz.max(1e-9);
    for _ in 0..100 {
        let r = residual(q);
        let mut jac = Matrix2::zeros();
        for j in 0..2 {
            let mut dq = Vector2::zeros();
            dq[j] = h;
            let col = (residual(q + dq) - residual(q - dq)) / (2.0 * h);
            jac.set_column(j, &col);
        }
        let Some(inv) = jac.try_inverse() else { break };
        let step = inv * r;
        // Damped Newton: never move more than one Hertz deflection at a time, so the
        // iteration cannot jump out of contact where the Jacobian vanishes.
        let scale = (hertz / step.norm().max(1e-300)).min(1.0);
        q -= step * scale;
        if step.norm() < 1e-15 {
            break;
        }
    }
    [q.x, q.y]
}

impl Simulation {
    /// Start at the static rest position at `t = 0`, at rest.
    pub fn new(params: &Params) -> Simulation {
        let model = RotorBearing::from_params(params);
        let q = static_equilibrium(&model, 0.0);
        Simulation::from_state(params, 0.0, [q[0], q[1], 0.0, 0.0])
    }

    /// Start from a given state (a warm start from another run's end).
    pub fn from_state(params: &Params, t0: f64, y0: State) -> Simulation {
        Simulation::seated(params, t0, y0, None)
    }

    /// [`Self::from_state`] in the lane `seat` if there is one.
    pub(crate) fn seated(params: &Params, t0: f64, y0: State, seat: Option<&Seat>) -> Simulation {
        let model = RotorBearing::from_params(params);
        let sp = solver_params(&model, params);
        let solver = match seat {
            Some(seat) => seat.main(&model, sp, t0, y0),
            None => Steps::Own(Dopri5::new(&model, sp, t0, y0)),
        };
        Simulation {
            model,
            solver,
            seat: seat.cloned(),
        }
    }

    /// The lane the run sits in, if any.
    pub(crate) fn seat(&self) -> Option<&Seat> {
        self.seat.as_ref()
    }

    /// Where the integrator stands, s: the end of its last accepted step (at or a
    /// little beyond the last instant asked for).
    pub fn t(&self) -> f64 {
        self.solver.t()
    }

    /// The state `[u, v, u', v']` at [`Self::t`], m and m/s.
    pub fn state(&self) -> State {
        self.solver.state()
    }

    /// The main trajectory's solver statistics so far (the exponents' tangent
    /// integration has its own).
    pub fn stats(&self) -> Stats {
        self.solver.stats()
    }

    /// Integrate to `t_end` and return the state there (from dense output).
    ///
    /// # Errors
    ///
    /// The solver's ([`crate::solver::Dopri5::advance_to`]).
    ///
    /// # Panics
    ///
    /// For a run seated in a lane, which its executor drives.
    pub fn advance_to(&mut self, t_end: f64) -> Result<State, SolverError> {
        now(self.advance(t_end))
    }

    /// [`Self::advance_to`], waiting for the lane's steps if the run sits in one.
    ///
    /// # Errors
    ///
    /// As [`Self::advance_to`].
    pub(crate) async fn advance(&mut self, t_end: f64) -> Result<State, SolverError> {
        self.solver.advance(&self.model, t_end).await
    }

    /// Integrate through the instants `times` (increasing, not before the current
    /// time) and hand each with its state to `f`.
    ///
    /// # Errors
    ///
    /// The first error of [`Self::advance_to`] (an instant before the last step
    /// included); the instants before it have been handed to `f`.
    ///
    /// # Panics
    ///
    /// For a run seated in a lane, as [`Self::advance_to`].
    pub fn sample_at(
        &mut self,
        times: impl IntoIterator<Item = f64>,
        mut f: impl FnMut(f64, &State),
    ) -> Result<(), SolverError> {
        for t in times {
            let y = self.advance_to(t)?;
            f(t, &y);
        }
        Ok(())
    }
}
