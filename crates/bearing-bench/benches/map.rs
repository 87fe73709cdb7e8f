//! Speed goals of regime maps and shards (issue 11), run with `cargo bench -p bearing-bench --bench
//! map`:
//!
//! 1. The 121 × 61 map (50 rpm × 1 µm over 0-6000 rpm × 0-60 µm) at the quick
//!    profile (the figures' quick maps: 0.1 s transient, 20 samples per cell), in
//!    process on all cores: goal ≤ 90 s wall on 2 cores (issue 11), ≤ 25 s at the
//!    default lanes (issue 20). Prints the wall and CPU time and the CPU time per
//!    cell.
//! 2. Shards through the binary, as a job array runs them: a 121 × 13 map (0-60 µm by
//!    5 µm) at the same profile run whole on one thread, then as N = 1, 2, 4 shards
//!    started together (one thread each) and merged. Prints each campaign's wall
//!    time and speed-up over the one-thread run, and the sharding overhead: the CPU
//!    time of the shards and the merge beyond the one-thread run's, as a share of it
//!    (goal ≤ 5 % at N = 4).
//!
//! A map is tens of seconds, so criterion's repetitions would add nothing but
//! minutes. CPU times come from /proc (this process's and its waited-for
//! children's): on a machine shared with other work the wall time says little, the
//! CPU time is what the work costs. `MAP_BENCH_SKIP_BIG=1` skips part 1.
//!
//! 0. First, the lanes (issue 20): a 23 × 9 map at 1, 2, 4 and 8 lanes,
//!    `MAP_BENCH_RUNS` runs each (default 5), min/median/max wall and CPU time, and
//!    each lane count's CPU speed-up over one lane's; every CSV must be the first's.
//!    Part 1 runs at 1 lane and at the default lanes, alternating, `MAP_BENCH_RUNS`
//!    runs each. `MAP_BENCH_LANES_ONLY=1` stops after part 0.

use bearing_campaign::map::{run_map, Axis, MapSpec};
use bearing_core::config::Params;
use bearing_core::dynamics::lanes::{default_lanes, LANE_COUNTS};
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::sweep::{Direction, SweepParameter};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

const TRANSIENT_S: &str = "0.1";
const SAMPLES: &str = "20";

/// A speed (rpm, `(from, to, step)`) x gap (um) map at the quick profile.
fn speed_gap_map(speed: (f64, f64, f64), gap: (f64, f64, f64)) -> MapSpec {
    MapSpec {
        x: Axis::grid(SweepParameter::SPEED, speed, "x").unwrap(),
        y: Axis::grid(SweepParameter::GAP, gap, "y").unwrap(),
        direction: Direction::Up,
        transient_s: TRANSIENT_S.parse().unwrap(),
        samples: SAMPLES.parse().unwrap(),
        section: SectionPeriod::Vc,
    }
}

/// Min, median and max.
fn spread(v: &mut [f64]) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2], v[v.len() - 1])
}

/// The 121 x 61 map at 1 lane and at the default lanes, `runs` runs each,
/// alternating: min, median and max wall and CPU time. Every CSV must be the first's.
fn big_map(runs: usize) {
    let spec = speed_gap_map((0.0, 6000.0, 50.0), (0.0, 60.0, 1.0));
    let mut csv = None;
    let counts = [1, default_lanes()];
    let (mut walls, mut cpus) = ([vec![], vec![]], [vec![], vec![]]);
    for _ in 0..runs {
        for (k, &lanes) in counts.iter().enumerate() {
            let (t, (c, _)) = (Instant::now(), bearing_bench::cpu_s());
            let m = run_map(&Params::paper(), &spec, lanes, &|_, _| {}).unwrap();
            walls[k].push(t.elapsed().as_secs_f64());
            cpus[k].push(bearing_bench::cpu_s().0 - c);
            assert_eq!(
                m.rows.iter().map(|r| r.cells.len()).sum::<usize>(),
                spec.cells()
            );
            let this = m.csv();
            assert!(
                csv.get_or_insert_with(|| this.clone()) == &this,
                "lanes change the map's bytes"
            );
        }
    }
    for (k, lanes) in counts.into_iter().enumerate() {
        let ((w0, w, w1), (c0, c, c1)) = (spread(&mut walls[k]), spread(&mut cpus[k]));
        println!(
            "map 121 x 61, quick profile, {lanes} lanes, {runs} runs, {} threads: {} cells, \
             wall {w0:.1} / {w:.1} / {w1:.1} s (goal <= 25 s at the default lanes on 2 cores), \
             CPU {c0:.1} / {c:.1} / {c1:.1} s (min / median / max), {:.2} ms CPU per cell",
            rayon::current_num_threads(),
            spec.cells(),
            1e3 * c / spec.cells() as f64,
        );
    }
}

