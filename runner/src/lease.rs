//! Leases: a runner takes a lease on a realization before computing it, so that several runners
//! on one cache (one machine or many, sharing it over NFS) compute each realization once.
//!
//! The lease `<cache>/<key>.lease` is created with `O_EXCL` (`create_new`), which is atomic on
//! local file systems and on NFSv3+; only its creator holds it. It carries the holder's host,
//! pid, a random-enough token and a heartbeat time, refreshed every [`LeaseConfig::heartbeat`]
//! by writing a new file and renaming it over the lease (never an in-place edit, so a reader
//! sees a whole lease or none).
//!
//! A lease is stale when its heartbeat is older than `timeout + clock_skew` by the reader's
//! clock (the skew margin covers hosts whose clocks disagree), or at once when its host is this
//! host and its pid no longer runs. A stale lease is taken over in three steps: the taker
//! creates (`O_EXCL`) a marker named after that incarnation of the lease (a hash of its bytes,
//! heartbeat included), so only one taker proceeds; it renames the lease to a private name
//! (atomic: the lease is gone or whole) and checks that it got the very bytes it judged stale
//! (a lease refreshed in between is put back); then it creates its own lease with `O_EXCL`,
//! which again only one runner can win, and only then removes the marker.
//!
//! Claims only save work: records are write-once and bit-identical whoever computes them, so a
//! lost race (a holder frozen past the timeout) at worst computes a realization twice.

use crate::cache::{Cache, CacheError};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

/// Lease timing.
#[derive(Clone, Debug, PartialEq)]
pub struct LeaseConfig {
    /// A lease whose heartbeat is older than this (plus `clock_skew`) is stale. Default 300 s:
    /// long enough for a loaded NFS server, short enough that a dead host's realizations are
    /// picked up within minutes.
    pub timeout: Duration,
    /// Allowance for clock differences between hosts. Default 60 s.
    pub clock_skew: Duration,
    /// How often a holder refreshes its leases; also how often a waiting runner looks again at
    /// realizations claimed by others. Default `timeout / 10`, within 1–30 s.
    pub heartbeat: Duration,
}

impl LeaseConfig {
    pub fn with_timeout(timeout: Duration) -> Self {
        let heartbeat = (timeout / 10).clamp(Duration::from_secs(1), Duration::from_secs(30));
        Self {
            timeout,
            clock_skew: Duration::from_secs(60),
            heartbeat,
        }
    }
}

impl Default for LeaseConfig {
    fn default() -> Self {
        Self::with_timeout(Duration::from_secs(300))
    }
}

/// The content of a lease file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lease {
    pub host: String,
    pub pid: u32,
    /// Unique to one claim, so that a holder can tell its lease from a successor's.
    pub token: String,
    /// Unix time (s) of the claim.
    pub started: f64,
    /// Unix time (s) of the last heartbeat, by the holder's clock.
    pub heartbeat: f64,
}

/// What a lease file says about its realization.
#[derive(Clone, Debug, PartialEq)]
pub enum LeaseState {
    /// Its holder is computing it.
    Live(Lease),
    /// Its holder died or stopped refreshing it: the next runner takes it over.
    Stale(Lease),
}

/// The result of [`Claims::try_claim`].
#[derive(Clone, Debug, PartialEq)]
pub enum Claim {
    /// This runner holds the lease.
    Won,
    /// Another runner holds a live lease.
    Busy(Lease),
}

pub use crate::cache::host_name;

/// Unix time in seconds.
pub fn unix_now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

pub fn lease_path(cache: &Cache, key: &str) -> PathBuf {
    cache.dir().join(format!("{key}.lease"))
}

/// Whether `pid` runs on this machine; `None` where `/proc` cannot tell.
fn pid_alive(pid: u32) -> Option<bool> {
    Path::new("/proc/self")
        .exists()
        .then(|| Path::new(&format!("/proc/{pid}")).exists())
}

/// Judges a lease by the reader's clock `now` (Unix seconds).
pub fn judge(lease: Lease, now: f64, config: &LeaseConfig, this_host: &str) -> LeaseState {
    if lease.host == this_host && pid_alive(lease.pid) == Some(false) {
        return LeaseState::Stale(lease);
    }
    let limit = (config.timeout + config.clock_skew).as_secs_f64();
    // A heartbeat in the future (a clock ahead of ours) counts as fresh.
    if now - lease.heartbeat > limit {
        LeaseState::Stale(lease)
    } else {
        LeaseState::Live(lease)
    }
}

