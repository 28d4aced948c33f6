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

use nalgebra::DMatrix;

use crate::TaskRows;
use crate::dense::{LANES, axpy, column, column_mut, dot, padded};
use crate::error::PlanningError;
use crate::gram_levels::{self, LEVELS, Rows};
use crate::pseudo_inverse::{
    DEFAULT_RANK_TOLERANCES, InverseMethod, InverseReport, InverseScratch, closed_two_rows,
    inverse_gram, pseudo_inverse, two_row_pseudo_inverse,
};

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
        let (n, stride) = (self.n, self.stride);
        let settings = self.settings;
        if let InverseMethod::Closed { det_tol } = settings.inverse
            && stride == LANES
            && !settings.singular_values
            && self.levels[..tasks.len()].iter().all(|l| l.rows == 2)
            && tasks.len() <= LEVELS
        {
            self.keep_two_row_tasks(tasks);
            let solved = self.solve_by_gram(tasks.len(), det_tol);
            if !solved {
                self.solve_two_row_levels(tasks.len(), det_tol, true);
            }
            self.solved = tasks.len();
            return &self.qdot[..n];
        }
        // Both two-row paths write all of q̇; the general loop accumulates it.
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
        &self.qdot[..n]
    }

    /// Copies the rows (as rows: `J` is column-major) and rates of 2-row
    /// tasks, at most [`LEVELS`], for the two-row paths; the levels beyond
    /// are empty (zero).
    fn keep_two_row_tasks(&mut self, tasks: &[TaskRows]) {
        let n = self.n;
        let kept = self.two_row_rows.iter_mut().zip(&mut self.two_row_rates);
        for (i, (rows, rate)) in kept.enumerate() {
            let Some(task) = tasks.get(i) else {
                (*rows, *rate) = ([[0.0; LANES]; 2], [0.0; 2]);
                continue;
            };
            assert_eq!(
                (task.rows(), task.dof()),
                (2, n),
                "task {i} must be 2 x {n}"
            );
            // Column-major J: the pairs (J_0c, J_1c) one after the other.
            for (c, pair) in task
                .jacobian
                .as_slice()
                .as_chunks::<2>()
                .0
                .iter()
                .enumerate()
            {
                rows[0][c] = pair[0];
                rows[1][c] = pair[1];
            }
            *rate = [task.rate[0], task.rate[1]];
        }
    }

    /// [`TaskPriority::solve`] of the `count` kept two-row tasks by their
    /// Gram matrix ([`gram_levels`]); `false`, with nothing solved, where
    /// that would be inaccurate.
    fn solve_by_gram(&mut self, count: usize, det_tol: f64) -> bool {
        let Some(solution) = gram_levels::solve(
            &self.two_row_rows,
            &self.two_row_rates,
            self.settings.null_update,
            det_tol,
        ) else {
            return false;
        };
        for (i, level) in self.levels.iter_mut().take(count).enumerate() {
            level.report.inverse = InverseReport {
                det: solution.det[i].abs(),
                sigma_min: f64::NAN,
                sigma_max: f64::NAN,
                rank: 0,
                damping: 0.0,
                active: solution.active[i],
            };
        }
        let qdot: &mut [f64; LANES] = (&mut self.qdot[..]).try_into().expect("one block");
        *qdot = solution.qdot;
        self.explicit = false;
        true
    }

    /// Forms the levels' `J_iᵀ`, `C_iᵀ`, `C_i⁺` and `J_i⁺` after a solve by
    /// the Gram path, by the explicit two-row path on the same tasks (its
    /// rate and reports are not kept: they are the last solve's up to
    /// rounding).
    fn make_explicit(&mut self) {
        if self.explicit {
            return;
        }
        let InverseMethod::Closed { det_tol } = self.settings.inverse else {
            unreachable!("only the closed inverse takes the Gram path");
        };
        self.solve_two_row_levels(self.solved, det_tol, false);
    }

    /// [`TaskPriority::solve`] of the `count` kept two-row tasks by explicit
    /// projections of their rows: the same operations in the same order as
    /// the general loop (a test holds them equal bit for bit), on fixed-size
    /// rows that the compiler keeps in registers. Where the Gram path
    /// declines, and to form the matrices after it (`write_rate` false: the
    /// rate and the reports are left as they are).
    fn solve_two_row_levels(&mut self, count: usize, det_tol: f64, write_rate: bool) {
        let code = self.settings.null_update == NullSpaceUpdate::Code;
        let mut qdot = [0.0; LANES];
        for i in 0..count {
            let (j_t, rate) = (self.two_row_rows[i], self.two_row_rates[i]);
            let (done, rest) = self.levels.split_at_mut(i);
            let level = &mut rest[0];
            let mut c_t = j_t;
            // |row|² of J_i; after the last projection those of C_i, the
            // Gram matrix's diagonal (the same dot of the same row).
            let j_norms = [dot(&c_t[0], &c_t[0]), dot(&c_t[1], &c_t[1])];
            let mut norms = j_norms;
            for previous in done.iter() {
                let (basis, pinv) = if code {
                    (two_rows(&previous.j_t), two_rows(&previous.j_pinv))
                } else {
                    (two_rows(&previous.c_t), two_rows(&previous.c_pinv))
                };
                for (x, norm) in c_t.iter_mut().zip(norms.iter_mut()) {
                    let mut after = project_pair(x, basis, pinv);
                    if after < 1e-4 * *norm {
                        after = project_pair(x, basis, pinv);
                    }
                    *norm = after;
                }
            }
            // q̇ is still zero at the first level.
            let v = if i == 0 {
                rate
            } else {
                [rate[0] - dot(&j_t[0], &qdot), rate[1] - dot(&j_t[1], &qdot)]
            };
            let (report, c_pinv) = closed_pair(&c_t, norms, det_tol);
            axpy(v[0], &c_pinv[0], &mut qdot);
            axpy(v[1], &c_pinv[1], &mut qdot);
            if write_rate {
                level.report.inverse = report;
            }
            // `J_i` is read again only by the code update (as a later level's
            // basis, and by `null_space`).
            if code {
                *two_rows_mut(&mut level.j_t) = j_t;
            }
            *two_rows_mut(&mut level.c_t) = c_t;
            *two_rows_mut(&mut level.c_pinv) = c_pinv;
            if code && i + 1 < count {
                *two_rows_mut(&mut level.j_pinv) = closed_pair(&j_t, j_norms, det_tol).1;
            }
        }
        if write_rate {
            self.qdot.copy_from_slice(&qdot);
        }
        self.explicit = true;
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

    /// `C_i` of the last solve, written into `out` (m × n). After a solve by
    /// the two-row Gram path (the thesis' case) the rows are formed here, on
    /// a copy of the resolver: this allocates, and is meant for analysis.
    ///
    /// # Panics
    /// If level `i` was not solved or `out` has the wrong shape.
    pub fn task_matrix(&self, i: usize, out: &mut DMatrix<f64>) {
        assert!(i < self.solved, "level {i} was not solved");
        let level = &self.levels[i];
        assert_eq!(out.shape(), (level.rows, self.n), "output shape");
        if !self.explicit {
            // Solved by the Gram path: form the matrices on a copy.
            let mut explicit = self.clone();
            explicit.make_explicit();
            explicit.task_matrix(i, out);
            return;
        }
        for r in 0..level.rows {
            for (c, value) in column(&level.c_t, self.stride, r)[..self.n]
                .iter()
                .enumerate()
            {
                out[(r, c)] = *value;
            }
        }
    }

    /// The null-space matrix `B_K` after all solved levels (n × n), formed
    /// explicitly (this allocates a little scratch and is meant for analysis,
    /// not for the control loop).
    ///
    /// # Panics
    /// If `out` is not n × n.
    pub fn null_space(&mut self, out: &mut DMatrix<f64>) {
        let (n, stride) = (self.n, self.stride);
        assert_eq!(out.shape(), (n, n), "output must be {n} x {n}");
        self.make_explicit();
        let settings = self.settings;
        if settings.null_update == NullSpaceUpdate::Code && self.solved > 0 {
            let last = &mut self.levels[self.solved - 1];
            pseudo_inverse(
                settings.inverse,
                &last.j_t,
                last.rows,
                settings.rank_tolerances,
                &mut self.scratch,
                &mut last.j_pinv,
            );
        }
        // Rows of B: start from I, apply the factors to each row.
        let mut b_t = vec![0.0; stride * n];
        for k in 0..n {
            b_t[k * stride + k] = 1.0;
        }
        let mut coefficients = vec![0.0; self.levels.iter().map(|l| l.rows).max().unwrap_or(0)];
        let mut norms = vec![1.0; n];
        for level in &self.levels[..self.solved] {
            let (basis, basis_pinv) = match settings.null_update {
                NullSpaceUpdate::Eq => (&level.c_t, &level.c_pinv),
                NullSpaceUpdate::Code => (&level.j_t, &level.j_pinv),
            };
            project_rows(
                &mut b_t,
                n,
                basis,
                basis_pinv,
                level.rows,
                stride,
                &mut coefficients,
                &mut norms,
            );
        }
        for r in 0..n {
            for c in 0..n {
                out[(r, c)] = b_t[r * stride + c];
            }
        }
    }
}

