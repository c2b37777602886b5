//! The arguments of the commands that are tools beside the run (simulate, knots, bench,
//! converge, compare, ftle), and their translation into the library's options.

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use engine::fiber::ContactGuess;
use engine::knot::Closure;
use runner::{bench_cmd, compare_cmd, converge_cmd, ftle_cmd, knots_cmd, simulate_cmd};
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

impl SimulateArgs {
    pub fn options(&self) -> simulate_cmd::SimulateArgs {
        simulate_cmd::SimulateArgs {
            scene: self.scene.clone(),
            out: self.out.clone(),
            vtk: self.vtk,
        }
    }
}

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
    /// Closure of open chains, spelled as in manifests.
    #[arg(long, default_value_t = Closure::MinimallyInterfering, value_parser = closure_parser())]
    pub closure: Closure,
    /// One JSON object per chain per line.
    #[arg(long)]
    pub json: bool,
    /// Print to stderr how long indexing the knot table took, and per chain its time and
    /// reduction (points, points after KMT, crossings of the simplified diagram).
    #[arg(long)]
    pub timing: bool,
    /// Seconds one chain may take (default 10); past it the chain is reported as unknown with
    /// what was computed, never a hang.
    #[arg(long, value_name = "SECONDS")]
    pub budget_seconds: Option<f64>,
    /// Megabytes of working memory one chain's invariants may take (default 1024).
    #[arg(long, value_name = "MB")]
    pub budget_memory_mb: Option<f64>,
}

impl KnotsArgs {
    pub fn options(&self) -> knots_cmd::KnotsArgs {
        knots_cmd::KnotsArgs {
            file: self.file.clone(),
            ring: self.ring,
            locate: self.locate,
            closure: self.closure,
            json: self.json,
            timing: self.timing,
            budget_seconds: self.budget_seconds,
            budget_memory_mb: self.budget_memory_mb,
        }
    }
}

/// Parses `--contact-guess` with the engine's names.
fn contact_guess_parser() -> impl TypedValueParser<Value = ContactGuess> {
    PossibleValuesParser::new(ContactGuess::ALL.map(ContactGuess::name)).map(|name| {
        ContactGuess::ALL
            .into_iter()
            .find(|g| g.name() == name)
            .expect("a listed guess name")
    })
}

/// Parses `--closure` with the engine's names, which clap lists in `--help` and in errors.
fn closure_parser() -> impl TypedValueParser<Value = Closure> {
    PossibleValuesParser::new(Closure::ALL.map(Closure::name))
        .map(|name| name.parse().expect("a listed closure name parses"))
}

#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// Turnover times simulated per configuration.
    #[arg(long, default_value_t = 20.0)]
    pub duration: f64,
    /// Time step (default: the engine's).
    #[arg(long)]
    pub dt: Option<f64>,
    /// BDF order (default: the engine's).
    #[arg(long)]
    pub bdf_order: Option<usize>,
    /// Finite-difference order (default: the engine's).
    #[arg(long)]
    pub fd_order: Option<usize>,
    /// Stokes number (default 1e-2; 0 is the overdamped model).
    #[arg(long)]
    pub stokes: Option<f64>,
    /// `LENGTH:POINTS`, repeatable (default: the two references 4:256 and 12:1536).
    #[arg(long)]
    pub config: Vec<String>,
    /// Turn contact off.
    #[arg(long)]
    pub no_contact: bool,
    /// Explicit contact instead of the default linearly implicit one.
    #[arg(long)]
    pub explicit_contact: bool,
    /// Knot-analyse every sample (4 per turnover time), as a manifest run does by default.
    #[arg(long)]
    pub knots: bool,
    /// Start from a packed helix (radius 0.15, pitch 0.017 < 2 r0: every turn presses on the
    /// next) instead of a random straight fiber: the cost in dense contact.
    #[arg(long)]
    pub packed: bool,
    /// Start from this `x y z` curve file (checked as the manifest's `initial: {file: path}`),
    /// e.g. the crumpled λ = 12 state experiments/data/crumpled_L7_lambda12_N768.xyz.
    #[arg(long, value_name = "FILE", conflicts_with = "packed")]
    pub initial: Option<PathBuf>,
    /// Write the end state's positions to FILE (`x y z` per grid point, full precision).
    #[arg(long = "final", value_name = "FILE")]
    pub final_positions: Option<PathBuf>,
    /// First guess of the implicit contact's GMRES (numerics option `contact_guess`):
    /// the pairs' separations predicted from the motion, X^n + dt (3 V^n − V^{n−1}) / 2 (the
    /// default since numerics-7), or zero (numerics-6's cold start).
    #[arg(long, default_value = "predicted", value_parser = contact_guess_parser())]
    pub contact_guess: ContactGuess,
    /// Where the implicit contact's GMRES stops (numerics option `contact_tolerance`): its
    /// residual at this fraction of the right side, 0 < T < 1.
    #[arg(long, value_name = "T", default_value_t = engine::fiber::DEFAULT_CONTACT_TOLERANCE)]
    pub contact_tolerance: f64,
    /// Seed of the random straight initial state.
    #[arg(long, default_value_t = 3)]
    pub seed: u64,
    /// Print one JSON object per configuration instead of the tables.
    #[arg(long)]
    pub json: bool,
}

