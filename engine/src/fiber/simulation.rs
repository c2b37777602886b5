//! PLACEHOLDER integrator so that the runner can be built against the final API.
//! The real integrator replaces this file (issue 2).

use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;

/// Wall time spent per stage of a step (seconds).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StageTimers {
    pub flow: f64,
    pub bending: f64,
    pub tension: f64,
    pub contact: f64,
    pub other: f64,
}

/// Full integrator state, serializable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    pub step: u64,
    pub next_sample: usize,
    pub history: Vec<Vec<[f64; 3]>>,
}

pub struct Simulation {
    positions: Vec<[f64; 3]>,
    arclength: Vec<f64>,
    step: u64,
    dt: f64,
    steps_per_sample: u64,
    next_sample: usize,
    timers: StageTimers,
}

impl Simulation {
    /// New realization from `spec` and `seed`, sampled `samples_per_time` times per turnover time.
    pub fn new(spec: &SceneSpec, seed: u64, samples_per_time: f64) -> Result<Self, FiberError> {
        let n = spec.numerics.points;
        let lambda = spec.physics.length;
        let mut rng = ChaCha20Rng::seed_from_u64(seed);
        let origin = [rng.gen::<f64>(), rng.gen::<f64>(), rng.gen::<f64>()];
        let arclength: Vec<f64> = (0..n).map(|i| lambda * i as f64 / (n - 1) as f64).collect();
        let positions = arclength.iter().map(|&s| [origin[0] + s, origin[1], origin[2]]).collect();
        let interval = 1.0 / samples_per_time;
        let steps_per_sample = (interval / spec.numerics.dt).ceil().max(1.0) as u64;
        Ok(Self {
            positions,
            arclength,
            step: 0,
            dt: interval / steps_per_sample as f64,
            steps_per_sample,
            next_sample: 0,
            timers: StageTimers::default(),
        })
    }

    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }
    pub fn dt(&self) -> f64 {
        self.dt
    }
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }
    pub fn arclength(&self) -> &[f64] {
        &self.arclength
    }
    pub fn diagnostics(&self) -> Diagnostics {
        Diagnostics { steps: self.step, min_distance: f64::INFINITY, ..Default::default() }
    }
    pub fn timers(&self) -> &StageTimers {
        &self.timers
    }

    /// Integrates until time `until`, calling `on_sample` at every sample time reached (sample 0
    /// is t = 0). `on_sample` returns `false` to stop early.
    pub fn run_sampled(
        &mut self,
        until: f64,
        on_sample: &mut dyn FnMut(&Sample) -> bool,
    ) -> Result<(), FiberError> {
        let last_step = (until / self.dt).round() as u64;
        loop {
            if self.step == self.next_sample as u64 * self.steps_per_sample {
                let sample = Sample {
                    index: self.next_sample,
                    time: self.time(),
                    positions: &self.positions,
                    arclength: &self.arclength,
                    diagnostics: self.diagnostics(),
                };
                self.next_sample += 1;
                if !on_sample(&sample) {
                    return Ok(());
                }
            }
            if self.step >= last_step {
                return Ok(());
            }
            self.step += 1;
        }
    }

    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint { step: self.step, next_sample: self.next_sample, history: vec![self.positions.clone()] }
    }

    pub fn restore(spec: &SceneSpec, cp: &Checkpoint, samples_per_time: f64) -> Result<Self, FiberError> {
        let mut sim = Self::new(spec, 0, samples_per_time)?;
        sim.step = cp.step;
        sim.next_sample = cp.next_sample;
        sim.positions = cp.history[0].clone();
        Ok(sim)
    }
}
