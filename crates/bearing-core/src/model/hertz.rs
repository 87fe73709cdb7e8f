//! The Hertz constant C_b of a ball between two races, eqs. (10)-(12).
//!
//! Each ball touches the inner and the outer race; each contact is a Hertz point
//! contact `F = K delta^1.5`, and the two in series give (eq. 10)
//!
//! ```text
//! C_b = [ (1/K_inner)^(2/3) + (1/K_outer)^(2/3) ]^(-3/2)
//! ```
//!
//! with (eqs. 11-12) `K = (2 sqrt 2 / 3) (E / (1 - nu^2)) (sum rho)^(-1/2) (delta*)^(-3/2)`.
//! `sum rho` is the curvature sum of the contact and `delta*` the dimensionless
//! deformation of the contact ellipse, `delta* = (2 F / pi) (pi / (2 kappa^2 E))^(1/3)`,
//! where `kappa = a/b` is the ellipticity and `F`, `E` the complete elliptic integrals
//! of the first and second kind (Harris, Rolling Bearing Analysis, ch. 6). We use
//! the Hamrock-Brewe approximations for kappa, F and E (errors below 3%), which the
//! tests compare with the exact integrals.

/// Bearing geometry and material for eqs. (10)-(12), in SI.
#[derive(Debug, Clone, Copy)]
pub struct HertzInput {
    /// Ball diameter D_b.
    pub ball_diameter_m: f64,
    /// Pitch diameter D_p.
    pub pitch_diameter_m: f64,
    /// Young's modulus E of balls and races.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio nu of balls and races.
    pub poisson_ratio: f64,
    /// Inner groove radius over ball diameter, f_i (above 0.5).
    pub inner_groove_curvature: f64,
    /// Outer groove radius over ball diameter, f_o (above 0.5).
    pub outer_groove_curvature: f64,
}

/// One ball-race contact: its curvature sum and its load-deflection constant.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    /// sum rho, 1/m.
    pub curvature_sum: f64,
    /// Ellipticity kappa = a/b (Hamrock-Brewe).
    pub ellipticity: f64,
    /// delta*, dimensionless.
    pub deformation_coefficient: f64,
    /// K in N/m^1.5.
    pub stiffness: f64,
}

/// The two contacts and their series combination C_b.
#[derive(Debug, Clone, Copy)]
pub struct HertzConstant {
    /// The ball on the inner race.
    pub inner: Contact,
    /// The ball on the outer race.
    pub outer: Contact,
    /// C_b in N/m^1.5, eq. (10).
    pub c_b: f64,
}

/// C_b from geometry and material, eqs. (10)-(12).
pub fn hertz_constant(input: &HertzInput) -> HertzConstant {
    let d = input.ball_diameter_m;
    let dp = input.pitch_diameter_m;
    // Radii of curvature in the rolling (x) and transverse (y) planes: the ball is
    // convex in both; the inner race is convex in x (radius (dp - d)/2) and concave
    // in y (groove radius f_i d); the outer race concave in both.
    let inner_rho_x = 2.0 / d + 2.0 / (dp - d);
    let inner_rho_y = 2.0 / d - 1.0 / (input.inner_groove_curvature * d);
    let outer_rho_x = 2.0 / d - 2.0 / (dp + d);
    let outer_rho_y = 2.0 / d - 1.0 / (input.outer_groove_curvature * d);
    let e_eff = input.youngs_modulus_pa / (1.0 - input.poisson_ratio.powi(2));
    let inner = contact(inner_rho_x, inner_rho_y, e_eff);
    let outer = contact(outer_rho_x, outer_rho_y, e_eff);
    // eq. (10)
    let c_b = ((1.0 / inner.stiffness).powf(2.0 / 3.0) + (1.0 / outer.stiffness).powf(2.0 / 3.0))
        .powf(-1.5);
    HertzConstant { inner, outer, c_b }
}

fn contact(rho_x: f64, rho_y: f64, e_eff: f64) -> Contact {
    let curvature_sum = rho_x + rho_y;
    // Hamrock & Brewe (1983): with Rx = 1/rho_x, Ry = 1/rho_y (Ry > Rx in a groove).
    let ry_over_rx = rho_x / rho_y;
    let ellipticity = 1.0339 * ry_over_rx.powf(0.636);
    let second_kind = 1.0003 + 0.5968 / ry_over_rx;
    let first_kind = 1.5277 + 0.6023 * ry_over_rx.ln();
    let deformation_coefficient = deformation_coefficient(ellipticity, first_kind, second_kind);
    // eqs. (11)-(12)
    let stiffness = 2.0 * std::f64::consts::SQRT_2 / 3.0
        * e_eff
        * curvature_sum.powf(-0.5)
        * deformation_coefficient.powf(-1.5);
    Contact {
        curvature_sum,
        ellipticity,
        deformation_coefficient,
        stiffness,
    }
}

