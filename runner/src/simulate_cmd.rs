//! `runner simulate SCENE.yaml --out DIR`: one realization, conformations written as they are
//! sampled (KymoKnot's format, which `runner knots` reads back).

use crate::format::{format_bytes, format_seconds};
use crate::manifest::MAX_TASK_CORE_HOURS;
use crate::plan::Estimate;
use crate::scene::{KeyError, ResolvedScene, SceneConfig};
use crate::settings::{AnalysisSettings, RunSettings};
use engine::fiber::Simulation;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The options of `runner simulate` (parsed by the binary's `cli`).
#[derive(Debug, Clone)]
pub struct SimulateArgs {
    /// Scene file: the same keys as a manifest's `scene:` plus duration, samples_per_time, seed.
    pub scene: PathBuf,
    /// Output folder (conformations.xyz, times.txt, summary.json).
    pub out: PathBuf,
    /// Also write VTK polylines (one file per sample) with the knotted portion as a point field.
    pub vtk: bool,
}

/// Largest output `runner simulate` is allowed to write (conformations and VTK files).
pub const MAX_OUTPUT_BYTES: f64 = 16.0 * 1024.0 * 1024.0 * 1024.0;

/// Bytes of one point in `conformations.xyz` (three `{:.10e}` numbers, two spaces, a newline).
const XYZ_BYTES_PER_POINT: f64 = 52.0;

/// The samples (duration × samples_per_time), the bytes they would write and the CPU time,
/// checked against their limits before the simulation starts (issue 26): a duration of 1e300
/// would otherwise fill the disk.
fn check_size(scene: &ResolvedScene, vtk: bool) -> Result<(), KeyError> {
    let samples = (scene.duration * scene.samples_per_time).floor() + 1.0;
    let n = scene.spec.numerics.points as f64;
    // A VTK file holds the points once more, with a point field.
    let bytes = samples * (n * XYZ_BYTES_PER_POINT + 16.0) * if vtk { 2.5 } else { 1.0 };
    if bytes.is_nan() || bytes > MAX_OUTPUT_BYTES {
        return Err(KeyError::new(
            "duration",
            format!(
                "{samples:.3e} samples of {n} points would write about {} (limit {}): shorten duration or lower samples_per_time",
                format_bytes(bytes),
                format_bytes(MAX_OUTPUT_BYTES)
            ),
        ));
    }
    let run = RunSettings {
        duration: scene.duration,
        transient: 0.0,
        transient_law: None,
        samples_per_time: scene.samples_per_time,
        realizations: 1,
        checkpoint_every: scene.duration,
        target: None,
    };
    let analysis = AnalysisSettings {
        knots: vtk,
        ..AnalysisSettings::default()
    };
    let (seconds, _, _) = Estimate::task(&scene.spec, &run, &analysis);
    if seconds.is_nan() || seconds > MAX_TASK_CORE_HOURS * 3600.0 {
        return Err(KeyError::new(
            "duration",
            format!(
                "the realization would take about {} of CPU (limit {MAX_TASK_CORE_HOURS} core-hours)",
                format_seconds(seconds)
            ),
        ));
    }
    Ok(())
}

/// Reads and validates a scene file, and the size of what it would write (`vtk`: with VTK
/// files); errors name the key (and line, for YAML errors).
pub fn load_scene(path: &Path, vtk: bool) -> Result<ResolvedScene, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let config: SceneConfig =
        serde_yaml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let checked = config
        .resolve(base)
        .and_then(|scene| check_size(&scene, vtk).map(|()| scene));
    checked.map_err(|e| {
        let line = text
            .lines()
            .position(|l| {
                l.trim_start()
                    .starts_with(&format!("{}:", e.key.split('.').next().unwrap_or("")))
            })
            .map(|l| format!(" (line {})", l + 1))
            .unwrap_or_default();
        format!("{}: {e}{line}", path.display())
    })
}

