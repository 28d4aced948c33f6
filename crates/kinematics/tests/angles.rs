//! Absolute ↔ relative conversions of angles, rates and torques (Q-K2, Q-Y6).

mod common;

use common::strategies::planar_chain_and_q;
use manip_kinematics::{
    AngleConvention, ArmModel, PlanarChain, absolute_forces_from_joint_torques,
    absolute_from_relative, joint_torques_from_absolute_forces, relative_from_absolute,
};
use proptest::prelude::*;

proptest! {
    #[test]
    fn angles_round_trip(theta in prop::collection::vec(-4.0..4.0f64, 1..10)) {
        let mut lambda = vec![0.0; theta.len()];
        let mut back = vec![0.0; theta.len()];
        absolute_from_relative(&theta, &mut lambda);
        relative_from_absolute(&lambda, &mut back);
        for (a, b) in theta.iter().zip(&back) {
            prop_assert!((a - b).abs() < 1e-13);
        }
        relative_from_absolute(&theta, &mut lambda);
        absolute_from_relative(&lambda, &mut back);
        for (a, b) in theta.iter().zip(&back) {
            prop_assert!((a - b).abs() < 1e-13);
        }
    }

    #[test]
    fn torques_round_trip_and_preserve_power(
        tau in prop::collection::vec(-10.0..10.0f64, 1..10),
        rates in prop::collection::vec(-2.0..2.0f64, 10),
    ) {
        let n = tau.len();
        let mut q_forces = vec![0.0; n];
        let mut back = vec![0.0; n];
        absolute_forces_from_joint_torques(&tau, &mut q_forces);
        joint_torques_from_absolute_forces(&q_forces, &mut back);
        for (a, b) in tau.iter().zip(&back) {
            prop_assert!((a - b).abs() < 1e-12);
        }
        // Power τ·θ̇ = Q·λ̇ with λ̇ = Σθ̇.
        let theta_dot = &rates[..n];
        let mut lambda_dot = vec![0.0; n];
        absolute_from_relative(theta_dot, &mut lambda_dot);
        let p_joint: f64 = tau.iter().zip(theta_dot).map(|(t, w)| t * w).sum();
        let p_abs: f64 = q_forces.iter().zip(&lambda_dot).map(|(f, w)| f * w).sum();
        prop_assert!((p_joint - p_abs).abs() < 1e-11);
    }

    #[test]
    fn absolute_and_relative_chains_agree((arm, q) in planar_chain_and_q()) {
        let other = PlanarChain::new(
            arm.link_lengths(),
            arm.base(),
            match arm.angle_convention() {
                AngleConvention::Absolute => AngleConvention::Relative,
                AngleConvention::Relative => AngleConvention::Absolute,
            },
        ).unwrap();
        let mut q_other = vec![0.0; q.len()];
        match arm.angle_convention() {
            AngleConvention::Absolute => relative_from_absolute(&q, &mut q_other),
            AngleConvention::Relative => absolute_from_relative(&q, &mut q_other),
        }
        let (mut w1, mut w2) = (arm.new_workspace(), other.new_workspace());
        arm.update(&mut w1, &q).unwrap();
        other.update(&mut w2, &q_other).unwrap();
        for (a, b) in w1.joint_positions().iter().zip(w2.joint_positions()) {
            prop_assert!((a - b).norm() < 1e-12);
        }
    }
}

#[test]
fn conversion_examples() {
    let mut out = [0.0; 3];
    absolute_from_relative(&[0.1, 0.2, -0.4], &mut out);
    assert_eq!(out, [0.1, 0.1 + 0.2, 0.1 + 0.2 - 0.4]);
    absolute_forces_from_joint_torques(&[3.0, 2.0, 0.5], &mut out);
    assert_eq!(out, [1.0, 1.5, 0.5]);
}