/// delta* = (2 F / pi) (pi / (2 kappa^2 E))^(1/3) (Harris).
pub fn deformation_coefficient(kappa: f64, first_kind: f64, second_kind: f64) -> f64 {
    use std::f64::consts::PI;
    2.0 * first_kind / PI * (PI / (2.0 * kappa * kappa * second_kind)).cbrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Complete elliptic integrals K(m), E(m) by the arithmetic-geometric mean
    /// (Abramowitz & Stegun 17.6), exact to rounding: the reference for Hamrock-Brewe.
    fn elliptic_k_e(m: f64) -> (f64, f64) {
        let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
        let mut c2_sum = m / 2.0; // sum of 2^(n-1) c_n^2, starting with c_0^2 / 2
        let mut pow = 1.0;
        for _ in 0..30 {
            let c = (a - b) / 2.0;
            let an = (a + b) / 2.0;
            b = (a * b).sqrt();
            a = an;
            pow *= 2.0;
            c2_sum += pow / 2.0 * c * c;
        }
        let k = std::f64::consts::PI / (2.0 * a);
        (k, k * (1.0 - c2_sum))
    }

    #[test]
    fn elliptic_reference_is_right() {
        // K(0.5) = 1.8540746773, E(0.5) = 1.3506438810 (A&S table 17.1)
        let (k, e) = elliptic_k_e(0.5);
        assert!((k - 1.854_074_677_3).abs() < 1e-9);
        assert!((e - 1.350_643_881_0).abs() < 1e-9);
    }

    fn steel_6306() -> HertzInput {
        // A 6306-class deep-groove bearing: bore 30 mm, outside 72 mm, pitch ~51 mm,
        // balls of 1/2 in. (12.7 mm), groove curvatures 0.52, bearing steel.
        HertzInput {
            ball_diameter_m: 12.7e-3,
            pitch_diameter_m: 51.0e-3,
            youngs_modulus_pa: 208e9,
            poisson_ratio: 0.3,
            inner_groove_curvature: 0.52,
            outer_groove_curvature: 0.52,
        }
    }

    #[test]
    fn hamrock_brewe_matches_exact_ellipse() {
        // Exact kappa solves F(rho) = ((k^2+1) E - 2 K) / ((k^2-1) E), m = 1 - 1/k^2.
        // Hamrock and Brewe state errors of a few per cent; delta* (which enters C_b)
        // should agree with the exact value within 3%.
        let input = steel_6306();
        let d = input.ball_diameter_m;
        let rho_x = 2.0 / d + 2.0 / (input.pitch_diameter_m - d);
        let rho_y = 2.0 / d - 1.0 / (0.52 * d);
        let f_rho = (rho_x - rho_y) / (rho_x + rho_y);
        let eq = |kappa: f64| {
            let m = 1.0 - 1.0 / (kappa * kappa);
            let (kk, ee) = elliptic_k_e(m);
            ((kappa * kappa + 1.0) * ee - 2.0 * kk) / ((kappa * kappa - 1.0) * ee) - f_rho
        };
        let (mut lo, mut hi) = (1.0001, 50.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if eq(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let kappa = 0.5 * (lo + hi);
        let (kk, ee) = elliptic_k_e(1.0 - 1.0 / (kappa * kappa));
        let exact = deformation_coefficient(kappa, kk, ee);
        let approx = hertz_constant(&input).inner;
        assert!(
            (approx.ellipticity / kappa - 1.0).abs() < 0.03,
            "kappa {} vs {}",
            approx.ellipticity,
            kappa
        );
        assert!(
            (approx.deformation_coefficient / exact - 1.0).abs() < 0.03,
            "delta* {} vs {}",
            approx.deformation_coefficient,
            exact
        );
    }

    #[test]
    fn c_b_of_a_6306_bearing_matches_the_published_value() {
        // Harsha (2005) and Tiwari et al. (2000) use C_b = 13.34e9 N/m^1.5 for a
        // 6306-class bearing. Eqs. (10)-(12) with the groove curvature f = 0.515 common
        // in deep-groove bearings must give it within 3% (the Hamrock-Brewe error), and
        // the plausible groove range f = 0.51 ... 0.52 must bracket it.
        let with_f = |f: f64| {
            hertz_constant(&HertzInput {
                inner_groove_curvature: f,
                outer_groove_curvature: f,
                ..steel_6306()
            })
            .c_b
        };
        let published = 13.34e9;
        let c_b = with_f(0.515);
        assert!((c_b / published - 1.0).abs() < 0.03, "C_b = {c_b:e}");
        assert!(with_f(0.52) < published && published < with_f(0.51));
    }
}
