# bearing-dynamics recipes; each is the plain cargo command shown, so nothing here
# needs `just` (cargo install just brings it).

# Regenerate every paper figure (SVG + CSV + provenance) into figures/
figures:
    cargo run --release -- figures --profile paper

# The test suite, as CI runs it (golden images use the quick profile)
test:
    cargo test --release

# Everything the suite leaves out for time: every committed figure and every named
# set's committed claims regenerated at the paper profile and compared byte for byte
# (a few minutes on 2 cores; run it before committing a change to the model or solver)
verify:
    cargo test --release --test it -- --ignored

# Quick-profile figures into target/figures-quick (what the golden tests render)
figures-quick:
    cargo run --release -- figures --profile quick --out target/figures-quick

# Rewrite the golden images after an intended change to a figure (and `bearing plot`'s)
bless:
    BLESS=1 cargo test --release --test it -- figures_golden plot_

# The terminal dashboard
tui:
    cargo run --release -- tui

# Speed goals: simulator (criterion), full sweeps, dashboard latency, solver
# comparison, claims, maps, defects (the benches are their own package,
# crates/bearing-bench, so that `cargo test` never builds them)
bench:
    cargo bench -p bearing-bench --bench simulate
    cargo bench -p bearing-bench --bench sweep
    cargo bench -p bearing-bench --bench tui_latency
    cargo bench -p bearing-bench --bench solver_compare
    cargo bench -p bearing-bench --bench claims
    cargo bench -p bearing-bench --bench map
    cargo bench -p bearing-bench --bench defects

# Formatting and lints, as required before a commit
check:
    cargo fmt --check
    cargo clippy --workspace --all-targets -- -D warnings

# Draw a file a command wrote (sweep, map, simulate run, envelope): just plot out/sweep.csv
plot FILE:
    cargo run --release -- plot {{FILE}}

# The tmux end-to-end run of the dashboard
tui-e2e:
    bash scripts/tui_e2e.sh