/// `X ← X (I − N⁺ N)` for the `rows` rows of `X` stored as columns of `x_t`
/// (n each), with `N` (`basis_rows` × n) given as `Nᵀ` and `N⁺` (n ×
/// `basis_rows`). `norms` holds `|x_r|²` of every row before, and after.
///
/// A row that the projection shrinks by more than a factor 100 is projected
/// once more ("twice is enough"): the rounding left in it is relative to the
/// row before projection, and a later inverse would amplify it by the
/// inverse of the small result.
fn project_rows(
    x_t: &mut [f64],
    rows: usize,
    basis_t: &[f64],
    basis_pinv: &[f64],
    basis_rows: usize,
    n: usize,
    coefficients: &mut [f64],
    norms: &mut [f64],
) {
    for r in 0..rows {
        let x = column_mut(x_t, n, r);
        let before = norms[r];
        let mut after = project_once(x, basis_t, basis_pinv, basis_rows, n, coefficients);
        if after < 1e-4 * before {
            after = project_once(x, basis_t, basis_pinv, basis_rows, n, coefficients);
        }
        norms[r] = after;
    }
}

/// The storage of a two-row level on one block, as rows.
fn two_rows(v: &[f64]) -> &[[f64; LANES]; 2] {
    <&[[f64; LANES]; 2]>::try_from(v.as_chunks::<LANES>().0).expect("two rows of one block")
}

