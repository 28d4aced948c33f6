//! Universal Robots UR5.

use std::f64::consts::{FRAC_PI_2, PI};

use manip_kinematics::{DhConvention, DhRow, JointLimits, Pose3, SpatialChain};

/// The UR5 from its published standard DH parameters (Universal Robots), tip
/// at the tool flange. Limits ±2π rad, 3.15 rad/s, efforts 150/150/150/28/28/28 N·m.
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn ur5_chain() -> SpatialChain {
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

/// The UR5's rigid-body model: [`ur5_chain`] with the link masses and centres of
/// mass Universal Robots publishes for its DH frames (3.7, 8.393, 2.33,
/// 1.219, 1.219, 0.1879 kg), and rotational inertias of uniform solid
/// cylinders of the links' sizes (radius 6 cm; the shoulder and wrist
/// housings along their joint axes, the upper arm and forearm along their
/// lengths), the approximation ROS' `ur_description` uses. No armature,
/// standard gravity along −z.
///
/// The inertias are approximations, not identified values: use this model
/// to exercise controllers, and a URDF with identified parameters for
/// model-based control of a real UR5.
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn ur5_dynamics() -> manip_dynamics::SpatialDynamics {
    use manip_dynamics::BodyInertia;
    use manip_kinematics::{Mat3, Vec3};
    #[rustfmt::skip]
    let links: [(f64, [f64; 3], f64, f64, usize); 6] = [
        // mass (kg), centre of mass in DH frame i (m), cylinder radius and
        // length (m), cylinder axis in DH frame i (0 = x, 2 = z)
        (3.7,    [0.0, -0.025_61, 0.001_93],  0.06,   0.15,     2),
        (8.393,  [0.2125, 0.0, 0.113_36],     0.06,   0.425,    0),
        (2.33,   [0.15, 0.0, 0.0265],         0.06,   0.392_25, 0),
        (1.219,  [0.0, -0.0018, 0.016_34],    0.06,   0.12,     2),
        (1.219,  [0.0, 0.0018, 0.016_34],     0.06,   0.12,     2),
        (0.1879, [0.0, 0.0, -0.001_159],      0.0375, 0.0345,   2),
    ];
    // (a, alpha) of each standard DH row: DH frame i is body frame i
    // followed by Tx(a) Rx(alpha).
    let a_alpha = [
        (0.0, FRAC_PI_2),
        (-0.425, 0.0),
        (-0.392_25, 0.0),
        (0.0, FRAC_PI_2),
        (0.0, -FRAC_PI_2),
        (0.0, 0.0),
    ];
    let bodies = links
        .iter()
        .zip(a_alpha)
        .enumerate()
        .map(|(i, ((mass, com, radius, length, axis), (a, alpha)))| {
            let across = mass * (3.0 * radius * radius + length * length) / 12.0;
            let mut principal = Vec3::from_element(across);
            principal[*axis] = mass * radius * radius / 2.0;
            let r = manip_kinematics::nalgebra::Rotation3::from_axis_angle(&Vec3::x_axis(), alpha);
            let com_body = Vec3::new(a, 0.0, 0.0) + r * Vec3::from(*com);
            let inertia: Mat3 =
                r.matrix() * Mat3::from_diagonal(&principal) * r.matrix().transpose();
            BodyInertia::new(&format!("ur5_link{}", i + 1), *mass, com_body, inertia)
                .expect("bundled parameters are valid")
        })
        .collect();
    manip_dynamics::SpatialDynamics::new(ur5_chain(), bodies).expect("bundled parameters are valid")
}

/// The UR5 as one [`manip_robot::Robot`]: the kinematics of [`ur5_chain`], the rigid-body model of [`ur5_dynamics`], links as capsules of 0.06 m, no acceleration limits (Universal Robots publishes none per joint).
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn ur5() -> manip_robot::Robot {
    manip_robot::Robot::from_dynamics("ur5", ur5_dynamics())
        .with_link_radii(&[0.06; 6])
        .expect("bundled parameters are valid")
}
