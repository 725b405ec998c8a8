//! The bounds a scene's values must keep, and the checks the components' settings share. Beyond
//! the bounds a value is a typo or a unit slip, and a run would never end, exhaust memory, or
//! overflow the arithmetic; `check` refuses it. docs/scenes.md#limits lists
//! them.

/// An error about one key (dotted from the scene's root, e.g. `brake.release_lag`), before the
/// scene places it at a line of its file.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldError {
    /// The dotted key (e.g. `brake.release_lag`).
    pub key: String,
    /// What is wrong with the key's value.
    pub message: String,
}

impl FieldError {
    /// An error about `key`.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        FieldError {
            key: key.into(),
            message: message.into(),
        }
    }
}

/// Control periods in one run: 1e8 is 27.8 h at 1 ms, far past any experiment in the papers
/// (seconds) and about an hour of wall time on the analytic plant.
pub(crate) const MAX_STEPS: f64 = 1e8;
/// Physics steps in one run (control periods times `substeps`): 1e9 is hours on either plant.
pub(crate) const MAX_PHYSICS_STEPS: f64 = 1e9;
/// `plant.substeps` and `plant.solver_iterations`: 1000 gives a 1 us physics step at 1 ms.
pub(crate) const MAX_SUBSTEPS: u64 = 1000;
pub(crate) const MAX_SOLVER_ITERATIONS: u64 = 1000;
/// `duration / control_period` must be a whole number to this relative tolerance: decimal
/// inputs carry about 1e-16 of rounding, a real mismatch (a period that does not divide the
/// run) at least 1 / steps.
pub(crate) const PERIOD_TOLERANCE: f64 = 1e-9;
/// Link lengths, m: a millimetre to a hundred metres.
pub(crate) const LENGTH: [f64; 2] = [1e-3, 1e2];
/// Link masses, kg.
pub(crate) const MASS: [f64; 2] = [1e-6, 1e6];
/// Inertias (links, rotor), kg m^2; friction coefficients (N m s/rad, N m) and the gear's
/// damping: 1e6 is a thousand times a tonne-scale arm's.
pub(crate) const MAX_INERTIA: f64 = 1e6;
pub(crate) const MAX_FRICTION: f64 = 1e6;
/// Torque bounds (`actuator.torque_limit`, `brake.holding_torque`), N m: a limit far over any
/// drive is how a scene asks for an unlimited one (a runaway then diverges at 1e4 rad/s, as the
/// tests drive it with 1e9); 1e12 keeps the torque's square and its sums finite.
pub(crate) const MAX_TORQUE: f64 = 1e12;
/// Gear stiffness, N m/rad (a harmonic drive: about 1e4).
pub(crate) const MAX_STIFFNESS: f64 = 1e9;
/// Initial angles, rad: at 1e6 rad a double still resolves 1e-10 rad, five orders below the
/// finest encoder count (2 pi / 200 000).
pub(crate) const MAX_ANGLE: f64 = 1e6;
/// Encoder counts per revolution (a 32-bit encoder).
pub(crate) const MAX_COUNTS: u64 = 1 << 32;
/// Sensor noise standard deviation, rad.
pub(crate) const MAX_NOISE: f64 = 1.0;
/// A scene file, bytes.
pub(crate) const MAX_SCENE_BYTES: u64 = 16 << 20;
/// A table file a scene names (`torque = { kind = "table", file = ... }`), bytes.
pub(crate) const MAX_TABLE_BYTES: u64 = 64 << 20;
/// Rows of a plan's precomputed table (Arai's tracking tables: five numbers a row, 400 MB).
pub(crate) const MAX_PLAN_ROWS: f64 = 1e7;
/// Runs in one sweep (grid points times seeds): ten times the largest sweep in the papers'
/// reproductions (a 10 000-point grid).
pub(crate) const MAX_SWEEP_RUNS: f64 = 1e5;

