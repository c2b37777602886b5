//! One step of the integrator, as its stages in their fixed order (determinism depends on it).
//! From level n to n+1:
//! 1. derivatives X_s … X_ssss of X^n, and those of V^n the model reads ([`super::fields`]);
//! 2. flow u(X^n) and ∇u(X^n) (skipped for a quiescent fluid; [`super::fields`]);
//! 3. contact forces F_c(X^n) from the cell list (skipped when contact is off;
//!    [`super::contact`]);
//! 4. tension T^n from its boundary-value problem ([`super::tension`]);
//! 5. explicit terms E^n (the model's); push E^n and T^n into their histories;
//! 6. extrapolate E*, T* (b_j) and the BDF sums Σ a_j X, Σ a_j V ([`super::stepper`]);
//! 7. assemble the implicit operator with free-end rows, factor, solve for X^{n+1}
//!    ([`super::implicit`]); V^{n+1} from the BDF formula;
//!    With `constraint_corrections` > 0, tension corrections then move X^{n+1} onto the
//!    linearised length constraint ([`super::projection`]);
//! 8. checks: finite values, length error, strand passage (contact on only; [`super::checks`]).
//!
//! The model ([`super::model`]) supplies every term that differs between St > 0 and St = 0;
//! the stages here are the same for both. Each stage's wall time is taken between stages.

use super::checks::Checks;
use super::implicit_contact::Motion;
use super::projection::Operator;
use super::stepper::coefficients;
use super::timers::lap;
use super::vec3::map3;
use super::{Diagnostics, FiberError, Simulation};
use std::time::Instant;

impl Simulation {
    /// Advances one step.
    pub fn step(&mut self) -> Result<(), FiberError> {
        let order = self.numerics.bdf_order;
        if order >= 3 && self.state.x.levels.len() < order {
            self.start_step()
        } else {
            self.advance(order)
        }
    }

    /// One step of a BDF of order ≥ 3 whose history is still short (at t = 0, and after every
    /// change of dt). Its own ramp, one BDF1 step then one BDF2 step, leaves an error O(dt²)
    /// that would cap the global order at 2. So the step is taken as m = ⌈dt^(−1/2)⌉ BDF2
    /// substeps, whose ramp error O((dt/m)²) = O(dt³) keeps the global order at 3 for about 2m
    /// steps' work per start. BDF2 substeps, because BDF3 at dt/m could fall in its unstable
    /// window (dt < St/6). The penalty rate stays that of dt: substeps solve the same model.
    fn start_step(&mut self) -> Result<(), FiberError> {
        let (dt, step, order) = (self.dt, self.state.step, self.numerics.bdf_order);
        let substeps = (1.0 / dt).sqrt().ceil().max(2.0) as u64;
        let mut history = (
            self.state.x.clone(),
            self.state.v.clone(),
            std::mem::take(&mut self.state.explicit),
            std::mem::take(&mut self.state.tension),
        );
        for h in [&mut self.state.x, &mut self.state.v] {
            h.levels.truncate(1);
        }
        self.dt = dt / substeps as f64;
        // time() = step · dt stays the same instant.
        self.state.step = step * substeps;
        let mut at_start = None;
        let mut result = Ok(());
        for j in 0..substeps {
            result = self.advance(2);
            if result.is_err() {
                break;
            }
            if j == 0 {
                // The explicit terms and tension of the start level, for the coarse history.
                at_start = Some((
                    self.state.explicit.newest().to_vec(),
                    self.state.tension.newest().to_vec(),
                ));
            }
        }
        self.dt = dt;
        self.state.step = step + 1;
        self.state.worst.steps = self.state.step;
        let (mut x, mut v, mut explicit, mut tension) = {
            history.0.push_from(self.state.x.newest(), order);
            history.1.push_from(self.state.v.newest(), order);
            history
        };
        if let Some((e, t)) = at_start.filter(|_| result.is_ok()) {
            explicit.push(e, order);
            tension.push(t, order);
        }
        std::mem::swap(&mut self.state.x, &mut x);
        std::mem::swap(&mut self.state.v, &mut v);
        std::mem::swap(&mut self.state.explicit, &mut explicit);
        std::mem::swap(&mut self.state.tension, &mut tension);
        result
    }

