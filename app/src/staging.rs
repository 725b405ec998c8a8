//! A run's output folder, written as one set: every file goes into a private folder beside
//! the target (created exclusively, mode 0700, so nothing in it can be a planted link), and
//! [`Staging::commit`] renames that folder onto the target in one step. Until then the old set
//! stays whole; a run that fails leaves it untouched. A lock file beside the target keeps a
//! second run out while one is writing.

use std::ffi::OsString;
use std::fs::{File, OpenOptions};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// This process's stagings not yet ended: each one's private folder and lock file, for
/// [`abandon_all`].
static LIVE: Mutex<Vec<(PathBuf, PathBuf)>> = Mutex::new(Vec::new());

/// Removes every staging folder of this process that is not yet committed, and its lock file:
/// for a process about to die of a signal (SIGINT, SIGTERM), whose folders would otherwise stay
/// (up to a GB of trace) until the next run into the same target. Nothing committed is touched.
pub fn abandon_all() {
    let live = LIVE
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    for (path, lock) in live.iter() {
        let _ = std::fs::remove_dir_all(path);
        let _ = std::fs::remove_file(lock);
    }
}

/// The file every committed set holds: the mark that lets the next run replace the folder.
pub(crate) const MARKER: &str = ".underarm";
/// What [`MARKER`] holds: only a regular file with this text marks a set (a folder, a link or
/// a user's file of that name does not).
const MARKER_TEXT: &str = "written by underarm\n";

/// Why an output folder cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The target is not a folder underarm may replace (bad input: exit 2).
    #[error("{path}: {why}")]
    Refused {
        /// The target folder.
        path: PathBuf,
        /// Why it may not be replaced.
        why: String,
    },
    /// Another run holds the target's lock.
    #[error(
        "{path}: another underarm run is writing this folder; wait for it or give another --out"
    )]
    Busy {
        /// The target folder.
        path: PathBuf,
    },
    /// The target could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The error.
        source: io::Error,
    },
}

fn io_at(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A private folder beside `target`, holding a run's files until they are committed.
#[derive(Debug)]
pub struct Staging {
    target: PathBuf,
    path: PathBuf,
    /// Held (an exclusive `flock`) until the staging is committed or dropped.
    _lock: File,
    /// Where the lock file is, removed (while still held) when the staging ends.
    lock_path: PathBuf,
    done: bool,
}

impl Staging {
    /// Checks `target` (absent, empty, or a set an earlier run committed; never a link), takes
    /// its lock, removes what killed runs left beside it, and creates the private folder.
    pub fn new(target: &Path) -> Result<Staging, OutputError> {
        let Some(name) = target.file_name() else {
            return Err(OutputError::Refused {
                path: target.to_path_buf(),
                why: "expected a folder to create or replace (a path ending in a name)".into(),
            });
        };
        let (parent, target) = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => (p.to_path_buf(), p.join(name)),
            _ => (PathBuf::from("."), PathBuf::from(name)),
        };
        // `target` has lost any trailing `/`, through which `LINK/` would be the folder it
        // links to: the link itself is what is checked and replaced.
        let target = target.as_path();
        std::fs::create_dir_all(&parent).map_err(io_at(&parent))?;
        let lock_path = parent.join(hidden(name, ".lock"));
        let lock = lock(&lock_path).map_err(|e| match e.kind() {
            io::ErrorKind::WouldBlock => OutputError::Busy {
                path: target.to_path_buf(),
            },
            _ => OutputError::Io {
                path: lock_path.clone(),
                source: e,
            },
        })?;
        replaceable(target)?;
        let prefix = hidden(name, ".staging-");
        remove_stale(&parent, &prefix).map_err(io_at(&parent))?;
        let path = create_private(&parent, &prefix).map_err(io_at(&parent))?;
        LIVE.lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .push((path.clone(), lock_path.clone()));
        let staging = Staging {
            target: target.to_path_buf(),
            path,
            _lock: lock,
            lock_path,
            done: false,
        };
        std::fs::write(staging.path.join(MARKER), MARKER_TEXT).map_err(io_at(&staging.path))?;
        Ok(staging)
    }

    /// The private folder the run's files go into.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The folder the set will appear as.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Puts the set in place of the target in one rename (the old set, if any, is removed).
    pub fn commit(mut self) -> Result<(), OutputError> {
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            // Private while written; as a plain `mkdir` would have made it once in place.
            let mode = std::fs::Permissions::from_mode(0o777 & !umask());
            std::fs::set_permissions(&self.path, mode).map_err(io_at(&self.path))?;
        }
        File::open(&self.path)
            .and_then(|d| d.sync_all())
            .map_err(io_at(&self.path))?;
        replaceable(&self.target)?;
        swap_in(&self.path, &self.target).map_err(io_at(&self.target))?;
        self.done = true;
        // The old set now sits at the staging path (or nothing does).
        match std::fs::remove_dir_all(&self.path) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(io_at(&self.path)(e)),
            _ => {}
        }
        if let Some(parent) = self.target.parent().filter(|p| !p.as_os_str().is_empty()) {
            // Durability of the rename; failure to sync a folder is not worth failing for.
            let _ = File::open(parent).and_then(|d| d.sync_all());
        }
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.path);
        }
        // Still held here (the file closes after this): a run that opened it meanwhile finds
        // it gone once it locks and takes a new one ([`lock`]), so lock files do not pile up.
        let _ = std::fs::remove_file(&self.lock_path);
        LIVE.lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .retain(|(p, _)| *p != self.path);
    }
}