/// [`two_rows`], mutable.
fn two_rows_mut(v: &mut [f64]) -> &mut [[f64; LANES]; 2] {
    <&mut [[f64; LANES]; 2]>::try_from(v.as_chunks_mut::<LANES>().0).expect("two rows of one block")
}

/// One pass of [`project_rows`] on a row of one block against a two-row
/// basis; returns `|x|²` after it.
#[allow(clippy::inline_always)] // fixed-size rows stay in registers only when inlined
#[inline(always)]
fn project_pair(x: &mut [f64; LANES], basis: &[[f64; LANES]; 2], pinv: &[[f64; LANES]; 2]) -> f64 {
    let coefficients = [dot(x, &pinv[0]), dot(x, &pinv[1])];
    axpy(-coefficients[0], &basis[0], x);
    axpy(-coefficients[1], &basis[1], x);
    dot(x, x)
}

/// [`closed_two_rows`] on two rows of one block: the report and `C⁺`, by
/// the same operations on fixed-size rows (calling `closed_two_rows` on the
/// flattened rows measured 50 ns slower per thesis step). `norms` are the
/// rows' `|c|²`, which the caller has at hand.
#[allow(clippy::inline_always)] // as `project_pair`
#[inline(always)]
fn closed_pair(
    c_t: &[[f64; LANES]; 2],
    norms: [f64; 2],
    det_tol: f64,
) -> (InverseReport, [[f64; LANES]; 2]) {
    let [c0, c1] = c_t;
    let (det, inverse) = inverse_gram(norms[0], dot(c0, c1), norms[1], det_tol);
    let mut out = [[0.0; LANES]; 2];
    let [out0, out1] = &mut out;
    two_row_pseudo_inverse(c0, c1, inverse, out0, out1);
    let report = InverseReport {
        det: det.abs(),
        sigma_min: f64::NAN,
        sigma_max: f64::NAN,
        rank: 0,
        damping: 0.0,
        active: inverse.is_some(),
    };
    (report, out)
}

/// One pass of [`project_rows`] on one row; returns `|x|²` after it.
#[inline]
fn project_once(
    x: &mut [f64],
    basis_t: &[f64],
    basis_pinv: &[f64],
    basis_rows: usize,
    n: usize,
    coefficients: &mut [f64],
) -> f64 {
    for k in 0..basis_rows {
        coefficients[k] = dot(x, column(basis_pinv, n, k));
    }
    for k in 0..basis_rows {
        axpy(-coefficients[k], column(basis_t, n, k), x);
    }
    dot(x, x)
}

