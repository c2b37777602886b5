//! All integration tests of the crate in one binary: one link at opt-level 3 instead of one per file.

mod extremes;
mod fiber_initial;
mod fiber_physics;
mod fiber_projection;
mod fiber_recovery;
mod fiber_validate;
mod knot_composites;
mod knot_identify;
mod knot_open;
mod knot_table;
mod stats;
mod stats_coverage;
mod stats_ftle;
