//! The steepest-descent rate is minus the gradient of its index function
//! (finite differences, planar arms in both conventions and spatial arms),
//! and the qualitative finding of Fig. 2.13.

use manip_kinematics::{
    AngleConvention, ArmModel, PlanarChain, PlanarObstacle, ProximityWorkspace, SpatialObstacle,
    Vec2, Vec3, compute_link_clearances, compute_spatial_link_clearances,
};
use manip_planning::{
    Fig213Variant, ObstaclePotential, ObstacleTerms, PlannerState, SteepestDescentGains,
    SteepestDescentOptions, SteepestDescentPlanner, steepest_descent_rate,
};
use proptest::prelude::*;

const GAINS: SteepestDescentGains = SteepestDescentGains::THESIS_REFERENCE;

/// The unscheduled index function whose descent the rate is:
/// `k1 d_eg − k2 Σ ln d_i` (code) or `k1 d_eg + k2 Σ 1/d_i` (inverse).
fn index<const D: usize>(
    deg: f64,
    proximity: &ProximityWorkspace<D>,
    options: SteepestDescentOptions,
) -> f64 {
    let distances: Vec<f64> = match options.obstacle_terms {
        ObstacleTerms::AllLinks => proximity.clearances().iter().map(|c| c.distance).collect(),
        ObstacleTerms::NearestLink => vec![proximity.nearest(0).distance],
    };
    let obstacle: f64 = distances
        .iter()
        .map(|&d| match options.obstacle_potential {
            ObstaclePotential::Code => -d.ln(),
            ObstaclePotential::Inverse => 1.0 / d,
        })
        .sum();
    GAINS.k1 * deg + GAINS.k2 * obstacle
}

fn all_options() -> Vec<SteepestDescentOptions> {
    let mut out = Vec::new();
    for terms in [ObstacleTerms::AllLinks, ObstacleTerms::NearestLink] {
        for potential in [ObstaclePotential::Code, ObstaclePotential::Inverse] {
            out.push(SteepestDescentOptions {
                obstacle_terms: terms,
                obstacle_potential: potential,
                gain_schedule: false,
                use_filter: false,
            });
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn planar_rate_is_minus_the_index_gradient(
        lengths in prop::collection::vec(0.1..0.5f64, 2..=8),
        q_seed in prop::collection::vec(-3.0..3.0f64, 8),
        relative in prop::bool::ANY,
        goal in (-1.5..1.5f64, -1.5..1.5f64),
        obstacles in prop::collection::vec((-1.5..1.5f64, -1.5..1.5f64), 1..=3),
    ) {
        let n = lengths.len();
        let convention = if relative { AngleConvention::Relative } else { AngleConvention::Absolute };
        let arm = PlanarChain::new(&lengths, Vec2::zeros(), convention).unwrap();
        let q = &q_seed[..n];
        let goal = Vec2::new(goal.0, goal.1);
        let points: Vec<PlanarObstacle> = obstacles.iter().map(|&(x, y)| PlanarObstacle::Point(Vec2::new(x, y))).collect();
        let mut ws = arm.new_workspace();
        let mut prox = ProximityWorkspace::new(n);
        let (mut raw, mut scratch) = (vec![0.0; n], Vec::new());
        for options in all_options() {
            arm.update(&mut ws, q).unwrap();
            compute_link_clearances(&arm, &ws, &points, &mut prox);
            prop_assume!(prox.min_distance() > 0.02);
            let deg = steepest_descent_rate(&arm, &ws, &goal, &prox, &GAINS, &options, &mut raw, &mut scratch);
            prop_assume!(deg > 1e-3);
            let h = 1e-6;
            for c in 0..n {
                let mut f = [0.0; 2];
                for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
                    let mut qq = q.to_vec();
                    qq[c] += sign * h;
                    arm.update(&mut ws, &qq).unwrap();
                    compute_link_clearances(&arm, &ws, &points, &mut prox);
                    f[k] = index((arm.tip_position(&ws) - goal).norm(), &prox, options);
                }
                let fd = (f[0] - f[1]) / (2.0 * h);
                prop_assert!((raw[c] + fd).abs() < 1e-5 * (1.0 + fd.abs()), "{options:?} column {c}: rate {} vs −∇f {}", raw[c], -fd);
            }
        }
    }

    #[test]
    fn spatial_rate_is_minus_the_index_gradient(
        q in prop::collection::vec(-2.0..2.0f64, 7),
        goal in (-0.6..0.6f64, -0.6..0.6f64, 0.2..1.0f64),
        ball in (-0.6..0.6f64, -0.6..0.6f64, 0.0..1.0f64),
    ) {
        let arm = manip_models::panda_chain();
        let goal = Vec3::new(goal.0, goal.1, goal.2);
        let obstacles = [SpatialObstacle::ball(Vec3::new(ball.0, ball.1, ball.2), 0.05).unwrap()];
        let radii = [0.0; 7];
        let mut ws = arm.new_workspace();
        let mut prox = ProximityWorkspace::new(7);
        let (mut raw, mut scratch) = (vec![0.0; 7], Vec::new());
        for options in all_options() {
            arm.update(&mut ws, &q).unwrap();
            compute_spatial_link_clearances(&arm, &ws, &radii, &obstacles, &mut prox);
            prop_assume!(prox.min_distance() > 0.02);
            let deg = steepest_descent_rate(&arm, &ws, &goal, &prox, &GAINS, &options, &mut raw, &mut scratch);
            prop_assume!(deg > 1e-3);
            let h = 1e-6;
            for c in 0..7 {
                let mut f = [0.0; 2];
                for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
                    let mut qq = q.clone();
                    qq[c] += sign * h;
                    arm.update(&mut ws, &qq).unwrap();
                    compute_spatial_link_clearances(&arm, &ws, &radii, &obstacles, &mut prox);
                    f[k] = index((arm.tip_position(&ws) - goal).norm(), &prox, options);
                }
                let fd = (f[0] - f[1]) / (2.0 * h);
                prop_assert!((raw[c] + fd).abs() < 1e-5 * (1.0 + fd.abs()), "{options:?} column {c}: rate {} vs −∇f {}", raw[c], -fd);
            }
        }
    }
}

