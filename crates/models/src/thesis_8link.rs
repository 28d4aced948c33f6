//! The 8-link planar arm of the thesis' planners.

use manip_kinematics::{AngleConvention, PlanarChain, Vec2};

/// Link lengths (m) of the reference scenario (docs/thesis-notes.md §11; the thesis
/// gives none, Q-G1).
pub const THESIS_8LINK_LENGTHS: [f64; 8] = [0.35, 0.32, 0.30, 0.30, 0.28, 0.28, 0.26, 0.25];

/// The reference start configuration, absolute angles (rad).
pub const THESIS_8LINK_Q0: [f64; 8] = [1.82, 1.426, 1.031, 0.637, 0.242, -0.152, -0.547, -0.941];

/// The 8-link planar arm, base at the origin, absolute angles.
///
/// # Panics
/// Never: the bundled lengths are valid.
pub fn thesis_8link() -> PlanarChain {
    PlanarChain::new(
        &THESIS_8LINK_LENGTHS,
        Vec2::zeros(),
        AngleConvention::Absolute,
    )
    .expect("bundled lengths are valid")
}
