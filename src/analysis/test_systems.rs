//! Systems with known answers shared by the analysis tests.

/// `n` iterates of the logistic map x -> r x (1 - x) from `x0`, after `skip`
/// iterates dropped: period-doubling for r in (3, 3.57), chaos with exponent ln 2
/// at r = 4.
pub fn logistic(r: f64, x0: f64, n: usize, skip: usize) -> Vec<f64> {
    let mut x = x0;
    for _ in 0..skip {
        x = r * x * (1.0 - x);
    }
    (0..n)
        .map(|_| {
            x = r * x * (1.0 - x);
            x
        })
        .collect()
}
