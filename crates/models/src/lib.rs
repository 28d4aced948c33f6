//! Bundled arms for manip: the thesis' planar arms and 3D arms from their
//! published kinematic parameters.
//!
//! | name | arm | dof |
//! |---|---|---|
//! | `thesis-8link` | the thesis' 8-link planar planner arm (docs/thesis-notes.md §11), absolute angles | 8 |
//! | `thesis-4link` | the thesis' 4-link geared planar arm (tracking chapter), absolute angles, with its inertial data | 4 |
//! | `planar3-urdf` | a 3-link planar arm described in URDF (ships with the crate) | 3 |
//! | `ur5` | Universal Robots UR5, standard DH | 6 |
//! | `panda` | Franka Emika Panda, modified DH, flange tip | 7 |
//! | `iiwa14` | KUKA LBR iiwa 14 R820, standard DH | 7 |
//!
//! ```
//! use manip_models::{BundledArm, load};
//! let arm = load("panda")?;
//! assert_eq!(arm.dof(), 7);
//! assert!(matches!(load("pnada"), Err(e) if e.to_string().contains("panda")));
//! # Ok::<(), manip_models::ModelError>(())
//! ```
#![warn(missing_docs)]

mod catalog;
mod dual_panda;
mod iiwa14;
mod panda;
mod panda_hand;
mod planar3_urdf;
mod thesis_4link;
mod thesis_8link;
mod ur5;

pub use catalog::{BundledArm, MODELS, ModelError, ModelInfo, load, robot};
pub use dual_panda::{DUAL_PANDA_URDF, dual_panda_tree};
pub use iiwa14::{iiwa14, iiwa14_chain, iiwa14_dynamics};
pub use panda::{PANDA_SRDF, PANDA_URDF, panda, panda_chain, panda_collision, panda_dynamics};
pub use panda_hand::{PANDA_HAND_URDF, panda_hand_tree};
pub use planar3_urdf::{PLANAR3_URDF, planar3_urdf};
pub use thesis_4link::{
    GearedPlanarArmData, thesis_4link, thesis_4link_data, thesis_4link_dynamics,
};
pub use thesis_8link::{THESIS_8LINK_LENGTHS, THESIS_8LINK_Q0, thesis_8link};
pub use ur5::{ur5, ur5_chain, ur5_dynamics};
