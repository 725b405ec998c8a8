use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    // Die quietly on a closed pipe (`underarm run ... | head`), as command-line tools do,
    // instead of panicking in `println!`.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Mesa's Vulkan and EGL drivers look for a Wayland compositor through libwayland, which
    // prints "error: XDG_RUNTIME_DIR is invalid or not set" when that variable is missing (a
    // headless machine, a container): any absolute folder lets the look-up fail quietly.
    #[cfg(target_os = "linux")]
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // SAFETY: no other thread exists yet to read the environment.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    underarm::cli::main_with(underarm::cli::Cli::parse())
}