#[cfg(test)]
mod tests {
    use super::{InverseMethod, NullSpaceUpdate, TaskPriority, TaskPrioritySettings};
    use crate::TaskRows;
    use crate::test_random::uniform;
    use nalgebra::DMatrix;

    /// Random 2-row tasks for the two-row paths: `levels` of them on `n`
    /// coordinates, now and then with nearly dependent rows (so that tasks
    /// drop, rows get projected twice and the Gram path declines).
    fn random_tasks(seed: &mut u64, n: usize, levels: usize, trial: usize) -> Vec<TaskRows> {
        let mut tasks: Vec<TaskRows> = Vec::new();
        for l in 0..levels {
            let mut t = TaskRows::new(2, n);
            for v in t.jacobian.iter_mut() {
                *v = uniform(seed);
            }
            if trial.is_multiple_of(5) && l > 0 {
                for c in 0..n {
                    t.jacobian[(1, c)] = t.jacobian[(0, c)] * 0.999_999_9 + 1e-6 * uniform(seed);
                }
            }
            if trial % 5 == 3 && l > 0 {
                // A row mostly along the previous level's: projected, it
                // keeps about 1e-3 of its squared norm.
                for c in 0..n {
                    t.jacobian[(1, c)] = tasks[l - 1].jacobian[(0, c)] + 0.03 * uniform(seed);
                }
            }
            for v in t.rate.iter_mut() {
                *v = uniform(seed);
            }
            tasks.push(t);
        }
        tasks
    }

    /// The rate, the task matrices, the dets and the null space of a solve.
    type Outcome = (Vec<f64>, Vec<DMatrix<f64>>, Vec<f64>, DMatrix<f64>);

    fn outcome(solver: &mut TaskPriority, tasks: &[TaskRows]) -> Outcome {
        let n = solver.n;
        let qdot = solver.qdot().to_vec();
        let mut matrices = Vec::new();
        let mut dets = Vec::new();
        for i in 0..tasks.len() {
            let mut c = DMatrix::zeros(2, n);
            solver.task_matrix(i, &mut c);
            matrices.push(c);
            dets.push(solver.report(i).inverse.det);
        }
        let mut b = DMatrix::zeros(n, n);
        solver.null_space(&mut b);
        (qdot, matrices, dets, b)
    }

    /// The drop threshold of the thesis' closed inverse, which the tests'
    /// solvers use.
    fn det_tol() -> f64 {
        let InverseMethod::Closed { det_tol } = InverseMethod::THESIS else {
            unreachable!("the thesis' inverse is the closed one");
        };
        det_tol
    }

    /// `tasks` solved by `solve` (the general loop with singular values,
    /// a two-row path without).
    fn solved(
        n: usize,
        null_update: NullSpaceUpdate,
        singular_values: bool,
        tasks: &[TaskRows],
    ) -> TaskPriority {
        let mut s = solver(n, null_update, singular_values);
        s.solve(tasks);
        s
    }

    fn solver(n: usize, null_update: NullSpaceUpdate, singular_values: bool) -> TaskPriority {
        let settings = TaskPrioritySettings {
            null_update,
            singular_values,
            ..TaskPrioritySettings::default()
        };
        TaskPriority::new(n, &[2; 3], settings).unwrap()
    }

    /// The outcome of `tasks` solved by the explicit two-row path.
    fn explicit_outcome(n: usize, null_update: NullSpaceUpdate, tasks: &[TaskRows]) -> Outcome {
        let mut explicit = solver(n, null_update, false);
        explicit.keep_two_row_tasks(tasks);
        explicit.solve_two_row_levels(tasks.len(), det_tol(), true);
        explicit.solved = tasks.len();
        outcome(&mut explicit, tasks)
    }

    #[test]
    fn the_explicit_two_row_path_equals_the_general_loop_bit_for_bit() {
        let mut seed = 20_261_213;
        for null_update in [NullSpaceUpdate::Eq, NullSpaceUpdate::Code] {
            for n in 1..=8 {
                for trial in 0..40 {
                    let levels = 1 + trial % 3;
                    let tasks = random_tasks(&mut seed, n, levels, trial);
                    // Singular values on: the general loop.
                    let general = outcome(&mut solved(n, null_update, true, &tasks), &tasks);
                    let explicit = explicit_outcome(n, null_update, &tasks);
                    assert_eq!(general, explicit, "n = {n}, trial {trial}, {null_update:?}");
                }
            }
        }
    }

