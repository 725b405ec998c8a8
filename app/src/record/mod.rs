//! The run's record: one sample per control period, kept in memory ([`Trace`]), or streamed to
//! `trace.csv` as the run goes with a decimated copy kept for the plots. The experiment writes
//! through one `Recorder`; the CSV format of a row lives here too, so that output, plots and
//! runners read the record and the record reads none of them.

mod csv;
mod decimation;
mod recorder;
mod stream;
mod trace;

pub use csv::{TRACE_COLUMNS, write_trace};
pub use decimation::MAX_SAMPLES;
pub use recorder::Kept;
pub(crate) use recorder::Recorder;
pub use trace::{Sample, Trace};
