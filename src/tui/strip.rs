//! The speed-bifurcation strip's state: the Poincaré values of Y at each speed of a
//! grid, for the current parameters other than the speed, filled in as the strip
//! worker reports; a cursor on the grid; the generation that drops stale points.
//! The points are computed by the sweep's own warm-start chain (see
//! [`super::worker`]); a strip continued after a pause resumes it from the last
//! point done.

use super::worker::{strip_speeds, strip_top_rpm, StripJob, StripValue};
use bearing_core::config::Params;

#[derive(Debug, Clone)]
pub struct Strip {
    pub(super) speeds_rpm: Vec<f64>,
    /// `None`: not computed yet; `Some(Err)`: the point failed, and why.
    pub(super) points: Vec<Option<Result<StripValue, String>>>,
    pub(super) cursor: usize,
    pub(super) generation: u64,
    /// The parameters the points belong to, with the speed zeroed.
    basis: Params,
}

impl Strip {
    pub(super) fn new(params: &Params) -> Strip {
        let speeds_rpm = strip_speeds(strip_top_rpm(params.operating.speed_rpm));
        let mut s = Strip {
            points: vec![None; speeds_rpm.len()],
            speeds_rpm,
            cursor: 0,
            generation: 0,
            basis: basis(params),
        };
        s.cursor = s.nearest(params.operating.speed_rpm);
        s
    }

    /// Points done (computed or failed).
    pub fn done(&self) -> usize {
        self.points.iter().filter(|p| p.is_some()).count()
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    pub fn generation(&self) -> u64 {
        self.generation
    }

    pub fn speeds_rpm(&self) -> &[f64] {
        &self.speeds_rpm
    }

    /// One per speed: `None` not computed yet, `Some(Err)` failed and why.
    pub fn points(&self) -> &[Option<Result<StripValue, String>>] {
        &self.points
    }

    pub fn cursor_rpm(&self) -> f64 {
        self.speeds_rpm[self.cursor]
    }

    pub fn max_rpm(&self) -> f64 {
        self.speeds_rpm.last().copied().unwrap_or(0.0)
    }

    /// The grid point nearest `speed_rpm` (the lower one on a tie).
    pub(super) fn nearest(&self, speed_rpm: f64) -> usize {
        let mut best = 0;
        for (i, s) in self.speeds_rpm.iter().enumerate() {
            if (s - speed_rpm).abs() < (self.speeds_rpm[best] - speed_rpm).abs() {
                best = i;
            }
        }
        best
    }

    /// Move the cursor by `by` grid points, clamped to the grid.
    pub(super) fn move_cursor(&mut self, by: isize) {
        let n = self.speeds_rpm.len() as isize;
        self.cursor = (self.cursor as isize + by).clamp(0, n - 1) as usize;
    }

    /// Whether the points were computed for `params` (the speed aside) and the
    /// strip's range holds its speed.
    pub(super) fn belongs_to(&self, params: &Params) -> bool {
        basis(params) == self.basis && strip_top_rpm(params.operating.speed_rpm) == self.max_rpm()
    }

    /// Forget every point: they are for other parameters (or another speed range)
    /// now.
    pub(super) fn reset(&mut self, params: &Params) {
        self.generation += 1;
        self.basis = basis(params);
        let top = strip_top_rpm(params.operating.speed_rpm);
        if top != self.max_rpm() {
            self.speeds_rpm = strip_speeds(top);
        }
        self.points = vec![None; self.speeds_rpm.len()];
        self.cursor = self.nearest(params.operating.speed_rpm);
    }

    /// The job that computes the points still missing, from the first missing one,
    /// warm-started from the hand-over of the point before it when that one is
    /// done; `None` when the strip is complete. Bumps the generation.
    pub(super) fn next_job(&mut self, params: &Params) -> Option<StripJob> {
        let start = self.points.iter().position(Option::is_none)?;
        self.generation += 1;
        let warm = start
            .checked_sub(1)
            .and_then(|i| self.points[i].as_ref())
            .and_then(|p| p.as_ref().ok())
            .map(|p| p.handover);
        Some(StripJob {
            generation: self.generation,
            params: params.clone(),
            speeds_rpm: self.speeds_rpm.clone(),
            start,
            warm,
        })
    }

    /// Take a worker's point; `false` if it is stale (another generation) or off
    /// the grid.
    pub(super) fn take(
        &mut self,
        generation: u64,
        index: usize,
        result: Result<StripValue, String>,
    ) -> bool {
        if generation != self.generation || index >= self.points.len() {
            return false;
        }
        self.points[index] = Some(result);
        true
    }
}

/// `p` with the speed zeroed: what the strip's points depend on.
fn basis(p: &Params) -> Params {
    let mut b = p.clone();
    b.operating.speed_rpm = 0.0;
    b
}
