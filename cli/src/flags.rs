//! The bounds of the counts and times typed on the command line, as `app/src/limits.rs` bounds
//! a scene's keys: each flag beyond them is refused before anything runs (exit 2).

use underarm::limits::{MAX_ROBUSTNESS_RUNS, MAX_THREADS};

/// `--threads N`: 0 (one worker per core) to [`MAX_THREADS`].
pub(crate) fn threads(s: &str) -> Result<usize, String> {
    let n: u64 = s
        .parse()
        .map_err(|_| format!("expected a whole number of threads, got `{s}`"))?;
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
        .map_err(|_| format!("expected a whole number of runs, got `{s}`"))?;
    if !(1..=MAX_ROBUSTNESS_RUNS).contains(&n) {
        return Err(format!(
            "expected 1 to {MAX_ROBUSTNESS_RUNS} runs per level, got {n}"
        ));
    }
    Ok(n as usize)
}

/// A time in a run (`--from`, `--to`), s: a finite number, zero or more.
pub(crate) fn time(s: &str) -> Result<f64, String> {
    let t: f64 = s
        .parse()
        .map_err(|_| format!("expected a time in seconds, got `{s}`"))?;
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
    }
}
