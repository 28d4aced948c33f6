//! Pose IK: reachable targets (the poses of random configurations within the
//! limits) are reached within the tolerances from a fixed start, every
//! iterate stays within the limits, an unreachable target is reported as
//! such with its best residual, and bad input is refused.

use manip_kinematics::nalgebra::Translation3;
use manip_kinematics::{ArmModel, Pose3, SpatialChain};
use manip_planning::{PoseIk, PoseIkOptions};

fn random_within(chain: &SpatialChain, state: &mut u64) -> Vec<f64> {
    chain
        .joint_limits()
        .iter()
        .map(|l| {
            *state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            let u = (*state >> 11) as f64 / (1u64 << 53) as f64;
            l.lower + (l.upper - l.lower) * (0.1 + 0.8 * u)
        })
        .collect()
}

fn reaches_random_targets(chain: &SpatialChain, start: &[f64]) {
    let frame = chain.frame_id("tip").unwrap();
    let mut ik = PoseIk::new(chain);
    let mut ws = chain.new_workspace();
    let mut state = 11u64;
    let options = PoseIkOptions::default();
    let (mut solved, cases) = (0, 40);
    for _ in 0..cases {
        let q = random_within(chain, &mut state);
        chain.update(&mut ws, &q).unwrap();
        let target = chain.frame_placement(&ws, frame);
        let report = ik.solve(chain, frame, &target, start, &options).unwrap();
        let found = ik.solution();
        for (v, l) in found.iter().zip(chain.joint_limits()) {
            assert!(
                *v >= l.lower && *v <= l.upper,
                "{v} outside [{}, {}]",
                l.lower,
                l.upper
            );
        }
        if report.success {
            solved += 1;
            chain.update(&mut ws, found).unwrap();
            let reached = chain.frame_placement(&ws, frame);
            let dp = (reached.translation.vector - target.translation.vector).norm();
            assert!(dp <= options.position_tolerance, "{dp}");
            assert!(report.orientation_error <= options.orientation_tolerance);
        }
    }
    assert_eq!(solved, cases, "{solved} of {cases} reached");
}

#[test]
fn the_panda_reaches_every_reachable_pose() {
    let chain = manip_models::panda_chain();
    reaches_random_targets(&chain, &[0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]);
}

#[test]
fn the_iiwa_and_the_ur5_reach_them_too() {
    reaches_random_targets(&manip_models::iiwa14_chain(), &[0.0; 7]);
    reaches_random_targets(&manip_models::ur5_chain(), &[0.0, -1.0, 1.0, 0.0, 1.0, 0.0]);
}

#[test]
fn an_unreachable_target_reports_its_best_residual() {
    let chain = manip_models::panda_chain();
    let frame = chain.frame_id("tip").unwrap();
    let far = Pose3::from_parts(Translation3::new(2.0, 0.0, 0.5), Default::default());
    let mut ik = PoseIk::new(&chain);
    let options = PoseIkOptions {
        restarts: 3,
        max_iterations: 100,
        ..PoseIkOptions::default()
    };
    let report = ik.solve(&chain, frame, &far, &[0.0; 7], &options).unwrap();
    assert!(!report.success);
    assert_eq!(report.attempts, 4);
    assert_eq!(report.iterations, 400);
    // The Panda reaches about 0.9 m: the best is about 1.1 m short.
    assert!(
        report.position_error > 0.9 && report.position_error < 1.3,
        "{report:?}"
    );
}

#[test]
fn bad_input_names_what_is_wrong() {
    let chain = manip_models::panda_chain();
    let frame = chain.frame_id("tip").unwrap();
    let mut ik = PoseIk::new(&chain);
    let target = Pose3::identity();
    let err = ik
        .solve(&chain, frame, &target, &[0.0; 6], &PoseIkOptions::default())
        .unwrap_err();
    assert!(err.to_string().contains("q0"), "{err}");
    let zero = PoseIkOptions {
        damping: 0.0,
        ..PoseIkOptions::default()
    };
    let err = ik
        .solve(&chain, frame, &target, &[0.0; 7], &zero)
        .unwrap_err();
    assert!(err.to_string().contains("damping"), "{err}");
}
