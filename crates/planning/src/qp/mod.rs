//! Task priority with inequality constraints, solved level by level as
//! quadratic programs (feature `qp`), by the active-set `HierarchicalQp`
//! (the default backend, `active_set_backend.rs`) or by clarabel.
//!
//! Level `k` minimises `½‖J_k q̇ − ṗ_k‖² + ½ λ‖q̇‖²` subject to every limit
//! `G q̇ ≤ h` and to `J_j q̇ = J_j q̇*_{k−1}` for the levels `j < k` above it
//! (what they achieved stays achieved; `q̇*_{k−1}` satisfies the limits, so
//! the equalities never conflict with them). When the limits themselves
//! cannot all hold, a least-squares relaxation `min ‖t‖²` over
//! `G q̇ − t ≤ h, t ≥ 0` first finds the smallest violations; the rows it
//! relaxes are reported and the hierarchy runs on `h + t`, so the resolver
//! returns the least-violating rate instead of failing.
//!
//! With clarabel, every problem keeps one dense sparsity pattern, built
//! once; each solve overwrites its values in place (presolve, equilibration
//! and zero-dropping off, as clarabel's data updates require).
//!
//! This file holds the resolver with its settings and reports and, for
//! clarabel, its three problem forms (the levels, the minimum-norm QP and
//! the relaxation), which share its state; one clarabel level's problem is
//! in `level_problem.rs`.

mod active_set_backend;
mod level_problem;

use active_set_backend::ActiveSetBackend;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSolver, SolverStatus};

use crate::error::PlanningError;
use crate::{LimitKind, LimitRows, TaskRows};
use level_problem::{
    LevelProblem, column_rows, cones, fill_constraints, is_infeasible, solver_settings,
};

/// A limit row counts as relaxed when it needs more than this (rad/s or m/s).
const RELAXED: f64 = 1e-7;

/// Which solver resolves the levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QpBackend {
    /// The warm-started dual active-set solver ([`crate::HierarchicalQp`]):
    /// exact active sets, joint limits as bounds, a few microseconds a step.
    #[default]
    ActiveSet,
    /// clarabel's interior-point method, one QP per level: the reference.
    Clarabel,
}

/// How a level's QP ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpStatus {
    /// Solved to the solver's tolerance.
    Solved,
    /// Solved to a reduced accuracy (clarabel's `AlmostSolved`).
    AlmostSolved,
}

/// Settings of the QP resolver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpSettings {
    /// The solver.
    pub backend: QpBackend,
    /// `λ`, the damping of every level (> 0; it makes each QP strictly convex).
    pub damping: f64,
    /// clarabel: tolerance on the duality gap and feasibility.
    pub tolerance: f64,
    /// clarabel: interior-point iterations per QP.
    pub max_iterations: u32,
    /// Resolve the freedom left after the last level exactly as the
    /// pseudo-inverse resolution does, by one more QP for the minimum-norm
    /// rate among those that keep every level (without it, the damping
    /// chooses it, to its accuracy).
    pub minimum_norm: bool,
}

impl QpSettings {
    /// Checks the values.
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] for a damping or tolerance that is
    /// not finite and positive, or no iterations.
    pub fn validate(&self) -> Result<(), PlanningError> {
        crate::error::check_positive("damping", self.damping)?;
        crate::error::check_positive("tolerance", self.tolerance)?;
        if self.max_iterations == 0 {
            return Err(PlanningError::InvalidSetting {
                name: "max_iterations",
                value: 0.0,
                reason: "the solver needs at least one iteration",
            });
        }
        Ok(())
    }
}

impl Default for QpSettings {
    fn default() -> QpSettings {
        QpSettings {
            backend: QpBackend::ActiveSet,
            damping: 1e-6,
            tolerance: 1e-8,
            max_iterations: 100,
            minimum_norm: false,
        }
    }
}

/// How one level's QP ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpLevelReport {
    /// `Solved`, or `AlmostSolved` at reduced accuracy (clarabel).
    pub status: QpStatus,
    /// Interior-point iterations (clarabel) or active-set changes.
    pub iterations: u32,
    /// `‖J_k q̇ − ṗ_k‖` at the level's solution.
    pub residual: f64,
}

