//! What one chain may cost (issue 26): a time and a memory budget, the cost model that decides
//! before each invariant whether it fits, and the clock that stops whatever is left.
//!
//! Decisions are made on *estimates* (operation counts and bytes from the diagram's size at a
//! fixed nominal rate), so they are the same on every machine and at any thread count. The
//! wall clock is only a backstop for what the estimates cannot see (a state sum that grows
//! faster than expected, a machine far slower than nominal); a result it cuts short says so
//! ([`LimitReason::Time`]), so it is never silently different.

use std::time::{Duration, Instant};

/// Per-chain budget of the knot analysis. Beyond it an invariant is not computed and the
/// report says which and why ([`Limited`]); the analysis never runs away or takes the
/// machine's memory.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct KnotBudget {
    /// Seconds one chain may take, all closures and the localisation included (default 10).
    /// Invariants whose estimated cost exceeds it are skipped; the clock stops the rest.
    /// Fiber conformations take about a millisecond.
    #[cfg_attr(feature = "serde", serde(default = "default_seconds"))]
    pub seconds: f64,
    /// Megabytes of working memory one invariant may hold (default 1024). The Alexander
    /// matrix of n crossings takes 24·n² bytes; the Jones state sum is stopped when its states
    /// would exceed it.
    #[cfg_attr(feature = "serde", serde(default = "default_memory_mb"))]
    pub memory_mb: f64,
}

fn default_seconds() -> f64 {
    10.0
}
fn default_memory_mb() -> f64 {
    1024.0
}

impl Default for KnotBudget {
    fn default() -> Self {
        Self {
            seconds: default_seconds(),
            memory_mb: default_memory_mb(),
        }
    }
}

/// A budget value that is not a finite positive number: the field and the value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("knot budget `{field}` must be a finite number > 0, got {value}")]
pub struct BudgetError {
    /// `seconds` or `memory_mb`.
    pub field: &'static str,
    /// The value given.
    pub value: f64,
}

impl KnotBudget {
    /// Whether this is the default budget (which keeps cache keys as they were before it).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
    /// Checks both fields.
    pub fn validate(&self) -> Result<(), BudgetError> {
        for (field, value) in [("seconds", self.seconds), ("memory_mb", self.memory_mb)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(BudgetError { field, value });
            }
        }
        Ok(())
    }
    pub(crate) fn memory_bytes(&self) -> f64 {
        self.memory_mb * 1024.0 * 1024.0
    }
    /// Modular multiplications (or comparable steps) the estimate allows: the budget at a
    /// nominal 2·10^8 per second, a quarter of what one core does, so that an estimate that
    /// fits leaves the clock room.
    pub(crate) fn operations(&self) -> f64 {
        self.seconds * NOMINAL_RATE
    }
}

/// Operations per second the estimates assume.
pub(crate) const NOMINAL_RATE: f64 = 2e8;

/// Which limit an analysis ran into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum LimitReason {
    /// The estimated time of an invariant exceeded the budget (decided before it ran).
    Cost,
    /// The estimated or measured memory exceeded the budget.
    Memory,
    /// The clock ran out (the backstop).
    Time,
    /// An exact result has coefficients past i128 (a polynomial that large names no knot in
    /// the table; the determinant, of any size, is kept).
    Overflow,
}

impl std::fmt::Display for LimitReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LimitReason::Cost => "estimated time over budget",
            LimitReason::Memory => "memory over budget",
            LimitReason::Time => "time budget spent",
            LimitReason::Overflow => "coefficients past i128",
        })
    }
}

/// An invariant the analysis can leave out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Invariant {
    /// The Alexander polynomial Δ(t) (the determinant may still be known).
    Alexander,
    /// The determinant |Δ(−1)|.
    Determinant,
    /// The Jones polynomial.
    Jones,
    /// The signature.
    Signature,
    /// The shortest knotted portion.
    Portion,
}

impl Invariant {
    /// The name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Invariant::Alexander => "alexander",
            Invariant::Determinant => "determinant",
            Invariant::Jones => "jones",
            Invariant::Signature => "signature",
            Invariant::Portion => "portion",
        }
    }
}

/// What an analysis left out to stay within its [`KnotBudget`], and what it knows anyway.
#[derive(Clone, Debug, PartialEq)]
pub struct Limited {
    /// The first limit met.
    pub reason: LimitReason,
    /// Invariants not computed, in declaration order.
    pub skipped: Vec<Invariant>,
    /// |Δ(−1)| in decimal, when computed (exact, of any size). A value other than 1 proves
    /// the chain knotted.
    pub determinant: Option<String>,
    /// Whether `candidates` were chosen by the Alexander polynomial (and signature, if known)
    /// alone, without the Jones polynomial.
    pub alexander_only: bool,
}

impl Limited {
    pub(crate) fn new(reason: LimitReason) -> Self {
        Self {
            reason,
            skipped: Vec::new(),
            determinant: None,
            alexander_only: false,
        }
    }
    pub(crate) fn skip(&mut self, i: Invariant) {
        if !self.skipped.contains(&i) {
            self.skipped.push(i);
            self.skipped.sort();
        }
    }
}

/// The limit an invariant computation ran into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Exceeded(pub(crate) LimitReason);

/// The clock and memory limit of one chain's analysis.
#[derive(Clone, Debug)]
pub(crate) struct Meter {
    deadline: Option<Instant>,
    pub(crate) budget: KnotBudget,
}

impl Meter {
    pub(crate) fn start(budget: KnotBudget) -> Self {
        Self {
            deadline: Instant::now().checked_add(Duration::from_secs_f64(budget.seconds.min(1e9))),
            budget,
        }
    }
    /// A meter that never stops anything (tests, and the unbudgeted public diagram helpers).
    pub(crate) fn unlimited() -> Self {
        Self {
            deadline: None,
            budget: KnotBudget {
                seconds: f64::INFINITY,
                memory_mb: f64::INFINITY,
            },
        }
    }
    /// `Err(Time)` once the clock has run out.
    #[inline]
    pub(crate) fn check(&self) -> Result<(), Exceeded> {
        match self.deadline {
            Some(d) if Instant::now() >= d => Err(Exceeded(LimitReason::Time)),
            _ => Ok(()),
        }
    }
    /// Whether an estimated cost fits: `Err(Memory)` or `Err(Cost)` otherwise.
    pub(crate) fn fits(&self, operations: f64, bytes: f64) -> Result<(), Exceeded> {
        if bytes > self.budget.memory_bytes() {
            return Err(Exceeded(LimitReason::Memory));
        }
        if operations > self.budget.operations() {
            return Err(Exceeded(LimitReason::Cost));
        }
        Ok(())
    }
}