/// The process's file-mode creation mask (read from /proc, which does not change it; 022 where
/// that is unavailable).
#[cfg(unix)]
fn umask() -> u32 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            let line = s.lines().find(|l| l.starts_with("Umask:"))?;
            u32::from_str_radix(line["Umask:".len()..].trim(), 8).ok()
        })
        .unwrap_or(0o022)
}

/// `.NAME` followed by `suffix`.
fn hidden(name: &std::ffi::OsStr, suffix: &str) -> OsString {
    let mut s = OsString::from(".");
    s.push(name);
    s.push(suffix);
    s
}

/// Whether a run may replace `target`: absent, an empty folder, or one holding [`MARKER`].
fn replaceable(target: &Path) -> Result<(), OutputError> {
    let refuse = |why: String| OutputError::Refused {
        path: target.to_path_buf(),
        why,
    };
    let meta = match std::fs::symlink_metadata(target) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(io_at(target)(e)),
        Ok(m) => m,
    };
    if meta.file_type().is_symlink() {
        return Err(refuse(
            "is a symbolic link; underarm does not write through links: give the folder itself"
                .into(),
        ));
    }
    if !meta.is_dir() {
        return Err(refuse("exists and is not a folder".into()));
    }
    let mut foreign = Vec::new();
    for entry in std::fs::read_dir(target).map_err(io_at(target))? {
        let entry = entry.map_err(io_at(target))?;
        let name = entry.file_name();
        if name == MARKER && is_marker(&entry.path()) {
            return Ok(());
        }
        foreign.push(name.to_string_lossy().into_owned());
    }
    if foreign.is_empty() {
        return Ok(());
    }
    foreign.sort();
    let more = if foreign.len() > 3 { ", ..." } else { "" };
    foreign.truncate(3);
    Err(refuse(format!(
        "holds files no underarm run wrote ({}{more}); a run replaces its folder whole, so \
         give an empty or new folder with --out",
        foreign.join(", ")
    )))
}

/// Whether `path` is underarm's marker: a regular file (not followed through a link) holding
/// exactly [`MARKER_TEXT`].
fn is_marker(path: &Path) -> bool {
    use std::io::Read;
    let regular = std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file());
    let mut text = Vec::new();
    regular
        && File::open(path)
            .and_then(|f| f.take(MARKER_TEXT.len() as u64 + 1).read_to_end(&mut text))
            .is_ok()
        && text == MARKER_TEXT.as_bytes()
}

/// Opens (creating) the lock file without following a link and takes an exclusive lock,
/// failing with `WouldBlock` when another process holds it. A lock taken on a file its holder
/// removed before letting go (the staging's end) locks nothing: it is let go and taken anew.
fn lock(path: &Path) -> io::Result<File> {
    let mut options = OpenOptions::new();
    options.read(true).write(true).create(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.mode(0o600).custom_flags(libc::O_NOFOLLOW);
    }
    loop {
        let file = options.open(path)?;
        file.try_lock().map_err(|e| match e {
            std::fs::TryLockError::WouldBlock => io::ErrorKind::WouldBlock.into(),
            std::fs::TryLockError::Error(e) => e,
        })?;
        if same_file(&file, path)? {
            return Ok(file);
        }
    }
}

/// Whether the open `file` is the one at `path` now (not a removed or replaced one).
fn same_file(file: &File, path: &Path) -> io::Result<bool> {
    let now = match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(false),
        r => r?,
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let held = file.metadata()?;
        Ok(held.dev() == now.dev() && held.ino() == now.ino())
    }
    #[cfg(not(unix))]
    {
        let _ = (file, now);
        Ok(true)
    }
}

