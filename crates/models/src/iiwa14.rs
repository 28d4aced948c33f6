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
pub fn iiwa14_chain() -> SpatialChain {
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

/// The iiwa 14's rigid-body model: [`iiwa14_chain`] with the link masses, centres
/// of mass and principal moments of inertia tabulated by the Explicit
/// robotics library (Lachner et al.) for the arm standing straight up
/// (6.404, 7.89, 2.54, 4.82, 1.76, 2.5, 0.42 kg; principal axes along the
/// world axes in that pose), carried into the DH body frames by the forward
/// kinematics at `q = 0`. The table's small sideways joint offsets (1 to 6
/// cm) are not in the DH chain. No armature, standard gravity along −z.
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn iiwa14_dynamics() -> manip_dynamics::SpatialDynamics {
    use manip_dynamics::BodyInertia;
    use manip_kinematics::{ArmModel, Mat3, Vec3};
    #[rustfmt::skip]
    let links: [(f64, [f64; 3], [f64; 3]); 7] = [
        // mass (kg), centre of mass in the world at q = 0 (m), principal
        // moments about it along world x, y, z (kg·m²)
        (6.404, [0.0, -0.014, 0.2545],  [0.069, 0.071, 0.02]),
        (7.89,  [0.0, 0.003, 0.424],    [0.08, 0.08, 0.01]),
        (2.54,  [0.0, 0.019, 0.6905],   [0.02, 0.02, 0.06]),
        (4.82,  [0.0, -0.009, 0.866],   [0.04, 0.03, 0.01]),
        (1.76,  [0.0, -0.013, 1.0585],  [0.01, 0.01, 0.01]),
        (2.5,   [0.0, -0.002, 1.196],   [0.007, 0.006, 0.005]),
        (0.42,  [0.0, 0.0, 1.2706],     [0.0003, 0.0003, 0.0005]),
    ];
    let chain = iiwa14_chain();
    let mut ws = chain.new_workspace();
    chain
        .update(&mut ws, &[0.0; 7])
        .expect("seven finite angles");
    let bodies = links
        .iter()
        .zip(ws.world_from_body())
        .enumerate()
        .map(|(i, ((mass, com, principal), world_from_body))| {
            let r = world_from_body.rotation;
            let com_body = r.inverse() * (Vec3::from(*com) - world_from_body.translation.vector);
            let inertia: Mat3 =
                r.matrix().transpose() * Mat3::from_diagonal(&Vec3::from(*principal)) * r.matrix();
            BodyInertia::new(&format!("iiwa_link_{}", i + 1), *mass, com_body, inertia)
                .expect("bundled parameters are valid")
        })
        .collect();
    manip_dynamics::SpatialDynamics::new(chain, bodies).expect("bundled parameters are valid")
}

/// The iiwa 14 as one [`manip_robot::Robot`]: the kinematics of [`iiwa14_chain`], the rigid-body model of [`iiwa14_dynamics`], links as capsules of 0.07 m, no acceleration limits (KUKA publishes none).
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn iiwa14() -> manip_robot::Robot {
    manip_robot::Robot::from_dynamics("iiwa14", iiwa14_dynamics())
        .with_link_radii(&[0.07; 7])
        .expect("bundled parameters are valid")
}
