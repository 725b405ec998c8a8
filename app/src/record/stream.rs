//! `trace.csv` written while the run goes. Rows are handed to a writer thread in blocks through
//! a channel that holds at most [`BLOCKS_QUEUED`], so a run holds at most
//! `(BLOCKS_QUEUED + 2) * BLOCK_ROWS` rows however long it is; formatting runs beside the
//! physics. `[output] trace_every = N` keeps every N-th row (`t = 0, N T, 2 N T, ...`).

use super::csv::{TRACE_COLUMNS, push_row};
use super::trace::Sample;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

/// Rows per block handed to the writer thread.
pub(crate) const BLOCK_ROWS: usize = 4096;
/// Blocks waiting in the channel; the run waits when the writer is this far behind.
pub(crate) const BLOCKS_QUEUED: usize = 2;

/// Samples of one block and their controller values (`channels` per sample).
#[derive(Default)]
struct Block {
    samples: Vec<Sample>,
    values: Vec<f64>,
}

pub(crate) struct TraceStream {
    block: Block,
    channels: usize,
    every: usize,
    /// Samples offered so far (written or skipped).
    offered: usize,
    tx: Option<SyncSender<Block>>,
    writer: Option<JoinHandle<io::Result<()>>>,
}

impl TraceStream {
    /// Creates `path` (which must not exist) with the header row; `every` >= 1 thins the rows.
    pub(crate) fn create(
        path: &Path,
        channels: &[String],
        every: usize,
    ) -> io::Result<TraceStream> {
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(path)?;
        let mut w = BufWriter::with_capacity(1 << 16, file);
        let mut header: Vec<&str> = TRACE_COLUMNS.to_vec();
        header.extend(channels.iter().map(String::as_str));
        writeln!(w, "{}", header.join(","))?;
        let (tx, rx) = sync_channel(BLOCKS_QUEUED);
        let n = channels.len();
        let writer = std::thread::Builder::new()
            .name("trace writer".into())
            .spawn(move || write_blocks(w, rx, n))?;
        Ok(TraceStream {
            block: Block::with_capacity(n),
            channels: n,
            every: every.max(1),
            offered: 0,
            tx: Some(tx),
            writer: Some(writer),
        })
    }

    /// Offers the next sample (one per control period, in order).
    pub(crate) fn push(&mut self, sample: &Sample, values: &[f64]) {
        let keep = self.offered.is_multiple_of(self.every);
        self.offered += 1;
        if !keep {
            return;
        }
        self.block.samples.push(sample.clone());
        self.block.values.extend_from_slice(values);
        if self.block.samples.len() == BLOCK_ROWS {
            self.send();
        }
    }

    fn send(&mut self) {
        let block = std::mem::replace(&mut self.block, Block::with_capacity(self.channels));
        // A writer that failed has hung up; its error comes back from `finish`.
        if let Some(tx) = &self.tx
            && tx.send(block).is_err()
        {
            self.tx = None;
        }
    }

    /// Writes what is left and syncs the file to the disk.
    pub(crate) fn finish(mut self) -> io::Result<()> {
        if !self.block.samples.is_empty() {
            self.send();
        }
        self.tx = None;
        let writer = self.writer.take().expect("finish runs once");
        writer
            .join()
            .map_err(|_| io::Error::other("the trace writer panicked"))?
    }
}

impl Drop for TraceStream {
    fn drop(&mut self) {
        // An unfinished stream (a run that failed) stops its writer; the caller drops the file.
        self.tx = None;
        if let Some(w) = self.writer.take() {
            let _ = w.join();
        }
    }
}

impl Block {
    fn with_capacity(channels: usize) -> Block {
        Block {
            samples: Vec::with_capacity(BLOCK_ROWS),
            values: Vec::with_capacity(BLOCK_ROWS * channels),
        }
    }
}

fn write_blocks(mut w: BufWriter<File>, rx: Receiver<Block>, channels: usize) -> io::Result<()> {
    let mut text = String::with_capacity(BLOCK_ROWS * 256);
    for block in rx {
        text.clear();
        for (k, s) in block.samples.iter().enumerate() {
            push_row(
                &mut text,
                s,
                &block.values[k * channels..(k + 1) * channels],
            );
        }
        w.write_all(text.as_bytes())?;
    }
    w.into_inner().map_err(|e| e.into_error())?.sync_all()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brake::BrakeState;
    use crate::record::Trace;
    use crate::record::write_trace;
    use underarm_control::{ArmState, BrakeCommand, Measurement};

    fn trace(n: usize) -> Trace {
        let samples = (0..n)
            .map(|k| {
                let x = k as f64 * 1e-3;
                Sample {
                    truth: ArmState {
                        phi: x.sin(),
                        psi: x.cos(),
                        phi_dot: x,
                        psi_dot: -x,
                    },
                    measured: Measurement {
                        t: x,
                        ..Default::default()
                    },
                    tau_cmd: 2.0 * x,
                    tau: x,
                    tau2: 0.0,
                    brake_cmd: BrakeCommand::Release,
                    brake: BrakeState::Released,
                    phase: "run",
                }
            })
            .collect();
        Trace {
            control_period: 1e-3,
            channels: vec!["a".into(), "b".into()],
            values: (0..2 * n).map(|i| i as f64 / 7.0).collect(),
            samples,
            disturbance: Vec::new(),
        }
    }

    fn streamed(t: &Trace, every: usize) -> String {
        static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("underarm-stream-{}-{call}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trace.csv");
        let mut s = TraceStream::create(&path, &t.channels, every).unwrap();
        for (k, sample) in t.samples.iter().enumerate() {
            s.push(sample, t.values_at(k));
        }
        s.finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        text
    }

    #[test]
    fn the_stream_writes_what_the_whole_trace_writes() {
        // Several blocks and a partial one.
        let t = trace(2 * BLOCK_ROWS + 17);
        let mut whole = Vec::new();
        write_trace(&mut whole, &t, 1).unwrap();
        assert!(streamed(&t, 1) == String::from_utf8(whole).unwrap());
    }

    #[test]
    fn trace_every_keeps_every_nth_row_from_the_first() {
        let t = trace(BLOCK_ROWS + 5);
        let all = streamed(&t, 1);
        let thinned = streamed(&t, 3);
        let rows: Vec<&str> = all.lines().collect();
        let expected: Vec<&str> = std::iter::once(rows[0])
            .chain(rows[1..].iter().step_by(3).copied())
            .collect();
        assert_eq!(expected.len(), 1 + (BLOCK_ROWS + 5).div_ceil(3));
        assert!(thinned.lines().eq(expected));
    }

    #[test]
    fn an_existing_file_is_not_overwritten() {
        let dir = std::env::temp_dir().join(format!("underarm-stream-x-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trace.csv");
        std::fs::write(&path, "old").unwrap();
        assert!(TraceStream::create(&path, &[], 1).is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
