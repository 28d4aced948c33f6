//! A desired trajectory known at evenly spaced samples (a planner's output).

use crate::ControlError;

/// A desired trajectory given at samples `t_k = k · period`: between two
/// samples `q`, `q̇` and `q̈` are interpolated linearly in time; from the last
/// sample on, the trajectory holds its last `q` with zero rates.
///
/// This is how a controller running faster than its planner follows the
/// plan (`desired = "plan"` in the scenario files).
///
/// # Examples
/// ```
/// use manip_control::SampledTrajectory;
/// let mut plan = SampledTrajectory::new(1, 0.01)?;
/// plan.push(&[0.0], &[1.0], &[0.0])?;
/// plan.push(&[0.01], &[1.0], &[0.0])?;
/// let (mut q, mut dq, mut ddq) = ([0.0], [0.0], [0.0]);
/// plan.sample(0.005, &mut q, &mut dq, &mut ddq);
/// assert!((q[0] - 0.005).abs() < 1e-15 && dq[0] == 1.0);
/// plan.sample(0.5, &mut q, &mut dq, &mut ddq); // after the end: held
/// assert_eq!((q[0], dq[0]), (0.01, 0.0));
/// # Ok::<(), manip_control::ControlError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SampledTrajectory {
    dof: usize,
    period: f64,
    /// Row-major: `q`, `q̇`, `q̈` of each sample.
    values: Vec<f64>,
}

impl SampledTrajectory {
    /// An empty trajectory of `dof` coordinates sampled every `period` s.
    ///
    /// # Errors
    /// [`ControlError::InvalidSetting`] for a period that is not finite and
    /// positive.
    pub fn new(dof: usize, period: f64) -> Result<SampledTrajectory, ControlError> {
        if !(period.is_finite() && period > 0.0) {
            return Err(ControlError::InvalidSetting {
                name: "period",
                value: period,
                reason: "must be finite and > 0",
            });
        }
        Ok(SampledTrajectory {
            dof,
            period,
            values: Vec::new(),
        })
    }

    /// Appends the next sample.
    ///
    /// # Errors
    /// [`ControlError::WrongLength`] for a slice that does not have `dof`
    /// entries, [`ControlError::NotFinite`] for a non-finite entry.
    pub fn push(&mut self, q: &[f64], dq: &[f64], ddq: &[f64]) -> Result<(), ControlError> {
        for (name, v) in [("q", q), ("dq", dq), ("ddq", ddq)] {
            crate::error::check_vector(name, v, self.dof)?;
        }
        self.values.extend_from_slice(q);
        self.values.extend_from_slice(dq);
        self.values.extend_from_slice(ddq);
        Ok(())
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The time between samples (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        if self.dof == 0 {
            0
        } else {
            self.values.len() / (3 * self.dof)
        }
    }

    /// Whether no sample was pushed.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Writes `(q_d, q̇_d, q̈_d)` at time `t ≥ 0` (s). (A negative `t`
    /// extends the first interval backwards.)
    ///
    /// # Panics
    /// If no sample was pushed, or a slice does not have `dof` entries.
    pub fn sample(&self, t: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let n = self.dof;
        let rows = self.len();
        assert!(rows > 0, "sampling an empty trajectory");
        let row = |k: usize| &self.values[3 * n * k..3 * n * (k + 1)];
        let x = t / self.period;
        let k = (x.floor().max(0.0) as usize).min(rows - 1);
        if k + 1 >= rows {
            q.copy_from_slice(&row(rows - 1)[..n]);
            dq.fill(0.0);
            ddq.fill(0.0);
            return;
        }
        SampledTrajectory::blend(row(k), row(k + 1), x - k as f64, q, dq, ddq);
    }

    /// The sample a fraction `w` of the way from sample `a` to sample `b`
    /// (each `q`, `q̇`, `q̈` in a row of `3·dof` values), as
    /// [`sample`](Self::sample) computes it between two samples: for a
    /// caller that keeps only the two samples around `t` (a plan read back
    /// from a file as time goes on).
    ///
    /// # Panics
    /// If `a` or `b` is not `3·q.len()` long, or `dq`, `ddq` not as long
    /// as `q`.
    pub fn blend(a: &[f64], b: &[f64], w: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let n = q.len();
        assert!(
            a.len() == 3 * n && b.len() == 3 * n && dq.len() == n && ddq.len() == n,
            "blend: rows of 3·{n} values and outputs of {n}"
        );
        for i in 0..n {
            q[i] = a[i] + w * (b[i] - a[i]);
            dq[i] = a[n + i] + w * (b[n + i] - a[n + i]);
            ddq[i] = a[2 * n + i] + w * (b[2 * n + i] - a[2 * n + i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::SampledTrajectory;
    use crate::ControlError;

    fn two_samples() -> SampledTrajectory {
        let mut plan = SampledTrajectory::new(2, 0.1).unwrap();
        plan.push(&[0.0, 1.0], &[1.0, -1.0], &[2.0, 0.0]).unwrap();
        plan.push(&[0.1, 0.9], &[3.0, -1.0], &[4.0, 2.0]).unwrap();
        plan
    }

    #[test]
    fn interpolates_each_quantity_linearly_between_samples() {
        let plan = two_samples();
        assert_eq!((plan.len(), plan.dof(), plan.period()), (2, 2, 0.1));
        let (mut q, mut dq, mut ddq) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        plan.sample(0.025, &mut q, &mut dq, &mut ddq);
        // w = 0.25 (up to the rounding of 0.025 / 0.1).
        let w = 0.025 / 0.1;
        assert_eq!(q, [w * 0.1, 1.0 + w * (0.9 - 1.0)]);
        assert_eq!(dq, [1.0 + w * 2.0, -1.0]);
        assert_eq!(ddq, [2.0 + w * 2.0, w * 2.0]);
        plan.sample(0.0, &mut q, &mut dq, &mut ddq);
        assert_eq!((q, dq, ddq), ([0.0, 1.0], [1.0, -1.0], [2.0, 0.0]));
    }

    #[test]
    fn holds_the_last_position_at_rest_from_the_last_sample_on() {
        let plan = two_samples();
        let (mut q, mut dq, mut ddq) = ([9.0; 2], [9.0; 2], [9.0; 2]);
        for t in [0.1, 0.15, 1e6] {
            plan.sample(t, &mut q, &mut dq, &mut ddq);
            assert_eq!((q, dq, ddq), ([0.1, 0.9], [0.0; 2], [0.0; 2]), "t = {t}");
        }
    }

    #[test]
    fn bad_periods_and_samples_are_errors() {
        for period in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                SampledTrajectory::new(2, period),
                Err(ControlError::InvalidSetting { name: "period", .. })
            ));
        }
        let mut plan = SampledTrajectory::new(2, 0.1).unwrap();
        assert_eq!(
            plan.push(&[0.0], &[0.0; 2], &[0.0; 2]),
            Err(ControlError::WrongLength {
                name: "q",
                expected: 2,
                got: 1
            })
        );
        assert!(matches!(
            plan.push(&[0.0; 2], &[f64::NAN, 0.0], &[0.0; 2]),
            Err(ControlError::NotFinite {
                what: "dq",
                index: 0,
                ..
            })
        ));
        assert!(plan.is_empty(), "a refused sample is not kept");
    }
}
