use bearing_core::config::Params;
use bearing_core::dynamics::poincare::SectionPeriod;
use bearing_core::dynamics::sweep::{Start, SweepSpec};
use bearing_paper::claims::runs::RunSpec;
use bearing_paper::claims::{ClaimSet, Profile};
fn with_sets(p: &Params, sets: &[String]) -> Params {
    let mut p = p.clone();
    for a in sets { let (k, v) = a.split_once('=').unwrap(); p = p.set(k.trim(), v.trim()).unwrap(); }
    p
}
fn main() {
    let set = ClaimSet::embedded();
    let base = Params::paper();
    for profile in [Profile::Quick, Profile::Paper] {
        let mut starts: Vec<(String, String)> = vec![];
        for name in set.runs_needed() {
            match set.run_spec(&name, profile).unwrap() {
                RunSpec::Point(p) => { let q = with_sets(&base, &p.set).set("speed_rpm", &p.speed_rpm.to_string()).unwrap(); starts.push((format!("{name} cold"), format!("{q:?}"))); }
                RunSpec::Compare(p) => for m in ["improved", "traditional"] { let q = with_sets(&base, &p.set).set("speed_rpm", &p.speed_rpm.to_string()).unwrap().set("model", m).unwrap(); starts.push((format!("{name} {m} cold"), format!("{q:?}"))); },
                RunSpec::Sweep(s) => {
                    let q = with_sets(&base, &s.set);
                    let spec = SweepSpec { parameter: s.parameter.parse().unwrap(), from: s.from, to: s.to, step: s.step, direction: s.direction.parse().unwrap(), transient_s: s.transient_s, samples: s.samples, section: SectionPeriod::Vc, block_size: 8, load_follows_weight: false };
                    for b in spec.blocks() {
                        let v = match b.start { Start::Cold => b.values[0], Start::LeadIn { before } => before, Start::Warm(_) => continue };
                        starts.push((format!("{name} {:?} block from {v} ({:?})", b.direction, b.start), format!("{:?}", spec.params_at(&q, v).unwrap())));
                    }
                }
            }
        }
        let mut shared = 0;
        for i in 0..starts.len() { for j in i + 1..starts.len() { if starts[i].1 == starts[j].1 { shared += 1; println!("{profile:?}: {} == {}", starts[i].0, starts[j].0); } } }
        println!("{profile:?}: {} cold starts, {shared} shared", starts.len());
    }
}
