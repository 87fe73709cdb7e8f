//! Shards through the real binary: `--shard I/N` on `sweep`, `map` and `calibrate`,
//! `bearing merge`, and the scripts of `bearing campaign slurm` run by a plain shell
//! loop (the Slurm end-to-end run is `scripts/slurm_e2e.sh`, run by `.ci/run`).
//!
//! The reference of every merge is the same command run whole in one process: the
//! merged files must be its bytes, for N = 1 to 4 and parts given in any order. Bad
//! shard sets (missing, duplicated, foreign, truncated, edited parts) exit 2 naming
//! the part and write nothing.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bearing(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bearing"))
        .args(args)
        .output()
        .expect("run bearing")
}

fn ok(args: &[&str]) -> Output {
    let out = bearing(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bd-shards-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> String {
    p.to_str().unwrap().to_string()
}

/// Every file of DIR with its bytes.
fn contents(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap_or_default(),
            )
        })
        .collect()
}

/// A small map: 5 speeds (2500-3500 rpm, where rows hold chaotic cells, so a changed
/// start would show in every digit) × 4 gaps, short transients.
const MAP: [&str; 18] = [
    "map",
    "speed",
    "gap",
    "--x-from",
    "2500",
    "--x-to",
    "3500",
    "--x-step",
    "250",
    "--y-from",
    "5",
    "--y-to",
    "35",
    "--y-step",
    "10",
    "--transient-s",
    "0.05",
    "--threads=2",
];

/// A small sweep over both directions: 9 values in blocks of 2 (10 blocks).
const SWEEP: [&str; 15] = [
    "sweep",
    "speed",
    "--from",
    "2000",
    "--to",
    "3000",
    "--step",
    "125",
    "--direction",
    "both",
    "--block-size",
    "2",
    "--transient-s",
    "0.05",
    "--samples=20",
];

fn with(base: &[&str], extra: &[&str]) -> Vec<String> {
    base.iter()
        .chain(extra)
        .map(std::string::ToString::to_string)
        .collect()
}

