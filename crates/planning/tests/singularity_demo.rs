//! Fig. 2.2 behaviour: near a singular avoidance task the closed-form inverse
//! jumps (det(C₂C₂ᵀ) just above its 1e-9 threshold gives huge rates), while the
//! adaptive damped inverse keeps the rates bounded and still reaches the goal.
//!
//! The start configuration was found by a random search around the reference
//! start (docs/thesis-notes.md §12 reports such starts: det(C₂C₂ᵀ) of 1e-9..1e-7 and
//! rates of 100–1000 rad/s).

use manip_kinematics::Vec2;
use manip_planning::{
    InverseMethod, PlannerState, Preset, PseudoInverseGains, PseudoInverseOptions,
    PseudoInversePlanner,
};

const Q0: [f64; 8] = [
    1.835305844490525,
    1.715419165106988,
    1.1489760856672104,
    0.34889246948122615,
    0.08529000177111373,
    -0.34988884780526985,
    -0.709433092140499,
    -0.718002849869169,
];

struct Outcome {
    max_rate: f64,
    min_active_det2: f64,
    final_goal_distance: f64,
}

fn run(inverse: InverseMethod) -> Outcome {
    let gains = PseudoInverseGains::THESIS_REFERENCE;
    let options = PseudoInverseOptions {
        inverse,
        ..PseudoInverseOptions::preset(Preset::Corrected)
    };
    let arm = manip_models::thesis_8link();
    let mut planner = PseudoInversePlanner::new(&arm, gains, options, 0.01).unwrap();
    let mut state = PlannerState::at_rest(&Q0);
    let goal = Vec2::new(0.545, 0.94);
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    let mut outcome = Outcome {
        max_rate: 0.0,
        min_active_det2: f64::INFINITY,
        final_goal_distance: f64::NAN,
    };
    for _ in 0..600 {
        let report = *planner
            .step_among_points(&mut state, &goal, &obstacles)
            .unwrap();
        if report.active[1] {
            outcome.min_active_det2 = outcome.min_active_det2.min(report.dets[1]);
        }
        outcome.max_rate = state
            .dq
            .iter()
            .fold(outcome.max_rate, |m, v| m.max(v.abs()));
        outcome.final_goal_distance = report.goal_distance;
    }
    outcome
}

#[test]
fn adaptive_damping_bounds_the_rates_where_the_closed_form_jumps() {
    let closed = run(InverseMethod::THESIS);
    let adaptive = run(InverseMethod::Adaptive {
        max_damping: 0.05,
        threshold: 0.05,
    });
    // The thesis' singularity problem: an active task with det just above
    // 1e-9 (3.9e-9), rates of 683 rad/s, the run ending 0.91 m away
    // (docs/task-priority.md; 1 % for the rounding a near-singular run
    // amplifies).
    let near = |a: f64, b: f64| (a - b).abs() <= 0.01 * b;
    assert!(
        near(closed.min_active_det2, 3.9e-9),
        "min det {:e}",
        closed.min_active_det2
    );
    assert!(
        near(closed.max_rate, 683.0),
        "closed max rate {}",
        closed.max_rate
    );
    assert!(
        near(closed.final_goal_distance, 0.91),
        "closed run ends {} m away",
        closed.final_goal_distance
    );
    // Adaptive damping: rates of 1.51 rad/s at most and the goal reached.
    assert!(
        near(adaptive.max_rate, 1.51),
        "adaptive max rate {}",
        adaptive.max_rate
    );
    assert!(
        adaptive.final_goal_distance < 1e-3,
        "adaptive run ends {} m away",
        adaptive.final_goal_distance
    );
}
