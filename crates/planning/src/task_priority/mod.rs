//! The recursive null-space resolution of eqs. 2.30–2.31 for any number of
//! priority levels (with the correction of Q-P1 and the choice of Q-P2).
//!
//! With `B_0 = I`, `q̇_0 = 0`, for each level `i`:
//! `C_i = J_i B_{i−1}`, `q̇_i = q̇_{i−1} + C_i⁺ (ṗ_i − J_i q̇_{i−1})`, and
//! `B_i = B_{i−1} (I − N_i⁺ N_i)` with `N_i = C_i` (`eq`, eq. 2.30) or
//! `N_i = J_i` (`code`, the listing's RemMat).
//!
//! `B` is never formed: `J_i B_{i−1}` is computed by applying the factors
//! `(I − N_j⁺ N_j)` to the rows of `J_i` one after the other, which costs
//! `O(m_i m_j n)` per pair of levels instead of `O(n³)`. Every vector is
//! stored zero-padded to a whole number of kernel blocks (8 values), so the
//! loops have no remainder; the padding stays zero through every operation.

mod analysis;
mod gram;
mod projection;
mod two_rows;

use crate::TaskRows;
use crate::dense::{LANES, axpy, column, dot, padded};
use crate::error::PlanningError;
use crate::pseudo_inverse::{
    DEFAULT_RANK_TOLERANCES, InverseMethod, InverseReport, InverseScratch, closed_two_rows,
    pseudo_inverse,
};
use gram::{LEVELS, Rows};
use projection::project_rows;

/// Which null-space update the recursion uses (Q-P2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NullSpaceUpdate {
    /// Eq. 2.30: `B_i = B_{i−1}(I − C_i⁺ C_i)`; lower levels never disturb
    /// higher ones.
    #[default]
    Eq,
    /// The listing: `B_i = B_{i−1}(I − J_i⁺ J_i)` with the raw task Jacobian.
    Code,
}

/// Settings of a [`TaskPriority`] resolver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskPrioritySettings {
    /// The null-space update.
    pub null_update: NullSpaceUpdate,
    /// How each level's `C_i` (and, for `code`, `J_i`) is inverted.
    pub inverse: InverseMethod,
    /// `(rtol, atol)` of the reported rank.
    pub rank_tolerances: (f64, f64),
    /// Report σ_min, σ_max and the rank of every level. With `false`, the
    /// closed form skips them for 2-row levels (NaN and 0 are reported): the
    /// thesis planner's step is latency-bound and does not need them.
    pub singular_values: bool,
}

impl Default for TaskPrioritySettings {
    fn default() -> Self {
        TaskPrioritySettings {
            null_update: NullSpaceUpdate::Eq,
            inverse: InverseMethod::THESIS,
            rank_tolerances: DEFAULT_RANK_TOLERANCES,
            singular_values: true,
        }
    }
}

impl TaskPrioritySettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] naming the bad parameter.
    pub fn validate(&self) -> Result<(), PlanningError> {
        self.inverse.validate()
    }
}

/// What one priority level reported in the last solve (Q-P4).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LevelReport {
    /// The inversion of `C_i`: `|det(C_i C_iᵀ)|`, σ_min, rank, activity.
    pub inverse: InverseReport,
}

/// How a resolver solves, chosen once from its stack and settings.
#[derive(Debug, Clone, Copy, PartialEq)]
enum SolvePath {
    /// The recursion below, for any stack and inverse.
    General,
    /// Up to [`LEVELS`] levels of 2 rows on at most [`LANES`] coordinates
    /// with the closed inverse and no singular values: the two-row paths
    /// ([`two_rows`]).
    TwoRows {
        /// The closed inverse's drop threshold.
        det_tol: f64,
    },
}

#[derive(Debug, Clone)]
struct Level {
    rows: usize,
    /// `J_iᵀ`, n × m.
    j_t: Vec<f64>,
    /// `C_iᵀ`, n × m.
    c_t: Vec<f64>,
    /// `C_i⁺`, n × m.
    c_pinv: Vec<f64>,
    /// `J_i⁺`, n × m (code update only).
    j_pinv: Vec<f64>,
    /// `ṗ_i − J_i q̇_{i−1}`.
    v: Vec<f64>,
    /// Scratch for the coefficients `X N_j⁺` of one row.
    coefficients: Vec<f64>,
    /// `|row|²` of the rows of `C_i` while they are projected.
    norms: Vec<f64>,
    report: LevelReport,
}

