//! The progress bar the command line draws for the library's long work.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressFinish, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;
use underarm::progress::Progress;

/// A progress bar on stderr, drawn only where stderr is a terminal and only once the work has
/// gone on for [`Bar::DELAY`] (a short run shows none); cleared when the work ends.
pub(crate) struct Bar {
    bar: ProgressBar,
    terminal: bool,
    shown: AtomicBool,
}

impl Bar {
    const DELAY: Duration = Duration::from_secs(1);

    /// A bar counting `unit` ("runs", "frames").
    pub(crate) fn new(unit: &str) -> Bar {
        let bar = ProgressBar::hidden().with_finish(ProgressFinish::AndClear);
        bar.set_style(
            ProgressStyle::with_template(&format!(
                "{{bar:40}} {{pos}}/{{len}} {unit}, {{elapsed}} ({{eta}} left)"
            ))
            .expect("the template is valid"),
        );
        Bar {
            bar,
            terminal: std::io::stderr().is_terminal(),
            shown: AtomicBool::new(false),
        }
    }
}

impl Progress for Bar {
    fn start(&self, total: u64) {
        self.bar.set_length(total);
        self.bar.set_position(0);
        self.bar.reset_elapsed();
    }

    fn advance(&self, n: u64) {
        self.bar.inc(n);
        if self.terminal
            && self.bar.elapsed() >= Bar::DELAY
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