impl BenchArgs {
    pub fn options(&self) -> bench_cmd::BenchArgs {
        bench_cmd::BenchArgs {
            duration: self.duration,
            dt: self.dt,
            bdf_order: self.bdf_order,
            fd_order: self.fd_order,
            stokes: self.stokes,
            config: self.config.clone(),
            no_contact: self.no_contact,
            explicit_contact: self.explicit_contact,
            knots: self.knots,
            packed: self.packed,
            initial: self.initial.clone(),
            final_positions: self.final_positions.clone(),
            contact_guess: self.contact_guess,
            contact_tolerance: self.contact_tolerance,
            seed: self.seed,
            json: self.json,
        }
    }
}

#[derive(Args, Debug, Clone)]
pub struct ConvergeArgs {
    /// The study file (YAML, see experiments/studies/convergence_orders.yaml).
    pub study: PathBuf,
    /// Where the report goes (`<name>.md` and `<name>/`).
    #[arg(long, default_value = "results/reports")]
    pub reports_dir: PathBuf,
    /// Cache folder holding the probability manifest's realizations.
    #[arg(long, default_value = "results/cache")]
    pub cache_dir: PathBuf,
    /// Override the study's horizon (turnover times).
    #[arg(long)]
    pub horizon: Option<f64>,
    /// Profile of the probability manifests (default: the study's `probability.profile`),
    /// e.g. `equivalence` once a Slurm job has computed it.
    #[arg(long)]
    pub profile: Option<String>,
}

impl ConvergeArgs {
    pub fn options(&self) -> converge_cmd::ConvergeArgs {
        converge_cmd::ConvergeArgs {
            study: self.study.clone(),
            reports_dir: self.reports_dir.clone(),
            cache_dir: self.cache_dir.clone(),
            horizon: self.horizon,
            profile: self.profile.clone(),
        }
    }
}

#[derive(Args, Debug, Clone)]
pub struct CompareArgs {
    /// The experiment manifest (YAML).
    pub manifest: PathBuf,
    /// The two profiles, `A,B`: B is compared with A (with --along, one profile).
    #[arg(long, value_delimiter = ',', required = true)]
    pub profiles: Vec<String>,
    /// Compare the profile's points at the second value of this swept key with those at its
    /// first (e.g. `points_per_length`), instead of two profiles.
    #[arg(long)]
    pub along: Option<String>,
    /// Cache folder.
    #[arg(long, default_value = "results/cache")]
    pub cache_dir: PathBuf,
    /// Folder of the compact results (`NAME/PROFILE.jsonl`).
    #[arg(long, default_value = "results")]
    pub results_root: PathBuf,
    /// Write the Markdown table here instead of to standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl CompareArgs {
    pub fn options(&self) -> compare_cmd::CompareArgs {
        compare_cmd::CompareArgs {
            manifest: self.manifest.clone(),
            profiles: self.profiles.clone(),
            along: self.along.clone(),
            cache_dir: self.cache_dir.clone(),
            results_root: self.results_root.clone(),
            out: self.out.clone(),
        }
    }
}

#[derive(Args, Debug, Clone)]
pub struct FtleArgs {
    /// Table I labels (default: all 14 flows).
    pub flows: Vec<String>,
    /// Cache folder (results go to `<cache>/ftle/`).
    #[arg(long, default_value = "results/cache")]
    pub cache_dir: PathBuf,
}

impl FtleArgs {
    pub fn options(&self) -> ftle_cmd::FtleArgs {
        ftle_cmd::FtleArgs {
            flows: self.flows.clone(),
            cache_dir: self.cache_dir.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        knots: KnotsArgs,
    }

    #[test]
    fn closure_names_are_the_manifest_spelling() {
        for c in Closure::ALL {
            let cli = Cli::try_parse_from(["knots", "f.txt", "--closure", c.name()]).unwrap();
            assert_eq!(cli.knots.options().closure, c);
            // The manifest (serde) spelling is the same.
            assert_eq!(serde_json::to_value(c).unwrap(), c.name());
        }
        let cli = Cli::try_parse_from(["knots", "f.txt"]).unwrap();
        assert_eq!(cli.knots.closure, Closure::MinimallyInterfering);
        let err = Cli::try_parse_from(["knots", "f.txt", "--closure", "minimally-interfering"])
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains("minimally_interfering"), "{err}");
    }

    #[test]
    fn every_flag_reaches_the_options() {
        let cli = Cli::try_parse_from([
            "knots",
            "f.txt",
            "--ring",
            "--locate",
            "--json",
            "--timing",
            "--budget-seconds",
            "2.5",
            "--budget-memory-mb",
            "64",
            "--closure",
            "direct",
        ])
        .unwrap();
        let o = cli.knots.options();
        assert_eq!(o.file, PathBuf::from("f.txt"));
        assert!(o.ring && o.locate && o.json && o.timing);
        assert_eq!(
            (o.budget_seconds, o.budget_memory_mb),
            (Some(2.5), Some(64.0))
        );
        assert_eq!(o.closure, Closure::Direct);
        assert!(Cli::try_parse_from(["knots", "f.txt", "--ring", "--open"]).is_err());
    }
}
