//! Franka Emika Panda.

use std::f64::consts::FRAC_PI_2;

use manip_kinematics::nalgebra::Translation3;
use manip_kinematics::{DhConvention, DhRow, JointLimits, Pose3, SpatialChain};

/// The Panda arm as URDF (Franka's joint frames and limits, the inertials
/// of [`panda_dynamics`], tip link `panda_link8` at the flange): the same arm
/// as [`panda_chain`] through the URDF loader, and a test file for `manip eval`.
pub const PANDA_URDF: &str = include_str!("../urdf/panda.urdf");

/// The Panda from Franka's published modified-DH parameters, tip at the
/// flange (0.107 m beyond joint 7), with Franka's joint position, velocity
/// and torque limits.
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn panda_chain() -> SpatialChain {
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

/// The Panda's rigid-body model: [`panda_chain`] with the link masses, centres of
/// mass and inertia tensors published in Franka's `franka_description`
/// (identified by Gaz et al., 2019; link frames are the modified-DH frames),
/// no hand, no armature, standard gravity along −z.
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn panda_dynamics() -> manip_dynamics::SpatialDynamics {
    use manip_dynamics::BodyInertia;
    use manip_kinematics::{Mat3, Vec3};
    #[rustfmt::skip]
    let links: [(f64, [f64; 3], [f64; 6]); 7] = [
        // mass, centre of mass, (ixx, ixy, ixz, iyy, iyz, izz)
        (4.970684, [3.875e-03, 2.081e-03, -0.1750], [7.0337e-01, -1.3900e-04, 6.7720e-03, 7.0661e-01, 1.9169e-02, 9.1170e-03]),
        (0.646926, [-3.141e-03, -2.872e-02, 3.495e-03], [7.9620e-03, -3.9250e-03, 1.0254e-02, 2.8110e-02, 7.0400e-04, 2.5995e-02]),
        (3.228604, [2.7518e-02, 3.9252e-02, -6.6502e-02], [3.7242e-02, -4.7610e-03, -1.1396e-02, 3.6155e-02, -1.2805e-02, 1.0830e-02]),
        (3.587895, [-5.317e-02, 1.04419e-01, 2.7454e-02], [2.5853e-02, 7.7960e-03, -1.3320e-03, 1.9552e-02, 8.6410e-03, 2.8323e-02]),
        (1.225946, [-1.1953e-02, 4.1065e-02, -3.8437e-02], [3.5549e-02, -2.1170e-03, -4.0370e-03, 2.9474e-02, 2.2900e-04, 8.6270e-03]),
        (1.666555, [6.0149e-02, -1.4117e-02, -1.0517e-02], [1.9640e-03, 1.0900e-04, -1.1580e-03, 4.3540e-03, 3.4100e-04, 5.4330e-03]),
        (7.35522e-01, [1.0517e-02, -4.252e-03, 6.1597e-02], [1.2516e-02, -4.2800e-04, -1.1960e-03, 1.0027e-02, -7.4100e-04, 4.8150e-03]),
    ];
    let bodies = links
        .iter()
        .enumerate()
        .map(|(i, (mass, com, [xx, xy, xz, yy, yz, zz]))| {
            let inertia = Mat3::new(*xx, *xy, *xz, *xy, *yy, *yz, *xz, *yz, *zz);
            BodyInertia::new(
                &format!("panda_link{}", i + 1),
                *mass,
                Vec3::from(*com),
                inertia,
            )
            .expect("bundled parameters are valid")
        })
        .collect();
    manip_dynamics::SpatialDynamics::new(panda_chain(), bodies)
        .expect("bundled parameters are valid")
}

/// The Panda as one [`manip_robot::Robot`]: the kinematics of [`panda_chain`] (frames `tip` and the joints' names), the rigid-body model of [`panda_dynamics`], links as capsules of 0.06 m for obstacles, the collision model of [`panda_collision`] for self-collision, and Franka's acceleration limits (15, 7.5, 10, 12.5, 15, 20, 20 rad/s²).
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn panda() -> manip_robot::Robot {
    manip_robot::Robot::from_dynamics("panda", panda_dynamics())
        .with_link_radii(&[0.06; 7])
        .and_then(|r| r.with_acceleration_limits(&[15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]))
        .and_then(|r| r.with_collision(panda_collision()))
        .expect("bundled parameters are valid")
}

/// The Panda's self-collision pairs that are not checked (SRDF): links two
/// joints apart whose capsules are always within 1 cm.
pub const PANDA_SRDF: &str = include_str!("../srdf/panda.srdf");

/// The Panda's collision model: the capsules of [`PANDA_URDF`]'s
/// `<collision>` elements (an approximation of the link shells: ten
/// capsules, 5.5 to 9 cm in radius) less the pairs of [`PANDA_SRDF`].
///
/// # Panics
/// Never: the bundled files are valid.
pub fn panda_collision() -> manip_kinematics::CollisionModel {
    let urdf = manip_kinematics::UrdfChain::from_urdf_str(PANDA_URDF, &Default::default())
        .expect("bundled URDF is valid");
    manip_kinematics::CollisionModel::from_urdf(&urdf)
        .and_then(|m| m.with_srdf(PANDA_SRDF))
        .expect("bundled files are valid")
}
