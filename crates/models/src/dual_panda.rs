//! Two Pandas on a turning torso, as one kinematic tree.

/// Two Franka Emika Panda arms (the links, inertials, collision capsules
/// and limits of [`crate::PANDA_URDF`], prefixed `left_` and `right_`) on a
/// torso that turns about the vertical axis (`torso_joint`, ±2.6 rad); the
/// arms' bases are 0.3 m either side of the torso axis, 0.5 m up.
pub const DUAL_PANDA_URDF: &str = include_str!("../urdf/dual_panda.urdf");

/// The tree of [`DUAL_PANDA_URDF`]: 15 coordinates (the torso, then the
/// left arm's seven, then the right arm's), the hands' flanges
/// `left_panda_link8` and `right_panda_link8` as frames.
///
/// # Panics
/// Never: the bundled file is valid (a test loads it).
pub fn dual_panda_tree() -> manip_kinematics::SpatialTree {
    manip_kinematics::SpatialTree::from_urdf_str(DUAL_PANDA_URDF).expect("bundled URDF is valid")
}