/// What the last [`QpResolver::solve`] did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct QpReport {
    /// One entry per level solved.
    pub levels: Vec<QpLevelReport>,
    /// Limit rows that could not all hold and were relaxed (indices into
    /// the [`LimitRows`]), empty when the limits were feasible.
    pub relaxed_rows: Vec<usize>,
    /// The largest relaxation `t` applied (0 when feasible).
    pub max_relaxation: f64,
}

impl QpReport {
    /// An empty report with room for `levels` levels and `rows` relaxed
    /// rows, so that filling it in a solve allocates nothing.
    fn with_room(levels: usize, rows: usize) -> QpReport {
        QpReport {
            levels: Vec::with_capacity(levels),
            relaxed_rows: Vec::with_capacity(rows),
            max_relaxation: 0.0,
        }
    }
}

/// Strict task priority with inequality constraints, solved level by level
/// as quadratic programs (feature `qp`) by the backend of
/// [`QpSettings::backend`]: the active-set [`crate::HierarchicalQp`] (the
/// default) or clarabel.
///
/// Level `k` minimises `½‖J_k q̇ − ṗ_k‖² + ½ λ‖q̇‖²` subject to every limit
/// `G q̇ ≤ h` and to `J_j q̇ = J_j q̇*_{k−1}` for the levels `j < k` above it:
/// what they achieved stays achieved (`q̇*_{k−1}` satisfies the limits, so
/// the equalities never conflict with them). When the limits themselves
/// cannot all hold, a least-squares relaxation `min ‖t‖²` over
/// `G q̇ − t ≤ h, t ≥ 0` first finds the smallest violations; the rows it
/// relaxes are reported ([`QpReport`]) and the hierarchy runs on `h + t`, so
/// the resolver returns the least-violating rate instead of failing.
///
/// Made once for a stack of levels and limit rows; every solve overwrites
/// the problems' values in place (docs/qp.md says where the two backends
/// differ on infeasible limits).
pub struct QpResolver {
    n: usize,
    level_rows: Vec<usize>,
    limit_rows: usize,
    /// Per limit row, the only joint it may involve (position and velocity
    /// rows), or `None` (any).
    single: Vec<Option<usize>>,
    settings: QpSettings,
    /// clarabel: one problem per level (empty with the active-set backend).
    levels: Vec<LevelProblem>,
    /// The single-level weighted form: one QP with these level weights.
    weights: Option<Vec<f64>>,
    /// clarabel: the minimum-norm problem under every level (when enabled).
    minimum_norm: Option<LevelProblem>,
    /// clarabel: the least-violation problem over `[q̇, t]`.
    relaxation: Option<LevelProblem>,
    /// The active-set backend.
    active_set: Option<ActiveSetBackend>,
    h: Vec<f64>,
    x: Vec<f64>,
    report: QpReport,
}

impl std::fmt::Debug for QpResolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("QpResolver")
            .field("n", &self.n)
            .field("level_rows", &self.level_rows)
            .field("limit_rows", &self.limit_rows)
            .field("settings", &self.settings)
            .field("report", &self.report)
            .finish_non_exhaustive()
    }
}