/// A task-priority resolver for a fixed stack of levels (row counts) on `n`
/// coordinates; made once, then [`TaskPriority::solve`] allocates nothing.
///
/// # Examples
/// ```
/// use manip_planning::{TaskPriority, TaskPrioritySettings, TaskRows};
/// // Two scalar tasks on 3 coordinates: x0 + x1 = 1 first, then x2 = 2.
/// let mut first = TaskRows::new(1, 3);
/// first.jacobian.copy_from_slice(&[1.0, 1.0, 0.0]);
/// first.rate[0] = 1.0;
/// let mut second = TaskRows::new(1, 3);
/// second.jacobian.copy_from_slice(&[0.0, 0.0, 1.0]);
/// second.rate[0] = 2.0;
/// let mut solver = TaskPriority::new(3, &[1, 1], TaskPrioritySettings::default())?;
/// let qdot = solver.solve(&[first, second]);
/// assert!((qdot[0] - 0.5).abs() < 1e-15 && (qdot[2] - 2.0).abs() < 1e-15);
/// # Ok::<(), manip_planning::PlanningError>(())
/// ```
#[derive(Debug, Clone)]
pub struct TaskPriority {
    settings: TaskPrioritySettings,
    path: SolvePath,
    n: usize,
    /// `n` padded to the kernels' block length: the stride of every vector.
    stride: usize,
    levels: Vec<Level>,
    solved: usize,
    qdot: Vec<f64>,
    scratch: InverseScratch,
    /// Whether the levels' `J_iᵀ`, `C_iᵀ`, `C_i⁺` (and `J_i⁺`) hold the last
    /// solve; after a solve by the Gram path they are formed on demand.
    explicit: bool,
    /// The task rows of the last two-row solve.
    two_row_rows: [Rows; LEVELS],
    /// Their rates.
    two_row_rates: [[f64; 2]; LEVELS],
}

impl TaskPriority {
    /// A resolver for levels of the given row counts on `n` coordinates.
    ///
    /// # Errors
    /// Invalid settings; `n == 0`.
    pub fn new(
        n: usize,
        rows: &[usize],
        settings: TaskPrioritySettings,
    ) -> Result<TaskPriority, PlanningError> {
        settings.validate()?;
        if n == 0 {
            return Err(PlanningError::InvalidSetting {
                name: "dof",
                value: 0.0,
                reason: "a resolver needs at least one coordinate",
            });
        }
        let max_rows = rows.iter().copied().max().unwrap_or(0);
        let stride = padded(n);
        let path = match settings.inverse {
            InverseMethod::Closed { det_tol }
                if stride == LANES
                    && !settings.singular_values
                    && rows.len() <= LEVELS
                    && rows.iter().all(|&m| m == 2) =>
            {
                SolvePath::TwoRows { det_tol }
            }
            _ => SolvePath::General,
        };
        let levels = rows
            .iter()
            .map(|&m| Level {
                rows: m,
                j_t: vec![0.0; stride * m],
                c_t: vec![0.0; stride * m],
                c_pinv: vec![0.0; stride * m],
                j_pinv: vec![0.0; stride * m],
                v: vec![0.0; m],
                coefficients: vec![0.0; max_rows],
                norms: vec![0.0; m],
                report: LevelReport::default(),
            })
            .collect();
        Ok(TaskPriority {
            settings,
            path,
            n,
            stride,
            levels,
            solved: 0,
            qdot: vec![0.0; stride],
            scratch: InverseScratch::new(stride, max_rows.max(1)),
            explicit: true,
            two_row_rows: [[[0.0; LANES]; 2]; LEVELS],
            two_row_rates: [[0.0; 2]; LEVELS],
        })
    }

    /// The settings.
    pub fn settings(&self) -> &TaskPrioritySettings {
        &self.settings
    }

    /// Resolves the levels in priority order and returns `q̇`. `tasks` may be
    /// shorter than the stack (the remaining levels are skipped).
    ///
    /// # Panics
    /// If there are more tasks than levels, or a task's shape differs from
    /// its level's `rows × n`.
    pub fn solve(&mut self, tasks: &[TaskRows]) -> &[f64] {
        assert!(
            tasks.len() <= self.levels.len(),
            "{} tasks for {} levels",
            tasks.len(),
            self.levels.len()
        );
        if let SolvePath::TwoRows { det_tol } = self.path {
            self.keep_two_row_tasks(tasks);
            if !self.solve_by_gram(tasks.len(), det_tol) {
                self.solve_two_row_levels(tasks.len(), det_tol, true);
            }
            self.solved = tasks.len();
            return &self.qdot[..self.n];
        }
        self.solve_general(tasks);
        &self.qdot[..self.n]
    }

