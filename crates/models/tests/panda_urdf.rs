//! The bundled Panda URDF and the DH model with Franka's inertials describe
//! the same arm: placements, Jacobians and every dynamics quantity agree.

use manip_dynamics::SpatialDynamics;
use manip_kinematics::nalgebra::DMatrix;
use manip_kinematics::{FrameReference, UrdfChain, UrdfOptions};

#[test]
fn panda_urdf_matches_the_dh_model() {
    let urdf = UrdfChain::from_urdf_str(manip_models::PANDA_URDF, &UrdfOptions::default()).unwrap();
    assert_eq!(urdf.tip_link, "panda_link8");
    let from_urdf = SpatialDynamics::from_urdf(&urdf).unwrap();
    let from_dh = manip_models::panda_dynamics();
    let (mut wu, mut wd) = (from_urdf.new_workspace(), from_dh.new_workspace());
    let q = [0.3, -0.5, 0.4, -1.9, 0.2, 1.6, 0.7];
    let dq = [0.8, -0.6, 0.5, 0.9, -1.2, 0.7, 1.5];
    let ddq = [1.1, 0.4, -0.7, 0.3, 2.0, -1.5, 0.6];
    from_urdf.crba(&mut wu, &q).unwrap();
    from_dh.crba(&mut wd, &q).unwrap();
    for (a, b) in wu
        .kinematics
        .world_from_body()
        .iter()
        .zip(wd.kinematics.world_from_body())
    {
        assert!((a.to_homogeneous() - b.to_homogeneous()).amax() < 1e-14);
    }
    let tip = (wu.kinematics.world_from_tip().to_homogeneous()
        - wd.kinematics.world_from_tip().to_homogeneous())
    .amax();
    assert!(tip < 1e-14);
    let (mut ju, mut jd) = (DMatrix::zeros(6, 7), DMatrix::zeros(6, 7));
    urdf.chain.tip_jacobian(
        &wu.kinematics,
        FrameReference::WorldAligned,
        ju.as_view_mut(),
    );
    from_dh.chain().tip_jacobian(
        &wd.kinematics,
        FrameReference::WorldAligned,
        jd.as_view_mut(),
    );
    assert!((ju - jd).amax() < 1e-14);
    assert!((&wu.mass_matrix - &wd.mass_matrix).amax() < 1e-13);
    from_urdf.coriolis_matrix(&mut wu, &q, &dq).unwrap();
    from_dh.coriolis_matrix(&mut wd, &q, &dq).unwrap();
    assert!((&wu.coriolis - &wd.coriolis).amax() < 1e-13);
    from_urdf.rnea(&mut wu, &q, &dq, &ddq).unwrap();
    from_dh.rnea(&mut wd, &q, &dq, &ddq).unwrap();
    for (a, b) in wu.tau.iter().zip(&wd.tau) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
}