/// Removes staging folders of runs that died before committing (the lock is ours, so no live
/// run owns one).
fn remove_stale(parent: &Path, prefix: &OsString) -> io::Result<()> {
    let prefix = prefix.to_string_lossy();
    for entry in std::fs::read_dir(parent)? {
        let entry = entry?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let ours = name.strip_prefix(prefix.as_ref()).is_some_and(|rest| {
            !rest.is_empty() && rest.chars().all(|c| c.is_ascii_digit() || c == '-')
        });
        if ours && entry.file_type()?.is_dir() {
            std::fs::remove_dir_all(entry.path())?;
        }
    }
    Ok(())
}

/// Creates `PARENT/PREFIX<pid>-<n>` exclusively (`mkdir` fails on anything already there, link
/// or not), readable by its owner only.
fn create_private(parent: &Path, prefix: &OsString) -> io::Result<PathBuf> {
    let mut builder = std::fs::DirBuilder::new();
    #[cfg(unix)]
    {
        use std::os::unix::fs::DirBuilderExt;
        builder.mode(0o700);
    }
    for n in 0u32.. {
        let mut name = prefix.clone();
        name.push(format!("{}-{n}", std::process::id()));
        let path = parent.join(name);
        match builder.create(&path) {
            Ok(()) => return Ok(path),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    unreachable!("u32 staging names run out")
}

/// Renames `from` onto `to`: a plain rename when `to` is absent, else an atomic exchange (the
/// old folder ends up at `from`).
fn swap_in(from: &Path, to: &Path) -> io::Result<()> {
    if std::fs::symlink_metadata(to).is_err() {
        return std::fs::rename(from, to);
    }
    exchange(from, to)
}

#[cfg(target_os = "linux")]
// The one `unsafe` of the library: renameat2(RENAME_EXCHANGE), which std has no safe form of.
#[allow(unsafe_code)]
fn exchange(a: &Path, b: &Path) -> io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| {
        std::ffi::CString::new(p.as_os_str().as_bytes())
            .map_err(|_| io::Error::from(io::ErrorKind::InvalidInput))
    };
    let (ca, cb) = (c(a)?, c(b)?);
    // SAFETY: two valid NUL-terminated paths; renameat2 only reads them.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if r == 0 {
        return Ok(());
    }
    let e = io::Error::last_os_error();
    match e.raw_os_error() {
        // A file system without RENAME_EXCHANGE: two renames.
        Some(libc::EINVAL) | Some(libc::ENOSYS) => two_renames(a, b),
        _ => Err(e),
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(a: &Path, b: &Path) -> io::Result<()> {
    two_renames(a, b)
}

/// The old folder moved aside, the new one renamed in (a reader may briefly find neither).
fn two_renames(new: &Path, target: &Path) -> io::Result<()> {
    let mut aside = new.as_os_str().to_owned();
    aside.push("-old");
    let aside = PathBuf::from(aside);
    std::fs::rename(target, &aside)?;
    std::fs::rename(new, target)?;
    std::fs::rename(&aside, new)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("underarm-staging-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn stage(target: &Path, content: &str) -> Staging {
        let s = Staging::new(target).unwrap();
        std::fs::write(s.path().join("trace.csv"), content).unwrap();
        s
    }

    #[test]
    fn a_set_appears_whole_and_replaces_the_old_one() {
        let dir = scratch("replace");
        let target = dir.join("run");
        stage(&target, "old").commit().unwrap();
        std::fs::write(target.join("stale.png"), "from the old set").unwrap();
        let s = stage(&target, "new");
        // Until the commit the old set is all there is.
        assert_eq!(
            std::fs::read_to_string(target.join("trace.csv")).unwrap(),
            "old"
        );
        s.commit().unwrap();
        assert_eq!(
            std::fs::read_to_string(target.join("trace.csv")).unwrap(),
            "new"
        );
        assert!(!target.join("stale.png").exists(), "the old set goes whole");
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert_eq!(
            left,
            ["run"],
            "the set only (its lock file removed): {left:?}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_run_leaves_the_old_set_and_no_staging() {
        let dir = scratch("fail");
        let target = dir.join("run");
        stage(&target, "old").commit().unwrap();
        drop(stage(&target, "half"));
        assert_eq!(
            std::fs::read_to_string(target.join("trace.csv")).unwrap(),
            "old"
        );
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_second_writer_is_refused_while_the_first_stages() {
        let dir = scratch("busy");
        let target = dir.join("run");
        let first = stage(&target, "first");
        assert!(matches!(
            Staging::new(&target),
            Err(OutputError::Busy { .. })
        ));
        first.commit().unwrap();
        stage(&target, "second").commit().unwrap();
        assert_eq!(
            std::fs::read_to_string(target.join("trace.csv")).unwrap(),
            "second"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn links_foreign_folders_and_files_are_refused() {
        let dir = scratch("refuse");
        let victim = dir.join("victim");
        std::fs::create_dir(&victim).unwrap();
        std::fs::write(victim.join("notes.txt"), "precious").unwrap();
        let link = dir.join("link");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        let file = dir.join("file");
        std::fs::write(&file, "precious").unwrap();
        for (target, why) in [
            (&victim, "holds files no underarm run wrote (notes.txt)"),
            (&link, "symbolic link"),
            (&file, "not a folder"),
        ] {
            match Staging::new(target) {
                Err(OutputError::Refused { why: w, .. }) => assert!(w.contains(why), "{w}"),
                other => panic!("{}: {other:?}", target.display()),
            }
        }
        // A planted link at the lock is not followed either.
        std::os::unix::fs::symlink(dir.join("file"), dir.join(".run.lock")).unwrap();
        assert!(matches!(
            Staging::new(&dir.join("run")),
            Err(OutputError::Io { .. })
        ));
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "precious");
        assert_eq!(
            std::fs::read_to_string(victim.join("notes.txt")).unwrap(),
            "precious"
        );
        for bare in [".", "..", "/"] {
            assert!(matches!(
                Staging::new(Path::new(bare)),
                Err(OutputError::Refused { .. })
            ));
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn only_underarm_s_marker_file_marks_a_set() {
        // Issue 25 (reproducer 02): a folder `.underarm` (a run of a scene so named) made all
        // of `out/` replaceable; so would a user's empty file of that name, or a link to one.
        let dir = scratch("marker");
        let target = dir.join("out");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("NOTES.txt"), "my notes").unwrap();
        let marker = target.join(MARKER);
        std::fs::create_dir(&marker).unwrap();
        std::fs::write(marker.join("trace.csv"), "a run's").unwrap();
        let refused = |why: &str| match Staging::new(&target) {
            Err(OutputError::Refused { why: w, .. }) => assert!(w.contains(why), "{w}"),
            other => panic!("{other:?}"),
        };
        refused("(.underarm, NOTES.txt)");
        std::fs::remove_dir_all(&marker).unwrap();
        std::fs::write(&marker, "").unwrap();
        refused("(.underarm, NOTES.txt)");
        std::fs::remove_file(&marker).unwrap();
        std::fs::write(dir.join("real"), MARKER_TEXT).unwrap();
        std::os::unix::fs::symlink(dir.join("real"), &marker).unwrap();
        refused("(.underarm, NOTES.txt)");
        assert!(target.join("NOTES.txt").exists());
        // underarm's own marker does mark it.
        std::fs::remove_file(&marker).unwrap();
        std::fs::write(&marker, MARKER_TEXT).unwrap();
        stage(&target, "new").commit().unwrap();
        assert!(!target.join("NOTES.txt").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_link_with_a_trailing_slash_is_refused_before_the_run() {
        // Issue 25 (reproducer 08): `LINK/` was the folder it links to until the commit.
        let dir = scratch("slash");
        let real = dir.join("real");
        stage(&real, "old").commit().unwrap();
        std::os::unix::fs::symlink(&real, dir.join("link")).unwrap();
        for given in ["link", "link/", "link//"] {
            match Staging::new(&dir.join(given)) {
                Err(OutputError::Refused { why, .. }) => {
                    assert!(why.contains("symbolic link"), "{given}: {why}")
                }
                other => panic!("{given}: {other:?}"),
            }
        }
        assert_eq!(
            std::fs::read_to_string(real.join("trace.csv")).unwrap(),
            "old"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_lock_file_removed_under_a_waiting_run_is_taken_anew() {
        let dir = scratch("relock");
        let path = dir.join(".run.lock");
        let first = lock(&path).unwrap();
        // A second run opened the file before the first removed it and let go.
        let stale = OpenOptions::new().read(true).open(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        drop(first);
        stale.try_lock().unwrap();
        assert!(!same_file(&stale, &path).unwrap());
        // What `lock` then takes is the file at the path, which a third run sees held.
        let second = lock(&path).unwrap();
        assert!(same_file(&second, &path).unwrap());
        assert_eq!(lock(&path).unwrap_err().kind(), io::ErrorKind::WouldBlock);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_killed_run_s_staging_is_removed_by_the_next() {
        let dir = scratch("stale");
        let stale = dir.join(".run.staging-1-0");
        std::fs::create_dir(&stale).unwrap();
        let other = dir.join(".run.staging-x");
        std::fs::create_dir(&other).unwrap();
        stage(&dir.join("run"), "new").commit().unwrap();
        assert!(!stale.exists());
        assert!(
            other.exists(),
            "only names of the staging pattern are removed"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
