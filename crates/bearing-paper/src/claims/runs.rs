//! The runs that claims share: their specs (a `[runs.NAME]` table of
//! `paper/claims.toml`, merged for one profile) and their outputs.
//!
//! - `point`: one speed, the steady state of [`bearing_core::dynamics::steady::analyse`]
//!   (time series, spectrum with labelled peaks, Poincaré section, regime).
//! - `compare`: the same at one speed for both contact models.
//! - `sweep`: one parameter, [`bearing_core::dynamics::sweep::run_sweep`] (warm-started, the
//!   section at the VC period, every value classified).

use super::ClaimsError;
use bearing_core::config::{table, Origin, Overrides, ParamError, Params, Value};
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::steady::{self, RunPlan, SteadyRun, SteadySpec};
use bearing_core::dynamics::sweep::{self, Direction, SweepParameter, SweepResult, SweepSpec};
use bearing_core::model::RotorBearing;
use serde::Deserialize;

/// Which kind of run a check reads (and a claim's run is).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunKind {
    /// A steady run at one speed.
    Point,
    /// The steady runs of both contact models at one speed.
    Compare,
    /// A sweep of one parameter.
    Sweep,
}

/// One steady operating point (`kind = "point"` or `"compare"`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointRun {
    /// The rotor speed, rpm.
    pub speed_rpm: f64,
    /// Time dropped from the static rest position, s.
    pub transient_s: f64,
    /// The steady-state window sampled, s.
    pub duration_s: f64,
    /// The uniform sampling rate of the window, Hz.
    pub sample_rate_hz: f64,
    /// Poincaré section points kept.
    #[serde(default = "default_section_samples")]
    pub section_samples: usize,
    /// Overrides of the parameter set for this run only.
    #[serde(default)]
    pub set: Vec<String>,
}

fn default_section_samples() -> usize {
    SteadySpec::default().section_samples
}

/// One sweep (`kind = "sweep"`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRun {
    /// The swept parameter's key (`speed_rpm`).
    pub parameter: String,
    /// The first value, in the parameter's units.
    pub from: f64,
    /// The last value, in the parameter's units.
    pub to: f64,
    /// The step between values, in the parameter's units.
    pub step: f64,
    /// The direction: `up`, `down` or `both`.
    pub direction: String,
    /// Time dropped at each value before sampling, s.
    pub transient_s: f64,
    /// Poincaré samples per value.
    pub samples: usize,
    /// Overrides of the parameter set for this run only.
    #[serde(default)]
    pub set: Vec<String>,
}

/// A run's spec for one profile.
#[derive(Debug, Clone)]
pub enum RunSpec {
    /// A `point` run.
    Point(PointRun),
    /// A `compare` run.
    Compare(PointRun),
    /// A `sweep` run.
    Sweep(SweepRun),
}

/// What a run produced.
#[derive(Debug, Clone)]
pub enum RunOutput {
    /// The steady run of a `point`.
    Point(Box<SteadyRun>),
    /// The steady runs of a `compare`.
    Compare {
        /// With the improved contact model.
        improved: Box<SteadyRun>,
        /// With the traditional one.
        traditional: Box<SteadyRun>,
    },
    /// The sweep of a `sweep`.
    Sweep(Box<SweepResult>),
}

impl RunSpec {
    /// The kind of run, as the checks name it.
    pub fn kind(&self) -> RunKind {
        match self {
            RunSpec::Point(_) => RunKind::Point,
            RunSpec::Compare(_) => RunKind::Compare,
            RunSpec::Sweep(_) => RunKind::Sweep,
        }
    }

    /// Read a merged `[runs.NAME]` table; `kind` selects the variant.
    pub(crate) fn from_table(mut table: toml::Table) -> Result<RunSpec, String> {
        let kind = match table.remove("kind") {
            Some(toml::Value::String(s)) => s,
            Some(other) => return Err(format!("`kind` = {other}: must be a string")),
            None => return Err("`kind` is missing (point, compare or sweep)".into()),
        };
        let value = toml::Value::Table(table);
        match kind.as_str() {
            "point" => value.try_into().map(RunSpec::Point),
            "compare" => value.try_into().map(RunSpec::Compare),
            "sweep" => {
                let s: SweepRun = value.try_into().map_err(|e| e.to_string())?;
                s.parameter
                    .parse::<SweepParameter>()
                    .and(s.direction.parse::<Direction>().map_err(|e| e.to_string()))?;
                return Ok(RunSpec::Sweep(s));
            }
            other => {
                return Err(format!(
                    "`kind` = `{other}`: allowed are point, compare and sweep"
                ))
            }
        }
        .map_err(|e| e.to_string())
    }

    /// The parameter keys the run sets itself, whatever the parameter set says: the
    /// speed of a point, the model of a compare run, the swept parameter, and the
    /// run's own `set`.
    pub(crate) fn overridden_keys(&self) -> Vec<String> {
        let (own, sets): (Vec<&str>, &[String]) = match self {
            RunSpec::Point(p) => (vec!["speed_rpm"], &p.set),
            RunSpec::Compare(p) => (vec!["speed_rpm", "model"], &p.set),
            RunSpec::Sweep(s) => {
                let key = s
                    .parameter
                    .parse::<SweepParameter>()
                    .expect("checked when the file was read")
                    .key();
                (vec![key], &s.set)
            }
        };
        let mut keys: Vec<String> = own.into_iter().map(str::to_string).collect();
        for a in sets {
            let key = a.split_once('=').map_or(a.as_str(), |(k, _)| k).trim();
            if !keys.iter().any(|k| k == key) {
                keys.push(key.to_string());
            }
        }
        keys
    }