/// Runs the command; returns the process exit status (2 for bad input, 1 for a failed run).
pub fn run(args: &SimulateArgs) -> i32 {
    let scene = match load_scene(&args.scene, args.vtk) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    match simulate(&scene, &args.out, args.vtk) {
        Ok(true) => 0,
        Ok(false) => 1,
        Err(e) => {
            eprintln!("error: {e}");
            1
        }
    }
}

/// Writes the outputs; returns whether the realization completed.
fn simulate(scene: &ResolvedScene, out: &Path, vtk: bool) -> Result<bool, String> {
    let io = |e: std::io::Error| format!("{}: {e}", out.display());
    std::fs::create_dir_all(out).map_err(io)?;
    let mut sim = Simulation::new(&scene.spec, scene.seed, scene.samples_per_time)
        .map_err(|e| e.to_string())?;
    let mut xyz = BufWriter::new(std::fs::File::create(out.join("conformations.xyz")).map_err(io)?);
    let mut times = BufWriter::new(std::fs::File::create(out.join("times.txt")).map_err(io)?);
    let mut write_error: Option<std::io::Error> = None;
    let mut samples = 0usize;
    let vtk_dir = out.join("vtk");
    if vtk {
        std::fs::create_dir_all(&vtk_dir).map_err(io)?;
    }
    let mut analyzer = engine::knot::KnotAnalyzer::new(engine::knot::KnotOptions::default());
    let clock = std::time::Instant::now();
    let result = sim.run_sampled(scene.duration, &mut |s| {
        let mut write = || -> std::io::Result<()> {
            writeln!(xyz, "{}", s.positions.len())?;
            for p in s.positions {
                writeln!(xyz, "{:.10e} {:.10e} {:.10e}", p[0], p[1], p[2])?;
            }
            writeln!(times, "{}", s.time)?;
            if vtk {
                let knotted = match analyzer.analyze_open(s.positions) {
                    Ok(r) => r.portion.map(|p| (p.start, p.end)),
                    Err(_) => None,
                };
                let path = vtk_dir.join(format!("sample_{:06}.vtk", s.index));
                crate::export::write_vtk_polyline(&path, s.positions, knotted)?;
            }
            Ok(())
        };
        samples += 1;
        match write() {
            Ok(()) => true,
            Err(e) => {
                write_error = Some(e);
                false
            }
        }
    });
    let wall = clock.elapsed().as_secs_f64();
    if let Some(e) = write_error {
        return Err(io(e));
    }
    xyz.flush().map_err(io)?;
    times.flush().map_err(io)?;
    let outcome = crate::record::Outcome::new(result.as_ref().err(), sim.recoveries());
    let status = match &outcome {
        crate::record::Outcome::Completed => "completed",
        crate::record::Outcome::Recovered { .. } => "recovered",
        crate::record::Outcome::Failed { .. } => "failed",
    };
    let error = match &result {
        Ok(()) => serde_json::Value::Null,
        Err(e) => serde_json::to_value(e).unwrap_or_default(),
    };
    let summary = serde_json::json!({
        "status": status,
        "recoveries": sim.recoveries(),
        "error": error,
        "error_message": result.as_ref().err().map(|e| e.to_string()),
        "scene": scene,
        "engine_version": engine::NUMERICS_VERSION,
        "effective_dt": sim.dt(),
        "penalty_rate": sim.penalty_rate(),
        "final_time": sim.time(),
        "samples": samples,
        "wall_seconds": wall,
        "wall_seconds_per_turnover": wall / sim.time().max(f64::MIN_POSITIVE),
        "worst_diagnostics": sim.worst_diagnostics(),
        "stage_seconds": sim.timers(),
    });
    let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    std::fs::write(out.join("summary.json"), text).map_err(io)?;
    if let Err(e) = &result {
        eprintln!("realization stopped: {e}");
    }
    Ok(result.is_ok())
}
