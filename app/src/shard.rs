//! What identifies a sweep's shard (`underarm sweep --shard K/N`), written beside its files as
//! `shard.json` and checked by `underarm merge`: the scene it ran (a hash of its resolved text:
//! its keys and values after the command line's edits, without comments or layout), a hash of
//! each file the scene names (its tables), the shard, underarm's version, and a hash of the
//! `summary.csv` it wrote (a cut or edited copy differs).

use crate::limits;
use crate::scene::Scene;
use std::collections::BTreeMap;
use std::path::Path;

/// The identity file's name in a shard's folder.
pub const FILE: &str = "shard.json";
/// The identity file's largest size, bytes (a few short fields and a hash per file the scene
/// names).
const MAX_ID_BYTES: u64 = 64 << 10;
/// A shard's `summary.csv`, bytes: 2.6 kB a row for the largest sweep (10^5 runs).
pub(crate) const MAX_SUMMARY_BYTES: u64 = 256 << 20;

/// A shard's identity.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ShardId {
    /// The FNV-1a hash of the scene's resolved text, 16 hex digits.
    pub scene: String,
    /// The FNV-1a hash of each file the scene names (a table, a trajectory), by the name the
    /// scene gives it.
    pub files: BTreeMap<String, String>,
    /// `K/N`.
    pub shard: String,
    /// The version of underarm that ran it.
    pub version: String,
    /// The FNV-1a hash of its `summary.csv`, 16 hex digits, and the file's length.
    pub summary_hash: String,
    /// `summary.csv`'s length, bytes.
    pub summary_bytes: u64,
}

/// FNV-1a (64 bits) of `bytes`, as 16 hex digits: fixed forever, unlike std's hasher.
fn fnv1a(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The hash of `scene`'s resolved text: its keys and values (tables in key order), so that a
/// comment or a layout change leaves it, and any value or key changes it.
pub fn scene_hash(scene: &Scene) -> String {
    let text = scene.to_toml();
    let resolved = toml::from_str::<toml::Table>(&text)
        .ok()
        .and_then(|t| toml::to_string(&t).ok())
        .unwrap_or_else(|| text.to_string());
    fnv1a(resolved.as_bytes())
}

/// The hash of each file `scene` names: every string of its resolved text that is a regular
/// file (of a table's size at most) in the scene's folder, so that a table edited between the
/// shards' runs and the merge tells them apart.
pub fn file_hashes(scene: &Scene) -> BTreeMap<String, String> {
    fn strings<'a>(v: &'a toml::Value, out: &mut Vec<&'a str>) {
        match v {
            toml::Value::String(s) => out.push(s),
            toml::Value::Array(a) => a.iter().for_each(|v| strings(v, out)),
            toml::Value::Table(t) => t.values().for_each(|v| strings(v, out)),
            _ => {}
        }
    }
    let Ok(table) = toml::from_str::<toml::Table>(&scene.to_toml()) else {
        return BTreeMap::new();
    };
    let mut names = Vec::new();
    table.values().for_each(|v| strings(v, &mut names));
    let mut out = BTreeMap::new();
    for name in names {
        let path = scene.dir.join(name);
        if name.is_empty() || limits::regular_file(&path, limits::MAX_TABLE_BYTES).is_err() {
            continue;
        }
        if let Ok(bytes) = read_bounded(&path, limits::MAX_TABLE_BYTES) {
            out.insert(name.to_string(), fnv1a(&bytes));
        }
    }
    out
}

/// A file's bytes, at most `max` of them (an error past that).
fn read_bounded(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(max + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(std::io::Error::other("over the limit"));
    }
    Ok(bytes)
}

