//! Joint-rate limits without a QP: the saturation-in-the-null-space
//! algorithm (Flacco, De Luca and Khatib, "Prioritized multi-task motion
//! control of redundant robots under hard joint constraints", IROS 2012),
//! for one task with task scaling.
//!
//! `q̇ = J⁺ ẋ` may ask a joint for more than its limit. SNS then takes the
//! most critical joint out of the task (its column of `J` zeroed), holds
//! it at its limit, and solves again with the others; if the task cannot be
//! met at all it is scaled down (`J q̇ = s ẋ`, `0 < s ≤ 1`, the largest `s`
//! found), keeping its direction.

use crate::error::{PlanningError, check_finite};
use crate::pseudo_inverse::{
    DEFAULT_RANK_TOLERANCES, InverseMethod, InverseScratch, pseudo_inverse,
};

/// What an SNS solve did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SnsReport {
    /// The task scaling `s`: 1 when the task is met in full.
    pub scale: f64,
    /// Joints held at a limit.
    pub saturated: usize,
    /// Pseudo-inverses computed.
    pub iterations: usize,
}

/// Buffers of [`SnsSolver::solve`] for tasks of up to `max_rows` rows on `n`
/// joints; solving allocates nothing.
#[derive(Debug, Clone)]
pub struct SnsSolver {
    n: usize,
    max_rows: usize,
    method: InverseMethod,
    scratch: InverseScratch,
    /// `(J W)ᵀ`, n × m column-major.
    jw_t: Vec<f64>,
    /// `(J W)⁺`, n × m column-major.
    pinv: Vec<f64>,
    free: Vec<bool>,
    held: Vec<f64>,
    best_free: Vec<bool>,
    best_held: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    rows: Vec<f64>,
    qdot: Vec<f64>,
}

