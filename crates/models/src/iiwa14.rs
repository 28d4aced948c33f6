//! KUKA LBR iiwa 14 R820.

use std::f64::consts::FRAC_PI_2;

use manip_kinematics::{DhConvention, DhRow, JointLimits, Pose3, SpatialChain};

/// The iiwa 14 R820 from its standard DH parameters (link offsets 0.36,
/// 0.42, 0.40, 0.126 m), with KUKA's position limits (±170°/±120°, ±175° on
/// joint 7), speed limits (85, 85, 100, 75, 130, 135, 135 °/s) and torque
/// limits (320, 320, 176, 176, 110, 40, 40 N·m).
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn iiwa14() -> SpatialChain {
    let deg = std::f64::consts::PI / 180.0;
    #[rustfmt::skip]
    let rows = [
        // name, alpha, d, range (deg), speed (deg/s), effort
        ("iiwa_joint_1", -FRAC_PI_2, 0.36, 170.0, 85.0, 320.0),
        ("iiwa_joint_2", FRAC_PI_2, 0.0, 120.0, 85.0, 320.0),
        ("iiwa_joint_3", FRAC_PI_2, 0.42, 170.0, 100.0, 176.0),
        ("iiwa_joint_4", -FRAC_PI_2, 0.0, 120.0, 75.0, 176.0),
        ("iiwa_joint_5", -FRAC_PI_2, 0.40, 170.0, 130.0, 110.0),
        ("iiwa_joint_6", FRAC_PI_2, 0.0, 120.0, 135.0, 40.0),
        ("iiwa_joint_7", 0.0, 0.126, 175.0, 135.0, 40.0),
    ];
    let rows = rows.map(|(name, alpha, d, range, speed, effort)| {
        DhRow::revolute(name, 0.0, alpha, d, 0.0).with_limits(JointLimits {
            lower: -range * deg,
            upper: range * deg,
            velocity: speed * deg,
            effort,
        })
    });
    SpatialChain::from_dh(
        DhConvention::Standard,
        &rows,
        Pose3::identity(),
        Pose3::identity(),
    )
    .expect("bundled parameters are valid")
}