/// Writes `dir/shard.json` for the shard `shard` of `base`'s sweep, whose `summary.csv` is
/// already in `dir`.
pub fn write(dir: &Path, base: &Scene, shard: Shard) -> std::io::Result<()> {
    let summary = std::fs::read(dir.join("summary.csv"))?;
    let id = ShardId {
        scene: scene_hash(base),
        files: file_hashes(base),
        shard: format!("{}/{}", shard.k, shard.n),
        version: env!("CARGO_PKG_VERSION").to_string(),
        summary_hash: fnv1a(&summary),
        summary_bytes: summary.len() as u64,
    };
    let json = serde_json::to_string_pretty(&id).map_err(std::io::Error::other)?;
    std::fs::write(dir.join(FILE), json + "\n")
}

/// The shard in `dir`, checked against `base` (this merge's scene, with its edits): its
/// `shard.json` and its `summary.csv` (the text returned), each a regular file of bounded size,
/// must be of this scene and version and unchanged since the shard wrote them.
pub(crate) fn read(dir: &Path, base: &Scene) -> Result<(Shard, String), String> {
    let id_path = dir.join(FILE);
    if std::fs::symlink_metadata(&id_path).is_err() {
        return Err(format!(
            "{}: no {FILE}: not the folder of a shard (`underarm sweep --shard K/N` writes one)",
            dir.display()
        ));
    }
    let text = limits::read_text(&id_path, MAX_ID_BYTES)?;
    let id: ShardId = serde_json::from_str(&text).map_err(|e| {
        format!(
            "{}: not a shard's identity: {}",
            id_path.display(),
            limits::shown(&e.to_string())
        )
    })?;
    let shard: Shard = id
        .shard
        .parse()
        .map_err(|e| format!("{}: `shard`: {e}", id_path.display()))?;
    let version = env!("CARGO_PKG_VERSION");
    if id.version != version {
        return Err(format!(
            "{}: made by underarm {}, this is {version}: run every shard with one version",
            dir.display(),
            limits::shown(&id.version)
        ));
    }
    let hash = scene_hash(base);
    if id.scene != hash {
        return Err(format!(
            "{}: made from another scene or other settings (resolved scene hash {}, this merge's \
             {hash}): merge with the scene file and the --set, --duration and --seed the shards \
             ran with",
            dir.display(),
            limits::shown(&id.scene)
        ));
    }
    let files = file_hashes(base);
    if id.files != files {
        let name = id
            .files
            .keys()
            .chain(files.keys())
            .find(|k| id.files.get(*k) != files.get(*k))
            .cloned()
            .unwrap_or_default();
        return Err(format!(
            "{}: made with another `{}` (a file the scene names changed since the shard ran): \
             merge with the files the shards ran with",
            dir.display(),
            limits::shown(&name)
        ));
    }
    let csv_path = dir.join("summary.csv");
    let csv = limits::read_text(&csv_path, MAX_SUMMARY_BYTES)?;
    if csv.len() as u64 != id.summary_bytes || fnv1a(csv.as_bytes()) != id.summary_hash {
        return Err(format!(
            "{}: not the file the shard wrote ({} bytes, the shard wrote {}; or its content \
             changed): a cut or edited copy",
            csv_path.display(),
            csv.len(),
            id.summary_bytes
        ));
    }
    Ok((shard, csv))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_is_the_published_function() {
        // The reference vectors of FNV-1a 64 (Fowler, Noll, Vo).
        assert_eq!(fnv1a(b""), "cbf29ce484222325");
        assert_eq!(fnv1a(b"a"), "af63dc4c8601ec8c");
        assert_eq!(fnv1a(b"foobar"), "85944171f73967e8");
    }
}

/// The most shards a sweep is cut into: one a run of the largest sweep.
pub const MAX_SHARDS: usize = limits::MAX_SWEEP_RUNS as usize;

/// `--shard K/N` (parsed from `"K/N"`): the runs whose index `i` has `i % N == K - 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub(crate) k: usize,
    pub(crate) n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || {
            format!(
                "expected K/N with 1 <= K <= N <= {MAX_SHARDS} (a shard a run at most), got `{}`",
                limits::shown(s)
            )
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k < 1 || k > n || n > MAX_SHARDS {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}
