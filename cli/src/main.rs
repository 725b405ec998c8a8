fn main() -> std::process::ExitCode {
    underarm_cli::start(underarm::scene::Registry::builtin())
}
