//! The dashboard without the CLI:
//! `cargo run --release -p bearing-bench --example tui_dev [-- --params PARAMS.toml]`.
use bearing_core::config::Params;
use std::path::PathBuf;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = match args.as_slice() {
        [] => None,
        [flag, file] if flag == "--params" => Some(PathBuf::from(file)),
        [file] => Some(PathBuf::from(file)),
        _ => anyhow::bail!("usage: tui_dev [--params FILE]"),
    };
    let params = Params::load_or_paper(path.as_deref())?;
    bearing_tui::run(params, path)
}
