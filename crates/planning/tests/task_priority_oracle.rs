//! Every path of the task-priority resolver against a textbook oracle: the
//! recursion of eqs. 2.30–2.31 written with explicit projectors
//! `B_i = B_{i−1}(I − N_i⁺ N_i)` and SVD pseudo-inverses (nalgebra), on
//! random well-conditioned problems.
//!
//! The paths: the general recursion (SVD and closed inverses, both
//! null-space updates), and the two-row paths of the thesis' case (up to
//! three 2-row levels on at most 8 coordinates, closed inverse, no singular
//! values), which are chosen when the resolver is made.

use manip_planning::{
    InverseMethod, NullSpaceUpdate, TaskPriority, TaskPrioritySettings, TaskRows,
};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// The textbook recursion; also returns the worst condition number
/// `σ_max/σ_min` of the levels' `C_i` (and, for the code update, `J_i`).
fn oracle(n: usize, tasks: &[TaskRows], update: NullSpaceUpdate) -> (DVector<f64>, f64) {
    let mut b = DMatrix::<f64>::identity(n, n);
    let mut qdot = DVector::<f64>::zeros(n);
    let mut worst = 1.0f64;
    for task in tasks {
        let j = &task.jacobian;
        let c = j * &b;
        worst = worst.max(condition(&c));
        let c_pinv = c.clone().pseudo_inverse(1e-12).expect("SVD converges");
        let v = &task.rate - j * &qdot;
        qdot += &c_pinv * v;
        let basis = match update {
            NullSpaceUpdate::Eq => c,
            NullSpaceUpdate::Code => {
                worst = worst.max(condition(j));
                j.clone()
            }
        };
        let basis_pinv = basis.clone().pseudo_inverse(1e-12).expect("SVD converges");
        b = &b * (DMatrix::identity(n, n) - basis_pinv * basis);
    }
    (qdot, worst)
}

fn condition(m: &DMatrix<f64>) -> f64 {
    let s = m.singular_values();
    let max = s.iter().copied().fold(0.0, f64::max);
    let min = s.iter().copied().fold(f64::INFINITY, f64::min);
    max / min
}

/// A linear congruential generator mapped to [−1, 1).
fn uniform(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// Random tasks of the given row counts on `n` coordinates whose levels are
/// all well conditioned (`σ_max/σ_min ≤ 100`), drawn again until they are.
fn well_conditioned(
    seed: u64,
    n: usize,
    rows: &[usize],
    update: NullSpaceUpdate,
) -> (Vec<TaskRows>, DVector<f64>) {
    let mut state = seed;
    for _ in 0..1000 {
        let tasks: Vec<TaskRows> = rows
            .iter()
            .map(|&m| {
                let mut t = TaskRows::new(m, n);
                t.jacobian.iter_mut().for_each(|v| *v = uniform(&mut state));
                t.rate.iter_mut().for_each(|v| *v = uniform(&mut state));
                t
            })
            .collect();
        let (qdot, worst) = oracle(n, &tasks, update);
        if worst <= 100.0 {
            return (tasks, qdot);
        }
    }
    panic!("no well-conditioned problem for n = {n}, rows {rows:?} in 1000 draws");
}

fn assert_matches_oracle(solver: &mut TaskPriority, tasks: &[TaskRows], expected: &DVector<f64>) {
    let qdot = solver.solve(tasks);
    assert_eq!(qdot.len(), expected.len());
    let scale = expected.amax().max(1.0);
    for (k, (a, e)) in qdot.iter().zip(expected.iter()).enumerate() {
        assert!(
            (a - e).abs() <= 1e-10 * scale,
            "q̇[{k}] = {a}, oracle {e} (scale {scale})"
        );
    }
    for report in solver.reports() {
        assert!(
            report.inverse.active,
            "a well-conditioned level stays active"
        );
    }
}

fn update() -> impl Strategy<Value = NullSpaceUpdate> {
    prop_oneof![Just(NullSpaceUpdate::Eq), Just(NullSpaceUpdate::Code)]
}

/// 1–4 levels of 1–3 rows, at most `n` rows in all, on 2–10 coordinates.
fn stack() -> impl Strategy<Value = (usize, Vec<usize>)> {
    (2usize..=10).prop_flat_map(|n| {
        (Just(n), prop::collection::vec(1usize..=3, 1..=4)).prop_map(|(n, mut rows)| {
            while rows.iter().sum::<usize>() > n {
                let last = rows.len() - 1;
                if rows[last] > 1 {
                    rows[last] -= 1;
                } else {
                    rows.pop();
                }
            }
            (n, rows)
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn the_general_recursion_with_the_svd_inverse_equals_the_oracle(
        (n, rows) in stack(), update in update(), seed in any::<u64>(), singular_values in any::<bool>(),
    ) {
        let (tasks, expected) = well_conditioned(seed, n, &rows, update);
        let settings = TaskPrioritySettings {
            null_update: update,
            inverse: InverseMethod::Svd { rtol: 1e-12, atol: 1e-9 },
            singular_values,
            ..TaskPrioritySettings::default()
        };
        let mut solver = TaskPriority::new(n, &rows, settings).unwrap();
        assert_matches_oracle(&mut solver, &tasks, &expected);
    }

    #[test]
    fn the_general_recursion_with_the_closed_inverse_equals_the_oracle(
        (n, rows) in stack(), update in update(), seed in any::<u64>(),
    ) {
        let (tasks, expected) = well_conditioned(seed, n, &rows, update);
        let settings = TaskPrioritySettings {
            null_update: update,
            inverse: InverseMethod::THESIS,
            singular_values: true,
            ..TaskPrioritySettings::default()
        };
        let mut solver = TaskPriority::new(n, &rows, settings).unwrap();
        assert_matches_oracle(&mut solver, &tasks, &expected);
    }

    #[test]
    fn the_two_row_paths_equal_the_oracle(
        n in 2usize..=8, levels in 1usize..=3, update in update(), seed in any::<u64>(),
    ) {
        // At most n rows in all: on two coordinates one level, on 4 two.
        let levels = levels.min(n / 2);
        let rows = vec![2; levels];
        let (tasks, expected) = well_conditioned(seed, n, &rows, update);
        let settings = TaskPrioritySettings {
            null_update: update,
            inverse: InverseMethod::THESIS,
            singular_values: false,
            ..TaskPrioritySettings::default()
        };
        let mut solver = TaskPriority::new(n, &rows, settings).unwrap();
        assert_matches_oracle(&mut solver, &tasks, &expected);
    }
}

#[test]
fn the_oracle_itself_keeps_higher_levels_exact() {
    // The oracle's eq recursion satisfies every level exactly on a feasible
    // stack: J_i q̇ = ṗ_i (a check that the oracle is the textbook one).
    let (tasks, qdot) = well_conditioned(7, 9, &[3, 2, 3], NullSpaceUpdate::Eq);
    for (i, task) in tasks.iter().enumerate() {
        let residual = (&task.jacobian * &qdot - &task.rate).amax();
        assert!(residual < 1e-12, "level {i}: {residual}");
    }
}
