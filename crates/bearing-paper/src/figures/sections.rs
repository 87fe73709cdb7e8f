//! How to read a Poincaré section in a figure: how many section points one forcing
//! period holds. With `Bn = p / q` in lowest terms the whole forcing repeats after
//! `T_F = q T_r = p T_vc` (see [`bearing_core::dynamics::poincare`]), so a response of
//! period k forcing periods shows `k p` points in a VC section, `k q` in a shaft
//! section and `k` in a forcing section: the paper's `Bn = 3.5` puts 7 points in the
//! VC section of a period-1 response. Figures that label such a section "period-1"
//! say so beside it.

use bearing_core::config::Params;
use bearing_core::dynamics::poincare::{rational_bn, SectionPeriod};
use bearing_core::model::RotorBearing;

/// Section points per forcing period, and the `Bn` that makes it so; `None` when the
/// section does not divide the forcing period (irrational `Bn`, or no rotation).
pub(crate) fn points_per_forcing_period(
    params: &Params,
    section: SectionPeriod,
) -> Option<(u32, f64)> {
    let model = RotorBearing::from_params(params);
    let bn = model.bearing.bn();
    rational_bn(bn)?;
    let ratio = SectionPeriod::Forcing.seconds(&model) / section.seconds(&model);
    let n = ratio.round();
    (ratio.is_finite() && n >= 1.0 && (ratio - n).abs() < 1e-6).then_some((n as u32, bn))
}

/// `Bn` for text: at most four decimals, no trailing zeros (3.5, 3.5172).
fn bn_text(bn: f64) -> String {
    format!("{}", (bn * 1e4).round() / 1e4)
}

fn name(section: SectionPeriod) -> &'static str {
    match section {
        SectionPeriod::Vc => "VC",
        SectionPeriod::Shaft => "shaft",
        SectionPeriod::Forcing => "forcing",
    }
}

/// "VC section: 7 points per forcing period (Bn = 3.5)", for a section panel.
pub fn reading(params: &Params, section: SectionPeriod) -> Option<String> {
    let (n, bn) = points_per_forcing_period(params, section)?;
    let points = if n == 1 { "point" } else { "points" };
    Some(format!(
        "{} section: {n} {points} per forcing period (Bn = {})",
        name(section),
        bn_text(bn)
    ))
}

/// "7k dots per value, VC section, Bn = 3.5": what "period-k" looks like in a
/// bifurcation diagram.
pub fn dots_per_period_k(params: &Params, section: SectionPeriod) -> Option<String> {
    let (n, bn) = points_per_forcing_period(params, section)?;
    let k = if n == 1 {
        "k".to_string()
    } else {
        format!("{n}k")
    };
    Some(format!(
        "{k} dots per value, {} section, Bn = {}",
        name(section),
        bn_text(bn)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_bearing_puts_seven_vc_points_in_a_forcing_period() {
        // Bn = 7/2 (eq. 15 with the paper's geometry): T_F = 2 T_r = 7 T_vc.
        let p = Params::paper();
        assert_eq!(
            points_per_forcing_period(&p, SectionPeriod::Vc).map(|x| x.0),
            Some(7)
        );
        assert_eq!(
            points_per_forcing_period(&p, SectionPeriod::Shaft).map(|x| x.0),
            Some(2)
        );
        assert_eq!(
            points_per_forcing_period(&p, SectionPeriod::Forcing).map(|x| x.0),
            Some(1)
        );
        assert_eq!(
            reading(&p, SectionPeriod::Vc).unwrap(),
            "VC section: 7 points per forcing period (Bn = 3.5)"
        );
        assert_eq!(
            dots_per_period_k(&p, SectionPeriod::Vc).unwrap(),
            "7k dots per value, VC section, Bn = 3.5"
        );
    }

    #[test]
    fn the_count_follows_bn_not_a_constant() {
        // Nine balls: Bn = 9 (1 − d/D)/2 = 9 · 7/16 = 63/16, so the forcing repeats
        // after 63 VC periods (16 shaft turns). A ball of 7 mm makes Bn irrational
        // to within 1e-9 for q ≤ 64: no common period, no count.
        let nine = Params::paper().set("balls", "9").unwrap();
        let (n, bn) = points_per_forcing_period(&nine, SectionPeriod::Vc).unwrap();
        assert_eq!(n, 63);
        assert!((bn - 3.9375).abs() < 1e-12);
        assert_eq!(
            points_per_forcing_period(&nine, SectionPeriod::Shaft).map(|x| x.0),
            Some(16)
        );
        let odd = Params::paper().set("ball_diameter_mm", "7").unwrap();
        assert_eq!(points_per_forcing_period(&odd, SectionPeriod::Vc), None);
        assert_eq!(reading(&odd, SectionPeriod::Vc), None);
    }
}
