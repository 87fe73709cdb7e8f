//! Characteristic defect frequencies of a ball bearing with the outer ring fixed and
//! the inner ring turning with the shaft at `f_r`.
//!
//! With `N` balls, the diameter ratio `d = D_b / D_p` and the contact angle `alpha`
//! (`contact_angle_deg`, 0 by default: the deep-groove case), rolling without
//! slip gives (Harris, *Rolling Bearing Analysis*, ch. 8; Randall & Antoni 2011,
//! "Rolling element bearing diagnostics - a tutorial", MSSP 25, eqs. 1-4):
//!
//! ```text
//! FTF  = f_r (1 - d cos a) / 2            cage (fundamental train) frequency
//! BPFO = N FTF = N f_r (1 - d cos a) / 2  ball pass frequency, outer race
//! BPFI = N f_r (1 + d cos a) / 2          ball pass frequency, inner race
//! BSF  = f_r (1 - (d cos a)^2) / (2 d)    ball spin frequency, relative to the cage
//! ```
//!
//! FTF is the cage speed of eq. (15), so BPFO is the paper's varying-compliance
//! frequency `f_vc = Bn f_r`: in this model the two coincide. BPFO + BPFI = N f_r.
//! A spall on a ball strikes the outer and the inner race once each per spin
//! revolution, so its line is at `2 BSF`.

use super::{Bearing, RotorBearing};

/// The four defect frequencies and the shaft frequency they scale with, Hz.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CharacteristicFrequencies {
    /// Shaft (inner-ring) frequency f_r.
    pub f_r: f64,
    /// Cage frequency, FTF.
    pub ftf: f64,
    /// Ball pass frequency of the outer race; equals the VC frequency f_vc here.
    pub bpfo: f64,
    /// Ball pass frequency of the inner race.
    pub bpfi: f64,
    /// Ball spin frequency relative to the cage.
    pub bsf: f64,
    /// The contact angle they were computed for, degrees.
    pub contact_angle_deg: f64,
}

impl CharacteristicFrequencies {
    /// The frequencies at shaft frequency `f_r` (Hz) for `n_balls` balls and
    /// `diameter_ratio = D_b / D_p`, contact angle 0 (see the module docs).
    pub fn new(f_r: f64, n_balls: usize, diameter_ratio: f64) -> Self {
        Self::with_contact_angle(f_r, n_balls, diameter_ratio, 0.0)
    }

    /// The frequencies for the contact angle `contact_angle_deg`: `d cos a` in place
    /// of `d` in every formula (module docs).
    pub fn with_contact_angle(
        f_r: f64,
        n_balls: usize,
        diameter_ratio: f64,
        contact_angle_deg: f64,
    ) -> Self {
        let d_cos = diameter_ratio * contact_angle_deg.to_radians().cos();
        let d = d_cos;
        let n = n_balls as f64;
        let ftf = f_r * (1.0 - d) / 2.0;
        CharacteristicFrequencies {
            f_r,
            ftf,
            bpfo: n * ftf,
            bpfi: n * f_r * (1.0 + d) / 2.0,
            // BSF = f_r (D_p / D_b) (1 - (d cos a)^2) / 2: the spin divides by d, not
            // by d cos a.
            bsf: f_r * (1.0 - d * d) / (2.0 * diameter_ratio),
            contact_angle_deg,
        }
    }

    /// Where a ball spall shows: it strikes both races each spin revolution.
    pub fn ball_defect(&self) -> f64 {
        2.0 * self.bsf
    }
}

impl Bearing {
    /// d = D_b / D_p.
    pub fn diameter_ratio(&self) -> f64 {
        self.r_ball / self.r_mean
    }

    /// BSF / f_r = (1 - (d cos a)^2) / (2 d): ball spin revolutions per shaft
    /// revolution, relative to the cage.
    pub fn spin_ratio(&self) -> f64 {
        let d = self.diameter_ratio();
        let dc = d * self.contact_angle.cos();
        (1.0 - dc * dc) / (2.0 * d)
    }

    /// FTF, BPFO, BPFI and BSF of this bearing (its ball count, diameter ratio and
    /// contact angle) at the shaft frequency `f_r`, Hz.
    pub fn characteristic_frequencies(&self, f_r: f64) -> CharacteristicFrequencies {
        CharacteristicFrequencies::with_contact_angle(
            f_r,
            self.n_balls,
            self.diameter_ratio(),
            self.contact_angle.to_degrees(),
        )
    }
}

