//! bearing-campaign: work that outlives one call of the model, and what it leaves
//! on disk.
//!
//! - [`map`]: regime maps over two parameters, rows warm-started along X;
//! - [`shard`] and [`campaign`]: a sweep, map or design split into shards, their
//!   part files (checksummed) and the merge that gives the one-process result;
//! - [`limits`]: work estimated before it starts, refused beyond a budget;
//! - [`report`] and [`defect_report`]: the CSV, JSON and text of every result;
//! - [`provenance`]: what made an output;
//! - [`io`] and [`interrupt`]: every output written whole or not at all, also when a
//!   signal ends the run.
//!
//! Built on `bearing-core`; it knows nothing of the command line: errors name the
//! fields they refuse, and the `bearing` binary turns them into messages about its
//! flags and into exit codes.
//!
//! ```
//! use bearing_campaign::io::write_atomic;
//! let dir = std::env::temp_dir().join(format!("bearing-campaign-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! write_atomic(&dir.join("hello.txt"), b"whole or not at all\n")?;
//! assert_eq!(std::fs::read_to_string(dir.join("hello.txt"))?, "whole or not at all\n");
//! std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs, clippy::missing_errors_doc)]

pub mod campaign;
pub mod defect_report;
pub mod interrupt;
pub mod io;
pub mod limits;
pub mod map;
pub mod provenance;
pub mod report;
pub mod shard;
