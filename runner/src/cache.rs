//! The content-addressed result cache: `<dir>/<key>.json` holds one [`RealizationRecord`],
//! `<dir>/<key>.ckpt.json` the checkpoint of a realization in progress.
//!
//! Every file is written to a temporary name in the same folder, fsync'd, then moved into place
//! atomically, so a reader sees either nothing or a whole file. Records are write-once: the move
//! is a hard link that fails when the record already exists (another runner finished first), so
//! even without claims ([`crate::lease`]) two runners on one cache at worst compute a
//! realization twice and keep the first result. Nothing is ever edited in place and there is
//! no shared index file (the folder listing is the index), which is what makes the cache safe
//! on NFS. Format: README "Cache format".

use crate::key::{canonical_json, sha256_hex};
use crate::record::{RealizationRecord, Snapshot};
use engine::fiber::{Checkpoint, Diagnostics};
use engine::stats::KnotSeries;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

#[derive(Debug, thiserror::Error)]
pub enum CacheError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: not a valid cache file ({message}); delete it to recompute")]
    Corrupt { path: PathBuf, message: String },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> CacheError + '_ {
    move |source| CacheError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Version of the checkpoint file layout (not of the numerics).
pub const CHECKPOINT_FORMAT: u32 = 1;

/// What a realization in progress needs to resume bit-identically.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckpointFile {
    pub format: u32,
    pub key: String,
    /// The integrator's state.
    pub simulation: Checkpoint,
    /// Index of the last sample processed (samples at or before it are skipped on resume).
    pub last_sample: Option<usize>,
    pub series: KnotSeries,
    pub snapshots: Vec<Snapshot>,
    /// Worst diagnostics so far.
    pub worst: Diagnostics,
    /// The last sample's conformation (for the final snapshot).
    pub last_positions: Vec<[f64; 3]>,
    pub last_time: f64,
    /// Wall time spent before this checkpoint (not part of the result's identity).
    pub wall_seconds: f64,
    /// CPU time spent before it ([`crate::provenance::Computed::cpu_seconds`]); absent in
    /// checkpoints written before it was measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_seconds: Option<f64>,
    /// When the first attempt began (UTC), carried into the record's provenance.
    #[serde(default)]
    pub started: Option<String>,
    /// The tight-knot transition kept so far (`analysis.transition_interval`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transition: Option<crate::record::transition::TransitionCapture>,
    /// Samples the knot budget cut short so far.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub knot_limits: Vec<crate::record::KnotLimit>,
}