/// Reads a lease file: its bytes (to recognise it later) and its content. A file that does not
/// parse (its creator died between creating and writing it) is judged by its modification time.
fn read_lease(path: &Path) -> std::io::Result<(Vec<u8>, Lease)> {
    let bytes = std::fs::read(path)?;
    let lease = match serde_json::from_slice::<Lease>(&bytes) {
        Ok(l) => l,
        Err(_) => {
            let mtime = std::fs::metadata(path)?
                .modified()
                .ok()
                .and_then(|t| t.duration_since(UNIX_EPOCH).ok())
                .map_or(0.0, |d| d.as_secs_f64());
            Lease {
                host: String::new(),
                pid: 0,
                token: String::new(),
                started: mtime,
                heartbeat: mtime,
            }
        }
    };
    Ok((bytes, lease))
}

/// The state of `key`'s lease, `None` when there is none.
pub fn inspect(
    cache: &Cache,
    key: &str,
    config: &LeaseConfig,
    this_host: &str,
) -> Option<LeaseState> {
    let (_, lease) = read_lease(&lease_path(cache, key)).ok()?;
    Some(judge(lease, unix_now(), config, this_host))
}

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The leases one runner holds.
pub struct Claims {
    cache: Cache,
    pub config: LeaseConfig,
    host: String,
    pid: u32,
    /// key → token of each lease held.
    held: Mutex<HashMap<String, String>>,
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> CacheError + '_ {
    move |source| CacheError::Io {
        path: path.to_path_buf(),
        source,
    }
}

impl Claims {
    pub fn new(cache: &Cache, config: LeaseConfig) -> Self {
        Self {
            cache: cache.clone(),
            config,
            host: host_name(),
            pid: std::process::id(),
            held: Mutex::new(HashMap::new()),
        }
    }

    fn held(&self) -> std::sync::MutexGuard<'_, HashMap<String, String>> {
        self.held.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn unique(&self) -> String {
        let nanos = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        format!(
            "{}.{}.{nanos}.{}",
            self.host,
            self.pid,
            COUNTER.fetch_add(1, Ordering::Relaxed)
        )
    }

    fn lease_bytes(&self, token: &str, started: f64) -> Vec<u8> {
        let lease = Lease {
            host: self.host.clone(),
            pid: self.pid,
            token: token.to_string(),
            started,
            heartbeat: unix_now(),
        };
        let mut b = serde_json::to_vec(&lease).unwrap_or_default();
        b.push(b'\n');
        b
    }

    /// Claims `key`: creates its lease, or takes over a stale one.
    pub fn try_claim(&self, key: &str) -> Result<Claim, CacheError> {
        let path = lease_path(&self.cache, key);
        std::fs::create_dir_all(self.cache.dir()).map_err(io_err(self.cache.dir()))?;
        // Each round either wins, finds a live lease, or removes a stale one; a few rounds
        // bound the loop when runners race for the same stale lease.
        for _ in 0..8 {
            if self.create(key, &path)? {
                return Ok(Claim::Won);
            }
            let (seen, lease) = match read_lease(&path) {
                Ok(x) => x,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
                Err(e) => return Err(io_err(&path)(e)),
            };
            if let LeaseState::Live(l) = judge(lease, unix_now(), &self.config, &self.host) {
                return Ok(Claim::Busy(l));
            }
            match self.take_over(key, &path, &seen)? {
                Some(claim) => return Ok(claim),
                None => continue,
            }
        }
        match read_lease(&path) {
            Ok((_, l)) => Ok(Claim::Busy(l)),
            Err(e) => Err(io_err(&path)(e)),
        }
    }

