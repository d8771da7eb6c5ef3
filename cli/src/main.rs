//! `nullspace`: see `nullspace --help`.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = nullspace_cli::args::Cli::parse();
    match nullspace_cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
