//! `runner ftle [FLOW…]`: computes (or reads from the cache) the FTLE of each flow
//! ([`crate::ftle`]) and prints them with the ranking Favier states.

pub use crate::ftle::{cached, compute, load, ranking_check, FtleResult, FtleSettings, HorizonRow};
use engine::flow::TABLE_I;
use std::path::PathBuf;

/// The options of `runner ftle` (parsed by the binary's `cli`).
#[derive(Debug, Clone)]
pub struct FtleArgs {
    /// Table I labels (default: all 14 flows).
    pub flows: Vec<String>,
    /// Cache folder (results go to `<cache>/ftle/`).
    pub cache_dir: PathBuf,
}

/// Runs the command; returns the exit status (2 for an unknown flow label).
pub fn run(a: &FtleArgs) -> i32 {
    let flows: Vec<String> = if a.flows.is_empty() {
        TABLE_I.iter().map(|r| r.label.to_string()).collect()
    } else {
        a.flows.clone()
    };
    let mut results = Vec::new();
    let mut code = 0;
    for f in &flows {
        let Some(settings) = FtleSettings::default_for(f) else {
            let labels: Vec<&str> = TABLE_I.iter().map(|r| r.label).collect();
            eprintln!(
                "error: `{f}` is not a flow of Table I: use one of {}",
                labels.join(", ")
            );
            code = 2;
            continue;
        };
        let (result, cached) = match load(&a.cache_dir, &settings) {
            Some(r) => (r, true),
            None => match compute(&a.cache_dir, &settings) {
                Ok(r) => (r, false),
                Err(e) => {
                    eprintln!("error: {e}");
                    code = 1;
                    continue;
                }
            },
        };
        println!(
            "{f}: {} tracers{}",
            settings.tracers,
            if cached { " (cached)" } else { "" }
        );
        for row in &result.rows {
            println!(
                "  T = {:>5}: FTLE {:.4} ± {:.4}, chaotic fraction {:.2}{}",
                row.horizon,
                row.mean,
                row.std_error,
                row.chaotic_fraction,
                row.chaotic_mean.map_or_else(String::new, |m| format!(
                    " (mean over chaotic tracers {m:.4})"
                ))
            );
        }
        results.push(result);
    }
    println!(
        "Favier's FTLE values come from Alexakis (2011), not available here: only the ranking he \
         states is compared."
    );
    for line in ranking_check(&results) {
        println!("  {line}");
    }
    code
}
