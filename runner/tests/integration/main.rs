//! All integration tests of the crate in one binary: one link at opt-level 3 instead of one per file.

mod compare;
mod converge;
mod docs_commands;
mod dynamics_only;
mod experiments;
mod extend;
mod faults;
mod fuzz_inputs;
mod l7_lambda_8;
mod layers;
mod manifest_errors;
mod report;
mod report_vtk;
mod results;
mod run_cache;
mod shards_claims;
mod target;
