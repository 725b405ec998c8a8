//! The bounds of the counts and times typed on the command line, as `app/src/limits.rs` bounds
//! a scene's keys: each flag beyond them is refused before anything runs (exit 2).

use underarm::limits::{MAX_ROBUSTNESS_RUNS, MAX_THREADS, shown};

/// `--threads N`: 0 (one worker per core) to [`MAX_THREADS`].
pub(crate) fn threads(s: &str) -> Result<usize, String> {
    let n: u64 = s
        .parse()
        .map_err(|_| format!("expected a whole number of threads, got `{}`", shown(s)))?;
    if n > MAX_THREADS {
        return Err(format!(
            "expected 0 (one per core) to {MAX_THREADS} threads, got {n}"
        ));
    }
    Ok(n as usize)
}

/// `--runs N`: 1 to [`MAX_ROBUSTNESS_RUNS`] runs per level.
pub(crate) fn runs(s: &str) -> Result<usize, String> {
    let n: u64 = s
        .parse()
        .map_err(|_| format!("expected a whole number of runs, got `{}`", shown(s)))?;
    if !(1..=MAX_ROBUSTNESS_RUNS).contains(&n) {
        return Err(format!(
            "expected 1 to {MAX_ROBUSTNESS_RUNS} runs per level, got {n}"
        ));
    }
    Ok(n as usize)
}

/// `view --frames N`: at most this many, 4.6 hours of the window's 60 frames a second.
const MAX_VIEW_FRAMES: u64 = 1_000_000;

/// `view --frames N`: 1 to [`MAX_VIEW_FRAMES`] frames before the window closes.
#[cfg_attr(not(feature = "render"), allow(dead_code))] // the `view` and `render` verbs' flags
pub(crate) fn frames(s: &str) -> Result<u64, String> {
    let n: u64 = s
        .parse()
        .map_err(|_| format!("expected a whole number of frames, got `{}`", shown(s)))?;
    if !(1..=MAX_VIEW_FRAMES).contains(&n) {
        return Err(format!("expected 1 to {MAX_VIEW_FRAMES} frames, got {n}"));
    }
    Ok(n)
}

/// A time between two events (`render --stick-interval`), s: finite and over zero.
#[cfg_attr(not(feature = "render"), allow(dead_code))] // the `view` and `render` verbs' flags
pub(crate) fn interval(s: &str) -> Result<f64, String> {
    let t: f64 = s
        .parse()
        .map_err(|_| format!("expected a time in seconds, got `{}`", shown(s)))?;
    if !(t.is_finite() && t > 0.0) {
        return Err(format!("expected a finite time over 0 s, got {t}"));
    }
    Ok(t)
}

/// A time in a run (`--from`, `--to`), s: a finite number, zero or more.
pub(crate) fn time(s: &str) -> Result<f64, String> {
    let t: f64 = s
        .parse()
        .map_err(|_| format!("expected a time in seconds, got `{}`", shown(s)))?;
    if !(t.is_finite() && t >= 0.0) {
        return Err(format!("expected a finite time of 0 s or more, got {t}"));
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_times_beyond_their_bounds_are_refused() {
        assert_eq!(threads("0"), Ok(0));
        assert_eq!(threads("256"), Ok(256));
        assert!(threads("257").is_err() && threads("100000").is_err() && threads("-1").is_err());
        assert_eq!(runs("2000"), Ok(2000));
        for bad in ["0", "2001", "1000000", "18446744073709551615", "x"] {
            assert!(runs(bad).is_err(), "{bad}");
        }
        assert_eq!(time("1.5"), Ok(1.5));
        for bad in ["nan", "inf", "-0.5", "x"] {
            assert!(time(bad).is_err(), "{bad}");
        }
        assert_eq!(frames("60"), Ok(60));
        for bad in ["0", "1000001", "18446744073709551615", "x"] {
            assert!(frames(bad).is_err(), "{bad}");
        }
        assert_eq!(interval("0.05"), Ok(0.05));
        for bad in ["0", "-0.1", "nan", "inf", "x"] {
            assert!(interval(bad).is_err(), "{bad}");
        }
    }
}
