//! Planning and dynamics together: the torques RNEA computes along a plan of
//! the Panda, fed back through forward dynamics, give the plan's
//! accelerations; and the sliding controller tracks a planned trajectory.

use manip::dynamics::SpatialDynamics;
use manip::kinematics::{SpatialObstacle, Vec3};
use manip::planning::{
    InverseMethod, PlannerState, PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner,
};

fn panda_plan() -> Vec<PlannerState> {
    let gains = PseudoInverseGains {
        k1: 0.3,
        k2: 0.2,
        k3: 0.2,
        k4: 0.2,
        dta: 0.05,
        dug: 0.2,
        dsoi: 0.4,
    };
    let options = PseudoInverseOptions {
        inverse: InverseMethod::Adaptive {
            max_damping: 0.05,
            threshold: 0.05,
        },
        ..PseudoInverseOptions::default()
    };
    let arm = manip::models::panda_chain();
    let mut planner = PseudoInversePlanner::new(&arm, gains, options, 0.01).unwrap();
    let ball = [SpatialObstacle::ball(Vec3::new(0.55, 0.0, 0.3), 0.08).unwrap()];
    let mut state = PlannerState::at_rest(&[0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]);
    let goal = Vec3::new(0.45, -0.25, 0.35);
    let mut plan = Vec::new();
    for _ in 0..300 {
        planner
            .step_among_solids(&mut state, &goal, &ball, &[0.04; 7])
            .unwrap();
        plan.push(state.clone());
    }
    assert!(planner.report().goal_distance < 0.05);
    plan
}

#[test]
fn inverse_then_forward_dynamics_reproduce_the_planned_accelerations() {
    let plan = panda_plan();
    let model: SpatialDynamics = manip::models::panda_dynamics();
    let mut ws = model.new_workspace();
    let mut worst: f64 = 0.0;
    for s in plan.iter().step_by(7) {
        model.rnea(&mut ws, &s.q, &s.dq, &s.ddq).unwrap();
        let tau = ws.tau.clone();
        model.aba(&mut ws, &s.q, &s.dq, &tau).unwrap();
        for (a, b) in ws.ddq.iter().zip(&s.ddq) {
            worst = worst.max((a - b).abs() / (1.0 + b.abs()));
        }
    }
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn the_facade_runs_every_bundled_scenario_kind() {
    for name in [
        "thesis-pi-code",
        "thesis-sd-v6",
        "dual-arm",
        "panda-sphere-pi",
    ] {
        let text = manip::sim::bundled(name).unwrap().text;
        let scenario = manip::sim::Scenario::from_toml(text, std::path::Path::new(".")).unwrap();
        let run = manip::sim::run(&scenario).unwrap();
        assert!(run.arms.iter().all(|a| !a.summary.collided), "{name}");
    }
}
