//! The dashboard without the CLI: `cargo run --release --example tui_dev [PARAMS.toml]`.
use bearing_dynamics::config::Params;
use std::path::PathBuf;

fn main() -> anyhow::Result<()> {
    let path = std::env::args().nth(1).map(PathBuf::from);
    let params = Params::load_or_paper(path.as_deref())?;
    bearing_dynamics::tui::run(params, path)
}