    /// One step of the BDF of order `max_order` (lower while the history is shorter): the
    /// stages 1–8 of the module doc, in order, each timed.
    fn advance(&mut self, max_order: usize) -> Result<(), FiberError> {
        let order = max_order.min(self.state.x.levels.len());
        let (a0, a, b) = coefficients(order);
        let time = self.time();
        let clock = self.terms(time, Instant::now())?;
        let clock = self.extrapolate(max_order, (a, b), clock);
        let clock = self.solve_implicit(a0, max_order, time, clock)?;
        self.check_new_state(time + self.dt, clock)
    }

    /// Stages 1–4: the fields of X^n, V^n, the contact force and the tension T^n.
    fn terms(&mut self, time: f64, clock: Instant) -> Result<Instant, FiberError> {
        let (model, ops) = (&*self.model, &self.ops);
        let (f, timers) = (&mut self.fields, &mut self.timers);
        let (x, v) = (self.state.x.newest(), self.state.v.newest());
        f.derivatives(ops, x);
        model.velocity_derivatives(&ops.d[0], v, &mut f.vs);
        let clock = lap(&mut timers.derivatives, clock);

        f.flow(&*self.flow, x, time);
        let mut clock = lap(&mut timers.flow, clock);

        if let Some(c) = &mut self.contact {
            c.update_candidates(x, &self.s);
            clock = lap(&mut timers.contact_search, clock);
            c.step_forces(x, &ops.d[0], f);
            clock = lap(&mut timers.contact_forces, clock);
        }

        let solved = self.tension.solve(ops, model, f, v, self.penalty_rate);
        let clock = lap(&mut timers.tension, clock);
        solved.map_err(|e| {
            let cause = format!("tension operator singular at row {}", e.row);
            unstable(time, cause, &self.state.worst)
        })?;
        Ok(clock)
    }

    /// Stages 5–6: the explicit terms E^n into the history with T^n, then the extrapolations
    /// and BDF sums (`a`, `b`) over the histories of depth `depth`.
    fn extrapolate(&mut self, depth: usize, (a, b): (&[f64], &[f64]), clock: Instant) -> Instant {
        let (model, f, ex) = (&*self.model, &mut self.fields, &mut self.extrapolation);
        model.explicit_terms(f, self.state.v.newest(), &mut ex.e);
        // Explicit contact is extrapolated with the other explicit terms; implicit contact is
        // not: it enters stage 7 linearised about X^n.
        if f.contact {
            model.mobile_forces(&f.xs, &f.fc, &mut f.fc_mobile);
            if !self.numerics.implicit_contact {
                for (e, fc) in ex.e.iter_mut().zip(&f.fc_mobile) {
                    (0..3).for_each(|k| e[k] += fc[k]);
                }
            }
        }
        let s = &mut self.state;
        // E^n's buffer moves into the history; ex.e is overwritten with E* below.
        s.explicit.push_swap(&mut ex.e, depth);
        s.tension.push_from(&self.tension.tension, depth);
        ex.compute((a, b), &s.explicit, &s.tension, &s.x, &s.v, &self.ops.d[0]);
        lap(&mut self.timers.bending, clock)
    }

