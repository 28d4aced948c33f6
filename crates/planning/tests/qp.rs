//! The QP resolver: equal to the task-priority resolver when no limit is
//! active, limits never violated, the top task met when feasible, and
//! infeasible limits relaxed and reported.
#![cfg(feature = "qp")]

use manip_planning::{
    InverseMethod, LimitKind, LimitRows, NullSpaceUpdate, QpBackend, QpResolver, QpSettings,
    TaskPriority, TaskPrioritySettings, TaskRows,
};

const BACKENDS: [QpBackend; 2] = [QpBackend::ActiveSet, QpBackend::Clarabel];
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

fn tasks_strategy() -> impl Strategy<Value = (usize, Vec<TaskRows>)> {
    (3usize..=7).prop_flat_map(|n| {
        prop::collection::vec(1usize..=2, 1..=3)
            .prop_filter("rows fit", move |rows| rows.iter().sum::<usize>() <= n)
            .prop_flat_map(move |rows| {
                let total: usize = rows.iter().sum();
                (
                    Just(rows),
                    prop::collection::vec(-1.0..1.0f64, total * n),
                    prop::collection::vec(-1.0..1.0f64, total),
                )
            })
            .prop_map(move |(rows, j, v)| {
                let mut tasks = Vec::new();
                let mut at = 0;
                for m in rows {
                    let mut t = TaskRows::new(m, n);
                    for r in 0..m {
                        for c in 0..n {
                            t.jacobian[(r, c)] = j[(at + r) * n + c];
                        }
                        t.rate[r] = v[at + r];
                    }
                    at += m;
                    tasks.push(t);
                }
                (n, tasks)
            })
    })
}

/// Damping small enough that its bias on the tasks stays below 1e-6
/// (σ ≥ 0.05 on every level); the freedom left is resolved as the
/// pseudo-inverses resolve it, by the minimum-norm level.
fn settings(backend: QpBackend) -> QpSettings {
    QpSettings {
        backend,
        damping: 1e-11,
        tolerance: 1e-10,
        max_iterations: 200,
        minimum_norm: true,
    }
}

fn well_conditioned(tasks: &[TaskRows], n: usize) -> bool {
    // Every level keeps a singular value ≥ 0.05 in the null space above
    // (the lexicographic solution is then a continuous function of the data).
    let mut projector = DMatrix::<f64>::identity(n, n);
    for t in tasks {
        let c = &t.jacobian * &projector;
        let svd = c.clone().svd(true, true);
        if svd.singular_values.iter().any(|s| *s < 0.05) {
            return false;
        }
        let pinv = svd.pseudo_inverse(1e-12).unwrap();
        projector -= &pinv * &c;
    }
    true
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn without_active_limits_the_qp_equals_task_priority((n, tasks) in tasks_strategy()) {
        prop_assume!(well_conditioned(&tasks, n));
        let rows: Vec<usize> = tasks.iter().map(TaskRows::rows).collect();
        let mut reference = TaskPriority::new(n, &rows, TaskPrioritySettings {
            null_update: NullSpaceUpdate::Eq,
            inverse: InverseMethod::Svd { rtol: 1e-12, atol: 1e-12 },
            ..TaskPrioritySettings::default()
        }).unwrap();
        let expected = reference.solve(&tasks).to_vec();
        let limits = LimitRows::new(n, 0);
        for backend in BACKENDS {
            let mut qp = QpResolver::new(n, &rows, &limits.kinds, settings(backend)).unwrap();
            let got = qp.solve(&tasks, &limits).unwrap().to_vec();
            prop_assert_eq!(got.len(), expected.len());
            for (a, b) in got.iter().zip(&expected) {
                prop_assert!((a - b).abs() <= 1e-6, "{backend:?}: {got:?} vs {expected:?} {:?}", qp.report());
            }
            prop_assert!(qp.report().relaxed_rows.is_empty());
        }
    }

    #[test]
    fn limits_hold_and_the_top_task_is_met_when_feasible(
        (n, tasks) in tasks_strategy(),
        bounds in prop::collection::vec(0.2..1.0f64, 7),
        inside in prop::collection::vec(-0.5..0.5f64, 7),
    ) {
        let mut tasks = tasks;
        // Make the top task feasible: its rate is reached by a point inside the box.
        let x0 = DVector::from_fn(n, |i, _| inside[i] * bounds[i]);
        tasks[0].rate = &tasks[0].jacobian * &x0;
        let mut limits = LimitRows::new(n, 0);
        for i in 0..n {
            limits.g[(i, i)] = 1.0;
            limits.h[i] = bounds[i];
            limits.g[(n + i, i)] = -1.0;
            limits.h[n + i] = bounds[i];
        }
        let rows: Vec<usize> = tasks.iter().map(TaskRows::rows).collect();
        for backend in BACKENDS {
            let tight = QpSettings { backend, damping: 1e-10, ..QpSettings::default() };
            let mut qp = QpResolver::new(n, &rows, &limits.kinds, tight).unwrap();
            let dq = qp.solve(&tasks, &limits).unwrap().to_vec();
            prop_assert!(limits.violation(&dq) <= 1e-7, "{backend:?}: violation {}", limits.violation(&dq));
            prop_assert!(qp.report().levels[0].residual <= 1e-6, "{backend:?}: {:?}", qp.report());
        }
    }
}

