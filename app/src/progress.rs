//! How far long work has got, for whoever shows it: the library reports, the command line draws
//! the bar (on a terminal only).

/// A receiver of progress: `start` once with the total, then `advance` as parts finish (from
/// any worker thread), then `finish`.
pub trait Progress: Sync {
    /// The work has `total` parts.
    fn start(&self, total: u64);
    /// `n` more parts are done.
    fn advance(&self, n: u64);
    /// The work is over (done or stopped).
    fn finish(&self) {}
}

/// Progress that goes nowhere.
#[derive(Clone, Copy, Debug, Default)]
pub struct Silent;

impl Progress for Silent {
    fn start(&self, _: u64) {}
    fn advance(&self, _: u64) {}
}
