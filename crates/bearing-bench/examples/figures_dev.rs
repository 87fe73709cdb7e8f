//! Development driver for the figure generators (until and beside `bearing figures`):
//! `cargo run --release -p bearing-bench --example figures_dev -- [quick|paper] [fig01,fig02] [OUT]`.
//! Writes the figures to OUT (default `target/figures-dev/<profile>`) and a PNG
//! preview of each SVG beside it.
use bearing_paper::figures::{self, Options, Profile};
use std::path::PathBuf;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let profile: Profile = args
        .first()
        .map(|s| s.parse())
        .transpose()
        .map_err(anyhow::Error::msg)?
        .unwrap_or(Profile::Quick);
    let only = args
        .get(1)
        .filter(|s| !s.is_empty() && *s != "all")
        .map(|s| s.split(',').map(str::to_string).collect())
        .unwrap_or_default();
    let out = args
        .get(2)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(format!("target/figures-dev/{profile}")));
    let opts = Options {
        profile,
        only,
        out: out.clone(),
    };
    let result = figures::run(&opts);
    // Preview whatever was written, even if some figures failed.
    for f in figures::figures() {
        let svg = out.join(format!("{}.svg", f.id));
        if let Ok(text) = std::fs::read_to_string(&svg) {
            let png = figures::rasterize_png(&text, 1.0)?;
            bearing_campaign::io::write_atomic(&svg.with_extension("png"), &png)?;
        }
    }
    println!("{}", result?);
    Ok(())
}
