//! Shards: a deterministic partition of a plan's realizations into N parts of about equal
//! estimated cost, one per Slurm array task (`runner run --shard I/N`).
//!
//! Longest-processing-time first: realizations sorted by estimated cost (largest first, ties
//! by cache key), each given to the shard with the least cost so far (ties: lowest index).
//! The result depends only on the plan (keys and cost estimates), so every array task computes
//! the same partition on its own, and every realization lands in exactly one shard for any N.
//! LPT is within 4/3 of the best possible largest shard.

use crate::plan::Plan;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// `I/N`: shard I (0-based) of N.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShardSpec {
    pub index: usize,
    pub count: usize,
}

impl std::str::FromStr for ShardSpec {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!("`{s}`: expected I/N with 0 ≤ I < N, e.g. 3/16 (I counts from 0, as $SLURM_ARRAY_TASK_ID does with --array=0-15)")
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl std::fmt::Display for ShardSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Shard of every task (`result[i]` is the shard of `plan.tasks[i]`), and each shard's
/// estimated core-seconds.
pub fn partition(plan: &Plan, count: usize) -> (Vec<usize>, Vec<f64>) {
    let count = count.max(1);
    let cost = |i: usize| plan.points[plan.tasks[i].point].task_seconds;
    let mut order: Vec<usize> = (0..plan.tasks.len()).collect();
    order.sort_by(|&a, &b| {
        cost(b)
            .total_cmp(&cost(a))
            .then_with(|| plan.tasks[a].key.cmp(&plan.tasks[b].key))
    });
    // Min-heap on (load, index); loads compared through their bits, valid for finite ≥ 0.
    let mut heap: BinaryHeap<Reverse<(u64, usize)>> =
        (0..count).map(|s| Reverse((0f64.to_bits(), s))).collect();
    let mut loads = vec![0.0; count];
    let mut shard_of = vec![0; plan.tasks.len()];
    for i in order {
        let Some(Reverse((_, s))) = heap.pop() else {
            break;
        };
        shard_of[i] = s;
        loads[s] += cost(i).max(0.0);
        heap.push(Reverse((loads[s].to_bits(), s)));
    }
    (shard_of, loads)
}

/// Indices into `plan.tasks` of shard `spec`, in plan order.
pub fn tasks_of(plan: &Plan, spec: ShardSpec) -> Vec<usize> {
    let (shard_of, _) = partition(plan, spec.count);
    (0..plan.tasks.len())
        .filter(|&i| shard_of[i] == spec.index)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::{parse, LoadOptions};
    use std::path::Path;

    fn plan() -> Plan {
        // Three lengths: N grows with the length, so costs differ between points.
        let text = "name: t\nscene:\n  flow: L7\n  points_per_length: 32\n  contact_force: off\nrun:\n  duration: 2\n  realizations: 7\nsweep:\n  length: [2, 4, 8]\n";
        parse(text, "t.yaml", Path::new("."), &LoadOptions::default()).unwrap()
    }

    #[test]
    fn every_task_is_in_exactly_one_shard_for_any_count() {
        let plan = plan();
        let n = plan.tasks.len();
        for count in [1, 2, 3, 4, 7, 20, n, n + 5] {
            let mut seen = vec![0; n];
            for index in 0..count {
                for i in tasks_of(&plan, ShardSpec { index, count }) {
                    seen[i] += 1;
                }
            }
            assert!(seen.iter().all(|&c| c == 1), "count {count}: {seen:?}");
        }
    }

    #[test]
    fn shards_are_balanced_by_cost() {
        let plan = plan();
        let costs: Vec<f64> = plan.points.iter().map(|p| p.task_seconds).collect();
        assert!(costs[2] > 2.0 * costs[0], "{costs:?}");
        let (_, loads) = partition(&plan, 4);
        let max = loads.iter().cloned().fold(0.0, f64::max);
        let mean = loads.iter().sum::<f64>() / 4.0;
        // LPT bound: max ≤ mean + the largest single task.
        assert!(max <= mean + costs[2] + 1e-12, "{loads:?}");
        // Counting tasks instead would put 5 or 6 per shard whatever their cost.
        assert!(max < 1.25 * mean, "{loads:?}");
    }

    #[test]
    fn the_partition_depends_only_on_the_plan() {
        let (a, _) = partition(&plan(), 5);
        let (b, _) = partition(&plan(), 5);
        assert_eq!(a, b);
    }

    #[test]
    fn shard_specs_parse_and_bad_ones_say_why() {
        assert_eq!(
            "3/16".parse::<ShardSpec>().unwrap(),
            ShardSpec {
                index: 3,
                count: 16
            }
        );
        for bad in ["16/16", "1/0", "x/2", "3", "-1/4"] {
            let e = bad.parse::<ShardSpec>().unwrap_err();
            assert!(e.contains("I/N"), "{bad}: {e}");
        }
    }
}
