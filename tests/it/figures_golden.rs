//! Golden images of every figure, determinism of the SVG, and atomic output.
//!
//! `golden_images_match`: the quick profile of every figure is rendered, rasterised
//! with the embedded font at half scale, and compared with `tests/golden/<id>.png`.
//! A pixel differs when any channel differs by more than 32 counts (of 255); a figure
//! passes when fewer than 0.5% of its pixels differ. Why that tolerance: on one
//! machine the SVG is byte-identical run to run (`svg_is_byte_identical_*` below) and
//! so is its rasterisation, so the margin only absorbs what can legitimately move
//! elsewhere: anti-aliasing of edges between resvg/tiny-skia patch releases (faint,
//! under 32 counts) and last-bit floating-point differences between CPUs that shift a
//! handful of scatter dots in the chaotic parts of the quick sweeps. Anything a
//! reader would notice (an axis range, a curve, a missing panel or legend, shading)
//! changes well over 0.5% of the pixels.
//!
//! The data behind each figure are guarded too: the quick profile's CSV is compared
//! with `tests/golden/<id>.csv`. Header and row count must match exactly, text cells
//! exactly, numbers within a relative 1e-6 (plus 1e-18 absolute, for zeros); a figure
//! fails when more than 1% of its numeric cells differ. The 1% has the same reason
//! as the pixel fraction: in the chaotic parts of a sweep a last-bit difference
//! between CPUs grows to any size, but only there; a changed model, spec or analysis
//! moves far more cells.
//!
//! On failure the new image and a diff image (differing pixels red over a faded copy
//! of the golden) are written to `target/golden-failures/` and their paths printed.
//! Regenerate the goldens after an intended change with
//!
//! ```text
//! BLESS=1 cargo test --release --test it figures_golden
//! ```

use bearing_paper::figures::{self, Figure, Options, Profile, Rendered};
use rayon::prelude::*;
use resvg::tiny_skia::Pixmap;
use std::path::{Path, PathBuf};

/// Raster scale of the goldens (0.5: a 1300 px wide figure becomes 650 px).
const SCALE: f32 = 0.5;
/// A channel difference above this counts the pixel as different.
const CHANNEL_TOL: u8 = 32;
/// A figure fails when more than this fraction of its pixels differ.
const PIXEL_FRACTION_TOL: f64 = 0.005;
/// A CSV number differs when off by more than this, relatively (plus 1e-18).
const CSV_REL_TOL: f64 = 1e-6;
/// A figure's data fail when more than this fraction of the numbers differ.
const CSV_FRACTION_TOL: f64 = 0.01;

/// Compare the figure's CSV with its golden (see the module docs).
fn check_csv(id: &str, csv: &str, bless: bool) -> Result<(), String> {
    let golden_path = root().join("tests/golden").join(format!("{id}.csv"));
    if bless {
        return bearing_campaign::io::write_atomic(&golden_path, csv.as_bytes())
            .map_err(|e| e.to_string());
    }
    let new_path = root()
        .join("target/golden-failures")
        .join(format!("{id}.csv"));
    let fail = |what: String| {
        // Outputs are not put in new directories (bearing_campaign::io): make it.
        let _ = std::fs::create_dir_all(new_path.parent().unwrap());
        let _ = bearing_campaign::io::write_atomic(&new_path, csv.as_bytes());
        Err(format!(
            "{id}: data {what}; new CSV: {}",
            new_path.display()
        ))
    };
    let Ok(golden) = std::fs::read_to_string(&golden_path) else {
        return fail(format!("have no golden at {}", golden_path.display()));
    };
    let (g, n): (Vec<&str>, Vec<&str>) = (golden.lines().collect(), csv.lines().collect());
    if g.len() != n.len() || g.first() != n.first() {
        return fail(format!(
            "shape differs: {} rows, header {:?}, golden {} rows, header {:?}",
            n.len(),
            n.first(),
            g.len(),
            g.first()
        ));
    }
    let (mut numbers, mut off) = (0usize, 0usize);
    for (row, (a, b)) in g.iter().zip(&n).enumerate().skip(1) {
        let (ca, cb): (Vec<&str>, Vec<&str>) = (a.split(',').collect(), b.split(',').collect());
        if ca.len() != cb.len() {
            return fail(format!(
                "row {row} has {} cells, golden {}",
                cb.len(),
                ca.len()
            ));
        }
        for (x, y) in ca.iter().zip(&cb) {
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) => {
                    numbers += 1;
                    let same = (x.is_nan() && y.is_nan())
                        || (x - y).abs() <= CSV_REL_TOL * x.abs().max(y.abs()) + 1e-18;
                    if !same {
                        off += 1;
                    }
                }
                _ if x == y => {}
                _ => return fail(format!("row {row}: `{y}` where the golden has `{x}`")),
            }
        }
    }
    let frac = off as f64 / numbers.max(1) as f64;
    if frac > CSV_FRACTION_TOL {
        return fail(format!(
            "{:.2}% of {numbers} numbers differ beyond {CSV_REL_TOL:e} (tolerance {:.0}%)",
            100.0 * frac,
            100.0 * CSV_FRACTION_TOL
        ));
    }
    Ok(())
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn differing(a: &Pixmap, b: &Pixmap) -> Option<(usize, Vec<bool>)> {
    if a.width() != b.width() || a.height() != b.height() {
        return None;
    }
    let mask: Vec<bool> = a
        .pixels()
        .iter()
        .zip(b.pixels())
        .map(|(p, q)| {
            let d = |x: u8, y: u8| x.abs_diff(y) > CHANNEL_TOL;
            d(p.red(), q.red())
                || d(p.green(), q.green())
                || d(p.blue(), q.blue())
                || d(p.alpha(), q.alpha())
        })
        .collect();
    Some((mask.iter().filter(|&&m| m).count(), mask))
}