    /// Takes over the stale lease whose bytes were `seen`. `None`: it changed meanwhile, look
    /// again. Only the runner that creates the takeover marker of this very incarnation of the
    /// lease (its bytes, heartbeat included) may rename it, so two takers cannot both win.
    fn take_over(&self, key: &str, path: &Path, seen: &[u8]) -> Result<Option<Claim>, CacheError> {
        let dir = self.cache.dir();
        let id = crate::key::sha256_hex(&String::from_utf8_lossy(seen));
        let marker = dir.join(format!(".{key}.takeover.{}", &id[..16]));
        if let Err(e) = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&marker)
        {
            if e.kind() != std::io::ErrorKind::AlreadyExists {
                return Err(io_err(&marker)(e));
            }
            // A taker that died within its few milliseconds of takeover leaves its marker.
            let age = std::fs::metadata(&marker)
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok());
            if age.is_some_and(|a| a > self.config.timeout) {
                let _ = std::fs::remove_file(&marker);
                return Ok(None);
            }
            return Ok(Some(self.busy(path)));
        }
        let result = (|| {
            if std::fs::read(path).ok().as_deref() != Some(seen) {
                return Ok(None);
            }
            let private = self.cache.temp_path(&format!("{key}.lease.taken"));
            match std::fs::rename(path, &private) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
                Err(e) => return Err(io_err(path)(e)),
            }
            let got = std::fs::read(&private).map_err(io_err(&private))?;
            if got != seen {
                // Its holder refreshed it just now: it is live. Put it back (unless a newer
                // lease exists already, in which case that holder's heartbeat sees it lost).
                let _ = std::fs::hard_link(&private, path);
                let _ = std::fs::remove_file(&private);
                return Ok(Some(self.busy(path)));
            }
            let _ = std::fs::remove_file(&private);
            Ok(None)
        })();
        // Removed only now, so that a late taker of the same incarnation finds a new lease.
        let claim = match result {
            Ok(None) => match self.create(key, path) {
                Ok(true) => Ok(Some(Claim::Won)),
                Ok(false) => Ok(None),
                Err(e) => Err(e),
            },
            other => other,
        };
        let _ = std::fs::remove_file(&marker);
        claim
    }

    fn busy(&self, path: &Path) -> Claim {
        let lease = read_lease(path).map(|(_, l)| l).unwrap_or(Lease {
            host: String::new(),
            pid: 0,
            token: String::new(),
            started: 0.0,
            heartbeat: 0.0,
        });
        Claim::Busy(lease)
    }

    /// Creates `key`'s lease with `O_EXCL`; `false` when one exists.
    fn create(&self, key: &str, path: &Path) -> Result<bool, CacheError> {
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(path)
        {
            Ok(mut f) => {
                let token = self.unique();
                let bytes = self.lease_bytes(&token, unix_now());
                f.write_all(&bytes).map_err(io_err(path))?;
                f.sync_all().map_err(io_err(path))?;
                self.held().insert(key.to_string(), token);
                Ok(true)
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(false),
            Err(e) => Err(io_err(path)(e)),
        }
    }

    /// Whether this runner still holds `key` (a heartbeat may have found it taken over).
    pub fn holds(&self, key: &str) -> bool {
        self.held().contains_key(key)
    }

    /// Gives up `key`'s lease (after its record is written, or on interruption).
    pub fn release(&self, key: &str) {
        let Some(token) = self.held().remove(key) else {
            return;
        };
        let path = lease_path(&self.cache, key);
        if let Ok((_, lease)) = read_lease(&path) {
            if lease.token == token {
                let _ = std::fs::remove_file(&path);
            }
        }
    }

    /// Refreshes every lease held. Returns the keys whose lease was found gone or replaced
    /// (taken over as stale): they are no longer held.
    pub fn heartbeat(&self) -> Vec<String> {
        let held: Vec<(String, String)> = self
            .held()
            .iter()
            .map(|(k, t)| (k.clone(), t.clone()))
            .collect();
        let mut lost = Vec::new();
        for (key, token) in held {
            let path = lease_path(&self.cache, &key);
            let ours = read_lease(&path).ok().filter(|(_, l)| l.token == token);
            let Some((_, lease)) = ours else {
                lost.push(key);
                continue;
            };
            let tmp = self.cache.temp_path(&format!("{key}.lease.beat"));
            let bytes = self.lease_bytes(&token, lease.started);
            let ok = std::fs::write(&tmp, &bytes).is_ok() && std::fs::rename(&tmp, &path).is_ok();
            if !ok {
                let _ = std::fs::remove_file(&tmp);
            }
        }
        let mut h = self.held();
        for k in &lost {
            h.remove(k);
        }
        lost
    }
}

