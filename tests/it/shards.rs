//! Shards through the real binary: `--shard I/N` on `sweep`, `map` and `calibrate`,
//! `bearing merge`, and the scripts of `bearing campaign slurm` run by a plain shell
//! loop (the Slurm end-to-end run is `scripts/slurm_e2e.sh`, run by `.ci/run`).
//!
//! The reference of every merge is the same command run whole in one process: the
//! merged files must be its bytes, for N = 1 to 4 and parts given in any order. Bad
//! shard sets (missing, duplicated, foreign, truncated, edited parts) exit 2 naming
//! the part and write nothing.

use crate::util::{bearing, Scratch};

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};

fn ok(args: &[&str]) -> Output {
    let out = bearing(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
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

/// The command run whole into `dir/whole.csv` (one trajectory per lane), then as N
/// shards for N = 1..=4 (at 8, 4, 2 and 8 lanes, by shard) merged (parts in reverse
/// order) into `dir/nN/whole.csv`: the same files, byte for byte, the run log aside
/// (it holds wall times).
fn merged_equals_whole(base: &[&str], dir: &Path, outputs: &[&str]) {
    let whole = dir.join("whole");
    std::fs::create_dir_all(&whole).unwrap();
    run(&with(
        base,
        &["--lanes", "1", "--out", &s(&whole.join("whole.csv"))],
    ));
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
                    "--lanes",
                    ["8", "4", "2"][i % 3],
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
    let dir = Scratch::new("shards", "map");
    merged_equals_whole(&MAP, &dir, &["whole.csv", "whole.json"]);
    let csv = String::from_utf8(std::fs::read(dir.join("whole/whole.csv")).unwrap()).unwrap();
    assert_eq!(csv.lines().count(), 1 + 5 * 4, "{csv}");
}

#[test]
fn a_merged_sweep_is_the_whole_sweep_for_1_to_4_shards() {
    let dir = Scratch::new("shards", "sweep");
    merged_equals_whole(
        &SWEEP,
        &dir,
        &["whole.csv", "whole-table.csv", "whole.json"],
    );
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
    let dir = Scratch::new("shards", "bad-shard");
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
}

#[test]
fn missing_duplicate_foreign_and_damaged_parts_are_named() {
    let dir = Scratch::new("shards", "bad-merge");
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
    let dir = Scratch::new("shards", "cal");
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
}

#[test]
fn the_slurm_scripts_run_by_a_shell_loop_give_the_whole_map() {
    // The array script is what each Slurm task runs with its SLURM_ARRAY_TASK_ID;
    // here a loop plays the scheduler, then the merge script.
    let dir = Scratch::new("shards", "slurm");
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
}

/// Hostile values in `campaign slurm`: whatever `--out` (the campaign's, or the
/// command's after `--`) holds, the scripts run no code of it. The array script is
/// run as a Slurm task would run it (SLURM_ARRAY_TASK_ID=0, with `/bin/echo` as the
/// program), the merge script too, and submit.sh with an `sbatch` that only
/// echoes; the printed `sh DIR/submit.sh` hint is run as well. No `pwned` file may
/// appear, and each hostile value reaches the program as one literal word. A
/// control character in any argument is refused (exit 2, naming the argument).
#[test]
fn slurm_scripts_run_no_injected_code() {
    let dir = Scratch::new("shards", "inject");
    // An `sbatch` that prints a job id, so that submit.sh runs through.
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let sbatch = bin.join("sbatch");
    std::fs::write(&sbatch, "#!/bin/sh\necho 4242\n").unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&sbatch, std::fs::Permissions::from_mode(0o755)).unwrap();
    let path = format!("{}:{}", s(&bin), std::env::var("PATH").unwrap_or_default());
    let hostile = ["c`id>pwned1`", "$(id>pwned3)", "q'uote$(id>pwned4)'"];
    let pwned = |d: &Path| -> Vec<String> {
        std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("pwned"))
            .collect()
    };
    let run_in = |cwd: &Path, program: &str, args: &[&str], env: &[(&str, &str)]| -> Output {
        let mut c = Command::new(program);
        c.args(args).current_dir(cwd).env("PATH", &path);
        for (k, v) in env {
            c.env(k, v);
        }
        c.output().unwrap()
    };
    for (k, evil) in hostile.iter().enumerate() {
        for campaign_out in [true, false] {
            if campaign_out && evil.contains('\'') {
                // An #SBATCH line takes no quoting: refused there (below).
                continue;
            }
            let cwd = dir.join(format!("case{k}-{campaign_out}"));
            std::fs::create_dir_all(&cwd).unwrap();
            let (camp, map_out) = if campaign_out {
                (evil.to_string(), "map.csv".to_string())
            } else {
                ("camp".to_string(), evil.to_string())
            };
            let mut a: Vec<String> = ["campaign", "slurm", "--shards", "2", "--bearing"]
                .map(String::from)
                .to_vec();
            a.extend([
                "/bin/echo".into(),
                "--out".into(),
                camp.clone(),
                "--".into(),
            ]);
            a.extend(MAP.iter().map(std::string::ToString::to_string));
            a.extend(["--out".to_string(), map_out.clone()]);
            let args: Vec<&str> = a.iter().map(String::as_str).collect();
            let out = run_in(&cwd, env!("CARGO_BIN_EXE_bearing"), &args, &[]);
            let said = String::from_utf8_lossy(&out.stderr).into_owned();
            assert!(
                out.status.success(),
                "{evil}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let camp_dir = cwd.join(&camp);
            let task = run_in(
                &cwd,
                "bash",
                &[&s(&camp_dir.join("array.sbatch"))],
                &[("SLURM_ARRAY_TASK_ID", "0")],
            );
            assert!(task.status.success(), "{evil}: array task");
            let echoed = String::from_utf8_lossy(&task.stdout).into_owned();
            let want_part = format!("--part {camp}/parts/part-0-of-2.json");
            assert!(echoed.contains(&want_part), "{evil}: {echoed}");
            assert!(echoed.contains(&format!("--out {map_out}")), "{echoed}");
            let merge = run_in(&cwd, "bash", &[&s(&camp_dir.join("merge.sbatch"))], &[]);
            assert!(merge.status.success(), "{evil}: merge");
            let merged = String::from_utf8_lossy(&merge.stdout).into_owned();
            assert!(
                merged.starts_with(&format!("merge {map_out} {camp}/parts/part-0-of-2.json")),
                "{evil}: {merged}"
            );
            // The printed hint, run as a user would paste it (its comment included).
            let hint = said
                .lines()
                .find(|l| l.trim_start().starts_with("sh "))
                .unwrap_or_else(|| panic!("no `sh` hint in {said}"));
            let sub = run_in(&cwd, "bash", &["-c", hint.trim()], &[]);
            let subbed = String::from_utf8_lossy(&sub.stdout);
            assert!(
                sub.status.success(),
                "{evil}: `{hint}`: {}",
                String::from_utf8_lossy(&sub.stderr)
            );
            assert!(subbed.contains("submitted job array 4242"), "{subbed}");
            assert_eq!(pwned(&cwd), Vec::<String>::new(), "{evil}: code ran");
        }
    }
    // A newline (or any control character) in any argument: refused, nothing
    // written, nothing run.
    for (place, value) in [
        ("the command after --", "s.csv\ntouch pwned2 #"),
        ("--out", "camp\rx"),
        ("--bearing", "/bin/echo\n"),
    ] {
        let cwd = dir.join("control");
        std::fs::create_dir_all(&cwd).unwrap();
        let (camp, map_out, program) = match place {
            "--out" => (value, "m.csv", "/bin/echo"),
            "--bearing" => ("camp", "m.csv", value),
            _ => ("camp", value, "/bin/echo"),
        };
        let mut a: Vec<&str> = vec!["campaign", "slurm", "--shards", "2", "--bearing"];
        a.extend([program, "--out", camp, "--"]);
        a.extend(MAP);
        a.extend(["--out", map_out]);
        let out = run_in(&cwd, env!("CARGO_BIN_EXE_bearing"), &a, &[]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{place}: {err}");
        assert!(
            err.contains(place) && err.contains("control character"),
            "{err}"
        );
        assert!(
            std::fs::read_dir(&cwd).unwrap().next().is_none(),
            "{place}: something was written"
        );
    }
}

/// `v` with the checksum of its content, as `bearing` computes it (SHA-256 of the
/// compact JSON, keys sorted, without the checksum): a crafted part that passes.
fn reseal(v: &mut serde_json::Value) {
    use sha2::{Digest, Sha256};
    let o = v.as_object_mut().unwrap();
    o.remove("checksum");
    let text = serde_json::to_string(&*v).unwrap();
    let hex: String = Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    v["checksum"] = serde_json::Value::String(format!("sha256:{hex}"));
}

/// Run `bearing merge OUT PART` with a deadline; its exit code and stderr.
fn merge_bounded(out: &Path, part: &Path) -> (Option<i32>, String) {
    let mut child = crate::util::bearing_command()
        .args(["merge", &s(out), &s(part)])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
    while child.try_wait().unwrap().is_none() {
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            panic!("merge of {} hangs", part.display());
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let o = child.wait_with_output().unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A whole small map as one shard (0/1): the part file every crafted part starts from.
fn one_part(dir: &Path) -> serde_json::Value {
    let part = dir.join("whole.json");
    run(&with(
        &MAP,
        &["--shard", "0/1", "--part", &s(&part), "--out", "unused.csv"],
    ));
    serde_json::from_str(&std::fs::read_to_string(part).unwrap()).unwrap()
}

/// Parts re-checksummed with absurd content: sizes beyond any plan, sums that wrap,
/// a fragment that does not end its row, a shard that is none, an identity that is
/// no object, headers for other files. Each is refused (exit 2) naming the part and
/// the field, and nothing is written.
#[test]
fn crafted_parts_with_a_valid_checksum_are_refused_by_field() {
    let dir = Scratch::new("shards", "crafted");
    let base = one_part(&dir);
    let mut n = 0;
    let mut refused = |edit: &dyn Fn(&mut serde_json::Value), needles: &[&str]| {
        let mut v = base.clone();
        edit(&mut v);
        reseal(&mut v);
        n += 1;
        let part = dir.join(format!("crafted{n}.json"));
        std::fs::write(&part, serde_json::to_string_pretty(&v).unwrap()).unwrap();
        let out = dir.join(format!("m{n}.csv"));
        let (code, err) = merge_bounded(&out, &part);
        assert_eq!(code, Some(2), "case {n}: {err}");
        assert!(
            err.contains(&format!("part {}", s(&part))),
            "case {n}: {err}"
        );
        for k in needles {
            assert!(err.contains(k), "case {n}: `{k}` not in {err}");
        }
        assert!(!out.exists(), "case {n}: an output was written");
    };
    refused(
        &|v| v["campaign"]["units"] = 1_000_000_000_000_000u64.into(),
        &["campaign.units = 1000000000000000"],
    );
    refused(
        &|v| v["campaign"]["units"] = u64::MAX.into(),
        &["campaign.units = 18446744073709551615"],
    );
    refused(
        &|v| {
            v["shard"]["count"] = u64::MAX.into();
            v["campaign"]["units"] = u64::MAX.into();
        },
        &["campaign.units"],
    );
    refused(
        &|v| {
            for p in v["pieces"].as_array_mut().unwrap() {
                p["counts"]["accepted_steps"] = u64::MAX.into();
            }
        },
        &["counts.accepted_steps", "exceeds 18446744073709551615"],
    );
    refused(
        &|v| {
            let t = v["pieces"][1]["texts"][0]
                .as_str()
                .unwrap()
                .trim_end()
                .to_string();
            v["pieces"][1]["texts"][0] = t.into();
        },
        &["row 1, texts[0]", "does not end its last row"],
    );
    refused(
        &|v| {
            let h = v["campaign"]["headers"][0]
                .as_str()
                .unwrap()
                .trim_end()
                .to_string();
            v["campaign"]["headers"][0] = h.into();
        },
        &["campaign.headers[0]"],
    );
    refused(
        &|v| v["shard"]["count"] = 0.into(),
        &["shard: 0/0 is not a shard"],
    );
    refused(&|v| v["shard"]["index"] = 3.into(), &["shard: 3/1"]);
    refused(
        &|v| v["campaign"]["identity"] = serde_json::json!([1, 2]),
        &["campaign.identity"],
    );
    refused(
        &|v| v["campaign"]["identity"]["solver"] = 7.into(),
        &["campaign.identity"],
    );
    refused(
        &|v| {
            v["campaign"]["headers"]
                .as_array_mut()
                .unwrap()
                .push("extra\n".into());
            for p in v["pieces"].as_array_mut().unwrap() {
                p["texts"].as_array_mut().unwrap().push("".into());
            }
        },
        &["campaign.headers: 2 header(s), but a map assembles 1 file(s)"],
    );
    // Consistently crafted: a smaller map than the identity's (one row fewer, its
    // piece gone, every count in step), another column header, an identity that
    // plans no map. The merge compares the campaign with what the identity plans.
    let rows = base["campaign"]["units"].as_u64().unwrap();
    assert!(
        rows >= 2,
        "the crafted cases need a map of two rows or more"
    );
    refused(
        &|v| {
            v["campaign"]["units"] = (rows - 1).into();
            v["pieces"].as_array_mut().unwrap().pop();
        },
        &[&format!(
            "campaign.units = {}, but the map its identity describes has {rows} row(s)",
            rows - 1
        )],
    );
    refused(
        &|v| {
            let h = v["campaign"]["headers"][0]
                .as_str()
                .unwrap()
                .replace("class", "klass");
            v["campaign"]["headers"][0] = h.into();
        },
        &[
            "campaign.headers[0] = \"speed_rpm,gap_um,klass",
            "but the map its identity describes writes \"speed_rpm,gap_um,class",
        ],
    );
    refused(
        &|v| v["campaign"]["identity"]["map"]["samples"] = "many".into(),
        &["identity.map is not a map's spec"],
    );
    // The same part untouched but resealed merges (exit 0): the checks refuse the
    // edits, not the resealing.
    let mut v = base.clone();
    reseal(&mut v);
    let part = dir.join("resealed.json");
    std::fs::write(&part, serde_json::to_string(&v).unwrap()).unwrap();
    let (code, err) = merge_bounded(&dir.join("ok.csv"), &part);
    assert_eq!(code, Some(0), "{err}");
}

mod any_part {
    use super::*;
    use proptest::prelude::*;

    /// A JSON value of any kind, sizes and numbers at their extremes included.
    fn value() -> impl Strategy<Value = serde_json::Value> {
        use serde_json::json;
        let leaf = prop_oneof![
            Just(json!(null)),
            any::<bool>().prop_map(|b| json!(b)),
            any::<u64>().prop_map(|n| json!(n)),
            prop_oneof![Just(0u64), Just(1), Just(u64::MAX), Just(1 << 53)].prop_map(|n| json!(n)),
            any::<i64>().prop_map(|n| json!(n)),
            any::<f64>().prop_map(|x| json!(x)),
            "[a-z,0-9\n.]{0,12}".prop_map(|t| json!(t)),
        ];
        leaf.prop_recursive(2, 8, 3, |inner| {
            prop_oneof![
                prop::collection::vec(inner.clone(), 0..3).prop_map(serde_json::Value::Array),
                prop::collection::btree_map("[a-z_]{1,6}", inner, 0..3)
                    .prop_map(|m| serde_json::Value::Object(m.into_iter().collect())),
            ]
        })
    }

    /// The paths of every value inside `v` (object keys and array indices).
    fn paths(v: &serde_json::Value, at: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
        out.push(at.clone());
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    at.push(k.clone());
                    paths(x, at, out);
                    at.pop();
                }
            }
            serde_json::Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    at.push(i.to_string());
                    paths(x, at, out);
                    at.pop();
                }
            }
            _ => {}
        }
    }

    fn at<'a>(v: &'a mut serde_json::Value, path: &[String]) -> &'a mut serde_json::Value {
        path.iter().fold(v, |v, k| match v {
            serde_json::Value::Array(a) => &mut a[k.parse::<usize>().unwrap()],
            other => &mut other[k.as_str()],
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

        /// Any part content with a valid checksum: a real part with up to three of
        /// its values (anywhere, the whole part included) replaced by any JSON
        /// value, resealed. The merge exits 0 or 2, never panics (101), aborts or
        /// hangs.
        #[test]
        fn merge_of_any_resealed_part_exits_0_or_2(
            edits in prop::collection::vec((any::<prop::sample::Index>(), value()), 1..4)
        ) {
            use std::sync::OnceLock;
            // A static is never dropped: the next run removes the directory.
            static BASE: OnceLock<(Scratch, serde_json::Value)> = OnceLock::new();
            let (dir, base) = BASE.get_or_init(|| {
                let d = Scratch::new("shards", "any-part");
                let v = one_part(&d);
                (d, v)
            });
            let mut v = base.clone();
            for (i, x) in &edits {
                let mut all = vec![];
                paths(&v, &mut vec![], &mut all);
                let p = i.get(&all).clone();
                // The checksum field is resealed anyway; the root stays an object.
                if p.first().is_some_and(|k| k == "checksum") || p.is_empty() {
                    continue;
                }
                *at(&mut v, &p) = x.clone();
            }
            reseal(&mut v);
            let part = dir.join(format!("p{}.json", std::process::id()));
            std::fs::write(&part, serde_json::to_string(&v).unwrap()).unwrap();
            let out = dir.join("out.csv");
            let (code, err) = merge_bounded(&out, &part);
            prop_assert!(code == Some(0) || code == Some(2), "exit {code:?}: {err}\n{v}");
            for f in ["out.csv", "out.json", "out.run.json"] {
                let _ = std::fs::remove_file(dir.join(f));
            }
            let _ = std::fs::remove_dir_all(dir.join("out.csv"));
        }
    }
}
