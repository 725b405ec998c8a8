//! The `underarm` command line: every verb with the built-in controller kinds.
fn main() -> std::process::ExitCode {
    underarm_cli::start(underarm::scene::Registry::builtin())
}
