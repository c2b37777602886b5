//! Which code computed a realization, and when: stored in each record (and in the compact
//! results), so that a report regenerated from the same results says the same thing.

use serde::{Deserialize, Serialize};
use std::time::{SystemTime, UNIX_EPOCH};

/// Whether the code that computed differed from its commit (see `runner/build.rs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tree {
    /// The engine and runner sources, `Cargo.toml` and `Cargo.lock` were those of the commit.
    Clean,
    /// Some of them had uncommitted changes.
    Dirty,
    /// Built outside git.
    Unknown,
}

impl Tree {
    /// The state recorded when this runner was built.
    pub fn of_build() -> Self {
        match env!("KNOTFLOW_TREE") {
            "clean" => Tree::Clean,
            "dirty" => Tree::Dirty,
            _ => Tree::Unknown,
        }
    }
}

/// The commit this runner was built from (`unknown` outside git).
pub fn build_commit() -> &'static str {
    env!("KNOTFLOW_COMMIT")
}

/// Provenance of one realization.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Computed {
    /// Commit of the runner that computed it.
    pub commit: String,
    pub tree: Tree,
    /// When its computation began (UTC, `YYYY-MM-DDTHH:MM:SSZ`); for a realization resumed from
    /// a checkpoint, when the first attempt began.
    pub started: String,
    /// When its record was written (UTC).
    pub finished: String,
    /// CPU seconds of the thread that computed it, summed over resumed attempts: its cost
    /// whatever the load on the machine, where `wall_seconds` also counts the time the thread
    /// waited for a core. Absent where it was not measured (records written before it was, a
    /// resume from such a checkpoint, a platform without a thread clock).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_seconds: Option<f64>,
}

impl Computed {
    /// This build's commit and tree, between `started` and now, after `cpu_seconds` of CPU.
    pub fn by_this_build(started: String, cpu_seconds: Option<f64>) -> Self {
        Self {
            commit: build_commit().to_string(),
            tree: Tree::of_build(),
            started,
            finished: utc_now(),
            cpu_seconds,
        }
    }
}

/// CPU time the calling thread has used (seconds), where the platform has a thread clock.
#[cfg(target_os = "linux")]
pub fn thread_cpu_seconds() -> Option<f64> {
    use nix::time::{clock_gettime, ClockId};
    let t = clock_gettime(ClockId::CLOCK_THREAD_CPUTIME_ID).ok()?;
    Some(t.tv_sec() as f64 + t.tv_nsec() as f64 * 1e-9)
}

/// No thread clock here: the cost falls back to wall time.
#[cfg(not(target_os = "linux"))]
pub fn thread_cpu_seconds() -> Option<f64> {
    None
}

/// Now, in UTC.
pub fn utc_now() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64);
    format_utc(secs)
}

/// Seconds since the Unix epoch as `YYYY-MM-DDTHH:MM:SSZ` (proleptic Gregorian calendar).
pub fn format_utc(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86400), secs.rem_euclid(86400));
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// The inverse of [`format_utc`]; `None` for any other text.
pub fn parse_utc(text: &str) -> Option<i64> {
    let b = text.as_bytes();
    if b.len() != 20 || b[4] != b'-' || b[7] != b'-' || b[10] != b'T' || b[13] != b':' {
        return None;
    }
    if b[16] != b':' || b[19] != b'Z' {
        return None;
    }
    let num = |r: std::ops::Range<usize>| -> Option<i64> {
        let s = text.get(r)?;
        s.bytes()
            .all(|c| c.is_ascii_digit())
            .then(|| s.parse().ok())?
    };
    let (y, m, d) = (num(0..4)?, num(5..7)?, num(8..10)?);
    let (hh, mm, ss) = (num(11..13)?, num(14..16)?, num(17..19)?);
    if !(1..=12).contains(&m) || hh > 23 || mm > 59 || ss > 59 {
        return None;
    }
    let days = days_from_civil(y, m, d);
    // Refuses day numbers past the month's end (2026-02-30).
    (civil_from_days(days) == (y, m, d)).then_some(days * 86400 + hh * 3600 + mm * 60 + ss)
}

// Howard Hinnant's algorithms (chrono-compatible civil calendar), days from 1970-01-01.
fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y.rem_euclid(400);
    let mp = if m > 2 { m - 3 } else { m + 9 };
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_format_and_parse_back() {
        assert_eq!(format_utc(0), "1970-01-01T00:00:00Z");
        // Checked against `date -u -d @SECONDS`: a leap day and an end of day.
        assert_eq!(format_utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(format_utc(1_797_379_199), "2026-12-15T23:59:59Z");
        for s in [0, 951_782_400, 1_797_379_199, 4_102_444_800, -86_401] {
            assert_eq!(parse_utc(&format_utc(s)), Some(s), "{s}");
        }
        for bad in [
            "2026-02-30T00:00:00Z",
            "2026-12-15 10:00:00Z",
            "2026-13-01T00:00:00Z",
            "",
        ] {
            assert_eq!(parse_utc(bad), None, "{bad}");
        }
    }

    #[test]
    fn the_build_records_a_commit_or_says_unknown() {
        let c = build_commit();
        assert!(c == "unknown" || (c.len() == 40 && c.bytes().all(|b| b.is_ascii_hexdigit())));
        assert_eq!(Tree::of_build() == Tree::Unknown, c == "unknown");
    }
}
