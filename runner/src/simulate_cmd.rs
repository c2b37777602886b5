//! `runner simulate SCENE.yaml --out DIR` (issue 2).

use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct SimulateArgs {
    /// Scene file: the same keys as a manifest's `scene:` plus duration, samples_per_time, seed.
    pub scene: PathBuf,
    /// Output folder (conformations.xyz, times.txt, summary.json).
    #[arg(long)]
    pub out: PathBuf,
    /// Also write VTK polylines (one file per sample) with the knotted portion as a point field.
    #[arg(long)]
    pub vtk: bool,
}

/// Runs the command; returns the process exit status.
pub fn run(args: &SimulateArgs) -> i32 {
    eprintln!("runner simulate: not implemented yet ({})", args.scene.display());
    1
}