/// Sign changes of every joint rate over the last `window` steps of a run of
/// a Fig. 2.13 variant on the reference scenario, and the final goal distance.
fn chatter(variant: Fig213Variant, window: usize) -> (usize, f64) {
    let arm = manip_models::thesis_8link();
    let mut planner =
        SteepestDescentPlanner::new(&arm, GAINS, SteepestDescentOptions::variant(variant), 0.01)
            .unwrap();
    let mut state = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
    let (goal, obstacles) = (
        Vec2::new(0.545, 0.94),
        [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)],
    );
    let steps = 600;
    let mut previous = vec![0.0f64; 8];
    let mut changes = 0;
    for n in 0..steps {
        planner
            .step_among_points(&mut state, &goal, &obstacles)
            .unwrap();
        if n >= steps - window {
            changes += state
                .dq
                .iter()
                .zip(&previous)
                .filter(|(a, b): &(&f64, &f64)| a.signum() != b.signum() && **b != 0.0)
                .count();
        }
        previous.copy_from_slice(&state.dq);
    }
    (changes, planner.report().goal_distance)
}

#[test]
fn the_gain_schedule_removes_the_chatter_near_the_goal_and_the_filter_reduces_it() {
    // Fig. 2.13 on the reference scenario: sign changes of the joint rates
    // over the last 200 of 600 steps (8 joints: at most 1600).
    use Fig213Variant::{V1, V2, V3, V4, V5, V6};
    let count = |v| chatter(v, 200);
    let [c1, c2, c3, c4, c5, c6] = [V1, V2, V3, V4, V5, V6].map(count);
    let counts = [c1.0, c2.0, c3.0, c4.0, c5.0, c6.0];
    // Without filter and schedule, (1) nearest link and (4) all links, every
    // joint flips at nearly every step: measured 1488 and 1551.
    assert!(c1.0 >= 1400 && c4.0 >= 1400, "{counts:?}");
    // The filter alone, (2) and (5), reduces it about fourfold: 414 and 380.
    assert!(
        (300..=500).contains(&c2.0) && (300..=500).contains(&c5.0),
        "{counts:?}"
    );
    // The gain schedule, (3) and (6), removes it: 1 sign change each.
    assert!(c3.0 <= 5 && c6.0 <= 5, "{counts:?}");
    // Every variant still ends within 1 cm of the goal.
    for (k, (_, distance)) in [c1, c2, c3, c4, c5, c6].iter().enumerate() {
        assert!(*distance < 0.01, "variant {}: {distance} m", k + 1);
    }
}