fn run(args: &[String]) -> Output {
    ok(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

/// The command run whole into `dir/whole.csv`, then as N shards for N = 1..=4 merged
/// (parts in reverse order) into `dir/nN/whole.csv`: the same files, byte for byte,
/// the run log aside (it holds wall times).
fn merged_equals_whole(base: &[&str], dir: &Path, outputs: &[&str]) {
    let whole = dir.join("whole");
    std::fs::create_dir_all(&whole).unwrap();
    run(&with(base, &["--out", &s(&whole.join("whole.csv"))]));
    let want = contents(&whole);
    for f in outputs {
        assert!(want.contains_key(*f), "{f} not written: {:?}", want.keys());
    }
    for n in 1..=4 {
        let d = dir.join(format!("n{n}"));
        std::fs::create_dir_all(&d).unwrap();
        let mut parts = vec![];
        for i in 0..n {
            let part = d.join(format!("p{i}.json"));
            let shard = format!("{i}/{n}");
            run(&with(
                base,
                &[
                    "--shard",
                    &shard,
                    "--part",
                    &s(&part),
                    "--out",
                    "unused.csv",
                ],
            ));
            parts.push(s(&part));
        }
        assert!(
            !Path::new("unused.csv").exists(),
            "a shard writes only its part"
        );
        parts.reverse();
        let out = d.join("whole.csv");
        let mut args = vec!["merge".to_string(), s(&out)];
        args.extend(parts.iter().cloned());
        run(&args);
        for f in outputs {
            let got = std::fs::read(d.join(f)).unwrap();
            assert!(got == want[*f], "N = {n}: {f} differs from the whole run");
        }
        let log: serde_json::Value =
            serde_json::from_slice(&std::fs::read(d.join("whole.run.json")).unwrap()).unwrap();
        assert_eq!(log["run"]["shards"].as_array().unwrap().len(), n, "{log}");
    }
}

#[test]
fn a_merged_map_is_the_whole_map_for_1_to_4_shards() {
    let dir = scratch("map");
    merged_equals_whole(&MAP, &dir, &["whole.csv", "whole.json"]);
    let csv = String::from_utf8(std::fs::read(dir.join("whole/whole.csv")).unwrap()).unwrap();
    assert_eq!(csv.lines().count(), 1 + 5 * 4, "{csv}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_merged_sweep_is_the_whole_sweep_for_1_to_4_shards() {
    let dir = scratch("sweep");
    merged_equals_whole(
        &SWEEP,
        &dir,
        &["whole.csv", "whole-table.csv", "whole.json"],
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// Exit 2, every needle in stderr, and DIR's files as before.
fn refused(dir: &Path, args: &[String], needles: &[&str]) {
    let before = contents(dir);
    let out = bearing(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
    assert!(
        contents(dir) == before,
        "{args:?}: files written or changed"
    );
}

#[test]
fn bad_shards_are_refused_before_any_work() {
    let dir = scratch("bad-shard");
    let out = s(&dir.join("m.csv"));
    for (shard, needle) in [
        ("0/0", "N = 0"),
        ("4/4", "I = 4 must be below N = 4"),
        ("5/3", "I = 5 must be below N = 3"),
        ("x", "must be I/N"),
        // 4 rows: a fifth shard would be empty.
        ("0/5", "only 4 row"),
    ] {
        refused(
            &dir,
            &with(&MAP, &["--shard", shard, "--out", &out]),
            &["--shard", needle],
        );
    }
    refused(
        &dir,
        &with(&SWEEP, &["--shard", "0/11", "--out", &out]),
        &["only 10 block"],
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn missing_duplicate_foreign_and_damaged_parts_are_named() {
    let dir = scratch("bad-merge");
    let part = |name: &str, shard: &str, extra: &[&str]| -> String {
        let p = s(&dir.join(name));
        let mut a = with(&MAP, extra);
        a.extend(["--shard", shard, "--part", &p, "--out", "x.csv"].map(String::from));
        run(&a);
        p
    };
    let p0 = part("p0.json", "0/3", &[]);
    let p1 = part("p1.json", "1/3", &[]);
    let p2 = part("p2.json", "2/3", &[]);
    let other = part("other.json", "2/3", &["--set", "damping_ns_per_m=300"]);
    let out = s(&dir.join("out").join("m.csv"));
    let merge = |parts: &[&str]| {
        let mut a = vec!["merge".to_string(), out.clone()];
        a.extend(parts.iter().map(std::string::ToString::to_string));
        a
    };
    refused(&dir, &merge(&[&p0, &p2]), &["1/3", "missing"]);
    refused(
        &dir,
        &merge(&[&p0, &p1, &p2, &p1]),
        &["p1.json", "shard 1/3", "give every shard once"],
    );
    refused(
        &dir,
        &merge(&[&p0, &p1, &other]),
        &["other.json", "another campaign", "identity.params"],
    );
    let text = std::fs::read_to_string(&p2).unwrap();
    let cut = s(&dir.join("cut.json"));
    std::fs::write(&cut, &text[..text.len() / 2]).unwrap();
    refused(&dir, &merge(&[&p0, &p1, &cut]), &["cut.json", "truncated"]);
    // One digit of one cell's class evidence changed.
    let at = text.find("0.0").expect("a number in the part");
    let edited = s(&dir.join("edited.json"));
    std::fs::write(&edited, format!("{}0.1{}", &text[..at], &text[at + 3..])).unwrap();
    refused(
        &dir,
        &merge(&[&p0, &p1, &edited]),
        &["edited.json", "checksum"],
    );
    let nosuch = s(&dir.join("nosuch.json"));
    refused(
        &dir,
        &merge(&[&p0, &p1, &nosuch]),
        &["nosuch.json", "cannot be read"],
    );
    assert!(!dir.join("out").exists(), "nothing written");
    // The good set merges (into a directory that exists: outputs are never put in
    // new directories).
    std::fs::create_dir(dir.join("out")).unwrap();
    run(&merge(&[&p2, &p0, &p1]));
    std::fs::remove_dir_all(dir).unwrap();
}

const ONLY: &str = "fig06-vc-strongest,fig06-no-fr,fig07-fr-appears,fig05-900-periodic";
const FREE: &str = "damping_ns_per_m=log:100..600,eccentricity_um=2..30";

fn calibrate(out: &Path, extra: &[&str]) -> Vec<String> {
    let base = [
        "calibrate",
        "--free",
        FREE,
        "--only",
        ONLY,
        "--budget",
        "10",
        "--design",
        "5",
        "--seed",
        "3",
        "--out",
    ];
    let mut a = with(&base, &[&s(out)]);
    a.extend(extra.iter().map(std::string::ToString::to_string));
    a
}

#[test]
fn a_sharded_design_merged_and_resumed_is_the_whole_search() {
    // Reference: the search run whole in one process (tests/it/calibrate.rs shows it is
    // the same for any thread count and after a resume).
    let dir = scratch("cal");
    let whole = dir.join("whole");
    run(&calibrate(&whole, &[]));
    let parts: Vec<String> = (0..2)
        .map(|i| {
            let p = s(&dir.join(format!("d{i}.json")));
            run(&calibrate(
                &dir.join("unused"),
                &["--shard", &format!("{i}/2"), "--part", &p],
            ));
            p
        })
        .collect();
    assert!(!dir.join("unused").exists(), "a shard writes only its part");
    let merged = dir.join("merged");
    run(&[
        "merge".to_string(),
        s(&merged),
        parts[1].clone(),
        parts[0].clone(),
    ]);
    let log = std::fs::read_to_string(merged.join("checkpoint.log")).unwrap();
    assert_eq!(log.lines().count(), 5, "one line per design point: {log}");
    run(&calibrate(&merged, &["--resume"]));
    let (w, m) = (contents(&whole), contents(&merged));
    assert_eq!(w.keys().collect::<Vec<_>>(), m.keys().collect::<Vec<_>>());
    for (name, bytes) in &w {
        assert!(bytes == &m[name], "{name} differs from the whole search");
    }
    // 5 design points: a sixth shard would be empty.
    let e = bearing(
        &calibrate(&dir.join("unused"), &["--shard", "0/6"])
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    assert_eq!(e.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&e.stderr).contains("only 5 design point"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_slurm_scripts_run_by_a_shell_loop_give_the_whole_map() {
    // The array script is what each Slurm task runs with its SLURM_ARRAY_TASK_ID;
    // here a loop plays the scheduler, then the merge script.
    let dir = scratch("slurm");
    let camp = dir.join("camp");
    let map_out = s(&dir.join("map.csv"));
    let mut a = vec![
        "campaign",
        "slurm",
        "--shards",
        "4",
        "--time",
        "00:05:00",
        "--partition",
        "debug",
        "--cpus-per-task",
        "2",
        "--out",
    ]
    .into_iter()
    .map(String::from)
    .collect::<Vec<_>>();
    a.push(s(&camp));
    a.push("--".into());
    a.push(env!("CARGO_BIN_EXE_bearing").into());
    a.extend(MAP.iter().map(std::string::ToString::to_string));
    a.extend(["--out".to_string(), map_out.clone()]);
    let out = run(&a);
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(said.contains("submit.sh"), "{said}");
    let array = std::fs::read_to_string(camp.join("array.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=0-3",
        "#SBATCH --partition=debug",
        "#SBATCH --time=00:05:00",
        "#SBATCH --cpus-per-task=2",
        "--shard \"${SLURM_ARRAY_TASK_ID}/4\"",
    ] {
        assert!(array.contains(line), "`{line}` not in:\n{array}");
    }
    let submit = std::fs::read_to_string(camp.join("submit.sh")).unwrap();
    assert!(submit.contains("--dependency=afterok:"), "{submit}");
    for i in 0..4 {
        let st = Command::new("bash")
            .arg(camp.join("array.sbatch"))
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .env("SLURM_CPUS_PER_TASK", "1")
            .status()
            .unwrap();
        assert!(st.success(), "task {i}");
    }
    assert!(Command::new("bash")
        .arg(camp.join("merge.sbatch"))
        .status()
        .unwrap()
        .success());
    let whole = s(&dir.join("whole.csv"));
    run(&with(&MAP, &["--out", &whole]));
    for (a, b) in [
        (&map_out, &whole),
        (
            &map_out.replace(".csv", ".json"),
            &whole.replace(".csv", ".json"),
        ),
    ] {
        assert!(
            std::fs::read(a).unwrap() == std::fs::read(b).unwrap(),
            "{a} differs from {b}"
        );
    }
    // A command that cannot be sharded, or too many shards: refused, nothing written.
    let refuse = |cmd: &[&str], shards: &str, needle: &str| {
        let mut a = vec!["campaign", "slurm", "--shards", shards, "--out"];
        let o = s(&dir.join("camp2"));
        a.push(&o);
        a.push("--");
        a.extend_from_slice(cmd);
        let out = bearing(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "`{needle}` not in {err}");
        assert!(!dir.join("camp2").exists());
    };
    refuse(&MAP, "5", "only 4 row");
    refuse(&MAP, "0", "--shards = 0");
    refuse(&["simulate"], "2", "cannot be sharded");
    std::fs::remove_dir_all(dir).unwrap();
}
