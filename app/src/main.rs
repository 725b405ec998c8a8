use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    underarm::cli::main_with(underarm::cli::Cli::parse())
}
