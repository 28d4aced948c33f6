//! Desired trajectories for tracking.

/// A rest-to-rest quintic from `start` to `end` in `duration` seconds, then
/// held: `σ = 10x³ − 15x⁴ + 6x⁵`, `x = clamp(t/T, 0, 1)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Quintic {
    /// Start (rad).
    pub start: Vec<f64>,
    /// End (rad).
    pub end: Vec<f64>,
    /// Move time (s), > 0.
    pub duration: f64,
}

impl Quintic {
    /// Writes `(q_d, q̇_d, q̈_d)` at time `t`.
    ///
    /// # Panics
    /// If the slices do not all have the length of `start`.
    pub fn sample(&self, t: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let x = (t / self.duration).clamp(0.0, 1.0);
        let (x2, x3) = (x * x, x * x * x);
        let sigma = 10.0 * x3 - 15.0 * x3 * x + 6.0 * x3 * x2;
        let d_sigma = (30.0 * x2 - 60.0 * x3 + 30.0 * x2 * x2) / self.duration;
        let dd_sigma = (60.0 * x - 180.0 * x2 + 120.0 * x3) / (self.duration * self.duration);
        for i in 0..self.start.len() {
            let delta = self.end[i] - self.start[i];
            q[i] = self.start[i] + delta * sigma;
            dq[i] = delta * d_sigma;
            ddq[i] = delta * dd_sigma;
        }
    }
}
