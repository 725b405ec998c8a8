//! Files written safely: a new file never through a link and on the disk before its writer
//! returns, or a file replaced whole.

use std::io::{self, BufWriter, Write};
use std::path::Path;

/// Writes a new file at `path` (failing if anything, a link included, is already there), to the
/// disk before it returns. Runs write into a [`crate::staging::Staging`] folder, which makes the
/// whole set appear at once.
pub(crate) fn write_new(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    let file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)?;
    let mut w = BufWriter::new(file);
    write(&mut w)?;
    w.into_inner().map_err(|e| e.into_error())?.sync_all()
}

/// Replaces the file at `path` whole (the viewer's saves): written as a new private file beside
/// it ([`write_new`]: never through a link, never a name another writer shares), then renamed
/// over it, which replaces a link at `path` rather than writing its target.
pub(crate) fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    static WRITES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = WRITES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let tmp = path.with_file_name(format!(".{name}.{}-{n}.tmp", std::process::id()));
    let written = write_new(&tmp, write).and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}
