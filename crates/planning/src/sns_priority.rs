//! The task-priority resolver under joint-rate bounds: saturation in the
//! null space (Flacco, De Luca and Khatib, IROS 2012) level by level.
//!
//! The whole stack is solved first; when every rate is within its bounds
//! that is the answer, unchanged. Otherwise the levels are taken in
//! priority order. At level `k` the rate is `q̇ = s a + b`: `a` the share of
//! level `k`'s task rate, `b` the share of the levels above (at their
//! scales) and of the joints held at a bound. While some joint leaves its
//! bounds, the one that bounds the task scaling most tightly is held at the
//! bound it runs into (its column leaves every task) and the stack is solved
//! again, as long as the joints left free are at least as many as the rows
//! of the levels so far. A level that cannot be met in full with the joints left keeps the
//! largest scale `s ∈ [0, 1]` found, and the levels below it are not
//! solved (the joints they would move are at their bounds).

use crate::error::{PlanningError, check_finite};
use crate::{TaskPriority, TaskPrioritySettings, TaskRows};

/// What a [`SnsPriority::solve`] did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SnsPriorityReport {
    /// Levels met in full (scale 1), counted from the top.
    pub levels_met: usize,
    /// The scale of the first level not met in full (1 when all were).
    pub scale: f64,
    /// Joints held at a bound.
    pub saturated: usize,
    /// Stack solves made (1 when no bound was reached).
    pub solves: usize,
}

/// A [`TaskPriority`] resolver that keeps every joint rate within
/// `[lower_i, upper_i]`; solving allocates nothing.
///
/// ```
/// use manip_planning::{SnsPriority, TaskPrioritySettings, TaskRows};
/// // Two joints, one task q̇₀ + q̇₁ = 2; joint 0 may move at most 0.5.
/// let mut task = TaskRows::new(1, 2);
/// task.jacobian[(0, 0)] = 1.0;
/// task.jacobian[(0, 1)] = 1.0;
/// task.rate[0] = 2.0;
/// let mut sns = SnsPriority::new(2, &[1], TaskPrioritySettings::default())?;
/// let report = sns.solve(&[task], &[-0.5, -5.0], &[0.5, 5.0])?;
/// let qdot = sns.rates();
/// assert_eq!(qdot[0], 0.5);
/// assert!((qdot[1] - 1.5).abs() < 1e-15 && report.scale == 1.0);
/// # Ok::<(), manip_planning::PlanningError>(())
/// ```
#[derive(Debug, Clone)]
pub struct SnsPriority {
    n: usize,
    level_rows: Vec<usize>,
    resolver: TaskPriority,
    /// The tasks with the held joints' columns zeroed and the rates of the
    /// current solve.
    work: Vec<TaskRows>,
    free: Vec<bool>,
    held: Vec<f64>,
    best_free: Vec<bool>,
    best_held: Vec<f64>,
    scales: Vec<f64>,
    /// The levels' ranks in the plain solve.
    ranks: Vec<usize>,
    a: Vec<f64>,
    b: Vec<f64>,
    /// The rates of the levels above the one being solved.
    entry: Vec<f64>,
    qdot: Vec<f64>,
}

impl SnsPriority {
    /// A resolver for levels of `rows` rows on `n` joints.
    ///
    /// # Errors
    /// As [`TaskPriority::new`].
    pub fn new(
        n: usize,
        rows: &[usize],
        settings: TaskPrioritySettings,
    ) -> Result<SnsPriority, PlanningError> {
        let resolver = TaskPriority::new(n, rows, settings)?;
        Ok(SnsPriority {
            n,
            level_rows: rows.to_vec(),
            resolver,
            work: rows.iter().map(|&m| TaskRows::new(m, n)).collect(),
            free: vec![true; n],
            held: vec![0.0; n],
            best_free: vec![true; n],
            best_held: vec![0.0; n],
            scales: vec![1.0; rows.len()],
            ranks: vec![0; rows.len()],
            a: vec![0.0; n],
            b: vec![0.0; n],
            entry: vec![0.0; n],
            qdot: vec![0.0; n],
        })
    }

