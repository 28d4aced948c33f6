//! The QP planner's two backends give the same runs: the bundled QP
//! scenarios' summaries agree within 1e-6 with `backend = "active-set"`
//! (the default) and `backend = "clarabel"`, and both stay inside the
//! limits.

use std::path::Path;

use manip_planning::TaskResolver;
use manip_sim::{PlannerChoice, Scenario, Summary};

/// The scenario's summary with `backend` set in its `[planner.qp]`.
fn summary(name: &str, backend: &str) -> Summary {
    let text = manip_sim::bundled(name).unwrap().text;
    let line = format!("backend = \"{backend}\"");
    let text = if text.contains("[planner.qp]\n") {
        text.replace("[planner.qp]\n", &format!("[planner.qp]\n{line}\n"))
    } else {
        format!("{text}\n[planner.qp]\n{line}\n")
    };
    let mut scenario = Scenario::from_toml(&text, Path::new(".")).unwrap();
    // clarabel to its tightest: with a damping of 1e-6 the freedom the
    // levels leave is flat to 1e-6, where an interior point at its default
    // tolerance (1e-8) places the rate only to about 1e-3.
    if let PlannerChoice::PseudoInverse(_, options) = &mut scenario.arms[0].planner
        && let TaskResolver::Qp(qp) = &mut options.resolver
    {
        qp.resolver.tolerance = 1e-13;
        qp.resolver.max_iterations = 400;
    }
    let run = manip_sim::run(&scenario).unwrap();
    run.arms[0].summary.clone()
}

#[test]
fn the_bundled_qp_runs_agree_with_either_backend() {
    for name in ["limits-qp", "panda-sphere-qp"] {
        let (a, c) = (summary(name, "active-set"), summary(name, "clarabel"));
        for (what, x, y) in [
            (
                "final_goal_distance",
                a.final_goal_distance,
                c.final_goal_distance,
            ),
            (
                "min_goal_distance",
                a.min_goal_distance,
                c.min_goal_distance,
            ),
            ("min_clearance", a.min_clearance, c.min_clearance),
            ("max_joint_rate", a.max_joint_rate, c.max_joint_rate),
            (
                "max_limit_violation",
                a.max_limit_violation,
                c.max_limit_violation,
            ),
        ] {
            assert!(
                (x - y).abs() <= 1e-6,
                "{name} {what}: active-set {x}, clarabel {y}"
            );
        }
        assert_eq!(
            (a.reached, a.collided, a.steps),
            (c.reached, c.collided, c.steps),
            "{name}"
        );
        assert!(
            a.max_limit_violation <= 1e-9 && c.max_limit_violation <= 1e-9,
            "{name}"
        );
    }
}
