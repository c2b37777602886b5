//! The `runner` binary: a thin CLI over the `runner` library.

use clap::{Parser, Subcommand};
use runner::{knots_cmd, simulate_cmd};

#[derive(Parser)]
#[command(name = "runner", version, about = "knotflow experiment runner")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scene and write its conformations.
    Simulate(simulate_cmd::SimulateArgs),
    /// Identify knots in chains read from a file.
    Knots(knots_cmd::KnotsArgs),
}

fn main() {
    let cli = Cli::parse();
    let code = match &cli.command {
        Command::Simulate(a) => simulate_cmd::run(a),
        Command::Knots(a) => knots_cmd::run(a),
    };
    std::process::exit(code);
}