impl QpResolver {
    /// A resolver for `n` coordinates, levels of `level_rows` rows (highest
    /// priority first) and the limit rows described by `limit_kinds` (as in
    /// [`LimitRows::kinds`]): joint rows may involve only
    /// their own joint, which keeps the QPs sparse; collision rows any.
    ///
    /// # Errors
    /// No levels, a level without rows, a non-positive damping or
    /// tolerance; clarabel refusing the problem structure.
    pub fn new(
        n: usize,
        level_rows: &[usize],
        limit_kinds: &[LimitKind],
        settings: QpSettings,
    ) -> Result<QpResolver, PlanningError> {
        let limit_rows = limit_kinds.len();
        let single: Vec<Option<usize>> = limit_kinds
            .iter()
            .map(|k| match *k {
                LimitKind::Joint { joint, .. } => Some(joint),
                LimitKind::Collision { .. } | LimitKind::SelfCollision { .. } => None,
            })
            .collect();
        if let Some(joint) = single.iter().flatten().find(|j| **j >= n) {
            return Err(PlanningError::InvalidSetting {
                name: "limit_kinds",
                value: *joint as f64,
                reason: "a joint limit row names a joint beyond the coordinates",
            });
        }
        if level_rows.is_empty() || level_rows.contains(&0) || n == 0 {
            return Err(PlanningError::InvalidSetting {
                name: "levels",
                value: level_rows.len() as f64,
                reason: "need at least one level, each with rows, and at least one coordinate",
            });
        }
        settings.validate()?;
        if settings.backend == QpBackend::ActiveSet {
            return Ok(QpResolver {
                n,
                level_rows: level_rows.to_vec(),
                limit_rows,
                active_set: Some(ActiveSetBackend::new(
                    n, level_rows, &single, false, &settings,
                )?),
                single,
                settings,
                levels: Vec::new(),
                weights: None,
                minimum_norm: None,
                relaxation: None,
                h: vec![0.0; limit_rows],
                x: vec![0.0; n],
                report: QpReport::with_room(level_rows.len(), limit_rows),
            });
        }
        let mut levels = Vec::with_capacity(level_rows.len());
        let mut eq = 0;
        for &m in level_rows {
            levels.push(LevelProblem::new(n, eq, &single, &settings)?);
            eq += m;
        }
        let minimum_norm = if settings.minimum_norm {
            Some(LevelProblem::new(n, eq, &single, &settings)?)
        } else {
            None
        };
        // Relaxation: variables [q̇ (n), t (m)], rows G q̇ − t ≤ h and −t ≤ 0.
        let m = limit_rows;
        let relaxation = if m == 0 {
            LevelProblem::new(1, 0, &[], &settings)?
        } else {
            let vars = n + m;
            let p = {
                let colptr = (0..=vars).collect();
                let rowval = (0..vars).collect();
                CscMatrix::new(vars, vars, colptr, rowval, vec![1.0; vars])
            };
            // Columns 0..n: G (m dense rows) over rows 0..m; columns n..n+m:
            // −1 at row i and −1 at row m + i.
            let mut colptr = vec![0];
            let mut rowval = Vec::new();
            for j in 0..n {
                rowval.extend(column_rows(0, &single, j));
                colptr.push(rowval.len());
            }
            for i in 0..m {
                rowval.push(i);
                rowval.push(m + i);
                colptr.push(rowval.len());
            }
            let nz = rowval.len();
            let a = CscMatrix::new(2 * m, vars, colptr, rowval, vec![-1.0; nz]);
            let (q, b) = (vec![0.0; vars], vec![0.0; 2 * m]);
            let solver =
                DefaultSolver::new(&p, &q, &a, &b, &cones(0, 2 * m), solver_settings(&settings))
                    .map_err(|e| PlanningError::Solver {
                        level: 0,
                        message: e.to_string(),
                    })?;
            LevelProblem {
                solver,
                p: p.nzval,
                q,
                a: a.nzval,
                b,
            }
        };
        Ok(QpResolver {
            n,
            level_rows: level_rows.to_vec(),
            limit_rows,
            single,
            settings,
            levels,
            weights: None,
            minimum_norm,
            relaxation: Some(relaxation),
            active_set: None,
            h: vec![0.0; limit_rows],
            x: vec![0.0; n],
            report: QpReport::with_room(level_rows.len(), limit_rows),
        })
    }

    /// The single-level weighted form: one QP minimising
    /// `Σ_k w_k ‖J_k q̇ − ṗ_k‖² + λ‖q̇‖²` under the limits (no strict
    /// priority: the levels trade off by their weights).
    ///
    /// # Errors
    /// As [`QpResolver::new`]; a weight count other than the level count,
    /// or a negative or non-finite weight.
    pub fn weighted(
        n: usize,
        level_rows: &[usize],
        weights: &[f64],
        limit_kinds: &[LimitKind],
        settings: QpSettings,
    ) -> Result<QpResolver, PlanningError> {
        if weights.len() != level_rows.len() {
            return Err(PlanningError::WrongLength {
                what: "QP weights",
                expected: level_rows.len(),
                got: weights.len(),
            });
        }
        for &w in weights {
            crate::error::check_non_negative("weight", w)?;
        }
        let single_level = QpSettings {
            minimum_norm: false,
            ..settings
        };
        let total: usize = level_rows.iter().sum();
        let mut resolver = QpResolver::new(n, &[total.max(1)], limit_kinds, single_level)?;
        resolver.level_rows = level_rows.to_vec();
        resolver.weights = Some(weights.to_vec());
        if settings.backend == QpBackend::ActiveSet {
            resolver.active_set = Some(ActiveSetBackend::new(
                n,
                level_rows,
                &resolver.single,
                true,
                &single_level,
            )?);
        }
        Ok(resolver)
    }

