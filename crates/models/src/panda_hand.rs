//! The Panda with its hand and fingers, as one kinematic tree.

/// The Panda of [`crate::PANDA_URDF`] with Franka's hand on its flange: the
/// hand link (rotated −45° about the flange axis), its TCP frame
/// `panda_hand_tcp` 0.1034 m out, and the two finger joints
/// (`panda_finger_joint1`, prismatic 0–0.04 m, and `panda_finger_joint2`,
/// which mimics it), franka_description's frames and limits.
pub const PANDA_HAND_URDF: &str = include_str!("../urdf/panda_hand.urdf");

/// The tree of [`PANDA_HAND_URDF`]: 8 coordinates (the arm's seven and the
/// finger opening), the second finger following the first.
///
/// # Panics
/// Never: the bundled file is valid (a test loads it).
pub fn panda_hand_tree() -> manip_kinematics::SpatialTree {
    manip_kinematics::SpatialTree::from_urdf_str(PANDA_HAND_URDF).expect("bundled URDF is valid")
}