/// Red where the images differ, a faded golden elsewhere.
fn diff_image(golden: &Pixmap, mask: &[bool]) -> Pixmap {
    let mut out = golden.clone();
    for (p, &m) in out.pixels_mut().iter_mut().zip(mask) {
        *p = if m {
            resvg::tiny_skia::PremultipliedColorU8::from_rgba(255, 0, 0, 255).unwrap()
        } else {
            let fade = |c: u8| 255 - (255 - c) / 4;
            resvg::tiny_skia::PremultipliedColorU8::from_rgba(
                fade(p.red()),
                fade(p.green()),
                fade(p.blue()),
                255,
            )
            .unwrap()
        };
    }
    out
}

/// Compare `svg`, rasterised at [`SCALE`], with `tests/golden/<id>.png` (see the
/// module docs); with `bless`, write it there instead. `bearing plot`'s goldens
/// (`tests/it/plot.rs`) are checked by this too.
pub(crate) fn check(id: &str, svg: &str, bless: bool) -> Result<(), String> {
    let new = figures::rasterize(svg, SCALE)
        .map_err(|e| format!("{id}: rasterising: {}", figures::chain(&e)))?;
    let golden_path = root().join("tests/golden").join(format!("{id}.png"));
    if bless {
        let png = new.encode_png().map_err(|e| e.to_string())?;
        bearing_campaign::io::write_atomic(&golden_path, &png).map_err(|e| e.to_string())?;
        return Ok(());
    }
    let failures = root().join("target/golden-failures");
    let _ = std::fs::create_dir_all(&failures);
    let write_new = || -> String {
        let p = failures.join(format!("{id}.png"));
        let _ = bearing_campaign::io::write_atomic(&p, &new.encode_png().unwrap_or_default());
        p.display().to_string()
    };
    let golden = match std::fs::read(&golden_path) {
        Ok(bytes) => Pixmap::decode_png(&bytes).map_err(|e| format!("{id}: {}: {e}", golden_path.display()))?,
        Err(_) => {
            return Err(format!(
                "{id}: no golden at {} (new image: {}); bless with BLESS=1 cargo test --release --test it figures_golden (or plot_)",
                golden_path.display(),
                write_new()
            ))
        }
    };
    match differing(&golden, &new) {
        None => Err(format!(
            "{id}: size {}x{} differs from the golden's {}x{}; new image: {}",
            new.width(),
            new.height(),
            golden.width(),
            golden.height(),
            write_new()
        )),
        Some((n, mask)) => {
            let frac = n as f64 / mask.len() as f64;
            if frac < PIXEL_FRACTION_TOL {
                // a pass clears this figure's images from an earlier failing run
                let _ = std::fs::remove_file(failures.join(format!("{id}.png")));
                let _ = std::fs::remove_file(failures.join(format!("{id}-diff.png")));
                return Ok(());
            }
            let diff = failures.join(format!("{id}-diff.png"));
            let _ = bearing_campaign::io::write_atomic(
                &diff,
                &diff_image(&golden, &mask).encode_png().unwrap_or_default(),
            );
            Err(format!(
                "{id}: {:.2}% of pixels differ (tolerance {:.2}%); new image: {}, diff: {}",
                100.0 * frac,
                100.0 * PIXEL_FRACTION_TOL,
                write_new(),
                diff.display()
            ))
        }
    }
}