#[test]
fn conflicting_limits_are_relaxed_and_reported() {
    let n = 3;
    let mut task = TaskRows::new(1, n);
    task.jacobian[(0, 1)] = 1.0;
    task.rate[0] = 0.5;
    let mut limits = LimitRows::new(n, 0);
    // q̇_0 ≤ −1 (an upper position row) and q̇_0 ≥ 1 (a lower one): no rate holds both.
    limits.g[(0, 0)] = 1.0;
    limits.h[0] = -1.0;
    limits.g[(n, 0)] = -1.0;
    limits.h[n] = -1.0;
    let mut qp = QpResolver::new(n, &[1], &limits.kinds, QpSettings::default()).unwrap();
    let dq = qp
        .solve(std::slice::from_ref(&task), &limits)
        .unwrap()
        .to_vec();
    let report = qp.report();
    assert_eq!(report.relaxed_rows, vec![0, n]);
    assert!((report.max_relaxation - 1.0).abs() < 1e-6, "{report:?}");
    assert!(dq[0].abs() < 1e-6 && (dq[1] - 0.5).abs() < 1e-6, "{dq:?}");
    assert_eq!(
        limits.kinds[n],
        LimitKind::Joint {
            joint: 0,
            upper: false
        }
    );
}

#[test]
fn shapes_are_checked() {
    let limits = LimitRows::new(2, 0);
    assert!(QpResolver::new(2, &[], &limits.kinds, QpSettings::default()).is_err());
    assert!(QpResolver::new(2, &[0], &limits.kinds, QpSettings::default()).is_err());
    let mut qp = QpResolver::new(2, &[1], &limits.kinds, QpSettings::default()).unwrap();
    let wrong = TaskRows::new(2, 2);
    assert!(qp.solve(std::slice::from_ref(&wrong), &limits).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random planar arms with tight joint limits, a goal and an obstacle
    /// point: over a run the QP planner never leaves the position limits or
    /// exceeds the velocity limits (beyond the solver's tolerance).
    #[test]
    fn planner_runs_never_violate_the_limits(
        lengths in prop::collection::vec(0.2..0.5f64, 3..=6),
        start in prop::collection::vec(-0.8..0.8f64, 6),
        width in 0.2..0.6f64,
        goal in (-0.8..0.8f64, 0.3..1.2f64),
        obstacle in (-0.6..0.6f64, 0.2..0.9f64),
    ) {
        use manip_kinematics::{AngleConvention, JointLimits, PlanarChain, Vec2};
        use manip_planning::{PlannerState, PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner, QpOptions, QpSettings, TaskResolver};
        let n = lengths.len();
        let q0: Vec<f64> = start[..n].to_vec();
        let limits: Vec<JointLimits> = q0
            .iter()
            .map(|q| JointLimits { lower: q - width, upper: q + width, velocity: 0.8, effort: f64::INFINITY })
            .collect();
        let arm = PlanarChain::new(&lengths, Vec2::zeros(), AngleConvention::Relative)
            .unwrap()
            .with_limits(&limits)
            .unwrap();
        let gains = PseudoInverseGains { k1: 0.3, k2: 0.2, k3: 0.2, k4: 0.2, dta: 0.05, dug: 0.2, dsoi: 0.4 };
        let qp = QpOptions { resolver: QpSettings { damping: 1e-4, ..QpSettings::default() }, ..QpOptions::default() };
        let options = PseudoInverseOptions { resolver: TaskResolver::Qp(qp), ..PseudoInverseOptions::default() };
        let mut planner = PseudoInversePlanner::new(&arm, gains, options, 0.01).unwrap();
        let mut state = PlannerState::at_rest(&q0);
        let (goal, obstacles) = (Vec2::new(goal.0, goal.1), [Vec2::new(obstacle.0, obstacle.1)]);
        for _ in 0..80 {
            planner.step_among_points(&mut state, &goal, &obstacles).unwrap();
            for i in 0..n {
                prop_assert!(state.q[i] <= limits[i].upper + 1e-6 && state.q[i] >= limits[i].lower - 1e-6,
                    "joint {i}: {} outside [{}, {}]", state.q[i], limits[i].lower, limits[i].upper);
                prop_assert!(state.dq[i].abs() <= 0.8 + 1e-6, "rate {}", state.dq[i]);
            }
        }
    }
}

#[test]
fn the_weighted_form_is_a_damped_least_squares_under_the_limits() {
    let n = 4;
    let mut a = TaskRows::new(2, n);
    let mut b = TaskRows::new(2, n);
    for r in 0..2 {
        for c in 0..n {
            a.jacobian[(r, c)] = ((r * 7 + c * 3) % 5) as f64 * 0.3 - 0.5;
            b.jacobian[(r, c)] = ((r * 5 + c * 2) % 7) as f64 * 0.2 - 0.6;
        }
        a.rate[r] = 0.2 * r as f64 - 0.1;
        b.rate[r] = 0.3 - 0.25 * r as f64;
    }
    let (wa, wb, damping) = (1.0, 0.25, 1e-3);
    let limits = LimitRows::new(n, 0);
    let settings = QpSettings {
        damping,
        ..QpSettings::default()
    };
    let mut qp = QpResolver::weighted(n, &[2, 2], &[wa, wb], &limits.kinds, settings).unwrap();
    let got = qp.solve(&[a.clone(), b.clone()], &limits).unwrap().to_vec();
    let normal = wa * a.jacobian.transpose() * &a.jacobian
        + wb * b.jacobian.transpose() * &b.jacobian
        + DMatrix::identity(n, n) * damping;
    let rhs = wa * a.jacobian.transpose() * &a.rate + wb * b.jacobian.transpose() * &b.rate;
    let expected = normal.lu().solve(&rhs).unwrap();
    for i in 0..n {
        assert!((got[i] - expected[i]).abs() < 1e-6, "{got:?} vs {expected}");
    }
    assert_eq!(qp.report().levels.len(), 1);
    // A bound on the largest rate holds.
    let big = (0..n)
        .max_by(|&i, &j| expected[i].abs().total_cmp(&expected[j].abs()))
        .unwrap();
    let mut bounded = LimitRows::new(n, 0);
    let bound = 0.5 * expected[big].abs();
    bounded.g[(big, big)] = 1.0;
    bounded.h[big] = bound;
    bounded.g[(n + big, big)] = -1.0;
    bounded.h[n + big] = bound;
    let dq = qp.solve(&[a, b], &bounded).unwrap().to_vec();
    assert!(
        bounded.violation(&dq) <= 1e-8 && (dq[big].abs() - bound).abs() < 1e-6,
        "{dq:?}"
    );
    assert!(QpResolver::weighted(n, &[2, 2], &[1.0], &limits.kinds, settings).is_err());
    assert!(QpResolver::weighted(n, &[2, 2], &[1.0, -1.0], &limits.kinds, settings).is_err());
}

/// An arm that starts past a position limit: both backends step it back
/// towards its range at the joint's speed limit instead of failing.
#[test]
fn a_start_outside_the_limits_recovers_towards_them() {
    use manip_kinematics::{AngleConvention, JointLimits, PlanarChain, Vec2};
    use manip_planning::{
        PlannerState, PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner, QpOptions,
        TaskResolver,
    };
    let lengths = [0.4, 0.3, 0.3];
    let limits = [JointLimits {
        lower: -1.0,
        upper: 1.0,
        velocity: 0.5,
        effort: f64::INFINITY,
    }; 3];
    let arm = PlanarChain::new(&lengths, Vec2::zeros(), AngleConvention::Relative)
        .unwrap()
        .with_limits(&limits)
        .unwrap();
    let gains = PseudoInverseGains {
        k1: 0.3,
        k2: 0.2,
        k3: 0.2,
        k4: 0.2,
        dta: 0.05,
        dug: 0.2,
        dsoi: 0.4,
    };
    for backend in BACKENDS {
        let qp = QpOptions {
            resolver: QpSettings {
                backend,
                ..QpSettings::default()
            },
            ..QpOptions::default()
        };
        let options = PseudoInverseOptions {
            resolver: TaskResolver::Qp(qp),
            ..PseudoInverseOptions::default()
        };
        let mut planner = PseudoInversePlanner::new(&arm, gains, options, 0.01).unwrap();
        // Joint 0 is 0.3 rad past its upper limit: closing half the gap in one
        // step needs 15 rad/s, the speed limit allows 0.5.
        let mut state = PlannerState::at_rest(&[1.3, 0.2, 0.1]);
        let goal = Vec2::new(0.3, 0.6);
        planner.step_among_points(&mut state, &goal, &[]).unwrap();
        let report = planner.qp_report().unwrap();
        assert!(report.relaxed_rows.is_empty(), "{backend:?}: {report:?}");
        assert!(
            (state.dq[0] + 0.5).abs() < 1e-6,
            "{backend:?}: {:?}",
            state.dq
        );
        for _ in 0..200 {
            planner.step_among_points(&mut state, &goal, &[]).unwrap();
        }
        assert!(state.q[0] <= 1.0 + 1e-9, "{backend:?}: {:?}", state.q);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Random tasks under random joint bounds and damper-like rows (any
    /// joints): both backends hold every limit they do not report relaxed,
    /// and reach the same level residuals (clarabel at a tight tolerance;
    /// the damping of 1e-3 keeps the levels well posed).
    #[test]
    fn both_backends_agree_under_joint_and_collision_rows(
        (n, tasks) in tasks_strategy(),
        bounds in prop::collection::vec(0.1..1.0f64, 7),
        rows in prop::collection::vec(-1.0..1.0f64, 3 * 7),
        margins in prop::collection::vec(0.05..0.6f64, 3),
    ) {
        let mut limits = LimitRows::new(n, 3);
        for i in 0..n {
            limits.g[(i, i)] = 1.0;
            limits.h[i] = bounds[i];
            limits.g[(n + i, i)] = -1.0;
            limits.h[n + i] = bounds[i];
        }
        for k in 0..3 {
            for c in 0..n {
                limits.g[(2 * n + k, c)] = rows[k * 7 + c];
            }
            limits.h[2 * n + k] = margins[k] - 0.3;
        }
        let level_rows: Vec<usize> = tasks.iter().map(TaskRows::rows).collect();
        let mut residuals = Vec::new();
        for backend in BACKENDS {
            let settings = QpSettings {
                backend,
                damping: 1e-3,
                tolerance: 1e-12,
                max_iterations: 400,
                minimum_norm: false,
            };
            let mut qp = QpResolver::new(n, &level_rows, &limits.kinds, settings).unwrap();
            let Ok(dq) = qp.solve(&tasks, &limits).map(<[f64]>::to_vec) else {
                // clarabel may stop short at this tolerance; the active set may not.
                prop_assert!(backend == QpBackend::Clarabel, "active set failed");
                return Ok(());
            };
            let report = qp.report().clone();
            for r in 0..limits.rows() {
                let value: f64 = (0..n).map(|c| limits.g[(r, c)] * dq[c]).sum();
                if !report.relaxed_rows.contains(&r) {
                    prop_assert!(value <= limits.h[r] + 1e-7, "{backend:?}: row {r} {value} > {}", limits.h[r]);
                }
            }
            residuals.push((report.relaxed_rows.is_empty(), report.levels.iter().map(|l| l.residual).collect::<Vec<_>>()));
        }
        // Where neither relaxed anything, the levels' residuals agree.
        if residuals[0].0 && residuals[1].0 {
            for (a, c) in residuals[0].1.iter().zip(&residuals[1].1) {
                prop_assert!((a * a - c * c).abs() <= 1e-6 * (1.0 + c * c), "residuals {:?} vs {:?}", residuals[0].1, residuals[1].1);
            }
        }
    }
}
