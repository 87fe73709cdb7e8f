//! Classical fixed-step fourth-order Runge-Kutta, for cross-checks of [`super::Dopri5`].

use super::System;

/// Integrate `n_steps` steps of size `h` from `(t0, y0)`; return the final state.
pub fn rk4<const N: usize, S: System<N>>(
    sys: &S,
    t0: f64,
    y0: [f64; N],
    h: f64,
    n_steps: u64,
) -> [f64; N] {
    let (mut k1, mut k2, mut k3, mut k4) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
    let mut y = y0;
    let mut tmp = [0.0; N];
    for step in 0..n_steps {
        // t from the step count, not by accumulation, so long runs do not drift.
        let t = t0 + step as f64 * h;
        sys.rhs(t, &y, &mut k1);
        for i in 0..N {
            tmp[i] = y[i] + 0.5 * h * k1[i];
        }
        sys.rhs(t + 0.5 * h, &tmp, &mut k2);
        for i in 0..N {
            tmp[i] = y[i] + 0.5 * h * k2[i];
        }
        sys.rhs(t + 0.5 * h, &tmp, &mut k3);
        for i in 0..N {
            tmp[i] = y[i] + h * k3[i];
        }
        sys.rhs(t + h, &tmp, &mut k4);
        for i in 0..N {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    y
}