#[test]
fn golden_images_and_data_match() {
    let bless = std::env::var_os("BLESS").is_some_and(|v| v != "0");
    let results: Vec<Result<(), String>> = figures::figures()
        .par_iter()
        .map(|fig| {
            let r = figures::render(fig, Profile::Quick)
                .map_err(|e| format!("{}: {}", fig.id, figures::chain(&e)))?;
            let image = check(fig.id, &r.svg, bless);
            let data = check_csv(fig.id, &r.csv, bless);
            match (image, data) {
                (Ok(()), Ok(())) => Ok(()),
                (Err(a), Err(b)) => Err(format!("{a}\n{b}")),
                (Err(e), _) | (_, Err(e)) => Err(e),
            }
        })
        .collect();
    let failures: Vec<String> = results.into_iter().filter_map(Result::err).collect();
    for f in &failures {
        eprintln!("{f}");
    }
    assert!(
        failures.is_empty(),
        "{} figure(s) differ from their goldens:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

fn by_id(id: &str) -> Figure {
    *figures::figures()
        .iter()
        .find(|f| f.id == id)
        .expect("known id")
}

#[test]
fn svg_is_byte_identical_when_rendered_twice() {
    // A schematic, a single run with its spectrum, and a parallel sweep.
    for id in ["fig01", "fig06", "fig04"] {
        let a = figures::render(&by_id(id), Profile::Quick).unwrap().svg;
        let b = figures::render(&by_id(id), Profile::Quick).unwrap().svg;
        assert!(a == b, "{id}: two renders differ");
    }
}

fn temp_out(name: &str) -> PathBuf {
    let d = root()
        .join("target/figures-test")
        .join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != figures::RUN_LOG && (n.starts_with('.') || n.contains(".tmp")))
        .collect()
}

#[test]
fn a_failing_generator_leaves_the_earlier_files_intact() {
    let out = temp_out("atomic");
    let opts = Options {
        profile: Profile::Quick,
        only: vec!["fig01".into()],
        out: out.clone(),
    };
    figures::run(&opts).unwrap();
    let files = ["fig01.svg", "fig01.csv", "fig01.json"];
    let before: Vec<Vec<u8>> = files
        .iter()
        .map(|f| std::fs::read(out.join(f)).unwrap())
        .collect();

    // Same id, a generator that does its drawing and then fails on a spec `set`
    // the parameter set refuses.
    fn broken(ctx: &figures::Ctx) -> figures::Result<Rendered> {
        let good = (by_id("fig01").generate)(ctx)?;
        let _half = &good.svg[..good.svg.len() / 2];
        ctx.params_with(&["gap_um=-1".to_string()])?;
        Ok(good)
    }
    let fig = Figure {
        generate: broken,
        ..by_id("fig01")
    };
    let err = figures::run_figures(&opts, &[fig], &figures::Silent)
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("1 of 1 figures failed")
            && err.contains("fig01: spec `set`: `gap_um` = -1"),
        "{err}"
    );
    for (f, b) in files.iter().zip(&before) {
        assert_eq!(&std::fs::read(out.join(f)).unwrap(), b, "{f} changed");
    }
    assert!(
        leftovers(&out).is_empty(),
        "temporary files left: {:?}",
        leftovers(&out)
    );
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn unknown_ids_are_refused_with_the_valid_list() {
    let opts = Options {
        profile: Profile::Quick,
        only: vec!["fig4".into()],
        out: temp_out("unknown"),
    };
    let err = figures::run(&opts).unwrap_err().to_string();
    assert!(
        err.contains("fig4") && err.contains("fig01") && err.contains("fig16"),
        "{err}"
    );
}

#[test]
fn the_record_names_program_spec_and_params_and_the_run_log_the_rest() {
    let out = temp_out("provenance");
    let opts = Options {
        profile: Profile::Quick,
        only: vec!["fig02".into()],
        out: out.clone(),
    };
    figures::run(&opts).unwrap();
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("fig02.json")).unwrap()).unwrap();
    assert_eq!(v["program"]["version"], env!("CARGO_PKG_VERSION"));
    assert!(
        v["program"].get("git_revision").is_none(),
        "{}",
        v["program"]
    );
    assert!(v.get("wall_s").is_none());
    assert_eq!(v["profile"], "quick");
    assert!(v["spec"]["exaggeration"].is_number());
    assert!(v["params"]["bearing"]["gap_um"].is_number());
    // The run log has what the record leaves out, for this figure.
    let log: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join(figures::RUN_LOG)).unwrap()).unwrap();
    let entry = &log["figures"]["fig02"];
    assert!(entry["wall_s"].as_f64().unwrap() >= 0.0, "{log}");
    assert!(entry["git_revision"].is_string());
    assert!(entry["threads"].as_u64().unwrap() >= 1);
    assert_eq!(entry["profile"], "quick");
    // A second run of another figure keeps fig02's entry.
    let opts = Options {
        only: vec!["fig01".into()],
        ..opts
    };
    figures::run(&opts).unwrap();
    let log: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join(figures::RUN_LOG)).unwrap()).unwrap();
    assert!(log["figures"]["fig02"].is_object() && log["figures"]["fig01"].is_object());
    let csv = std::fs::read_to_string(out.join("fig02.csv")).unwrap();
    assert!(
        csv.lines().next().unwrap().contains("_mm"),
        "header names units"
    );
    // The SVG holds no wall time: it equals an in-memory render.
    let svg = std::fs::read_to_string(out.join("fig02.svg")).unwrap();
    assert_eq!(
        svg,
        figures::render(&by_id("fig02"), Profile::Quick)
            .unwrap()
            .svg
    );
    std::fs::remove_dir_all(&out).unwrap();
}
