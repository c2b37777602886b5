//! The tight-knot transition of Favier Fig. 6b, kept while a realization runs: every
//! `analysis.transition_interval` turnover times one analysed sample becomes a frame, and the
//! three successive frames that end at the smallest located knot seen at a frame are kept.
//! Only the last three frames and the best three are held (six conformations), and the state
//! goes into checkpoints, so that a resumed run keeps the same frames as an uninterrupted one.

use crate::record::Snapshot;
use engine::stats::SampleKnot;
use serde::{Deserialize, Serialize};

/// Frames in a transition.
pub const FRAMES: usize = 3;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TransitionCapture {
    /// Turnover times between frames.
    pub interval: f64,
    /// The sample at or after this time becomes the next frame (`None` before the first).
    pub next: Option<f64>,
    /// The latest frames, oldest first (at most [`FRAMES`]).
    pub frames: Vec<Snapshot>,
    /// The best transition so far and the size of its last frame's knot.
    pub best: Vec<Snapshot>,
    pub best_size: Option<f64>,
}

impl TransitionCapture {
    pub fn new(interval: f64) -> Self {
        Self {
            interval,
            next: None,
            frames: Vec::new(),
            best: Vec::new(),
            best_size: None,
        }
    }

    /// One analysed sample, in time order: `portion` is its located knotted portion
    /// `(start, end, arc length)`. `eps` is the tolerance on times (the clock carries rounding).
    pub fn offer(
        &mut self,
        time: f64,
        positions: &[[f64; 3]],
        knot: &SampleKnot,
        portion: Option<(usize, usize, f64)>,
        eps: f64,
    ) {
        if self.next.is_some_and(|next| time < next - eps) {
            return;
        }
        // From the frame's own time, so that a gap in the samples does not crowd the frames.
        self.next = Some(time + self.interval);
        let (start, end) = portion.map_or((-1, -1), |(s, e, _)| (s as i64, e as i64));
        if self.frames.len() == FRAMES {
            self.frames.remove(0);
        }
        self.frames.push(Snapshot {
            time,
            knot: Some(knot.clone()),
            start,
            end,
            positions: positions.to_vec(),
        });
        // Strictly smaller: of equal sizes the earliest transition stays.
        if let Some((_, _, size)) = portion {
            if self.frames.len() == FRAMES && self.best_size.is_none_or(|b| size < b) {
                self.best = self.frames.clone();
                self.best_size = Some(size);
            }
        }
    }

    /// The kept transition (empty when no located knot was framed after two frames).
    pub fn into_frames(self) -> Vec<Snapshot> {
        self.best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trefoil() -> SampleKnot {
        SampleKnot::Knot("3_1".parse().unwrap())
    }

    fn unknot() -> SampleKnot {
        SampleKnot::Knot(engine::knot::KnotName::Unknot)
    }

    /// One sample at `t`: a located trefoil of size `size` where `Some`, else the unknot.
    fn offer_at(capture: &mut TransitionCapture, t: f64, size: Option<f64>) {
        let portion = size.map(|s| (2, 9, s));
        let knot = if portion.is_some() {
            trefoil()
        } else {
            unknot()
        };
        capture.offer(t, &[[t, 0.0, 0.0]; 4], &knot, portion, 1e-9);
    }

    /// Samples every 0.25 turnover times up to `until`; returns the times that became frames.
    fn run(
        capture: &mut TransitionCapture,
        until: f64,
        size: &dyn Fn(f64) -> Option<f64>,
    ) -> Vec<f64> {
        let mut t: f64 = 0.0;
        let mut times = Vec::new();
        while t <= until {
            let before = capture.frames.last().map(|f| f.time);
            offer_at(capture, t, size(t));
            if capture.frames.last().map(|f| f.time) != before {
                times.push(t);
            }
            t += 0.25;
        }
        times
    }

    #[test]
    fn frames_are_an_interval_apart_and_end_at_the_tightest_framed_knot() {
        let mut c = TransitionCapture::new(10.0);
        // A knot from t = 15 on, tightening until t = 42, then loosening.
        let size = |t: f64| (t >= 15.0).then(|| 1.0 + (t - 42.0).abs() / 10.0);
        let framed = run(&mut c, 80.0, &size);
        assert_eq!(
            framed,
            [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0]
        );
        let best: Vec<f64> = c.clone().into_frames().iter().map(|f| f.time).collect();
        // The tightest knot at a frame is at t = 40 (size 1.2), not 42 (between frames).
        assert_eq!(best, [20.0, 30.0, 40.0]);
        assert!(
            (c.best_size.unwrap() - 1.2).abs() < 1e-12,
            "{:?}",
            c.best_size
        );
        let frames = c.into_frames();
        assert_eq!(frames[2].start, 2);
        assert_eq!(frames[2].knot, Some(trefoil()));
        assert_eq!(frames[2].positions, vec![[40.0, 0.0, 0.0]; 4]);
    }

    #[test]
    fn no_transition_without_a_located_knot_after_two_frames() {
        let mut c = TransitionCapture::new(10.0);
        // Knotted at the first two frames only: no two frames precede it.
        run(&mut c, 35.0, &|t| (t < 12.0).then_some(0.5));
        assert!(c.into_frames().is_empty());
        let mut c = TransitionCapture::new(10.0);
        run(&mut c, 50.0, &|_| None);
        assert!(c.into_frames().is_empty());
    }

    #[test]
    fn a_resumed_capture_keeps_the_same_frames() {
        let size = |t: f64| (t >= 5.0).then(|| 3.0 - (t / 30.0).min(2.0));
        let mut whole = TransitionCapture::new(7.5);
        run(&mut whole, 60.0, &size);
        // Through JSON half-way (between two frames), as a checkpoint carries it.
        let mut first = TransitionCapture::new(7.5);
        let mut t: f64 = 0.0;
        let mut resumed: Option<TransitionCapture> = None;
        while t <= 60.0 {
            if (t - 31.0).abs() < 1e-9 {
                let text = serde_json::to_string(&first).unwrap();
                resumed = Some(serde_json::from_str(&text).unwrap());
            }
            offer_at(resumed.as_mut().unwrap_or(&mut first), t, size(t));
            t += 0.25;
        }
        assert!(!whole.best.is_empty());
        assert_eq!(resumed.unwrap(), whole);
    }
}