    /// What the run costs with `params`, estimated before it is made: the fewest
    /// solver steps that cover the rotor time it integrates (the step is bounded by
    /// the contact mode, [`bearing_campaign::limits::min_steps`]): the transient,
    /// window and section of a point ([`RunPlan::min_steps`]), twice for a
    /// comparison (one run per contact model), every value and block start of a
    /// sweep ([`bearing_campaign::limits::sweep_min_steps`]). It orders the runs of a
    /// staged evaluation ([`super::stages`]); a run whose parameter set is not valid
    /// costs nothing (it fails at once).
    pub fn estimated_steps(&self, name: &str, params: &Params) -> f64 {
        let point = |p: &PointRun, model: Option<&'static str>| -> f64 {
            point_params(name, p, params, model).map_or(0.0, |params| {
                let m = RotorBearing::from_params(&params);
                RunPlan::new(&m, &steady_spec(p)).min_steps(&m)
            })
        };
        match self {
            RunSpec::Point(p) => point(p, None),
            RunSpec::Compare(p) => point(p, Some("improved")) + point(p, Some("traditional")),
            RunSpec::Sweep(s) => Overrides::parse_from(&s.set, &Origin::Claims(name.to_string()))
                .and_then(|o| o.apply(params))
                .ok()
                .and_then(|params| {
                    bearing_campaign::limits::sweep_min_steps(&params, &sweep_spec(s)).ok()
                })
                .map_or(0.0, |w| w.steps),
        }
    }

    /// Whether the run spreads its own work over the threads (a sweep runs its
    /// blocks in parallel); a point or a comparison runs on one thread (two).
    pub(crate) fn parallel_within(&self) -> bool {
        matches!(self, RunSpec::Sweep(_))
    }

    /// Make the run with `params` (and the run's own `set`), a sweep's chains
    /// `lanes` to a thread ([`bearing_core::dynamics::lanes::LANE_COUNTS`]; the
    /// output does not depend on it).
    /// # Errors
    ///
    /// A parameter set that is not valid with the run's overrides
    /// ([`ClaimsError::Param`]), or a run that fails ([`ClaimsError::Run`]).
    ///
    pub fn execute(
        &self,
        name: &str,
        params: &Params,
        lanes: usize,
    ) -> Result<RunOutput, ClaimsError> {
        let param_err = |source| ClaimsError::Param {
            run: name.to_string(),
            source,
        };
        let run_err = |e: &dyn std::fmt::Display| ClaimsError::Run {
            run: name.to_string(),
            message: e.to_string(),
        };
        match self {
            RunSpec::Point(p) => {
                let params = point_params(name, p, params, None).map_err(param_err)?;
                let run = steady::analyse(&params, &steady_spec(p)).map_err(|e| run_err(&e))?;
                Ok(RunOutput::Point(Box::new(run)))
            }
            RunSpec::Compare(p) => {
                let run_model = |model: &'static str| -> Result<SteadyRun, ClaimsError> {
                    let params = point_params(name, p, params, Some(model)).map_err(param_err)?;
                    steady::analyse(&params, &steady_spec(p)).map_err(|e| run_err(&e))
                };
                let (improved, traditional) =
                    rayon::join(|| run_model("improved"), || run_model("traditional"));
                Ok(RunOutput::Compare {
                    improved: Box::new(improved?),
                    traditional: Box::new(traditional?),
                })
            }
            RunSpec::Sweep(s) => {
                let params = Overrides::parse_from(&s.set, &Origin::Claims(name.to_string()))
                    .and_then(|o| o.apply(params))
                    .map_err(param_err)?;
                let spec = sweep_spec(s);
                let result =
                    sweep::run_sweep(&params, &spec, lanes, &|_, _| {}).map_err(|e| run_err(&e))?;
                Ok(RunOutput::Sweep(Box::new(result)))
            }
        }
    }
}

/// The run's parameter set: its own `set`, its speed and (when comparing) its
/// contact model, written typed and validated once.
fn point_params(
    name: &str,
    p: &PointRun,
    params: &Params,
    model: Option<&'static str>,
) -> Result<Params, ParamError> {
    let origin = Origin::Claims(name.to_string());
    let mut o = Overrides::parse_from(&p.set, &origin)?;
    let param = |key| table::param(key).expect("a key of the table");
    o.push_value(param("speed_rpm"), Value::Real(p.speed_rpm), origin.clone())?;
    if let Some(m) = model {
        o.push_value(param("model"), Value::Choice(m), origin)?;
    }
    o.apply(params)
}

fn steady_spec(p: &PointRun) -> SteadySpec {
    SteadySpec {
        transient_s: p.transient_s,
        duration_s: p.duration_s,
        sample_rate_hz: p.sample_rate_hz,
        section: SectionPeriod::Vc,
        section_samples: p.section_samples,
        full_points: 2,
    }
}

fn sweep_spec(s: &SweepRun) -> SweepSpec {
    SweepSpec {
        parameter: s.parameter.parse().expect("checked when the file was read"),
        from: s.from,
        to: s.to,
        step: s.step,
        direction: s.direction.parse().expect("checked when the file was read"),
        transient_s: s.transient_s,
        samples: s.samples,
        section: SectionPeriod::Vc,
        block_size: sweep::DEFAULT_BLOCK_SIZE,
        load_follows_weight: false,
    }
}
