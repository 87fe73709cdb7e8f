//! The `[defect]` table of a parameter file: a localized spall, none by default.
//! Beyond the paper; the model is in `crate::model::defect` (the geometry, its
//! sources and its equations).
//!
//! ```toml
//! [defect]
//! defect_kind = "outer"        # "none" (default), "outer", "inner" or "ball"
//! defect_depth_um = 50.0       # spall depth h
//! defect_width_deg = 2.0       # angular width w on the defective surface
//! defect_position_deg = 270.0  # centre: on the outer race; inner race and ball at t = 0
//! defect_slip_percent = 0.0    # random slip of the impacts, % of their spacing
//! defect_seed = 1              # seed of the slip sequence
//! ```
//!
//! The table is optional, and so is each of its keys (a missing key takes the
//! default below), so every parameter file written before defects existed still
//! loads. A set whose table is all defaults is written without it, so that the
//! files and records made from the paper's set do not change.
//!
//! The ranges are in the parameter table (`crates/bearing-core/src/config/keys.rs`); the one
//! constraint between keys, a width of at most the ball spacing `360° / balls`,
//! is checked by [`super::Params::validate`] through [`Defect::width_rad`] and
//! [`ball_spacing_rad`], the very values the model is built with, so that a set
//! that validates always builds its defect.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Where the spall is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DefectKind {
    /// A healthy bearing.
    #[default]
    None,
    /// On the outer race, fixed in space.
    Outer,
    /// On the inner race, turning with the shaft.
    Inner,
    /// On ball 0, turning with its spin and with the cage.
    Ball,
}

crate::named_enum!(DefectKind, "defect kind", { None => "none", Outer => "outer", Inner => "inner", Ball => "ball" });

impl DefectKind {
    /// Every kind, in the order of [`DefectKind::NAMES`].
    pub const ALL: [DefectKind; 4] = [
        DefectKind::None,
        DefectKind::Outer,
        DefectKind::Inner,
        DefectKind::Ball,
    ];
}

/// `[defect]`, in the units of its keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Defect {
    /// Where the spall is (`none`: no defect, the other keys unused).
    pub defect_kind: DefectKind,
    /// Spall depth h, µm.
    pub defect_depth_um: f64,
    /// Angular width w: about the bearing centre for a race spall, about the ball
    /// centre for a ball spall, degrees.
    pub defect_width_deg: f64,
    /// Centre: angle on the outer race (270: the bottom, where the weight loads the
    /// balls), angle on the inner race at t = 0, or the spall's spin angle at t = 0
    /// (0: facing the outer race), degrees.
    pub defect_position_deg: f64,
    /// Random slip of the impacts, per cent of their spacing.
    pub defect_slip_percent: f64,
    /// Seed of the slip sequence.
    pub defect_seed: u32,
}

impl Default for Defect {
    /// No defect; the geometry a `defect_kind` alone gets: a 2° spall at the bottom
    /// of the outer race (in the load zone), no depth yet, no slip.
    fn default() -> Self {
        Defect {
            defect_kind: DefectKind::None,
            defect_depth_um: 0.0,
            defect_width_deg: 2.0,
            defect_position_deg: 270.0,
            defect_slip_percent: 0.0,
            defect_seed: 1,
        }
    }
}

impl Defect {
    /// Whether the table is all defaults (it is then left out of a written file).
    pub(crate) fn is_default(&self) -> bool {
        *self == Defect::default()
    }

    /// The width in radians, as the model gets it.
    pub fn width_rad(&self) -> f64 {
        degrees_to_radians(self.defect_width_deg)
    }

    /// The position in radians, as the model gets it.
    pub fn position_rad(&self) -> f64 {
        degrees_to_radians(self.defect_position_deg)
    }
}

/// `deg / 360 · 2π`: exact at 360° (2π) and at the ball spacings of powers of two
/// (45° is π/4), where `to_radians` may be off by an ulp and a width equal to the
/// spacing would be refused.
pub(crate) fn degrees_to_radians(deg: f64) -> f64 {
    deg / 360.0 * (2.0 * PI)
}

/// The angle between neighbouring balls, 2π / N, rad.
pub fn ball_spacing_rad(balls: u32) -> f64 {
    2.0 * PI / f64::from(balls)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_conversion_is_exact_where_the_ranges_end() {
        // 360° must be 2π and 45° the spacing of 8 balls, bit for bit: the model
        // checks `position <= 2π` and `width <= 2π / N` in radians.
        assert_eq!(degrees_to_radians(360.0), 2.0 * PI);
        assert_eq!(degrees_to_radians(45.0), ball_spacing_rad(8));
        assert_eq!(degrees_to_radians(90.0), ball_spacing_rad(4));
        assert_eq!(degrees_to_radians(0.0), 0.0);
        // And it is the ordinary conversion elsewhere (to rounding, 1 ulp of 2π).
        for d in [1.0, 2.0, 17.3, 270.0] {
            assert!(
                (degrees_to_radians(d) - d.to_radians()).abs() < 1e-15,
                "{d}"
            );
        }
    }

    #[test]
    fn kinds_parse_by_name() {
        for k in DefectKind::ALL {
            assert_eq!(k.name().parse::<DefectKind>().unwrap(), k);
        }
        assert_eq!(
            DefectKind::NAMES,
            DefectKind::ALL.map(DefectKind::name),
            "NAMES in ALL's order"
        );
        let e = "cracked".parse::<DefectKind>().unwrap_err().to_string();
        assert!(e.contains("cracked") && e.contains("`ball`"), "{e}");
    }
}
