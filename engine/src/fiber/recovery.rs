//! The sampled run and its recovery from failed steps: a failed step sends the run back to the
//! last sample with dt halved ([`Numerics::recovery_levels`](super::Numerics) times at most),
//! and after [`Numerics::recovery_samples`](super::Numerics) good samples dt is doubled again.

use super::{FiberError, Recovery, Sample, Simulation};

impl Simulation {
    /// Sets dt, the steps per sample and the penalty rate from `state.refinement`.
    pub(super) fn apply_refinement(&mut self) {
        let factor = 1u64 << self.state.refinement;
        self.dt = self.base_dt / factor as f64;
        self.steps_per_sample = self.base_steps_per_sample * factor;
        self.penalty_rate = self.physics.penalty.min(0.5 / self.dt);
        self.state.dt = self.dt;
    }

    /// Changes the refinement level by ±1 at the current step, keeping the time exact (dt is
    /// halved or doubled exactly). The BDF restarts at first order from the newest X and V,
    /// since the history levels are spaced by the old step.
    fn change_refinement(&mut self, finer: bool) {
        if finer {
            self.state.refinement += 1;
            self.state.step *= 2;
        } else {
            debug_assert!(
                self.state.step.is_multiple_of(2),
                "coarsening off a sample boundary"
            );
            self.state.refinement -= 1;
            self.state.step /= 2;
        }
        for h in [&mut self.state.x, &mut self.state.v] {
            h.levels.truncate(1);
        }
        self.state.explicit.levels.clear();
        self.state.tension.levels.clear();
        self.state.refined_samples_left = self.numerics.recovery_samples;
        self.apply_refinement();
    }

    /// Integrates until time `until`, calling `on_sample` at every sample time reached (sample 0
    /// is t = 0). `on_sample` returns `false` to stop early.
    ///
    /// A failed step (instability or strand passage) sends the run back to the last sample (or
    /// to where this call began) with dt halved, up to `recovery_levels` halvings; after
    /// `recovery_samples` good samples dt is doubled again, one level at a time. Each return is
    /// recorded in [`Simulation::recoveries`]. The samples already handed out are never
    /// repeated, and everything depends only on the state, so runs stay deterministic.
    pub fn run_sampled(
        &mut self,
        until: f64,
        on_sample: &mut dyn FnMut(&Sample) -> bool,
    ) -> Result<(), FiberError> {
        let mut rollback = self.state.clone();
        loop {
            if self.state.step == self.state.next_sample as u64 * self.steps_per_sample {
                if self.state.refinement > 0 {
                    if self.state.refined_samples_left == 0 {
                        self.change_refinement(false);
                    } else {
                        self.state.refined_samples_left -= 1;
                    }
                }
                let sample = Sample {
                    index: self.state.next_sample,
                    time: self.time(),
                    positions: self.state.x.newest(),
                    arclength: &self.s,
                    diagnostics: self.diagnostics(),
                };
                self.state.next_sample += 1;
                if !on_sample(&sample) {
                    return Ok(());
                }
                rollback.clone_from(&self.state);
            }
            // After the sample: returning to the coarse step there changes dt.
            let last_step = (until / self.dt).round() as u64;
            if self.state.step >= last_step {
                return Ok(());
            }
            match self.step() {
                Ok(()) => {}
                Err(e @ (FiberError::Unstable { .. } | FiberError::SelfCrossing { .. }))
                    if rollback.refinement < self.numerics.recovery_levels =>
                {
                    self.recover(&mut rollback, e);
                }
                Err(e) => return Err(e),
            }
        }
    }

    /// Returns to `rollback` one refinement level finer, recording why.
    fn recover(&mut self, rollback: &mut super::Checkpoint, error: FiberError) {
        let failed_at = self.time();
        self.state.clone_from(rollback);
        self.apply_refinement();
        self.change_refinement(true);
        let record = Recovery {
            failed_at,
            restarted_at: self.time(),
            dt: self.dt,
            cause: error.to_string(),
        };
        self.state.recoveries.push(record);
        rollback.clone_from(&self.state);
    }
}
