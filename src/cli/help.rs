//! Help texts too long for the options' doc comments.

use bearing_core::dynamics::classify;

/// `bearing sweep --help`'s closing text: what the table's class codes mean.
pub fn sweep_after_help() -> String {
    let codes: String = classify::CLASS_CODES
        .iter()
        .map(|(code, what)| format!("  {code:<4}{what}\n"))
        .collect();
    format!(
        "Class codes of the table's `class` column:\n{codes}\
         A class the Lyapunov exponent contradicts (periodic, yet nearby trajectories \
         separate) is kept and marked `{}` in the `flag` column. The CSV files are plain \
         (one header row, no comment lines); the provenance JSON's `table_legend` repeats \
         these codes and gives every column's unit.",
        classify::Inconsistency::CODE
    )
}
