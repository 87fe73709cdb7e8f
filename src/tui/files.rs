//! Save and export: the parameters as TOML that `--params` loads again, the run on
//! screen as CSV. Every file goes through the output-set API ([`crate::io`]):
//! written whole or not at all, a missing directory refused (never made), and a
//! file another process is writing refused at once (the dashboard must not freeze
//! waiting for it).

use super::view::RunView;
use crate::analysis::report;
use crate::config::Params;
use std::path::Path;

/// The file `s` proposes when no `--params` file was given.
pub const DEFAULT_SAVE_PATH: &str = "bearing-params.toml";
pub const DEFAULT_EXPORT_PATH: &str = "bearing-run.csv";

/// Write `params` as TOML to `path`; the message to show.
pub fn save_params(path: &Path, params: &Params) -> Result<String, String> {
    if path.as_os_str().is_empty() {
        return Err("give a file name".into());
    }
    write_file(path, params.to_toml_string().as_bytes())?;
    Ok(format!(
        "saved parameters to {} (bearing tui --params {})",
        path.display(),
        path.display()
    ))
}

/// Write the steady state of `run` as CSV, SI units: the format of
/// `bearing simulate --out` ([`report::time_series_csv`]); the message to show.
pub fn export_run(path: &Path, run: &RunView) -> Result<String, String> {
    if path.as_os_str().is_empty() {
        return Err("give a file name".into());
    }
    let csv = report::time_series_csv(&run.steady);
    write_file(path, csv.as_bytes())?;
    let rows = run.steady.t.len();
    Ok(format!("exported {rows} samples to {}", path.display()))
}

/// Write one file: whole or not at all, refused at once when another process is
/// writing it.
fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let mut plan = crate::io::OutputPlan::new();
    let id = plan.output("", path);
    let set = plan
        .prepare(crate::io::Contention::Refuse)
        .map_err(|e| e.to_string())?;
    set.commit(&[(id, bytes)]).map_err(|e| e.to_string())?;
    Ok(())
}
