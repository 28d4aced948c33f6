//! Properties of the task-priority resolver over random problems.

use manip_planning::{
    InverseMethod, InverseScratch, NullSpaceUpdate, TaskPriority, TaskPrioritySettings, TaskRows,
    pseudo_inverse,
};
use nalgebra::DMatrix;
use proptest::prelude::*;

/// 1–4 tasks of 1–3 rows on 3–9 coordinates, entries in [−1, 1].
fn problem() -> impl Strategy<Value = (usize, Vec<TaskRows>)> {
    (3usize..=9, prop::collection::vec(1usize..=3, 1..=4)).prop_flat_map(|(n, rows)| {
        let tasks: Vec<_> = rows
            .iter()
            .map(|&m| {
                (
                    prop::collection::vec(-1.0..1.0f64, m * n),
                    prop::collection::vec(-1.0..1.0f64, m),
                )
                    .prop_map(move |(j, p)| {
                        let mut t = TaskRows::new(m, n);
                        for r in 0..m {
                            for c in 0..n {
                                t.jacobian[(r, c)] = j[r * n + c];
                            }
                        }
                        t.rate.copy_from_slice(&p);
                        t
                    })
            })
            .collect();
        (Just(n), tasks)
    })
}

fn solver(
    n: usize,
    tasks: &[TaskRows],
    null_update: NullSpaceUpdate,
    inverse: InverseMethod,
) -> TaskPriority {
    let rows: Vec<usize> = tasks.iter().map(TaskRows::rows).collect();
    TaskPriority::new(
        n,
        &rows,
        TaskPrioritySettings {
            null_update,
            inverse,
            ..Default::default()
        },
    )
    .unwrap()
}

/// Whether every level's `C_k` of the last solve is well posed: each of its
/// singular values is either clearly nonzero (≥ 3e-2 for these O(1) entries,
/// and ≥ 1 % of the largest) or rounding noise (≤ 1e-12). In between, any
/// inverse amplifies the rounding of the projections by `|J|/σ` (squared
/// for the closed form), and the properties below hold only to that accuracy.
fn well_posed(solver: &TaskPriority, tasks: &[TaskRows]) -> bool {
    tasks.iter().enumerate().all(|(k, t)| {
        let mut c = DMatrix::zeros(t.rows(), t.dof());
        solver.task_matrix(k, &mut c);
        let sigma = c.singular_values();
        let max = sigma.max();
        sigma
            .iter()
            .all(|&s| (s >= 1e-2 * max && s >= 3e-2) || s <= 1e-12)
    })
}

