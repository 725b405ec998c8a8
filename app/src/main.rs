fn main() -> std::process::ExitCode {
    underarm::cli::start(underarm::scene::Registry::builtin())
}