    #[test]
    fn the_gram_path_agrees_with_the_general_loop_or_declines() {
        let mut seed = 20_261_215;
        let (mut taken, mut declined) = (0, 0);
        for null_update in [NullSpaceUpdate::Eq, NullSpaceUpdate::Code] {
            for n in 1..=8 {
                for trial in 0..60 {
                    let levels = 1 + trial % 3;
                    let tasks = random_tasks(&mut seed, n, levels, trial);
                    let mut general = solved(n, null_update, true, &tasks);
                    let mut fast = solver(n, null_update, false);
                    fast.keep_two_row_tasks(&tasks);
                    let by_gram = fast.solve_by_gram(levels, det_tol());
                    fast.solved = levels;
                    if !by_gram {
                        // Declined: the explicit path, as `solve` then takes it.
                        declined += 1;
                        let by_solve = outcome(&mut solved(n, null_update, false, &tasks), &tasks);
                        assert_eq!(by_solve, explicit_outcome(n, null_update, &tasks));
                        continue;
                    }
                    taken += 1;
                    let context = format!("n = {n}, trial {trial}, {null_update:?}");
                    // Rounding is amplified by each level's condition: the
                    // bound is relative to the worst (σ_max/σ_min)² of C_i.
                    let condition = general
                        .reports()
                        .filter(|r| r.inverse.active)
                        .map(|r| (r.inverse.sigma_max / r.inverse.sigma_min).powi(2))
                        .fold(1.0f64, f64::max);
                    let scale = general.qdot().iter().fold(1.0f64, |m, v| m.max(v.abs()));
                    for (a, b) in fast.qdot().iter().zip(general.qdot()) {
                        let error = (a - b).abs() / (scale * condition);
                        assert!(
                            error <= 1e-13,
                            "{context}: q̇ {a} vs {b}, condition {condition:e}"
                        );
                    }
                    for ((f, g), task) in fast.reports().zip(general.reports()).zip(&tasks) {
                        let (f, g) = (f.inverse, g.inverse);
                        assert_eq!(f.active, g.active, "{context}");
                        // A det formed from entries of the size of the
                        // level's |J|² carries rounding relative to |J|⁴.
                        let scale = task.jacobian.norm_squared().powi(2);
                        assert!(
                            (f.det - g.det).abs() <= 1e-15 * scale + 1e-10 * g.det,
                            "{context}: det {} vs {}",
                            f.det,
                            g.det
                        );
                    }
                    // The matrices are formed by the explicit path: as the
                    // general loop's, bit for bit.
                    let (_, matrices, _, b) = outcome(&mut general, &tasks);
                    let (_, fast_matrices, _, fast_b) = outcome(&mut fast, &tasks);
                    assert_eq!((matrices, b), (fast_matrices, fast_b), "{context}");
                }
            }
        }
        // Both ways are exercised.
        assert!(
            taken > 600 && declined > 20,
            "taken {taken}, declined {declined}"
        );
    }

    #[test]
    fn the_gram_path_declines_a_row_shrunk_by_more_than_ten() {
        // Level 1's second row is level 0's first plus a small part: the
        // projection keeps 1e-4 of its squared norm, and the level stays
        // active (det ≈ 1e-4 ≫ 1e-9).
        let n = 4;
        let mut first = TaskRows::new(2, n);
        first
            .jacobian
            .copy_from_slice(&[1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        let mut second = TaskRows::new(2, n);
        second
            .jacobian
            .copy_from_slice(&[0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.01]);
        let tasks = [first, second];
        let mut fast = solver(n, NullSpaceUpdate::Eq, false);
        fast.keep_two_row_tasks(&tasks);
        assert!(!fast.solve_by_gram(2, det_tol()));
        // And takes an ordinary case.
        let mut third = TaskRows::new(2, n);
        third
            .jacobian
            .copy_from_slice(&[0.0, 1.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0]);
        fast.keep_two_row_tasks(&[tasks[0].clone(), third]);
        assert!(fast.solve_by_gram(2, det_tol()));
    }
}