const SVD: InverseMethod = InverseMethod::Svd {
    rtol: 1e-12,
    atol: 1e-9,
};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn feasible_first_level_is_met_exactly((n, tasks) in problem()) {
        prop_assume!(tasks[0].rows() < n);
        let j = tasks[0].jacobian.clone();
        let sigma = j.singular_values();
        prop_assume!(sigma.min() > 1e-3);
        // The listing's code update only guarantees it for two levels (Q-P2:
        // a third level disturbs the first).
        let updates: &[NullSpaceUpdate] =
            if tasks.len() <= 2 { &[NullSpaceUpdate::Eq, NullSpaceUpdate::Code] } else { &[NullSpaceUpdate::Eq] };
        // Stacks that are not well posed for a resolver are not checked; a
        // case with none checked is rejected, and proptest fails the test
        // when it rejects too many.
        let mut checked = 0;
        for &update in updates {
            for inverse in [InverseMethod::THESIS, SVD] {
                let mut s = solver(n, &tasks, update, inverse);
                let qdot = s.solve(&tasks).to_vec();
                if well_posed(&s, &tasks) {
                    checked += 1;
                    prop_assert!(tasks[0].residual(&qdot) <= 1e-10, "{update:?} {inverse:?}: {}", tasks[0].residual(&qdot));
                }
            }
        }
        prop_assume!(checked > 0);
    }

    #[test]
    fn lower_levels_do_not_disturb_higher_ones((n, tasks) in problem()) {
        // With the eq update each level is solved in the null space of all
        // levels above: adding levels below k never changes J_k q̇ for k
        // above them (compare the solution with and without the last level).
        prop_assume!(tasks.len() >= 2);
        let mut full = solver(n, &tasks, NullSpaceUpdate::Eq, SVD);
        let qdot_full = full.solve(&tasks).to_vec();
        prop_assume!(well_posed(&full, &tasks));
        let head = &tasks[..tasks.len() - 1];
        let mut partial = solver(n, head, NullSpaceUpdate::Eq, SVD);
        let qdot_head = partial.solve(head).to_vec();
        for t in head {
            let a = &t.jacobian * nalgebra::DVector::from_column_slice(&qdot_full);
            let b = &t.jacobian * nalgebra::DVector::from_column_slice(&qdot_head);
            prop_assert!((&a - &b).amax() <= 1e-9 * (1.0 + a.amax()), "{a} vs {b}");
        }
    }

    #[test]
    fn eq_projector_is_idempotent_symmetric_and_annihilates_the_tasks((n, tasks) in problem()) {
        let mut s = solver(n, &tasks, NullSpaceUpdate::Eq, SVD);
        s.solve(&tasks);
        let mut b = DMatrix::zeros(n, n);
        s.null_space(&mut b);
        prop_assert!((&b * &b - &b).abs().max() < 1e-9, "idempotent");
        prop_assert!((&b - b.transpose()).abs().max() < 1e-9, "symmetric");
        for t in &tasks {
            prop_assert!((&t.jacobian * &b).abs().max() < 1e-8, "J B = 0");
        }
    }

    #[test]
    fn damped_and_adaptive_gains_are_bounded(
        entries in prop::collection::vec(-1.0..1.0f64, 2 * 7),
        scale in prop::sample::select(vec![1.0, 1e-3, 1e-6, 0.0]),
        damping in 0.01..0.5f64,
    ) {
        // Rows nearly (or exactly) parallel: the second row is the first plus a small perturbation.
        let n = 7;
        let mut c_t = vec![0.0; 2 * n];
        for k in 0..n {
            c_t[k] = entries[k];
            c_t[n + k] = entries[k] + scale * entries[n + k];
        }
        let mut scratch = InverseScratch::new(n, 2);
        let mut out = vec![0.0; 2 * n];
        for method in [InverseMethod::Damped { damping }, InverseMethod::Adaptive { max_damping: damping, threshold: 0.1 }] {
            let report = pseudo_inverse(method, &c_t, 2, (1e-12, 1e-6), &mut scratch, &mut out);
            prop_assert!(out.iter().all(|v| v.is_finite()));
            let pinv = DMatrix::from_column_slice(n, 2, &out);
            let norm = pinv.singular_values().max();
            if report.damping > 0.0 {
                prop_assert!(norm <= 1.0 / (2.0 * report.damping) + 1e-9, "{method:?}: {norm} > 1/(2λ)");
            }
            if let InverseMethod::Damped { damping } = method {
                prop_assert!(norm <= 1.0 / (2.0 * damping) + 1e-9);
            }
        }
    }

    #[test]
    fn robust_inverses_never_produce_non_finite_rates((n, mut tasks) in problem(), copy in 0usize..4) {
        // Make the problem singular: duplicate a row of the first task into another task.
        let source = tasks[0].jacobian.row(0).into_owned();
        let k = copy % tasks.len();
        tasks[k].jacobian.set_row(0, &source);
        for inverse in [SVD, InverseMethod::Damped { damping: 0.05 }, InverseMethod::Adaptive { max_damping: 0.05, threshold: 0.05 }] {
            for update in [NullSpaceUpdate::Eq, NullSpaceUpdate::Code] {
                let mut s = solver(n, &tasks, update, inverse);
                prop_assert!(s.solve(&tasks).iter().all(|v| v.is_finite()));
            }
        }
    }
}
