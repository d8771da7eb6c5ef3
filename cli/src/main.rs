//! `nullspace`: see `nullspace --help`.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = nullspace_cli::args::Cli::parse();
    match nullspace_cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", nullspace_cli::message(&e));
            ExitCode::from(nullspace_cli::exit_code(&e))
        }
    }
}