/// The 23 x 9 map of issue 20's first goal (0-5500 rpm by 250 rpm, 0-40 um by
/// 5 um, quick profile), in process on all cores, at every lane count: min, median
/// and max wall and CPU time of `runs` runs each, and the speed-up of each lane
/// count's median CPU time over one lane's. Every run's CSV must be the first's.
fn lanes_map(runs: usize) {
    let spec = speed_gap_map((0.0, 5500.0, 250.0), (0.0, 40.0, 5.0));
    let mut csv: Option<String> = None;
    let mut one_lane = None;
    for lanes in LANE_COUNTS {
        let (mut walls, mut cpus) = (vec![], vec![]);
        for _ in 0..runs {
            let (t, (c, _)) = (Instant::now(), bearing_bench::cpu_s());
            let m = run_map(&Params::paper(), &spec, lanes, &|_, _| {}).unwrap();
            walls.push(t.elapsed().as_secs_f64());
            cpus.push(bearing_bench::cpu_s().0 - c);
            let this = m.csv();
            assert!(
                csv.get_or_insert_with(|| this.clone()) == &this,
                "{lanes} lanes change the map's bytes"
            );
        }
        let ((w0, w, w1), (c0, c, c1)) = (spread(&mut walls), spread(&mut cpus));
        let base = *one_lane.get_or_insert(c);
        println!(
            "map 23 x 9, quick profile, {lanes} lanes, {runs} runs, {} threads: wall \
             {w0:.2} / {w:.2} / {w1:.2} s, CPU {c0:.2} / {c:.2} / {c1:.2} s (min / median / \
             max); CPU speed-up over 1 lane {:.2}x (goal >= 2.5x at the default {})",
            rayon::current_num_threads(),
            base / c,
            default_lanes()
        );
    }
    println!("map 23 x 9: the CSV is byte-identical at every lane count and run");
}

/// `bearing map` of the shard experiment, with extra arguments.
fn map_cmd(bearing: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(bearing);
    c.args([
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
        "0",
        "--y-to",
        "60",
        "--y-step",
        "5",
        "--transient-s",
        TRANSIENT_S,
        "--samples",
        SAMPLES,
    ])
    .args(extra)
    .stderr(Stdio::null());
    c
}

fn shards(bearing: &Path, dir: &Path) {
    let out = |n: &str| dir.join(n).to_str().unwrap().to_string();
    let (t, (_, c)) = (Instant::now(), bearing_bench::cpu_s());
    assert!(
        map_cmd(bearing, &["--threads", "1", "--out", &out("whole.csv")])
            .status()
            .unwrap()
            .success()
    );
    let (wall1, cpu1) = (t.elapsed().as_secs_f64(), bearing_bench::cpu_s().1 - c);
    println!("shards: 121 x 13 map, one process on one thread: wall {wall1:.1} s, CPU {cpu1:.1} s");
    for n in [1usize, 2, 4] {
        let (t, (_, c)) = (Instant::now(), bearing_bench::cpu_s());
        let parts: Vec<String> = (0..n).map(|i| out(&format!("p{i}-of-{n}.json"))).collect();
        let children: Vec<_> = (0..n)
            .map(|i| {
                map_cmd(
                    bearing,
                    &[
                        "--threads",
                        "1",
                        "--shard",
                        &format!("{i}/{n}"),
                        "--part",
                        &parts[i],
                        "--out",
                        &out("unused.csv"),
                    ],
                )
                .spawn()
                .unwrap()
            })
            .collect();
        for mut ch in children {
            assert!(ch.wait().unwrap().success());
        }
        let shards_wall = t.elapsed().as_secs_f64();
        let (tm, (_, cm)) = (Instant::now(), bearing_bench::cpu_s());
        let merged = out(&format!("merged-{n}.csv"));
        let st = Command::new(bearing)
            .arg("merge")
            .arg(&merged)
            .args(&parts)
            .stderr(Stdio::null())
            .status()
            .unwrap();
        assert!(st.success());
        let (merge_wall, merge_cpu) = (tm.elapsed().as_secs_f64(), bearing_bench::cpu_s().1 - cm);
        let (wall, cpu) = (t.elapsed().as_secs_f64(), bearing_bench::cpu_s().1 - c);
        assert!(
            std::fs::read(&merged).unwrap() == std::fs::read(out("whole.csv")).unwrap(),
            "N = {n}: the merge differs from the whole run"
        );
        println!(
            "shards: N = {n}: shards {shards_wall:.1} s + merge {merge_wall:.3} s = wall {wall:.1} s, \
             speed-up {:.2}; CPU {cpu:.1} s (merge {merge_cpu:.2} s), overhead {:+.1} % of the \
             one-thread run's CPU",
            wall1 / wall,
            100.0 * (cpu - cpu1) / cpu1
        );
    }
}

fn main() {
    let runs =
        std::env::var("MAP_BENCH_RUNS").map_or(5, |r| r.parse().expect("MAP_BENCH_RUNS: a count"));
    lanes_map(runs);
    if std::env::var_os("MAP_BENCH_LANES_ONLY").is_some() {
        return;
    }
    if std::env::var_os("MAP_BENCH_SKIP_BIG").is_none() {
        big_map(runs);
    }
    let dir = std::env::temp_dir().join(format!("bd-map-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    shards(&bearing_bench::bearing_binary(), &dir);
    std::fs::remove_dir_all(&dir).unwrap();
}
