//! A run interrupted by SIGINT, SIGTERM or SIGHUP removes its staging folders before it dies
//! (a killed run's folder, up to a GB of trace, otherwise stays until the next run into the
//! same target; SIGKILL cannot be caught, and that next run still removes what it left).

/// The signals that clean up.
const SIGNALS: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

/// Blocks [`SIGNALS`] in this thread and every thread started after it, and starts a thread
/// that waits for one: it removes the live stagings ([`underarm::staging::abandon_all`]) and
/// dies of the signal, as the process would have. Call before any other thread starts.
// `unsafe`: the libc signal calls, each with its SAFETY below; std has no safe form of them.
#[allow(unsafe_code)]
pub(crate) fn clean_up_on_signal() {
    // SAFETY: a zeroed sigset_t is valid storage, initialized by sigemptyset before use.
    let mut set: libc::sigset_t = unsafe { std::mem::zeroed() };
    // SAFETY: `set` is a valid sigset_t; the mask is changed before any other thread exists.
    let blocked = unsafe {
        libc::sigemptyset(&mut set);
        for s in SIGNALS {
            libc::sigaddset(&mut set, s);
        }
        libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) == 0
    };
    if !blocked {
        return;
    }
    let waiter = std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            let mut sig: libc::c_int = 0;
            // SAFETY: `set` and `sig` are valid; sigwait only waits and writes `sig`.
            if unsafe { libc::sigwait(&set, &mut sig) } != 0 {
                return;
            }
            underarm::staging::abandon_all();
            // SAFETY: restores the default action and unblocks the signal in this thread, then
            // raises it here: the process dies of it.
            unsafe {
                libc::signal(sig, libc::SIG_DFL);
                libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
                libc::raise(sig);
            }
        });
    if waiter.is_err() {
        // No thread to wait: let the signals act as before.
        // SAFETY: `set` is the valid set blocked above.
        unsafe { libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut()) };
    }
}
