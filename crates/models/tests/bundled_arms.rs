//! The bundled arms: published reference poses, agreement between the URDF
//! and planar descriptions, Jacobians against finite differences.

use manip_kinematics::{
    AngleConvention, ArmModel, FrameReference, PlanarChain, SpatialChain, Vec2, Vec3,
    absolute_from_relative,
};
use manip_models::{
    BundledArm, MODELS, iiwa14_chain, load, panda_chain, planar3_urdf, thesis_4link_data, ur5_chain,
};
use nalgebra::DMatrix;

fn tip_at(arm: &SpatialChain, q: &[f64]) -> Vec3 {
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, q).unwrap();
    arm.tip_position(&ws)
}

#[test]
fn zero_poses_match_the_published_geometry() {
    // Panda flange at q = 0: x = a4 + a5 + a7 = 0.088, z = 0.333 + 0.316 + 0.384 − 0.107.
    assert!((tip_at(&panda_chain(), &[0.0; 7]) - Vec3::new(0.088, 0.0, 0.926)).norm() < 1e-12);
    // UR5 at q = 0: stretched along −x.
    let expected = Vec3::new(-0.425 - 0.392_25, -0.109_15 - 0.0823, 0.089_159 - 0.094_65);
    assert!((tip_at(&ur5_chain(), &[0.0; 6]) - expected).norm() < 1e-12);
    // iiwa straight up.
    assert!((tip_at(&iiwa14_chain(), &[0.0; 7]) - Vec3::new(0.0, 0.0, 1.306)).norm() < 1e-12);
}

#[test]
fn panda_elbow_pose_matches_hand_computation() {
    // q4 = −π/2 bends the elbow; composing the modified-DH rows by hand:
    // joint 5 sits at (0.0825 + 0.384, 0, 0.333 + 0.316 + 0.0825), joint 7
    // 0.088 below it, and the flange axis points along −x.
    let q = [0.0, 0.0, 0.0, -std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0];
    let tip = tip_at(&panda_chain(), &q);
    assert!(
        (tip - Vec3::new(0.4665 - 0.107, 0.0, 0.7315 - 0.088)).norm() < 1e-12,
        "{tip}"
    );
}

#[test]
fn planar_urdf_agrees_with_a_planar_chain() {
    let urdf = planar3_urdf();
    assert_eq!(urdf.locked_joints.len(), 0);
    assert_eq!(
        urdf.bodies.iter().map(Vec::len).collect::<Vec<_>>(),
        [1, 1, 2]
    );
    let relative =
        PlanarChain::new(&[0.5, 0.4, 0.3], Vec2::zeros(), AngleConvention::Relative).unwrap();
    let absolute =
        PlanarChain::new(&[0.5, 0.4, 0.3], Vec2::zeros(), AngleConvention::Absolute).unwrap();
    let theta = [0.4, -1.1, 0.7];
    let mut lambda = [0.0; 3];
    absolute_from_relative(&theta, &mut lambda);
    let (mut w_rel, mut w_abs, mut w_3d) = (
        relative.new_workspace(),
        absolute.new_workspace(),
        urdf.chain.new_workspace(),
    );
    relative.update(&mut w_rel, &theta).unwrap();
    absolute.update(&mut w_abs, &lambda).unwrap();
    urdf.chain.update(&mut w_3d, &theta).unwrap();
    let tip3 = urdf.chain.tip_position(&w_3d);
    for tip in [relative.tip_position(&w_rel), absolute.tip_position(&w_abs)] {
        assert!((Vec3::new(tip.x, tip.y, 0.0) - tip3).norm() < 1e-14);
    }
    // Jacobians agree too (planar rows of the 3D one, relative angles).
    let mut j2 = DMatrix::zeros(2, 3);
    relative.point_jacobian(&w_rel, 2, &relative.tip_position(&w_rel), j2.as_view_mut());
    let mut j6 = DMatrix::zeros(6, 3);
    urdf.chain
        .tip_jacobian(&w_3d, FrameReference::WorldAligned, j6.as_view_mut());
    assert!((j6.rows(0, 2) - j2).norm() < 1e-14);
}

#[test]
fn bundled_spatial_jacobians_match_finite_differences() {
    for info in MODELS.iter().filter(|m| m.space == "spatial") {
        let BundledArm::Spatial(arm) = load(info.name).unwrap() else {
            panic!("{} is spatial", info.name)
        };
        let n = arm.dof();
        assert_eq!(n, info.dof, "{}", info.name);
        let q: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64 + 1.0).sin()).collect();
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let mut j = DMatrix::zeros(6, n);
        arm.tip_jacobian(&ws, FrameReference::WorldAligned, j.as_view_mut());
        let h = 1e-6;
        for c in 0..n {
            let mut qp = q.clone();
            qp[c] += h;
            let plus = tip_at(&arm, &qp);
            qp[c] -= 2.0 * h;
            let minus = tip_at(&arm, &qp);
            let fd = (plus - minus) / (2.0 * h);
            assert!(
                (fd - j.fixed_view::<3, 1>(0, c)).norm() < 1e-8,
                "{} column {c}",
                info.name
            );
        }
    }
}

#[test]
fn planar_models_have_the_thesis_numbers() {
    let BundledArm::Planar(arm) = load("thesis-8link").unwrap() else {
        panic!()
    };
    assert_eq!(arm.link_lengths(), manip_models::THESIS_8LINK_LENGTHS);
    assert_eq!(arm.angle_convention(), AngleConvention::Absolute);
    let data = thesis_4link_data();
    assert_eq!(data.gear_ratios, [-146.0, -146.0, -98.5, -46.875]);
    assert_eq!(data.masses, [1.41, 1.41, 1.135, 0.756]);
    let BundledArm::Planar(arm4) = load("thesis-4link").unwrap() else {
        panic!()
    };
    assert_eq!(arm4.link_lengths(), data.link_lengths.as_slice());
}

#[test]
fn unknown_model_lists_the_names() {
    let e = load("kuka").unwrap_err().to_string();
    for m in MODELS {
        assert!(e.contains(m.name), "{e}");
    }
}
