//! Everything that lists parameters comes from the one table, `config::table::PARAMS`:
//! `bearing --help`'s key list, the keys `--set` accepts, the ranges the dashboard
//! shows, the dashboard's fields, the parameters `bearing sweep` accepts (and its
//! help) and the figures' axis labels. Each check compares a derived list with the
//! table's projection as sets both ways, so a key added to the table but not shown,
//! or a key shown that the table lacks, fails here.

use bearing_core::config::table::Value;
use bearing_core::config::{ranges, table, Params, PARAMS};
use bearing_core::dynamics::sweep::SweepParameter;
use bearing_tui::fields::{fields, PANEL};
use std::collections::BTreeSet;

/// The standard output of `bearing ARGS`, which must succeed.
fn stdout_of(args: &[&str]) -> String {
    let out = crate::util::bearing(args);
    assert!(out.status.success(), "{args:?}");
    String::from_utf8(out.stdout).unwrap()
}

fn table_keys() -> BTreeSet<&'static str> {
    PARAMS.iter().map(|p| p.key).collect()
}

#[test]
fn help_lists_exactly_the_table_keys_with_their_ranges() {
    let help = stdout_of(&["--help"]);
    // The key list: lines indented by four spaces whose first word is a key name.
    let listed: BTreeSet<&str> = help
        .lines()
        .filter(|l| l.starts_with("    ") && !l.starts_with("     "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|w| w.chars().all(|c| c.is_ascii_lowercase() || c == '_'))
        .collect();
    let listed: BTreeSet<&'static str> = table_keys()
        .into_iter()
        .filter(|k| listed.contains(k))
        .collect();
    assert_eq!(listed, table_keys(), "keys in --help:\n{help}");
    for p in PARAMS {
        assert!(help.contains(&p.allowed()), "{} range missing", p.key);
        assert!(help.contains(p.doc), "{} doc missing", p.key);
        assert!(help.contains(&format!("[{}]", p.section.name())));
    }
    // And nothing else that looks like a key (a hand-written leftover).
    for l in help
        .lines()
        .filter(|l| l.starts_with("    ") && !l.starts_with("     "))
    {
        let w = l.split_whitespace().next().unwrap();
        if w.contains('_') {
            assert!(
                table_keys().contains(w),
                "`{w}` in --help is not in the table"
            );
        }
    }
}

#[test]
fn set_accepts_exactly_the_table_keys() {
    assert_eq!(
        Params::keys().into_iter().collect::<BTreeSet<_>>(),
        table_keys()
    );
    let p = Params::paper();
    for q in PARAMS {
        let text = match q.get(&p) {
            Some(Value::Real(x)) => format!("{x}"),
            Some(Value::Count(n)) => format!("{n}"),
            Some(Value::Choice(name)) => name.to_string(),
            None => continue, // a material key on a C_b set
        };
        let again = p.set(q.key, &text).unwrap();
        assert_eq!(again, p, "{} = {text} changed the set", q.key);
    }
}

#[test]
fn dashboard_ranges_and_fields_are_the_table() {
    for q in PARAMS {
        let want = q.range.map(|r| (r.min, r.max, q.unit));
        assert_eq!(ranges::of(q.key), want, "{}", q.key);
    }
    assert_eq!(ranges::of("nosuch"), None);
    let shown: Vec<&str> = fields().iter().map(|f| f.key).collect();
    let want: Vec<&str> = PANEL.iter().map(|p| p.0).collect();
    assert_eq!(shown, want);
    for (f, p) in fields().iter().zip(PANEL) {
        assert_eq!((f.label, f.fine, f.coarse), (p.1, p.2, p.3));
        assert!(table::param(f.key).is_some(), "{}", f.key);
    }
    // The panel as it was before the table (same rows, same order), then the defect
    // rows (issue 12: kind, depth and slip in the dashboard).
    assert_eq!(
        shown,
        [
            "speed_rpm",
            "gap_um",
            "eccentricity_um",
            "mass_kg",
            "damping_ns_per_m",
            "radial_load_n",
            "model",
            "defect_kind",
            "defect_depth_um",
            "defect_slip_percent"
        ]
    );
}

#[test]
fn sweepable_parameters_are_the_table_entries_marked_so() {
    let names: BTreeSet<&str> = SweepParameter::all()
        .map(bearing_core::dynamics::sweep::SweepParameter::name)
        .collect();
    let want: BTreeSet<&str> = table::sweepable().map(|p| p.sweep.unwrap()).collect();
    assert_eq!(names, want);
    for n in [
        "speed",
        "gap",
        "eccentricity",
        "mass",
        "damping",
        "load",
        "stiffness",
    ] {
        let s: SweepParameter = n.parse().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.name(), n);
        assert_eq!(table::param(s.key()).unwrap().sweep, Some(n));
    }
    assert!("balls".parse::<SweepParameter>().is_err(), "a count");
    assert!("model".parse::<SweepParameter>().is_err(), "a choice");
    let help = stdout_of(&["sweep", "--help"]);
    for p in table::sweepable() {
        assert!(
            help.contains(&format!("- {}:", p.sweep.unwrap())) && help.contains(&p.allowed()),
            "{} missing from sweep --help:\n{help}",
            p.key
        );
    }
}

#[test]
fn figure_axis_labels_are_the_tables() {
    // The committed figures carry the labels the table makes (`gap c (µm)`).
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
    for (fig, key) in [
        ("fig04", "speed_rpm"),
        ("fig11", "gap_um"),
        ("fig12", "eccentricity_um"),
        ("fig13", "mass_kg"),
        ("fig14", "gap_um"),
        ("fig19", "damping_ns_per_m"),
    ] {
        let svg = std::fs::read_to_string(dir.join(format!("{fig}.svg"))).unwrap();
        let label = table::param(key).unwrap().axis_label();
        assert!(svg.contains(&label), "{fig}: `{label}` not drawn");
    }
    assert_eq!(
        table::param("stiffness_n_per_m").unwrap().axis_label(),
        "support stiffness k (N/m)"
    );
}
