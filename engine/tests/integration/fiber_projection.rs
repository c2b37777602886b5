//! Issue 22, item 2: the tension correction onto the length constraint
//! (`Numerics::constraint_corrections`). Off (0, the default) the scheme is the one before it,
//! to the bit; on, the length constraint holds after each step far more closely.

use engine::fiber::*;
use engine::flow::FlowSpec;

fn scene(stokes: f64, corrections: u32, dt: f64) -> SceneSpec {
    SceneSpec {
        flow: FlowSpec::from_label("L7").unwrap(),
        physics: Physics {
            stokes,
            length: 3.0,
            rigidity: 1e-1,
            penalty: 10.0,
            ..Physics::default()
        },
        numerics: Numerics {
            points: 192,
            dt,
            constraint_corrections: corrections,
            // The scheme without corrections passes the length bound in this scene.
            max_length_error: 1.0,
            max_stretch_error: 1.0,
            ..Numerics::default()
        },
        initial: Initial::Mode {
            mode: 2,
            amplitude: 0.35,
        },
    }
}

/// FNV-1a over the bits of every coordinate.
fn hash(x: &[[f64; 3]]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for v in x.iter().flatten() {
        for b in v.to_bits().to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x100000001b3);
        }
    }
    h
}

fn run(spec: &SceneSpec, until: f64) -> Simulation {
    let mut sim = Simulation::new(spec, 3, 4.0).unwrap();
    sim.run_sampled(until, &mut |_| true).unwrap();
    sim
}

/// The default leaves the step as it was: the same positions, to the bit, as a stored run of
/// the scheme before the option (and as the option written out as 0).
#[test]
fn corrections_off_is_the_default_scheme_bit_for_bit() {
    let spec = SceneSpec {
        flow: FlowSpec::from_label("L7").unwrap(),
        physics: Physics {
            length: 2.0,
            ..Physics::default()
        },
        numerics: Numerics {
            points: 128,
            ..Numerics::default()
        },
        initial: Initial::RandomStraight,
    };
    assert_eq!(Numerics::default().constraint_corrections, 0);
    let sim = run(&spec, 2.0);
    let mut off = spec.clone();
    off.numerics.constraint_corrections = 0;
    assert_eq!(run(&off, 2.0).positions(), sim.positions());
    let h = hash(sim.positions());
    assert_eq!(
        h, STORED_DEFAULT_HASH,
        "default trajectory changed: {h:#018x}"
    );
}

/// Positions after 2 turnover times of the scene above with seed 3, by the scheme without the
/// option (the runner outputs of that scheme and of this one at the default are the same
/// byte for byte over 150 turnover times of λ = 10 and 12 in dense contact). Taken at
/// `knotflow-numerics-6`: a change of it is a change of every default result, which needs a
/// numerics bump (docs/changelog.md).
const STORED_DEFAULT_HASH: u64 = 0x754b_f9aa_d6c9_d883;

/// A bent, stiff fiber (Γ = 0.1) relaxing in L7 under a weak penalty (K = 10): the local
/// stretch error after 20 steps, without and with the correction, for both models.
#[test]
fn corrections_hold_the_constraint_after_a_step() {
    for stokes in [1e-2, 0.0] {
        let dt = if stokes > 0.0 { 4e-3 } else { 2e-3 };
        let stretch = |k: u32| {
            let mut sim = Simulation::new(&scene(stokes, k, dt), 3, 4.0).unwrap();
            for _ in 0..20 {
                sim.step().unwrap();
            }
            sim.diagnostics().max_stretch_error
        };
        let (old, one, two) = (stretch(0), stretch(1), stretch(2));
        eprintln!(
            "St = {stokes}: stretch after 20 steps: {old:.3e} (off), {one:.3e} (1), {two:.3e} (2)"
        );
        // Measured: 6.5e-3 → 3.1e-6 at St = 1e-2, 1.1e-4 → 6.4e-6 at St = 0 (one correction
        // leaves e near the 1e-5 at which a second is skipped).
        let factor = if stokes > 0.0 { 1000.0 } else { 10.0 };
        assert!(one < old / factor, "St = {stokes}: {one:e} vs {old:e}");
        assert!(two <= 1.01 * one, "St = {stokes}: {two:e} vs {one:e}");
    }
}

/// With the correction on, a settled run keeps the length and stays deterministic.
#[test]
fn corrected_runs_are_deterministic_and_hold_the_length() {
    let spec = scene(1e-2, 1, 4e-3);
    let (a, b) = (run(&spec, 3.0), run(&spec, 3.0));
    assert_eq!(a.positions(), b.positions());
    let worst = a.worst_diagnostics();
    assert!(worst.length_error < 1e-4, "{worst:?}");
}