    /// The recursion of eqs. 2.30–2.31, level by level (the module's
    /// documentation); any stack, any inverse.
    fn solve_general(&mut self, tasks: &[TaskRows]) {
        let (n, stride) = (self.n, self.stride);
        let settings = self.settings;
        // The two-row paths write all of q̇; the recursion accumulates it.
        self.qdot.fill(0.0);
        self.explicit = true;
        for (i, task) in tasks.iter().enumerate() {
            let (done, rest) = self.levels.split_at_mut(i);
            let level = &mut rest[0];
            let m = level.rows;
            assert_eq!(
                (task.rows(), task.dof()),
                (m, n),
                "task {i} must be {m} x {n}"
            );
            // Jᵀ: row r of J (strided in the column-major J) becomes the
            // contiguous column r; the padding stays zero.
            let j = task.jacobian.as_slice();
            for (r, row) in level.j_t.chunks_exact_mut(stride).enumerate() {
                for (to, column) in row.iter_mut().zip(j.chunks_exact(m)) {
                    *to = column[r];
                }
            }
            // C_i = J_i Π_{j<i} (I − N_j⁺ N_j), row by row.
            level.c_t.copy_from_slice(&level.j_t);
            if !done.is_empty() {
                for r in 0..m {
                    let row = column(&level.c_t, stride, r);
                    level.norms[r] = dot(row, row);
                }
            }
            for previous in done.iter() {
                let (basis, basis_pinv) = match settings.null_update {
                    NullSpaceUpdate::Eq => (&previous.c_t, &previous.c_pinv),
                    NullSpaceUpdate::Code => (&previous.j_t, &previous.j_pinv),
                };
                project_rows(
                    &mut level.c_t,
                    m,
                    basis,
                    basis_pinv,
                    previous.rows,
                    stride,
                    &mut level.coefficients,
                    &mut level.norms,
                );
            }
            // v_i = ṗ_i − J_i q̇_{i−1} (Q-P1: the accumulated rate); q̇_0 = 0.
            for r in 0..m {
                level.v[r] = if i == 0 {
                    task.rate[r]
                } else {
                    task.rate[r] - dot(column(&level.j_t, stride, r), &self.qdot)
                };
            }
            level.report.inverse = match (settings.inverse, m, settings.singular_values) {
                (InverseMethod::Closed { det_tol }, 2, false) => {
                    closed_two_rows(&level.c_t, stride, det_tol, None, &mut level.c_pinv)
                }
                _ => pseudo_inverse(
                    settings.inverse,
                    &level.c_t,
                    m,
                    settings.rank_tolerances,
                    &mut self.scratch,
                    &mut level.c_pinv,
                ),
            };
            for r in 0..m {
                axpy(level.v[r], column(&level.c_pinv, stride, r), &mut self.qdot);
            }
            if settings.null_update == NullSpaceUpdate::Code && i + 1 < tasks.len() {
                pseudo_inverse(
                    settings.inverse,
                    &level.j_t,
                    m,
                    settings.rank_tolerances,
                    &mut self.scratch,
                    &mut level.j_pinv,
                );
            }
        }
        self.solved = tasks.len();
    }

    /// Resolves the last solve's levels again with the rates of `tasks`,
    /// whose Jacobians must be those of that solve: the inverses are reused,
    /// so this costs matrix–vector products only. `None` when the last solve
    /// took a two-row path that keeps no inverses (solve again instead).
    pub(crate) fn resolve_rates(&mut self, tasks: &[TaskRows]) -> Option<&[f64]> {
        if !self.explicit || self.path != SolvePath::General || tasks.len() != self.solved {
            return None;
        }
        let stride = self.stride;
        self.qdot.fill(0.0);
        for (i, task) in tasks.iter().enumerate() {
            let level = &mut self.levels[i];
            for r in 0..level.rows {
                level.v[r] = if i == 0 {
                    task.rate[r]
                } else {
                    task.rate[r] - dot(column(&level.j_t, stride, r), &self.qdot)
                };
            }
            for r in 0..level.rows {
                axpy(level.v[r], column(&level.c_pinv, stride, r), &mut self.qdot);
            }
        }
        Some(&self.qdot[..self.n])
    }

    /// The rate of the last solve.
    pub fn qdot(&self) -> &[f64] {
        &self.qdot[..self.n]
    }

    /// The reports of the levels of the last solve, in priority order.
    pub fn reports(&self) -> impl ExactSizeIterator<Item = &LevelReport> {
        self.levels[..self.solved].iter().map(|l| &l.report)
    }

    /// The report of level `i` of the last solve.
    ///
    /// # Panics
    /// If level `i` was not solved.
    pub fn report(&self, i: usize) -> &LevelReport {
        assert!(i < self.solved, "level {i} was not solved");
        &self.levels[i].report
    }
}
