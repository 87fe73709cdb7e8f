//! The classifier's classes as the figures show them: one colour, one code and one
//! name per class ([`bearing_core::dynamics::classify::CLASS_CODES`]), shared by the
//! regime maps (cells) and the bifurcation diagrams shaded by class, so that a class
//! looks the same in every figure.

use super::render::palette;
use bearing_core::dynamics::classify::Regime;
use plotters::style::RGBColor;

/// A class as drawn: its code in the sweep and map tables, its name, its colour.
#[derive(Debug, Clone, Copy)]
pub struct ClassStyle {
    pub code: &'static str,
    pub name: &'static str,
    pub color: RGBColor,
}

/// The classes in legend order (from rest to escape).
pub const CLASSES: [ClassStyle; 6] = [
    ClassStyle {
        code: "E",
        name: "equilibrium",
        color: palette::LIGHT_GREY,
    },
    ClassStyle {
        code: "Pk",
        name: "periodic",
        color: palette::SKY,
    },
    ClassStyle {
        code: "F2",
        name: "forced two-frequency",
        color: palette::GREEN,
    },
    ClassStyle {
        code: "T",
        name: "torus",
        color: palette::ORANGE,
    },
    ClassStyle {
        code: "C",
        name: "chaotic",
        color: palette::RED,
    },
    ClassStyle {
        code: "ESC",
        name: "escape",
        color: palette::BLACK,
    },
];

/// The index of a regime's class in [`CLASSES`].
pub fn index(r: &Regime) -> usize {
    match r {
        Regime::Equilibrium => 0,
        Regime::Periodic { .. } => 1,
        Regime::ForcedTwoFrequency => 2,
        Regime::Torus => 3,
        Regime::Chaotic => 4,
        Regime::Escape => 5,
    }
}

/// A class's legend label: `Pk: periodic`.
pub fn label(i: usize) -> String {
    format!("{}: {}", CLASSES[i].code, CLASSES[i].name)
}

/// Share of the class colour in a background tint (the rest white): light enough
/// for black dots on top to stay legible, dark enough to tell six classes apart.
const TINT: f64 = 0.3;

/// The background tint of class `i`, behind the dots of a bifurcation diagram.
pub fn tint(i: usize) -> RGBColor {
    let c = CLASSES[i].color;
    let mix = |v: u8| (TINT * f64::from(v) + (1.0 - TINT) * 255.0).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use bearing_core::dynamics::classify::CLASS_CODES;

    #[test]
    fn every_class_code_of_the_classifier_has_one_style() {
        let codes: Vec<&str> = CLASS_CODES.iter().map(|c| c.0).collect();
        for s in &CLASSES {
            assert!(codes.contains(&s.code), "{} is no class code", s.code);
        }
        assert_eq!(codes.len(), CLASSES.len());
        for r in [
            Regime::Escape,
            Regime::Equilibrium,
            Regime::Periodic { period: 3 },
            Regime::ForcedTwoFrequency,
            Regime::Torus,
            Regime::Chaotic,
        ] {
            let code = CLASSES[index(&r)].code;
            let short = r.short_name();
            assert!(
                short == code || (code == "Pk" && short.starts_with('P')),
                "{r}: {short} drawn as {code}"
            );
        }
        assert_eq!(tint(5), RGBColor(179, 179, 179));
    }
}