    /// The rates of the last solve.
    pub fn rates(&self) -> &[f64] {
        &self.qdot
    }

    /// The scale of each level in the last solve (0 for a level not
    /// solved).
    pub fn scales(&self) -> &[f64] {
        &self.scales
    }

    /// The plain resolver (its level reports are those of its last solve).
    pub fn resolver(&self) -> &TaskPriority {
        &self.resolver
    }

    /// Resolves `tasks` (one per level, in priority order) with every rate
    /// in `[lower_i, upper_i]`. When the plain solution is within the bounds
    /// it is returned as [`TaskPriority::solve`] gives it, bit for bit.
    ///
    /// # Errors
    /// [`PlanningError::WrongLength`] for tasks or bounds of the wrong
    /// shape, [`PlanningError::NotFinite`] for non-finite values,
    /// [`PlanningError::InvalidSetting`] for a lower bound above its upper.
    pub fn solve(
        &mut self,
        tasks: &[TaskRows],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<SnsPriorityReport, PlanningError> {
        self.check(tasks, lower, upper)?;
        let n = self.n;
        let levels = tasks.len();
        let mut report = SnsPriorityReport {
            levels_met: levels,
            scale: 1.0,
            saturated: 0,
            solves: 1,
        };
        self.qdot.copy_from_slice(self.resolver.solve(tasks));
        self.scales.fill(1.0);
        for (l, rank) in self.ranks.iter_mut().enumerate().take(levels) {
            *rank = self.resolver.report(l).inverse.rank;
        }
        if crate::sns::within(&self.qdot, lower, upper) {
            return Ok(report);
        }
        self.free.fill(true);
        self.held.fill(0.0);
        self.scales.fill(0.0);
        for (w, t) in self.work.iter_mut().zip(tasks) {
            w.jacobian.copy_from(&t.jacobian);
        }
        for k in 0..levels {
            // Below the top, the levels above as they are (scale 0 for this
            // one) are within the bounds: the fallback.
            let mut best_scale = if k == 0 { -1.0 } else { 0.0 };
            self.best_free.copy_from_slice(&self.free);
            self.best_held.copy_from_slice(&self.held);
            self.entry.copy_from_slice(&self.qdot);
            loop {
                self.split(tasks, k);
                report.solves += 2;
                // A held joint that costs a level above (or this one) rank
                // is taken back: the level then keeps its best scale.
                let lost = self.free.iter().any(|f| !*f)
                    && (0..=k).any(|l| self.resolver.report(l).inverse.rank < self.ranks[l]);
                if !lost {
                    for i in 0..n {
                        self.qdot[i] = self.a[i] + self.b[i];
                    }
                    if crate::sns::within(&self.qdot, lower, upper) {
                        self.scales[k] = 1.0;
                        break;
                    }
                }
                let (scale, critical) = if lost {
                    (-1.0, None)
                } else {
                    crate::sns::scaling(&self.free, &self.a, &self.b, lower, upper)
                };
                if scale > best_scale {
                    best_scale = scale;
                    self.best_free.copy_from_slice(&self.free);
                    self.best_held.copy_from_slice(&self.held);
                }
                // Holding a joint must leave as many free joints as the
                // levels so far have rows, or they could not all be met.
                let needed: usize = self.level_rows[..=k].iter().sum();
                let free = self.free.iter().filter(|f| **f).count();
                let Some(j) = critical.filter(|_| free > needed) else {
                    // Nothing more to hold: the level at its best scale,
                    // or not at all (the levels above as they were).
                    self.free.copy_from_slice(&self.best_free);
                    self.held.copy_from_slice(&self.best_held);
                    if k > 0 && best_scale <= 0.0 {
                        self.qdot.copy_from_slice(&self.entry);
                        self.scales[k] = 0.0;
                        break;
                    }
                    self.zero_held_columns(tasks);
                    self.split(tasks, k);
                    report.solves += 2;
                    let s = best_scale.max(0.0);
                    for i in 0..n {
                        self.qdot[i] = s * self.a[i] + self.b[i];
                    }
                    self.scales[k] = s;
                    break;
                };
                self.free[j] = false;
                self.held[j] = self.qdot[j].clamp(lower[j], upper[j]);
                self.zero_held_columns(tasks);
            }
            if self.scales[k] < 1.0 {
                report.levels_met = k;
                report.scale = self.scales[k];
                break;
            }
        }
        // Rounding aside, the rates are within their bounds already.
        for i in 0..n {
            self.qdot[i] = self.qdot[i].clamp(lower[i], upper[i]);
        }
        report.saturated = self.free.iter().filter(|f| !**f).count();
        Ok(report)
    }

    fn check(&self, tasks: &[TaskRows], lower: &[f64], upper: &[f64]) -> Result<(), PlanningError> {
        let n = self.n;
        if tasks.len() > self.level_rows.len() {
            return Err(PlanningError::WrongLength {
                what: "SNS levels (at most the resolver's)",
                expected: self.level_rows.len(),
                got: tasks.len(),
            });
        }
        for (t, &m) in tasks.iter().zip(&self.level_rows) {
            if t.rows() != m || t.dof() != n {
                return Err(PlanningError::WrongLength {
                    what: "SNS task rows (rows × dof of its level)",
                    expected: m * n,
                    got: t.rows() * t.dof(),
                });
            }
            check_finite("task Jacobian", t.jacobian.as_slice())?;
            check_finite("task rate", t.rate.as_slice())?;
        }
        for (what, bounds) in [("lower rates", lower), ("upper rates", upper)] {
            if bounds.len() != n {
                return Err(PlanningError::WrongLength {
                    what,
                    expected: n,
                    got: bounds.len(),
                });
            }
            if let Some(index) = bounds.iter().position(|v| v.is_nan()) {
                return Err(PlanningError::NotFinite {
                    what,
                    index,
                    value: bounds[index],
                });
            }
        }
        if let Some(i) = (0..n).find(|&i| lower[i] > upper[i]) {
            return Err(PlanningError::InvalidSetting {
                name: "lower rates",
                value: lower[i],
                reason: "a joint's lower rate bound is above its upper",
            });
        }
        Ok(())
    }

    fn zero_held_columns(&mut self, tasks: &[TaskRows]) {
        for (w, t) in self.work.iter_mut().zip(tasks) {
            for j in 0..self.n {
                let keep = self.free[j];
                for r in 0..t.rows() {
                    w.jacobian[(r, j)] = if keep { t.jacobian[(r, j)] } else { 0.0 };
                }
            }
        }
    }

    /// `a`: level `k`'s share of the rate; `b`: the levels above at their
    /// scales and the held joints.
    fn split(&mut self, tasks: &[TaskRows], k: usize) {
        let n = self.n;
        for (l, (w, t)) in self.work.iter_mut().zip(tasks).enumerate().take(k + 1) {
            for r in 0..t.rows() {
                let held: f64 = (0..n).map(|j| t.jacobian[(r, j)] * self.held[j]).sum();
                let own = if l < k {
                    self.scales[l] * t.rate[r]
                } else {
                    0.0
                };
                w.rate[r] = own - held;
            }
        }
        let b = self.resolver.solve(&self.work[..=k]);
        for i in 0..n {
            self.b[i] = b[i] + self.held[i];
        }
        for w in &mut self.work[..k] {
            w.rate.fill(0.0);
        }
        self.work[k].rate.copy_from(&tasks[k].rate);
        // Same Jacobians, other rates: the inverses of the solve above.
        if let Some(a) = self.resolver.resolve_rates(&self.work[..=k]) {
            self.a.copy_from_slice(a);
        } else {
            self.a
                .copy_from_slice(self.resolver.solve(&self.work[..=k]));
        }
    }
}
