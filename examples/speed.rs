use bearing_dynamics::analysis::run::Simulation;
use bearing_dynamics::config::Params;
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let rpm: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(3000.0);
    let rtol: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1e-6);
    let atol: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1e-3);
    let p = Params::paper().set("speed_rpm", &rpm.to_string()).unwrap()
        .set("rel_tol", &rtol.to_string()).unwrap().set("abs_tol_nm", &atol.to_string()).unwrap();
    let mut sim = Simulation::new(&p);
    let t0 = Instant::now();
    let y = sim.advance_to(1.0).unwrap();
    let el = t0.elapsed();
    println!("{rpm} rpm rtol {rtol} atol {atol}: {:?} state {:?} stats {}", el, y, sim.stats());
    let ts = sim.sample_uniform(1.0, 1.0/5000.0, 5000).unwrap();
    let yv = ts.y();
    let mn = yv.iter().cloned().fold(f64::INFINITY, f64::min);
    let mx = yv.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    println!("Y range {mn:e} .. {mx:e}");
}
