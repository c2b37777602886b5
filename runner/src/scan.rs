//! Reading a plan's records back from the cache: for `plan`, `status`, `run` (what is left
//! to do) and, through [`crate::gather`], `report`. The folder is the index: one record file
//! per key, read one at a time.

use crate::cache::{Cache, CacheError};
/// The old paths of what moved to [`crate::gather`].
pub use crate::gather::{
    compact_results, records_by_point, report_input, report_input_with, report_plan,
};
use crate::plan::{Plan, Task};
use crate::record::RealizationRecord;

/// What the cache holds for each task of a plan: `f` of each valid record at least as long as
/// the plan's run, read at its length ([`RealizationRecord::prefix`]; records are parsed one at
/// a time and dropped unless `f` keeps them).
pub struct CacheScan<T> {
    /// One entry per task of the plan, in plan order.
    pub records: Vec<Option<T>>,
    /// Records that are truncated, foreign or under the wrong name (recomputed by `run`).
    pub corrupt: Vec<String>,
    /// Records that could not be read at all.
    pub io_errors: Vec<String>,
}

impl<T> CacheScan<T> {
    pub fn found(&self) -> usize {
        self.records.iter().filter(|r| r.is_some()).count()
    }
}

pub fn scan<T>(
    plan: &Plan,
    cache: &Cache,
    f: impl Fn(&Task, RealizationRecord) -> T,
) -> CacheScan<T> {
    let mut s = CacheScan {
        records: Vec::with_capacity(plan.tasks.len()),
        corrupt: Vec::new(),
        io_errors: Vec::new(),
    };
    // A point sized by a precision target has its own length, one under a transient law its
    // own transient.
    let own = |t: &Task| plan.points[t.point].size.is_some() || plan.run.transient_law.is_some();
    let run_of = |t: &Task| {
        if own(t) {
            std::borrow::Cow::Owned(plan.run_of(t.point))
        } else {
            std::borrow::Cow::Borrowed(&plan.run)
        }
    };
    for t in &plan.tasks {
        match cache.load_record(&t.key) {
            // As long as the plan asks, read as that run sees it; shorter is not there yet.
            Ok(r) => s
                .records
                .push(r.and_then(|r| r.prefix(&run_of(t))).map(|r| f(t, r))),
            Err(e @ CacheError::Corrupt { .. }) => {
                s.corrupt.push(e.to_string());
                s.records.push(None);
            }
            Err(e) => {
                s.io_errors.push(e.to_string());
                s.records.push(None);
            }
        }
    }
    s
}