impl Drop for Claims {
    /// Leases are never left behind by a runner that stops normally.
    fn drop(&mut self) {
        let keys: Vec<String> = self.held().keys().cloned().collect();
        for k in keys {
            self.release(&k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    fn lease_with(host: &str, pid: u32, heartbeat: f64) -> Lease {
        Lease {
            host: host.into(),
            pid,
            token: "t".into(),
            started: heartbeat,
            heartbeat,
        }
    }

    #[test]
    fn a_second_runner_finds_the_lease_busy_until_released() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        let a = Claims::new(&cache, LeaseConfig::default());
        let b = Claims::new(&cache, LeaseConfig::default());
        assert_eq!(a.try_claim("k").unwrap(), Claim::Won);
        let Claim::Busy(l) = b.try_claim("k").unwrap() else {
            panic!("b must not win a live lease");
        };
        assert_eq!((l.host, l.pid), (host_name(), std::process::id()));
        assert!(a.holds("k"));
        // A heartbeat keeps the token and moves the time forward.
        std::thread::sleep(Duration::from_millis(20));
        assert!(a.heartbeat().is_empty());
        let (_, after) = read_lease(&lease_path(&cache, "k")).unwrap();
        assert_eq!(after.token, l.token);
        assert!(after.heartbeat > l.heartbeat);
        a.release("k");
        assert!(!lease_path(&cache, "k").exists());
        assert_eq!(b.try_claim("k").unwrap(), Claim::Won);
    }

    #[test]
    fn staleness_allows_for_clock_skew_and_dead_local_pids() {
        let c = LeaseConfig::with_timeout(Duration::from_secs(100));
        let now = 10_000.0;
        let live = |l| matches!(judge(l, now, &c, "here"), LeaseState::Live(_));
        // Old by the timeout, but within the skew margin: still live.
        assert!(live(lease_with("there", 1, now - 150.0)));
        assert!(!live(lease_with("there", 1, now - 161.0)));
        // A heartbeat from a clock ahead of ours is fresh.
        assert!(live(lease_with("there", 1, now + 500.0)));
        if Path::new("/proc/self").exists() {
            // Same host, pid above Linux's limit (never running): stale at once.
            assert!(!live(lease_with("here", u32::MAX, now)));
            assert!(live(lease_with("here", std::process::id(), now)));
        }
    }

    #[test]
    fn exactly_one_of_many_racing_runners_takes_over_a_stale_lease() {
        for round in 0..20 {
            let dir = tempfile::tempdir().unwrap();
            let cache = Cache::new(dir.path());
            // A lease from another host whose heartbeat stopped an hour ago.
            let stale = lease_with("elsewhere", 1, unix_now() - 3600.0);
            std::fs::write(lease_path(&cache, "k"), serde_json::to_vec(&stale).unwrap()).unwrap();
            let barrier = Arc::new(std::sync::Barrier::new(6));
            let winners: usize = std::thread::scope(|s| {
                let handles: Vec<_> = (0..6)
                    .map(|_| {
                        let (cache, barrier) = (cache.clone(), barrier.clone());
                        s.spawn(move || {
                            let claims = Claims::new(&cache, LeaseConfig::default());
                            barrier.wait();
                            let won = claims.try_claim("k").unwrap() == Claim::Won;
                            // Hold it until every thread has tried.
                            std::mem::forget(claims);
                            usize::from(won)
                        })
                    })
                    .collect();
                handles.into_iter().map(|h| h.join().unwrap()).sum()
            });
            assert_eq!(winners, 1, "round {round}");
            let left: Vec<_> = std::fs::read_dir(dir.path())
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
                .collect();
            assert_eq!(left, vec!["k.lease".to_string()], "round {round}");
        }
    }

    #[test]
    fn a_holder_whose_lease_was_taken_over_sees_it_lost() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        let a = Claims::new(&cache, LeaseConfig::default());
        assert_eq!(a.try_claim("k").unwrap(), Claim::Won);
        // Another runner replaced it (as after judging it stale).
        let other = lease_with("elsewhere", 1, unix_now());
        std::fs::write(lease_path(&cache, "k"), serde_json::to_vec(&other).unwrap()).unwrap();
        assert_eq!(a.heartbeat(), vec!["k".to_string()]);
        assert!(!a.holds("k"));
        // Releasing a lost lease leaves the successor's in place.
        a.release("k");
        assert!(lease_path(&cache, "k").exists());
    }

    #[test]
    fn an_unwritten_lease_is_judged_by_its_age() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        std::fs::write(lease_path(&cache, "k"), b"").unwrap();
        let b = Claims::new(&cache, LeaseConfig::default());
        // Just created: its creator may be writing it.
        assert!(matches!(b.try_claim("k").unwrap(), Claim::Busy(_)));
        let zero = LeaseConfig {
            timeout: Duration::ZERO,
            clock_skew: Duration::ZERO,
            heartbeat: Duration::from_secs(1),
        };
        std::thread::sleep(Duration::from_millis(20));
        let c = Claims::new(&cache, zero);
        assert_eq!(c.try_claim("k").unwrap(), Claim::Won);
    }
}
