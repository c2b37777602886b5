//! The `runner` binary: parses the command line ([`cli`]) and dispatches to the library.
//!
//! Exit status: 0 success, 1 a runtime failure (I/O, report), 2 an invalid manifest or
//! command line, 130 interrupted by Ctrl-C (finished realizations are kept).

mod cli;

use clap::Parser;

fn main() {
    if let Some(message) = engine::platform::unsupported_cpu_message() {
        eprintln!("error: {message}");
        std::process::exit(1);
    }
    let cli = cli::Cli::parse_from(cli::with_default_subcommand(std::env::args().collect()));
    std::process::exit(cli::dispatch(&cli.command));
}