#[derive(Clone, Debug)]
pub struct Cache {
    dir: PathBuf,
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

impl Cache {
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }
    pub fn dir(&self) -> &Path {
        &self.dir
    }
    pub fn record_path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.json"))
    }
    pub fn checkpoint_path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.ckpt.json"))
    }

    pub fn has_record(&self, key: &str) -> bool {
        self.record_path(key).is_file()
    }

    /// The record of `key`, `None` when absent. A file that does not parse, or whose key does
    /// not match its name, is [`CacheError::Corrupt`].
    pub fn load_record(&self, key: &str) -> Result<Option<RealizationRecord>, CacheError> {
        let path = self.record_path(key);
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(io(&path)(e)),
        };
        let rec: RealizationRecord =
            serde_json::from_slice(&bytes).map_err(|e| CacheError::Corrupt {
                path: path.clone(),
                message: e.to_string(),
            })?;
        if rec.key != key {
            return Err(CacheError::Corrupt {
                path,
                message: format!("it holds key {}", rec.key),
            });
        }
        if let Err(message) = rec.check_format() {
            return Err(CacheError::Corrupt { path, message });
        }
        // The key must also be that of the settings inside: a file copied or edited by hand
        // would otherwise be trusted as this realization's result.
        match rec.settings.key() {
            Ok(k) if k == key => Ok(Some(rec)),
            Ok(k) => Err(CacheError::Corrupt {
                path,
                message: format!("its settings hash to {k}, not to its name"),
            }),
            Err(e) => Err(CacheError::Corrupt {
                path,
                message: e.to_string(),
            }),
        }
    }

    /// Writes a record once. Returns `false` when a record for the key already existed (it is
    /// left untouched).
    pub fn write_record(&self, rec: &RealizationRecord) -> Result<bool, CacheError> {
        self.place_record(rec, false)
    }

    /// Stores a record: written once for a new key; a longer stretch of the same trajectory
    /// (an extension) replaces a shorter one; otherwise the existing file is kept. Returns
    /// whether it was placed. Both are prefixes of one trajectory, bit for bit, so a reader
    /// sees one or the other whole, never a mixture; a runner extending under a claim
    /// ([`crate::lease`]) is the only writer of its key.
    pub fn store_record(&self, rec: &RealizationRecord) -> Result<bool, CacheError> {
        match self.load_record(&rec.key) {
            Ok(Some(old)) if old.simulated_duration() >= rec.simulated_duration() => Ok(false),
            Ok(Some(_)) => self.place_record(rec, true),
            _ => self.place_record(rec, false),
        }
    }

    fn place_record(&self, rec: &RealizationRecord, replace: bool) -> Result<bool, CacheError> {
        let mut bytes = serde_json::to_vec(rec).map_err(|e| CacheError::Corrupt {
            path: self.record_path(&rec.key),
            message: e.to_string(),
        })?;
        bytes.push(b'\n');
        self.atomic_write(&self.record_path(&rec.key), &bytes, replace)
    }

    /// Removes a corrupt record so that it is recomputed.
    pub fn remove_record(&self, key: &str) -> Result<(), CacheError> {
        let path = self.record_path(key);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io(&path)(e)),
            _ => Ok(()),
        }
    }

    pub fn write_checkpoint(&self, cp: &CheckpointFile) -> Result<(), CacheError> {
        let path = self.checkpoint_path(&cp.key);
        let bytes = serde_json::to_vec(cp).map_err(|e| CacheError::Corrupt {
            path: path.clone(),
            message: e.to_string(),
        })?;
        self.atomic_write(&path, &bytes, true).map(|_| ())
    }

    /// The checkpoint of `key`, `None` when absent or unusable (a stale layout or a torn file
    /// cannot occur from this code, but a hand-edited one is ignored rather than trusted).
    pub fn load_checkpoint(&self, key: &str) -> Option<CheckpointFile> {
        let bytes = std::fs::read(self.checkpoint_path(key)).ok()?;
        let cp: CheckpointFile = serde_json::from_slice(&bytes).ok()?;
        (cp.format == CHECKPOINT_FORMAT && cp.key == key).then_some(cp)
    }

    pub fn has_checkpoint(&self, key: &str) -> bool {
        self.checkpoint_path(key).is_file()
    }

    pub fn remove_checkpoint(&self, key: &str) {
        let _ = std::fs::remove_file(self.checkpoint_path(key));
    }

    /// Removes temporary files left by runners of this host that were killed mid-write (their
    /// process id, part of the name with the host, no longer runs). Files of other hosts
    /// sharing the cache are never touched: their pids mean nothing here. Only on Linux, where
    /// `/proc` tells; elsewhere they are harmless leftovers. Returns how many were removed.
    pub fn remove_stale_temp_files(&self) -> usize {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return 0;
        };
        if !Path::new("/proc/self").exists() {
            return 0;
        }
        let host = temp_host();
        let mut removed = 0;
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            let Some(stem) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp")) else {
                continue;
            };
            let mut parts = stem.rsplit('.');
            let (_counter, pid, h) = (parts.next(), parts.next(), parts.next());
            let Some(pid) = pid.and_then(|p| p.parse::<u32>().ok()) else {
                continue;
            };
            if h == Some(host.as_str())
                && pid != std::process::id()
                && !Path::new(&format!("/proc/{pid}")).exists()
                && std::fs::remove_file(e.path()).is_ok()
            {
                removed += 1;
            }
        }
        removed
    }

    /// A temporary file name in the cache folder, unique to this host, process and call:
    /// `.<what>.<host>.<pid>.<n>.tmp`.
    pub fn temp_path(&self, what: &str) -> PathBuf {
        self.dir.join(format!(
            ".{what}.{}.{}.{}.tmp",
            temp_host(),
            std::process::id(),
            TEMP_COUNTER.fetch_add(1, Ordering::Relaxed)
        ))
    }

    /// Temp file in the same folder → fsync → rename (`overwrite`) or hard link (write-once).
    fn atomic_write(&self, path: &Path, bytes: &[u8], overwrite: bool) -> Result<bool, CacheError> {
        std::fs::create_dir_all(&self.dir).map_err(io(&self.dir))?;
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
        let tmp = self.temp_path(name);
        let result = (|| {
            let mut f = std::fs::File::create(&tmp).map_err(io(&tmp))?;
            f.write_all(bytes).map_err(io(&tmp))?;
            f.sync_all().map_err(io(&tmp))?;
            drop(f);
            let placed = if overwrite {
                std::fs::rename(&tmp, path).map_err(io(path))?;
                true
            } else {
                match std::fs::hard_link(&tmp, path) {
                    Ok(()) => true,
                    Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => false,
                    Err(e) => return Err(io(path)(e)),
                }
            };
            // Make the new directory entry durable too.
            if let Ok(d) = std::fs::File::open(&self.dir) {
                let _ = d.sync_all();
            }
            Ok(placed)
        })();
        let _ = std::fs::remove_file(&tmp);
        result
    }
}

/// This machine's host name (`/proc/sys/kernel/hostname`, else `$HOSTNAME`, else `unknown`).
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok().filter(|s| !s.is_empty()))
        .unwrap_or_else(|| "unknown".into())
}