    /// The report of the last solve.
    pub fn report(&self) -> &QpReport {
        &self.report
    }

    /// The settings.
    pub fn settings(&self) -> &QpSettings {
        &self.settings
    }

    /// Resolves the levels under the limits; returns `q̇`.
    ///
    /// # Errors
    /// Levels or limits of the wrong shape; a solver failure other than
    /// infeasibility (numerical trouble, iteration limit), naming the level.
    pub fn solve(
        &mut self,
        tasks: &[TaskRows],
        limits: &LimitRows,
    ) -> Result<&[f64], PlanningError> {
        let n = self.n;
        if tasks.len() != self.level_rows.len()
            || tasks
                .iter()
                .zip(&self.level_rows)
                .any(|(t, &m)| t.rows() != m || t.jacobian.ncols() != n)
        {
            return Err(PlanningError::WrongLength {
                what: "QP levels (rows per level)",
                expected: self.level_rows.iter().sum(),
                got: tasks.iter().map(TaskRows::rows).sum(),
            });
        }
        if limits.rows() != self.limit_rows || limits.g.ncols() != n {
            return Err(PlanningError::WrongLength {
                what: "QP limit rows",
                expected: self.limit_rows,
                got: limits.rows(),
            });
        }
        for (r, joint) in self.single.iter().enumerate() {
            if let Some(joint) = *joint
                && (0..n).any(|c| c != joint && limits.g[(r, c)] != 0.0)
            {
                return Err(PlanningError::InvalidSetting {
                    name: "limits",
                    value: r as f64,
                    reason: "a joint limit row involves another joint than its own",
                });
            }
        }
        self.report.levels.clear();
        self.report.relaxed_rows.clear();
        self.report.max_relaxation = 0.0;
        if let Some(backend) = &mut self.active_set {
            backend.solve(
                tasks,
                limits,
                &self.single,
                self.weights.as_deref(),
                &mut self.x,
                &mut self.report,
            )?;
            return Ok(&self.x);
        }
        self.h.copy_from_slice(&limits.h);
        let passes = if self.weights.is_some() {
            1
        } else {
            tasks.len()
        };
        for level in 0..passes {
            self.fill_level(level, tasks, limits);
            self.levels[level].solve(level)?;
            let mut status = self.levels[level].solver.solution.status;
            if level == 0 && is_infeasible(status) && self.limit_rows > 0 {
                self.relax(limits)?;
                self.fill_level(level, tasks, limits);
                self.levels[level].solve(level)?;
                status = self.levels[level].solver.solution.status;
            }
            if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
                return Err(PlanningError::Solver {
                    level,
                    message: format!("{status:?}"),
                });
            }
            let solution = &self.levels[level].solver.solution;
            self.x.copy_from_slice(&solution.x);
            let squared = |task: &TaskRows, x: &[f64]| -> f64 {
                (0..task.rows())
                    .map(|r| {
                        let v: f64 = (0..n).map(|j| task.jacobian[(r, j)] * x[j]).sum();
                        (v - task.rate[r]).powi(2)
                    })
                    .sum()
            };
            let residual = match &self.weights {
                Some(w) => tasks
                    .iter()
                    .zip(w)
                    .map(|(t, w)| w * squared(t, &self.x))
                    .sum::<f64>()
                    .sqrt(),
                None => squared(&tasks[level], &self.x).sqrt(),
            };
            self.report.levels.push(QpLevelReport {
                status: if status == SolverStatus::Solved {
                    QpStatus::Solved
                } else {
                    QpStatus::AlmostSolved
                },
                iterations: solution.iterations,
                residual,
            });
        }
        if self.minimum_norm.is_some() {
            self.solve_minimum_norm(tasks, limits)?;
        }
        Ok(&self.x)
    }

    /// `min ½‖q̇‖²` keeping every level's achieved value, under the limits.
    fn solve_minimum_norm(
        &mut self,
        tasks: &[TaskRows],
        limits: &LimitRows,
    ) -> Result<(), PlanningError> {
        let n = self.n;
        let level = tasks.len();
        let eq: usize = self.level_rows.iter().sum();
        let Some(problem) = self.minimum_norm.as_mut() else {
            return Ok(());
        };
        let mut k = 0;
        for col in 0..n {
            for row in 0..=col {
                problem.p[k] = if row == col { 1.0 } else { 0.0 };
                k += 1;
            }
        }
        problem.q.fill(0.0);
        fill_constraints(
            problem,
            tasks,
            limits,
            &self.single,
            &self.h,
            &self.x,
            n,
            eq,
        );
        problem.solve(level)?;
        let status = problem.solver.solution.status;
        if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
            return Err(PlanningError::Solver {
                level,
                message: format!("minimum-norm level: {status:?}"),
            });
        }
        self.x.copy_from_slice(&problem.solver.solution.x);
        Ok(())
    }

    /// Writes level `level`'s P, q, A, b from the tasks, the limits (with
    /// the current, possibly relaxed, `h`) and the previous level's rate.
    fn fill_level(&mut self, level: usize, tasks: &[TaskRows], limits: &LimitRows) {
        let n = self.n;
        let damping = self.settings.damping;
        let problem = &mut self.levels[level];
        // The objective's tasks and weights: this level alone, or every
        // level weighted (the single-level form).
        let (objective, weights): (&[TaskRows], &[f64]) = match &self.weights {
            Some(w) => (tasks, w),
            None => (&tasks[level..=level], &[1.0]),
        };
        // P = Σ w Jᵀ J + λ I, upper triangle by columns; q = −Σ w Jᵀ ṗ.
        let mut k = 0;
        for col in 0..n {
            for row in 0..=col {
                let mut v: f64 = objective
                    .iter()
                    .zip(weights)
                    .map(|(t, w)| {
                        w * (0..t.rows())
                            .map(|r| t.jacobian[(r, row)] * t.jacobian[(r, col)])
                            .sum::<f64>()
                    })
                    .sum();
                if row == col {
                    v += damping;
                }
                problem.p[k] = v;
                k += 1;
            }
        }
        for col in 0..n {
            problem.q[col] = -objective
                .iter()
                .zip(weights)
                .map(|(t, w)| {
                    w * (0..t.rows())
                        .map(|r| t.jacobian[(r, col)] * t.rate[r])
                        .sum::<f64>()
                })
                .sum::<f64>();
        }
        let above: &[TaskRows] = if self.weights.is_some() {
            &[]
        } else {
            &tasks[..level]
        };
        let eq: usize = above.iter().map(TaskRows::rows).sum();
        fill_constraints(
            problem,
            above,
            limits,
            &self.single,
            &self.h,
            &self.x,
            n,
            eq,
        );
    }

    /// The least-squares relaxation of infeasible limits: sets `h ← h + t`
    /// and reports the relaxed rows.
    fn relax(&mut self, limits: &LimitRows) -> Result<(), PlanningError> {
        let (n, m) = (self.n, self.limit_rows);
        let Some(problem) = self.relaxation.as_mut() else {
            return Ok(());
        };
        // min ½ ε‖q̇‖² + ½‖t‖² + Σ t: the linear term pins the rows that need
        // no relaxation at t = 0 (to the solver's tolerance).
        for (i, p) in problem.p.iter_mut().enumerate() {
            *p = if i < n { 1e-6 } else { 1.0 };
        }
        for (i, q) in problem.q.iter_mut().enumerate() {
            *q = if i < n { 0.0 } else { 1.0 };
        }
        let mut k = 0;
        for col in 0..n {
            for r in column_rows(0, &self.single, col) {
                problem.a[k] = limits.g[(r, col)];
                k += 1;
            }
        }
        for i in 0..m {
            problem.a[k] = -1.0;
            problem.a[k + 1] = -1.0;
            k += 2;
            problem.b[i] = limits.h[i];
            problem.b[m + i] = 0.0;
        }
        problem.solve(0)?;
        let status = problem.solver.solution.status;
        if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
            return Err(PlanningError::Solver {
                level: 0,
                message: format!("relaxation of the limits: {status:?}"),
            });
        }
        let t = &problem.solver.solution.x[n..];
        let margin = 10.0 * self.settings.tolerance;
        for i in 0..m {
            if t[i] > RELAXED {
                self.report.relaxed_rows.push(i);
                self.report.max_relaxation = self.report.max_relaxation.max(t[i]);
                self.h[i] = limits.h[i] + t[i] + margin;
            }
        }
        Ok(())
    }
}
