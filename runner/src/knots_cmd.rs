//! `runner knots FILE [--ring | --open] [--locate] [--closure NAME] [--json]` (issue 5).

use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct KnotsArgs {
    /// Chains in KymoKnot's format (N, then N lines `x y z`, repeated) or plain `x y z` lines.
    pub file: PathBuf,
    /// Treat each chain as a closed ring.
    #[arg(long, conflicts_with = "open")]
    pub ring: bool,
    /// Treat each chain as an open chain (default).
    #[arg(long)]
    pub open: bool,
    /// Locate the shortest knotted portion.
    #[arg(long)]
    pub locate: bool,
    /// Closure of open chains: minimally-interfering (default), direct, outside.
    #[arg(long, default_value = "minimally-interfering")]
    pub closure: String,
    /// One JSON object per chain per line.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command; returns the process exit status.
pub fn run(args: &KnotsArgs) -> i32 {
    eprintln!(
        "runner knots: not implemented yet ({})",
        args.file.display()
    );
    1
}