impl RotorBearing {
    /// FTF, BPFO, BPFI and BSF at the model's shaft speed.
    pub fn characteristic_frequencies(&self) -> CharacteristicFrequencies {
        self.bearing.characteristic_frequencies(self.f_r())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Params;

    #[test]
    fn a_6205_bearing_gives_the_published_defect_frequencies() {
        // The Case Western Reserve University bearing data centre publishes, for its
        // drive-end SKF 6205 (9 balls of 0.3126 in. on a 1.537 in. pitch), the defect
        // frequencies in multiples of the shaft speed: inner ring 5.4152, outer ring
        // 3.5848, cage 0.39828, rolling element 4.7135 (which is 2 BSF). They are
        // rounded to 5 digits, so they agree with the formulas to 1e-4 relative.
        let f = CharacteristicFrequencies::new(1.0, 9, 0.3126 / 1.537);
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-4;
        assert!(close(f.bpfi, 5.4152), "{f:?}");
        assert!(close(f.bpfo, 3.5848), "{f:?}");
        assert!(close(f.ftf, 0.39828), "{f:?}");
        assert!(close(f.ball_defect(), 4.7135), "{f:?}");
        // And its fan-end SKF 6203 (8 balls of 0.2656 in. on 1.122 in.): 4.9469,
        // 3.0530 and 3.9874. (Its cage value, 0.3817, is not the rounding of
        // 0.38164 that its own BPFO = 8 FTF = 3.0530 implies; BPFO checks FTF.)
        let f = CharacteristicFrequencies::new(1.0, 8, 0.2656 / 1.122);
        assert!(close(f.bpfi, 4.9469), "{f:?}");
        assert!(close(f.bpfo, 3.0530), "{f:?}");
        assert!(close(f.ball_defect(), 3.9874), "{f:?}");
    }

    #[test]
    fn the_contact_angle_enters_as_d_cos_a() {
        // A 7205-class angular-contact bearing, 13 balls of 7.938 mm on 38.5 mm at
        // 40°: d cos a = 0.2062 x 0.7660 = 0.1580, so BPFO = 13/2 (1 - 0.1580) = 5.473
        // and BPFI = 13/2 (1 + 0.1580) = 7.527 f_r, FTF = 0.4210 f_r, and BSF =
        // (1 - 0.1580^2) / (2 x 0.2062) = 2.364 f_r (the spin divides by d). The
        // sum BPFO + BPFI stays N f_r. 1e-3 relative: the inputs' four digits.
        let d = 7.938 / 38.5;
        let f = CharacteristicFrequencies::with_contact_angle(1.0, 13, d, 40.0);
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-3;
        assert!(close(f.bpfo, 5.473) && close(f.bpfi, 7.527), "{f:?}");
        assert!(close(f.ftf, 0.4210) && close(f.bsf, 2.364), "{f:?}");
        assert!((f.bpfo + f.bpfi - 13.0).abs() < 1e-12);
        // At 0° it is the deep-groove formula, bit for bit; the angle moves BPFO.
        assert_eq!(
            CharacteristicFrequencies::with_contact_angle(1.0, 13, d, 0.0),
            CharacteristicFrequencies::new(1.0, 13, d)
        );
        assert!(CharacteristicFrequencies::new(1.0, 13, d).bpfo < f.bpfo - 0.3);
        // The model's cage speed follows the same cos a (eq. 15), so BPFO stays f_vc.
        let p = Params::paper()
            .with_overrides(&["contact_angle_deg=40"])
            .unwrap();
        let m = RotorBearing::from_params(&p);
        let f = m.characteristic_frequencies();
        assert!((f.bpfo / m.f_vc() - 1.0).abs() < 1e-12, "{f:?}");
        assert!((f.contact_angle_deg - 40.0).abs() < 1e-12);
    }

    #[test]
    fn the_papers_bearing_has_bpfo_equal_to_the_vc_frequency() {
        // d = 0.125, N = 8: FTF = 0.4375 f_r, BPFO = 3.5 f_r = f_vc, BPFI = 4.5 f_r,
        // BSF = (1 - 1/64) / 0.25 f_r = 3.9375 f_r, all exact in binary, so to
        // rounding (1e-12 relative on products of a few terms).
        let mut m = RotorBearing::from_params(&Params::paper());
        m.omega = 2.0 * std::f64::consts::PI * 50.0;
        let f = m.characteristic_frequencies();
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12 * b;
        assert!(close(f.f_r, 50.0));
        assert!(close(f.ftf, 0.4375 * 50.0), "{f:?}");
        assert!(close(f.bpfo, 3.5 * 50.0), "{f:?}");
        assert!(close(f.bpfo, m.f_vc()), "{f:?}");
        assert!(close(f.bpfi, 4.5 * 50.0), "{f:?}");
        assert!(close(f.bsf, 3.9375 * 50.0), "{f:?}");
        assert!(close(f.bpfo + f.bpfi, 8.0 * 50.0));
        assert!(close(f.ftf, m.cage_speed() / (2.0 * std::f64::consts::PI)));
        assert!(close(m.bearing.spin_ratio() * f.f_r, f.bsf));
    }
}
