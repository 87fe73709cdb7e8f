//! `bearing modes`: the natural frequencies and damping ratios of the rotor
//! linearised about its static equilibrium, and the Floquet multipliers of the
//! settled response where Bn is rational.

use super::*;
use bearing_core::dynamics::modes::{self, Floquet, Modes};
use bearing_core::model::RotorBearing;

#[derive(Debug, Args)]
#[command(after_help = "\
How: the static equilibrium q0 solves <F_b(q0)> - k q0 + (0, -W) = 0, with <.> the mean \
over one VC period (the ball spacing in cage angle, 64 cage angles); the stiffness is \
K = k I + <-dF_b/dq> at q0 (central differences of the model's own bearing force, \
either contact model and every reading key); M = m I, C = c I. The natural frequencies \
|lambda| / 2 pi and damping ratios -Re lambda / |lambda| are those of the eigenvalues \
lambda of [[0, I], [-K/m, -C/m]]. The unbalance is forcing and a defect is left out.

The model has no centrifugal or gyroscopic terms, so the modes do not depend on the \
speed; the speed sets the excitation lines (f_r, f_vc, 2 f_vc, f_vc - 3 f_r), printed \
beside them, and the Floquet multipliers: where Bn is rational, those of the response \
settled for --transient-s over the forcing period T_F (variational equations). All \
|multipliers| < 1: the T_F-periodic response is stable; one leaving the unit circle at \
+1 is a fold, at -1 a period doubling, a complex pair a Neimark-Sacker (torus) \
bifurcation. The multipliers mean something only when the orbit closes (the report's \
closure, relative to the orbit's size).

The report goes to stderr; --json FILE (or /dev/stdout) writes the numbers.

Examples:
  bearing modes
  bearing modes --set gap_um=1000 --set stiffness_n_per_m=1e6   # no contact: sqrt(k/m)/2 pi
  bearing modes --set speed_rpm=1200 --json modes.json")]
pub struct ModesArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Settling time before the Floquet multipliers are taken, s (rounded up to
    /// whole forcing periods).
    #[arg(long, default_value_t = 0.5, value_name = "S")]
    pub transient_s: f64,
    /// Leave out the Floquet multipliers (they need a run of the rotor).
    #[arg(long)]
    pub no_floquet: bool,
    /// JSON with the equilibrium, the stiffness matrix, the eigenvalues, the modes,
    /// the excitation frequencies and the Floquet multipliers.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
}

/// The excitation lines at the model's speed, Hz, with their names.
pub fn excitations(model: &RotorBearing) -> Vec<(&'static str, f64)> {
    let (fr, fvc) = (model.f_r(), model.f_vc());
    vec![
        ("f_r", fr),
        ("f_vc", fvc),
        ("2 f_vc", 2.0 * fvc),
        ("f_vc - 3 f_r", (fvc - 3.0 * fr).abs()),
    ]
}

fn text(params: &Params, m: &RotorBearing, r: &Modes, fl: &Option<Floquet>, asked: bool) -> String {
    let mut s = format!(
        "modes at {} rpm ({} model): static equilibrium of the cage-averaged system \
         u = {:.4} um, v = {:.4} um; {}-{} balls in contact over a VC period\n",
        params.operating.speed_rpm,
        m.model,
        r.equilibrium_m[0] * 1e6,
        r.equilibrium_m[1] * 1e6,
        r.balls_in_contact.0,
        r.balls_in_contact.1
    );
    let k = r.stiffness_n_per_m;
    s += &format!(
        "K = k I + <K_b> = [[{:.4e}, {:.4e}], [{:.4e}, {:.4e}]] N/m (k = {} N/m)\n",
        k[0][0], k[0][1], k[1][0], k[1][1], m.stiffness
    );
    s += "mode  direction  stiffness N/m  natural Hz  damping ratio  damped Hz  over a VC period Hz\n";
    for (i, md) in r.modes.iter().enumerate() {
        s += &format!(
            "{:<4}  {:>7.1}°  {:>13.4e}  {:>10.3}  {:>13.4}  {:>9.3}  {:.3}-{:.3}\n",
            i + 1,
            md.direction_deg,
            md.stiffness_n_per_m,
            md.natural_hz,
            md.damping_ratio,
            md.damped_hz,
            md.instantaneous_hz.0,
            md.instantaneous_hz.1
        );
    }
    s += "excitation at this speed:";
    for (name, f) in excitations(m) {
        s += &format!("  {name} = {f:.3} Hz");
    }
    s.push('\n');
    match fl {
        Some(f) => {
            s += &format!(
                "Floquet multipliers over T_F = {:.6} s after {:.4} s (orbit closure {:.2e} of its size):",
                f.period_s, f.transient_s, f.closure_relative
            );
            for (re, im) in &f.multipliers {
                s += &format!("  {re:.4e}{im:+.4e}i");
            }
            s += &format!("\nlargest |multiplier| {:.4e}", f.largest_modulus);
        }
        None if asked => s += "no Floquet multipliers: Bn is not rational (or the speed is 0)",
        None => s += "Floquet multipliers not asked for (--no-floquet)",
    }
    s
}

pub fn modes_cmd(a: ModesArgs) -> Result<()> {
    let params = a.params.resolve()?;
    if !(a.transient_s.is_finite() && a.transient_s >= 0.0) {
        return Err(BadInput(format!(
            "--transient-s = {}: must be a finite number ≥ 0 s",
            a.transient_s
        ))
        .into());
    }
    let (outputs, ids) = prepare_outputs(&a.params, &[("--json", a.json.as_deref())])?;
    let model = RotorBearing::from_params(&params);
    let r = modes::modes(&model).map_err(|e| BadInput(e.to_string()))?;
    let fl = if a.no_floquet {
        None
    } else {
        modes::floquet(&params, a.transient_s)
            .map_err(|e| Failure::from(anyhow::Error::new(e).context("Floquet run failed")))?
    };
    let json = ids[0]
        .map(|_| {
            let ex: serde_json::Map<String, serde_json::Value> = excitations(&model)
                .into_iter()
                .map(|(n, f)| (n.to_string(), serde_json::json!(f)))
                .collect();
            serde_json::to_string_pretty(&serde_json::json!({
                "speed_rpm": params.operating.speed_rpm,
                "params": params,
                "linearisation": r,
                "excitation_hz": ex,
                "floquet": fl,
            }))
        })
        .transpose()?
        .map(|t| t + "\n");
    let contents: Vec<(OutputId, &[u8])> = [(ids[0], &json)]
        .into_iter()
        .filter_map(|(id, t)| Some((id?, t.as_deref()?.as_bytes())))
        .collect();
    outputs.commit(&contents)?;
    eprintln!("{}", text(&params, &model, &r, &fl, !a.no_floquet));
    Ok(())
}
