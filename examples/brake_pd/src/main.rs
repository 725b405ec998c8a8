//! The project's command line with the `brake_pd` kind added: `run`, `check`, `sweep`,
//! `render` and `view` all know it.

fn main() -> std::process::ExitCode {
    underarm_cli::start(underarm_brake_pd::registry())
}
