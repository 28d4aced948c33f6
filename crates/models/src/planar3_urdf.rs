//! A 3-link planar arm described in URDF.

use manip_kinematics::{UrdfChain, UrdfOptions};

/// The URDF text of the bundled 3-link planar arm (links 0.5, 0.4, 0.3 m,
/// joint axes along z, tip link `tool`).
pub const PLANAR3_URDF: &str = include_str!("../urdf/planar3.urdf");

/// The bundled 3-link planar arm loaded through the URDF loader, from `base`
/// to `tool`.
///
/// # Panics
/// Never: the bundled file is valid (a test loads it).
pub fn planar3_urdf() -> UrdfChain {
    let options = UrdfOptions {
        base_link: Some("base".to_owned()),
        tip_link: Some("tool".to_owned()),
        locked_positions: Vec::new(),
    };
    UrdfChain::from_urdf_str(PLANAR3_URDF, &options).expect("bundled URDF is valid")
}
