//! `bearing map X Y` through the real binary: the same bytes at 1 and 2 threads,
//! a down map that is the up map's rows run the other way, any two sweepable keys,
//! and bad input (exit 2, naming the flag, nothing written).

use crate::util::{bearing, Scratch};

use std::path::Path;
use std::process::Output;

/// A map of speed × damping (1500-3500 rpm, 100-400 N s/m): 5 × 3 cells.
fn map(out: &Path, extra: &[&str]) -> Output {
    let mut a = vec![
        "map",
        "speed",
        "damping",
        "--x-from",
        "1500",
        "--x-to",
        "3500",
        "--x-step",
        "500",
        "--y-from",
        "100",
        "--y-to",
        "400",
        "--y-step",
        "150",
        "--transient-s",
        "0.05",
        "--out",
    ];
    a.push(out.to_str().unwrap());
    a.extend_from_slice(extra);
    bearing(&a)
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

#[test]
fn the_map_is_the_same_at_1_and_2_threads_and_down_runs_rows_backwards() {
    let dir = Scratch::new("map", "threads");
    let (one, two, down) = (dir.join("1.csv"), dir.join("2.csv"), dir.join("d.csv"));
    for (out, extra) in [
        (&one, &["--threads", "1"][..]),
        (&two, &["--threads", "2"][..]),
        (&down, &["--direction", "down"][..]),
    ] {
        let o = map(out, extra);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert_eq!(read(&one), read(&two));
    assert_eq!(
        read(&one.with_extension("json")),
        read(&two.with_extension("json"))
    );
    let csv = read(&one);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "speed_rpm,damping_ns_per_m,class,period,k01,lyapunov_per_s,lyapunov_2_per_s,y_min_m,y_max_m"
    );
    assert_eq!(lines.len(), 1 + 5 * 3);
    // Rows by increasing Y, cells by increasing X, in both directions.
    let coords = |csv: &str| -> Vec<(String, String)> {
        csv.lines()
            .skip(1)
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (f[0].to_string(), f[1].to_string())
            })
            .collect()
    };
    assert_eq!(coords(&csv), coords(&read(&down)));
    assert_eq!(
        coords(&csv)[..2],
        [("1500".into(), "100".into()), ("2000".into(), "100".into())]
    );
    let prov: serde_json::Value = serde_json::from_str(&read(&one.with_extension("json"))).unwrap();
    assert_eq!(prov["cells"], 15);
    assert_eq!(prov["map"]["direction"], "up");
    let downp: serde_json::Value =
        serde_json::from_str(&read(&down.with_extension("json"))).unwrap();
    assert_eq!(downp["map"]["direction"], "down");
    // The run log holds the volatile facts, the provenance none of them.
    let log: serde_json::Value = serde_json::from_str(&read(&dir.join("1.run.json"))).unwrap();
    assert_eq!(log["run"]["threads"], 1);
    assert!(prov.get("wall_s").is_none() && prov.get("threads").is_none());
}

#[test]
fn bad_maps_exit_2_naming_the_flag_and_write_nothing() {
    let dir = Scratch::new("map", "bad");
    let out = dir.join("m.csv");
    for (extra, needle) in [
        (&["--direction", "both"][..], "--direction = both"),
        (&["--set", "damping_ns_per_m=200"][..], "damping_ns_per_m"),
        (&["--samples", "3"][..], "--samples = 3"),
        (&["--threads", "0"][..], "--threads = 0"),
    ] {
        let o = map(&out, extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: `{needle}` not in {err}");
    }
    for (args, needle) in [
        (
            vec![
                "map", "speed", "speed", "--x-from", "0", "--x-to", "1", "--x-step", "1",
                "--y-from", "0", "--y-to", "1", "--y-step", "1",
            ],
            "must differ from X",
        ),
        (
            vec![
                "map", "speed", "gap", "--x-from", "0", "--x-to", "100", "--x-step", "50",
                "--y-from", "10", "--y-to", "5", "--y-step", "1",
            ],
            "--y-to = 5",
        ),
        (
            vec![
                "map", "speed", "gap", "--x-from", "0", "--x-to", "100", "--x-step", "50",
                "--y-from", "0", "--y-to", "2000", "--y-step", "1000",
            ],
            "gap_um = 2000",
        ),
    ] {
        let mut a = args.clone();
        a.extend(["--out", out.to_str().unwrap()]);
        let o = bearing(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {err}");
        assert!(err.contains(needle), "`{needle}` not in {err}");
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
}

#[test]
fn a_row_of_the_committed_fig24_map_is_this_code_s() {
    // fig24 is drawn from a committed map (figures/data/fig24-map.csv, minutes to
    // make); one of its rows recomputed by the command of its spec must give the
    // committed lines byte for byte (rows are independent, so one row is the map's
    // own computation of it). Fails when a change moves the map without its data
    // being made again.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let committed = read(&root.join("figures/data/fig24-map.csv"));
    let dir = Scratch::new("map", "fig24");
    let out = dir.join("row.csv");
    let o = bearing(&[
        "map",
        "speed",
        "gap",
        "--x-from",
        "0",
        "--x-to",
        "6000",
        "--x-step",
        "50",
        "--y-from",
        "37",
        "--y-to",
        "37",
        "--y-step",
        "1",
        "--transient-s",
        "0.3",
        "--samples",
        "100",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let row = read(&out);
    let want: Vec<&str> = committed
        .lines()
        .filter(|l| l.split(',').nth(1) == Some("37"))
        .collect();
    assert_eq!(want.len(), 121);
    assert_eq!(row.lines().skip(1).collect::<Vec<_>>(), want);
    assert_eq!(row.lines().next(), committed.lines().next());
}