/// Runs per level of a robustness benchmark (`[robustness] runs`, `--runs`): 100 times the
/// default 20; every family's default levels (48) then make about 1e5 runs, a sweep's cap.
pub const MAX_ROBUSTNESS_RUNS: u64 = 2_000;
/// Worker threads (`--threads`): a worker beyond the cores only shares them, and thousands of
/// them exhaust the machine (issue 25: 1 579 threads hung it).
pub const MAX_THREADS: u64 = 256;

/// The most of a value an error echoes, bytes: enough to recognise it, never a whole file
/// (issue 25: a 64 MiB table line came back as one error line).
pub const SHOWN_BYTES: usize = 200;
/// The longest message a scene error gives, bytes (a parser's message echoing a value).
pub const MESSAGE_BYTES: usize = 1000;

/// `text` as an error shows a value: whole up to [`SHOWN_BYTES`], else clipped ([`clipped`]).
pub fn shown(text: &str) -> String {
    clipped(text, SHOWN_BYTES)
}

/// `text` whole up to `max` bytes, else its start and a note of its length.
pub fn clipped(text: &str, max: usize) -> String {
    if text.len() <= max {
        return text.to_string();
    }
    let mut end = max;
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}... ({} bytes in all)", &text[..end], text.len())
}

/// `v` within `[lo, hi]` (and finite), or an error saying so in `unit`.
pub(crate) fn within(key: &str, v: f64, [lo, hi]: [f64; 2], unit: &str) -> Result<f64, FieldError> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(FieldError::new(
            key,
            format!("expected {lo} to {hi}{unit}, got {v}"),
        ))
    }
}

/// A file's size, refused when it is not a regular file (a device, a FIFO, a folder) or larger
/// than `max` bytes.
pub(crate) fn regular_file(path: &std::path::Path, max: u64) -> Result<u64, String> {
    let meta =
        std::fs::metadata(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if !meta.is_file() {
        return Err(format!(
            "{} is not a regular file (a device, a FIFO or a folder)",
            path.display()
        ));
    }
    if meta.len() > max {
        return Err(format!(
            "{} is {} bytes, over the {max}-byte limit",
            path.display(),
            meta.len()
        ));
    }
    Ok(meta.len())
}

/// Reads a text file of at most `max` bytes that [`regular_file`] accepts (reading no more than
/// `max + 1` bytes, whatever the file became since).
pub(crate) fn read_text(path: &std::path::Path, max: u64) -> Result<String, String> {
    use std::io::Read;
    regular_file(path, max)?;
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(max + 1).read_to_string(&mut text))
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if text.len() as u64 > max {
        return Err(format!("{} grew over the {max}-byte limit", path.display()));
    }
    Ok(text)
}

/// Zero to `max`.
pub fn at_most(key: &str, v: f64, max: f64) -> Result<f64, FieldError> {
    within(key, non_negative(key, v)?, [0.0, max], "")
}

/// `v` if it is finite, else an error about `key`.
pub fn finite(key: &str, v: f64) -> Result<f64, FieldError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(FieldError::new(
            key,
            format!("expected a finite number, got {v}"),
        ))
    }
}

/// `v` if it is finite and over zero, else an error about `key`.
pub fn positive(key: &str, v: f64) -> Result<f64, FieldError> {
    if finite(key, v)? > 0.0 {
        Ok(v)
    } else {
        Err(FieldError::new(
            key,
            format!("expected a positive number, got {v}"),
        ))
    }
}

/// `v` if it is finite and zero or more, else an error about `key`.
pub fn non_negative(key: &str, v: f64) -> Result<f64, FieldError> {
    if finite(key, v)? >= 0.0 {
        Ok(v)
    } else {
        Err(FieldError::new(
            key,
            format!("expected zero or a positive number, got {v}"),
        ))
    }
}

/// An integer count from 1 to `max`.
pub(crate) fn count(key: &str, n: u64, max: u64) -> Result<usize, FieldError> {
    if (1..=max).contains(&n) {
        Ok(n as usize)
    } else {
        Err(FieldError::new(
            key,
            format!("expected 1 to {max}, got {n}"),
        ))
    }
}