    /// Stage 7: the implicit solve for X^{n+1} (with leading BDF coefficient `a0`), the
    /// implicit-contact terms, and V^{n+1}; pushes both at history depth `depth`.
    fn solve_implicit(
        &mut self,
        a0: f64,
        depth: usize,
        time: f64,
        clock: Instant,
    ) -> Result<Instant, FiberError> {
        let (model, ops, f, ex) = (
            &*self.model,
            &self.ops,
            &self.fields,
            &mut self.extrapolation,
        );
        let (solve, timers, dt) = (&mut self.implicit, &mut self.timers, self.dt);
        let contact_rhs = (f.contact && self.numerics.implicit_contact).then_some(&f.fc_mobile[..]);
        let operator = (self.physics.rigidity, model.tension_weight());
        solve.assemble(ops, operator, model.bdf_weights(a0, dt), ex, contact_rhs);
        let mut clock = lap(&mut timers.bending, clock);

        let (response, x) = (model.force_response(), self.state.x.newest());
        if let (Some(c), true) = (&self.contact, contact_rhs.is_some()) {
            solve.linearise_contact(c, response, x, &f.xs);
            clock = lap(&mut timers.contact_forces, clock);
        }
        let solved = solve.solve();
        clock = lap(&mut timers.bending, clock);
        solved.map_err(|e| {
            let cause = format!("implicit operator singular at row {}", e.row);
            unstable(time, cause, &self.state.worst)
        })?;
        if let Some(c) = &self.contact {
            let v = &self.state.v.levels;
            let motion = Motion {
                x,
                v: &v[0],
                v_old: v.get(1).map(Vec::as_slice),
                dt,
            };
            let ok = solve.correct_contact(c, response, &f.xs, motion);
            clock = lap(&mut timers.contact_implicit, clock);
            if !ok {
                let cause = "contact capacitance matrix singular".into();
                return Err(unstable(time, cause, &self.state.worst));
            }
        }

        if let Some(p) = &mut self.projection {
            let op = Operator {
                c0: model.bdf_weights(a0, dt).c0,
                gamma: operator.0,
                tension_weight: operator.1,
                t_star: &ex.t_star,
                t_s: &ex.t_s,
            };
            let interior = solve.interior_rows();
            for _ in 0..self.numerics.constraint_corrections {
                let tension = &self.tension;
                if !p.correction_force(ops, &solve.x, op, tension, interior.clone()) {
                    break;
                }
                solve.respond(&mut p.force);
                for (x, d) in solve.x.iter_mut().zip(&p.force) {
                    (0..3).for_each(|k| x[k] += d[k]);
                }
            }
            clock = lap(&mut timers.tension, clock);
        }
        self.prev_x.copy_from_slice(x);
        for (v, (x, s)) in ex.sum_v.iter_mut().zip(solve.x.iter().zip(&ex.sum_x)) {
            *v = map3(|k| (a0 * x[k] - s[k]) / dt);
        }
        // The buffers move into the histories: the next step overwrites both (the assembly
        // writes every row of the right side, stage 6 the BDF sums) before reading them.
        self.state.x.push_swap(&mut solve.x, depth);
        self.state.v.push_swap(&mut ex.sum_v, depth);
        self.state.step += 1;
        Ok(lap(&mut timers.bending, clock))
    }

    /// Stage 8: the checks of X^{n+1} at `time`.
    fn check_new_state(&mut self, time: f64, clock: Instant) -> Result<(), FiberError> {
        let (x, contact) = (self.state.x.newest(), self.contact.as_ref());
        let at = (time, self.state.step);
        let checked = self
            .checks
            .health(&self.ops, x, contact, at, &mut self.state.worst);
        let clock = lap(&mut self.timers.checks, clock);
        let diagnostics = checked?;
        if let Some(c) = contact {
            let crossed = Checks::crossing(c, &self.prev_x, x, time, diagnostics);
            lap(&mut self.timers.crossings, clock);
            crossed?;
        }
        Ok(())
    }
}

/// A failed step at `time`, with the worst diagnostics so far.
fn unstable(time: f64, cause: String, worst: &Diagnostics) -> FiberError {
    FiberError::Unstable {
        time,
        cause,
        diagnostics: worst.clone(),
    }
}