impl SnsSolver {
    /// A solver for `n` joints and tasks of up to `max_rows` rows, inverting
    /// with `method` (a damped method keeps the rates bounded near
    /// singularities).
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] for bad `method` parameters.
    pub fn new(
        n: usize,
        max_rows: usize,
        method: InverseMethod,
    ) -> Result<SnsSolver, PlanningError> {
        method.validate()?;
        Ok(SnsSolver {
            n,
            max_rows,
            method,
            scratch: InverseScratch::new(n, max_rows),
            jw_t: vec![0.0; n * max_rows],
            pinv: vec![0.0; n * max_rows],
            free: vec![true; n],
            held: vec![0.0; n],
            best_free: vec![true; n],
            best_held: vec![0.0; n],
            a: vec![0.0; n],
            b: vec![0.0; n],
            rows: vec![0.0; max_rows],
            qdot: vec![0.0; n],
        })
    }

    /// The joint rates of the last solve.
    pub fn rates(&self) -> &[f64] {
        &self.qdot
    }

    /// `q̇` for the task `J q̇ = ẋ` (`jacobian` row-major `m × n`) with every
    /// rate in `[lower_i, upper_i]` (each range containing 0).
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] for wrong lengths, more rows than
    /// the solver was made for, non-finite values, or a rate range that does
    /// not contain 0.
    pub fn solve(
        &mut self,
        jacobian: &[f64],
        xdot: &[f64],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<SnsReport, PlanningError> {
        let (n, m) = (self.n, xdot.len());
        self.check(jacobian, xdot, lower, upper)?;
        self.free.fill(true);
        self.held.fill(0.0);
        let mut best_scale = 0.0;
        let mut report = SnsReport::default();
        loop {
            let rank = self.invert(jacobian, m);
            report.iterations += 1;
            self.directions(jacobian, xdot, m);
            for i in 0..n {
                self.qdot[i] = self.a[i] + self.b[i];
            }
            if self.within(lower, upper) {
                report.scale = 1.0;
                break;
            }
            let (scale, critical) = self.scaling(lower, upper);
            if scale > best_scale {
                best_scale = scale;
                self.best_free.copy_from_slice(&self.free);
                self.best_held.copy_from_slice(&self.held);
            }
            let Some(j) = critical else {
                break;
            };
            // Hold the most critical joint at the limit it runs into.
            self.free[j] = false;
            self.held[j] = self.qdot[j].clamp(lower[j], upper[j]);
            let free_left = self.free.iter().filter(|f| **f).count();
            if free_left < rank.min(m) || free_left == 0 {
                // The task cannot be met with the joints left: the best
                // scaled solution found.
                self.free.copy_from_slice(&self.best_free);
                self.held.copy_from_slice(&self.best_held);
                self.invert(jacobian, m);
                report.iterations += 1;
                self.directions(jacobian, xdot, m);
                for i in 0..n {
                    self.qdot[i] = best_scale * self.a[i] + self.b[i];
                }
                report.scale = best_scale;
                break;
            }
        }
        report.saturated = self.free.iter().filter(|f| !**f).count();
        Ok(report)
    }

    fn check(
        &self,
        jacobian: &[f64],
        xdot: &[f64],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<(), PlanningError> {
        let (n, m) = (self.n, xdot.len());
        if m > self.max_rows {
            return Err(PlanningError::WrongLength {
                what: "task rows (at most the solver's)",
                expected: self.max_rows,
                got: m,
            });
        }
        for (what, len, expected) in [
            ("jacobian", jacobian.len(), m * n),
            ("lower rates", lower.len(), n),
            ("upper rates", upper.len(), n),
        ] {
            if len != expected {
                return Err(PlanningError::WrongLength {
                    what,
                    expected,
                    got: len,
                });
            }
        }
        check_finite("jacobian", jacobian)?;
        check_finite("task rate", xdot)?;
        check_finite("lower rates", lower)?;
        check_finite("upper rates", upper)?;
        for i in 0..n {
            for (name, value, ok) in [
                ("lower rates", lower[i], lower[i] <= 0.0),
                ("upper rates", upper[i], upper[i] >= 0.0),
            ] {
                if !ok {
                    return Err(PlanningError::InvalidSetting {
                        name,
                        value,
                        reason: "a joint's rate range must contain 0",
                    });
                }
            }
        }
        Ok(())
    }

    /// `(J W)⁺` into `pinv`; returns the rank of `J W`.
    fn invert(&mut self, jacobian: &[f64], m: usize) -> usize {
        let n = self.n;
        let jw_t = &mut self.jw_t[..n * m];
        for r in 0..m {
            for i in 0..n {
                jw_t[i + r * n] = if self.free[i] {
                    jacobian[r * n + i]
                } else {
                    0.0
                };
            }
        }
        let report = pseudo_inverse(
            self.method,
            jw_t,
            m,
            DEFAULT_RANK_TOLERANCES,
            &mut self.scratch,
            &mut self.pinv[..n * m],
        );
        report.rank
    }

    /// `a = (J W)⁺ ẋ` and `b = q̇_N − (J W)⁺ J q̇_N` (the held joints' share).
    fn directions(&mut self, jacobian: &[f64], xdot: &[f64], m: usize) {
        let n = self.n;
        for r in 0..m {
            self.rows[r] = (0..n).map(|i| jacobian[r * n + i] * self.held[i]).sum();
        }
        for i in 0..n {
            let mut a = 0.0;
            let mut held = 0.0;
            for r in 0..m {
                let p = self.pinv[i + r * n];
                a += p * xdot[r];
                held += p * self.rows[r];
            }
            self.a[i] = a;
            self.b[i] = self.held[i] - held;
        }
    }

    fn within(&self, lower: &[f64], upper: &[f64]) -> bool {
        within(&self.qdot, lower, upper)
    }

    fn scaling(&self, lower: &[f64], upper: &[f64]) -> (f64, Option<usize>) {
        scaling(&self.free, &self.a, &self.b, lower, upper)
    }
}

/// Whether every rate is within its bounds, to rounding (`1e-12` of the
/// larger finite bound).
pub(crate) fn within(qdot: &[f64], lower: &[f64], upper: &[f64]) -> bool {
    qdot.iter()
        .zip(lower.iter().zip(upper))
        .all(|(v, (lo, hi))| {
            let size = [*lo, *hi]
                .iter()
                .filter(|x| x.is_finite())
                .fold(0.0f64, |m, x| m.max(x.abs()));
            let slack = 1e-12 * (1.0 + size);
            *v >= lo - slack && *v <= hi + slack
        })
}

/// The largest `s ≤ 1` with `s a + b` within the bounds for the free
/// joints, and the free joint that bounds it; when no `s` in `[0, 1]` fits,
/// 0 and the joint the others push out.
pub(crate) fn scaling(
    free: &[bool],
    a: &[f64],
    b: &[f64],
    lower: &[f64],
    upper: &[f64],
) -> (f64, Option<usize>) {
    let (mut smax, mut smin, mut critical) = (f64::INFINITY, f64::NEG_INFINITY, None);
    let mut pushed = None;
    for i in 0..free.len() {
        if !free[i] {
            continue;
        }
        let (ai, bi) = (a[i], b[i]);
        if ai.abs() < 1e-14 {
            if !(lower[i]..=upper[i]).contains(&bi) {
                // Pushed out by the others alone: hold it first.
                return (0.0, Some(i));
            }
            continue;
        }
        let (mut lo, mut hi) = ((lower[i] - bi) / ai, (upper[i] - bi) / ai);
        if ai < 0.0 {
            std::mem::swap(&mut lo, &mut hi);
        }
        if hi < smax {
            smax = hi;
            critical = Some(i);
        }
        if lo > smin {
            smin = lo;
            pushed = Some(i);
        }
    }
    if smin > smax.min(1.0) {
        // No scale in [0, 1] keeps it within: the joint the others push
        // out is held first.
        return (0.0, pushed);
    }
    if smax < 0.0 {
        return (0.0, critical);
    }
    (smax.min(1.0), critical)
}
