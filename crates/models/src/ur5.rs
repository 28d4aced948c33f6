//! Universal Robots UR5.

use std::f64::consts::{FRAC_PI_2, PI};

use manip_kinematics::{DhConvention, DhRow, JointLimits, Pose3, SpatialChain};

/// The UR5 from its published standard DH parameters (Universal Robots), tip
/// at the tool flange. Limits ±2π rad, 3.15 rad/s, efforts 150/150/150/28/28/28 N·m.
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn ur5() -> SpatialChain {
    #[rustfmt::skip]
    let rows = [
        // name, a, alpha, d, effort
        ("shoulder_pan", 0.0, FRAC_PI_2, 0.089_159, 150.0),
        ("shoulder_lift", -0.425, 0.0, 0.0, 150.0),
        ("elbow", -0.392_25, 0.0, 0.0, 150.0),
        ("wrist_1", 0.0, FRAC_PI_2, 0.109_15, 28.0),
        ("wrist_2", 0.0, -FRAC_PI_2, 0.094_65, 28.0),
        ("wrist_3", 0.0, 0.0, 0.0823, 28.0),
    ];
    let rows = rows.map(|(name, a, alpha, d, effort)| {
        DhRow::revolute(name, a, alpha, d, 0.0).with_limits(JointLimits {
            lower: -2.0 * PI,
            upper: 2.0 * PI,
            velocity: 3.15,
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