/// The host name as it appears in temporary file names (no dots, so that names split).
fn temp_host() -> String {
    host_name()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// A digest of a record's results: everything except `wall_seconds`, `computed` (which build
/// ran it, and when) and `point` (the sweep coordinates of whichever manifest computed it),
/// canonical JSON, SHA-256. Two runs of one realization give the same digest whatever the
/// scheduling or interruptions.
pub fn result_digest(rec: &RealizationRecord) -> String {
    let mut r = rec.clone();
    r.wall_seconds = 0.0;
    r.computed = None;
    r.point = serde_json::Map::new();
    match canonical_json(&r) {
        Ok(text) => sha256_hex(&text),
        Err(e) => format!("unhashable: {e}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::test_record as record;

    #[test]
    fn records_round_trip_and_are_write_once() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path().join("c"));
        let r = record(0, 1.5);
        assert!(cache.load_record(&r.key).unwrap().is_none());
        assert!(cache.write_record(&r).unwrap());
        assert_eq!(cache.load_record(&r.key).unwrap().unwrap(), r);
        // A second write of the same key keeps the first file.
        assert!(!cache.write_record(&record(0, 9.0)).unwrap());
        assert_eq!(
            cache.load_record(&r.key).unwrap().unwrap().wall_seconds,
            1.5
        );
        // No temporary files are left behind.
        let names: Vec<_> = std::fs::read_dir(cache.dir())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    /// Issue 24: an extension replaces the shorter stretch of its trajectory, never the
    /// reverse; a record that is neither format 1 nor 2 is refused, naming why.
    #[test]
    fn longer_records_replace_shorter_ones_of_the_same_trajectory() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        let short = record(0, 1.0);
        let mut long = short.clone();
        long.duration = Some(3.0);
        assert!(cache.store_record(&short).unwrap());
        assert!(cache.store_record(&long).unwrap());
        assert_eq!(cache.load_record(&short.key).unwrap().unwrap(), long);
        assert!(!cache.store_record(&short).unwrap());
        assert_eq!(cache.load_record(&short.key).unwrap().unwrap(), long);
        let mut neither = record(1, 0.0);
        neither.duration = None;
        std::fs::write(
            cache.record_path(&neither.key),
            serde_json::to_vec(&neither).unwrap(),
        )
        .unwrap();
        let e = cache.load_record(&neither.key).unwrap_err();
        assert!(e.to_string().contains("no `duration`"), "{e}");
    }

    #[test]
    fn corrupt_and_mismatched_records_are_reported() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        std::fs::write(cache.record_path("bad"), b"{\"key\": ").unwrap();
        assert!(matches!(
            cache.load_record("bad"),
            Err(CacheError::Corrupt { .. })
        ));
        // A truncated file.
        let r = record(1, 0.0);
        let mut text = serde_json::to_vec(&r).unwrap();
        text.truncate(text.len() / 2);
        std::fs::write(cache.record_path(&r.key), &text).unwrap();
        assert!(matches!(
            cache.load_record(&r.key),
            Err(CacheError::Corrupt { .. })
        ));
        // A whole file under another key's name.
        let (a, b) = (record(2, 0.0), record(3, 0.0));
        cache.write_record(&a).unwrap();
        std::fs::rename(cache.record_path(&a.key), cache.record_path(&b.key)).unwrap();
        assert!(matches!(
            cache.load_record(&b.key),
            Err(CacheError::Corrupt { .. })
        ));
        // A file whose key field was edited to match its name, but whose settings do not.
        let mut forged = record(4, 0.0);
        let name = record(5, 0.0).key;
        forged.key = name.clone();
        std::fs::write(
            cache.record_path(&name),
            serde_json::to_vec(&forged).unwrap(),
        )
        .unwrap();
        let e = cache.load_record(&name).unwrap_err();
        assert!(e.to_string().contains("settings hash to"), "{e}");
    }

    #[test]
    fn stale_temp_files_of_dead_processes_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        let host = temp_host();
        // u32::MAX is above Linux's pid limit, so no such process runs.
        let dead = dir
            .path()
            .join(format!(".k.json.{host}.{}.0.tmp", u32::MAX));
        let mine = cache.temp_path("k.json");
        // Another host's file is never judged by this host's pids.
        let remote = dir
            .path()
            .join(format!(".k.json.other-{host}.{}.0.tmp", u32::MAX));
        for f in [&dead, &mine, &remote] {
            std::fs::write(f, b"x").unwrap();
        }
        let expected = usize::from(Path::new("/proc/self").exists());
        assert_eq!(cache.remove_stale_temp_files(), expected);
        assert_eq!(dead.exists(), expected == 0);
        assert!(mine.exists() && remote.exists());
    }

    #[test]
    fn digest_ignores_wall_time_only() {
        let a = record(0, 1.0);
        let mut b = record(0, 2.0);
        b.computed = Some(crate::provenance::Computed::by_this_build(
            "2026-01-01T00:00:00Z".into(),
            Some(1.5),
        ));
        assert_eq!(result_digest(&a), result_digest(&b));
        let mut c = a.clone();
        c.series.size[1] += 1e-16;
        assert_ne!(result_digest(&a), result_digest(&c));
    }
}
