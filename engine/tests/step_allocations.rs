//! A step allocates nothing once its buffers have their sizes: a counting global allocator
//! around N steps after a warm-up. Its own test binary, with one test, so that no other test's
//! allocations are counted.

use engine::fiber::{
    packed_helix, ContactGuess, Initial, Numerics, Physics, SceneSpec, Simulation,
};
use engine::flow::FlowSpec;
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn scene(stokes: f64, length: f64, points: usize, initial: Initial) -> SceneSpec {
    SceneSpec {
        flow: FlowSpec::from_label("L7").expect("L7 is in Table I"),
        physics: Physics {
            stokes,
            length,
            ..Physics::default()
        },
        numerics: Numerics {
            points,
            ..Numerics::default()
        },
        initial,
    }
}

/// Allocations (count, bytes) of `steps` steps after `warm_up` steps.
fn allocations_in_steps(spec: &SceneSpec, warm_up: usize, steps: usize) -> (usize, usize) {
    let mut sim = Simulation::new(spec, 3, 4.0).expect("valid scene");
    for _ in 0..warm_up {
        sim.step().expect("warm-up step");
    }
    let region = Region::new(GLOBAL);
    for _ in 0..steps {
        sim.step().expect("step");
    }
    let change = region.change();
    (
        change.allocations + change.reallocations,
        change.bytes_allocated,
    )
}

#[test]
fn steps_allocate_nothing_after_warm_up() {
    // Inertial and overdamped, contact on (neighbour-list rebuilds included: a straight fiber
    // in L7 rebuilds about every 9 steps), and a packed helix in dense contact (the implicit
    // contact's GMRES), whose buffers reach their size within the warm-up.
    let cases = [
        (
            "St = 1e-2, straight",
            scene(1e-2, 4.0, 256, Initial::RandomStraight),
        ),
        (
            "St = 0, straight",
            scene(0.0, 4.0, 256, Initial::RandomStraight),
        ),
        (
            "St = 1e-2, packed helix",
            scene(
                1e-2,
                4.0,
                256,
                Initial::Curve(packed_helix(4.0, 0.15, 0.017)),
            ),
        ),
    ];
    // The GMRES first guesses (off by default) keep their buffers too.
    let guessed = [ContactGuess::Predicted].map(|guess| {
        let mut spec = cases[2].1.clone();
        spec.numerics.contact_guess = guess;
        (guess.name(), spec)
    });
    for (name, spec) in cases.iter().chain(&guessed) {
        let (count, bytes) = allocations_in_steps(spec, 200, 300);
        assert_eq!(
            (count, bytes),
            (0, 0),
            "{name}: allocations in 300 steps after warm-up"
        );
    }
}
