//! The two-row paths of the resolver: up to three levels of 2-row tasks on
//! at most [`LANES`] coordinates with the closed inverse (the thesis
//! planner's case). The Gram path ([`super::gram`]) solves them from the
//! tasks' Gram matrix; where it declines, the explicit path projects the
//! fixed-size rows with the same operations, in the same order, as the
//! general recursion (a test holds them equal bit for bit).

use super::gram;
use super::{NullSpaceUpdate, TaskPriority};
use crate::TaskRows;
use crate::dense::{LANES, axpy, dot};
use crate::pseudo_inverse::{InverseMethod, InverseReport, inverse_gram, two_row_pseudo_inverse};

impl TaskPriority {
    /// Copies the rows (as rows: `J` is column-major) and rates of 2-row
    /// tasks, at most [`super::gram::LEVELS`], for the two-row paths; the levels beyond
    /// are empty (zero).
    pub(super) fn keep_two_row_tasks(&mut self, tasks: &[TaskRows]) {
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
    /// Gram matrix ([`gram`]); `false`, with nothing solved, where
    /// that would be inaccurate.
    pub(super) fn solve_by_gram(&mut self, count: usize, det_tol: f64) -> bool {
        let Some(solution) = gram::solve(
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
    pub(super) fn make_explicit(&mut self) {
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
    pub(super) fn solve_two_row_levels(&mut self, count: usize, det_tol: f64, write_rate: bool) {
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

/// `closed_two_rows` on two rows of one block: the report and `C⁺`, by the
/// same operations on fixed-size rows, which stay in registers. `norms` are
/// the rows' `|c|²`, which the caller has at hand.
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

#[cfg(test)]
mod tests {
    use super::super::{NullSpaceUpdate, TaskPriority, TaskPrioritySettings};
    use crate::TaskRows;
    use crate::pseudo_inverse::InverseMethod;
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
