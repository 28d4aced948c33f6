//! One level's QP for clarabel: a dense pattern made once (the upper
//! triangle of `P`, the equality rows of the levels above and the limit
//! rows), whose values every solve overwrites in place.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::QpSettings;
use crate::error::PlanningError;
use crate::{LimitRows, TaskRows};

/// One QP with a fixed dense pattern: `n` variables, `eq` equality rows,
/// `ineq` inequality rows.
pub(super) struct LevelProblem {
    pub(super) solver: DefaultSolver<f64>,
    pub(super) p: Vec<f64>,
    pub(super) q: Vec<f64>,
    pub(super) a: Vec<f64>,
    pub(super) b: Vec<f64>,
}

pub(super) fn solver_settings(s: &QpSettings) -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .equilibrate_enable(false)
        .max_iter(s.max_iterations)
        .tol_gap_abs(s.tolerance)
        .tol_gap_rel(s.tolerance)
        .tol_feas(s.tolerance)
        .iterative_refinement_enable(false)
        .build()
        .expect("static settings are valid")
}

/// The upper triangle of a dense symmetric `n × n`, column by column.
fn dense_upper(n: usize) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    for j in 0..n {
        rowval.extend(0..=j);
        colptr.push(rowval.len());
    }
    let values = rowval.iter().map(|_| 1.0).collect();
    CscMatrix::new(n, n, colptr, rowval, values)
}

/// The rows of column `j` of a level's `A`: the `eq` equality rows (dense),
/// then every limit row that may involve coordinate `j` (joint position
/// and velocity rows involve only their own joint, `single[r] = Some(joint)`).
pub(super) fn column_rows(
    eq: usize,
    single: &[Option<usize>],
    j: usize,
) -> impl Iterator<Item = usize> + '_ {
    (0..eq).chain(
        single
            .iter()
            .enumerate()
            .filter(move |(_, s)| s.is_none_or(|joint| joint == j))
            .map(move |(r, _)| eq + r),
    )
}

/// `A` with the pattern of [`column_rows`], for `n` coordinates.
pub(super) fn constraint_pattern(n: usize, eq: usize, single: &[Option<usize>]) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    for j in 0..n {
        rowval.extend(column_rows(eq, single, j));
        colptr.push(rowval.len());
    }
    let nz = rowval.len();
    CscMatrix::new(eq + single.len(), n, colptr, rowval, vec![0.0; nz])
}

pub(super) fn cones(eq: usize, ineq: usize) -> Vec<SupportedConeT<f64>> {
    let mut cones = Vec::new();
    if eq > 0 {
        cones.push(SupportedConeT::ZeroConeT(eq));
    }
    if ineq > 0 {
        cones.push(SupportedConeT::NonnegativeConeT(ineq));
    }
    cones
}

impl LevelProblem {
    pub(super) fn new(
        n: usize,
        eq: usize,
        single: &[Option<usize>],
        s: &QpSettings,
    ) -> Result<LevelProblem, PlanningError> {
        let ineq = single.len();
        let p = dense_upper(n);
        let a = constraint_pattern(n, eq, single);
        let (q, b) = (vec![0.0; n], vec![1.0; eq + ineq]);
        let solver = DefaultSolver::new(&p, &q, &a, &b, &cones(eq, ineq), solver_settings(s))
            .map_err(|e| PlanningError::Solver {
                level: 0,
                message: e.to_string(),
            })?;
        Ok(LevelProblem {
            solver,
            p: p.nzval,
            q,
            a: a.nzval,
            b,
        })
    }

    pub(super) fn solve(&mut self, level: usize) -> Result<(), PlanningError> {
        let failed = |e: clarabel::solver::DataUpdateError| PlanningError::Solver {
            level,
            message: e.to_string(),
        };
        self.solver
            .update_data(&self.p, &self.q, &self.a, &self.b)
            .map_err(failed)?;
        self.solver.solve();
        Ok(())
    }
}

/// `A = [J_0; …; J_{k−1}; G]` by columns on its pattern and
/// `b = [J_j q̇*; h]`, for the levels `above` (with `eq` rows in all).
#[allow(clippy::too_many_arguments)]
pub(super) fn fill_constraints(
    problem: &mut LevelProblem,
    above: &[TaskRows],
    limits: &LimitRows,
    single: &[Option<usize>],
    h: &[f64],
    x: &[f64],
    n: usize,
    eq: usize,
) {
    let mut row = 0;
    for task in above {
        for r in 0..task.rows() {
            problem.b[row] = (0..n).map(|c| task.jacobian[(r, c)] * x[c]).sum();
            row += 1;
        }
    }
    problem.b[eq..].copy_from_slice(h);
    let mut k = 0;
    for col in 0..n {
        for r in column_rows(eq, single, col) {
            problem.a[k] = if r < eq {
                equality_entry(above, r, col)
            } else {
                limits.g[(r - eq, col)]
            };
            k += 1;
        }
    }
}

/// Entry `(row, col)` of the stacked Jacobians of `tasks`.
fn equality_entry(tasks: &[TaskRows], mut row: usize, col: usize) -> f64 {
    for t in tasks {
        if row < t.rows() {
            return t.jacobian[(row, col)];
        }
        row -= t.rows();
    }
    0.0
}

pub(super) fn is_infeasible(status: SolverStatus) -> bool {
    matches!(
        status,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
    )
}
