//! Franka Emika Panda.

use std::f64::consts::FRAC_PI_2;

use manip_kinematics::nalgebra::Translation3;
use manip_kinematics::{DhConvention, DhRow, JointLimits, Pose3, SpatialChain};

/// The Panda from Franka's published modified-DH parameters, tip at the
/// flange (0.107 m beyond joint 7), with Franka's joint position, velocity
/// and torque limits.
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn panda() -> SpatialChain {
    #[rustfmt::skip]
    let rows = [
        // name, a, alpha, d, lower, upper, velocity, effort
        ("panda_joint1", 0.0, 0.0, 0.333, -2.8973, 2.8973, 2.1750, 87.0),
        ("panda_joint2", 0.0, -FRAC_PI_2, 0.0, -1.7628, 1.7628, 2.1750, 87.0),
        ("panda_joint3", 0.0, FRAC_PI_2, 0.316, -2.8973, 2.8973, 2.1750, 87.0),
        ("panda_joint4", 0.0825, FRAC_PI_2, 0.0, -3.0718, -0.0698, 2.1750, 87.0),
        ("panda_joint5", -0.0825, -FRAC_PI_2, 0.384, -2.8973, 2.8973, 2.6100, 12.0),
        ("panda_joint6", 0.0, FRAC_PI_2, 0.0, -0.0175, 3.7525, 2.6100, 12.0),
        ("panda_joint7", 0.088, FRAC_PI_2, 0.0, -2.8973, 2.8973, 2.6100, 12.0),
    ];
    let rows = rows.map(|(name, a, alpha, d, lower, upper, velocity, effort)| {
        DhRow::revolute(name, a, alpha, d, 0.0).with_limits(JointLimits {
            lower,
            upper,
            velocity,
            effort,
        })
    });
    let flange = Pose3::from_parts(
        Translation3::new(0.0, 0.0, 0.107),
        manip_kinematics::nalgebra::Rotation3::identity(),
    );
    SpatialChain::from_dh(DhConvention::Modified, &rows, Pose3::identity(), flange)
        .expect("bundled parameters are valid")
}
