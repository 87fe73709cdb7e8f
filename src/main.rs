//! `bearing`: parse, dispatch, map errors to exit codes (0 ok, 1 failure, 2 bad input,
//! as the error's type says).

mod cli;
mod exit;
mod flags;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    match cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("error: {failure}");
            ExitCode::from(failure.exit_code())
        }
    }
}
