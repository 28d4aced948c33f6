//! The list of bundled arms and loading them by name.

use manip_kinematics::{ArmModel, PlanarChain, SpatialChain, SpatialTree};
use thiserror::Error;

/// One bundled arm, as listed by `manip models`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelInfo {
    /// The name to load it by.
    pub name: &'static str,
    /// What it is and where its numbers come from.
    pub description: &'static str,
    /// Number of coordinates.
    pub dof: usize,
    /// `planar`, `spatial` (a chain) or `tree` (a spatial tree).
    pub space: &'static str,
}

/// Every bundled arm.
pub const MODELS: [ModelInfo; 8] = [
    ModelInfo {
        name: "thesis-8link",
        description: "the thesis' 8-link planar planner arm (docs/thesis-notes.md §11), absolute angles",
        dof: 8,
        space: "planar",
    },
    ModelInfo {
        name: "thesis-4link",
        description: "the thesis' 4-link geared planar arm with the listing's inertial data, absolute angles",
        dof: 4,
        space: "planar",
    },
    ModelInfo {
        name: "planar3-urdf",
        description: "3-link planar arm (0.5, 0.4, 0.3 m) loaded from the bundled URDF",
        dof: 3,
        space: "spatial",
    },
    ModelInfo {
        name: "ur5",
        description: "Universal Robots UR5, published standard DH parameters",
        dof: 6,
        space: "spatial",
    },
    ModelInfo {
        name: "panda",
        description: "Franka Emika Panda, published modified DH parameters, flange tip",
        dof: 7,
        space: "spatial",
    },
    ModelInfo {
        name: "iiwa14",
        description: "KUKA LBR iiwa 14 R820, standard DH parameters",
        dof: 7,
        space: "spatial",
    },
    ModelInfo {
        name: "dual-panda",
        description: "two Pandas (their URDF) on a torso turning about the vertical, one URDF tree",
        dof: 15,
        space: "tree",
    },
    ModelInfo {
        name: "panda-hand",
        description: "the Panda URDF with Franka's hand and two fingers, the second a mimic of the first",
        dof: 8,
        space: "tree",
    },
];

/// A bundled arm of either kind.
#[derive(Debug, Clone, PartialEq)]
pub enum BundledArm {
    /// A planar chain.
    Planar(PlanarChain),
    /// A spatial chain.
    Spatial(SpatialChain),
    /// A spatial tree.
    Tree(SpatialTree),
}

impl BundledArm {
    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        match self {
            BundledArm::Planar(a) => a.dof(),
            BundledArm::Spatial(a) => a.dof(),
            BundledArm::Tree(t) => t.dof(),
        }
    }
}

/// Loading a bundled arm failed.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// No bundled arm has this name.
    #[error("unknown model `{name}`; models are: {}", MODELS.map(|m| m.name).join(", "))]
    Unknown {
        /// The name asked for.
        name: String,
    },
    /// A planar arm or a tree asked for as a [`manip_robot::Robot`] (a
    /// robot is a chain).
    #[error("model `{name}` is not a spatial chain; robots are: panda, ur5, iiwa14, planar3-urdf")]
    NotSpatial {
        /// The name asked for.
        name: String,
    },
}

/// The bundled spatial arm called `name` as one [`manip_robot::Robot`]
/// (kinematics, dynamics, link capsules and limits): `panda`, `ur5`,
/// `iiwa14` or `planar3-urdf`.
///
/// ```
/// let robot = manip_models::robot("iiwa14")?;
/// assert_eq!((robot.name(), robot.dof()), ("iiwa14", 7));
/// assert!(manip_models::robot("thesis-8link").is_err());
/// # Ok::<(), manip_models::ModelError>(())
/// ```
///
/// # Errors
/// [`ModelError::Unknown`] listing the valid names;
/// [`ModelError::NotSpatial`] for a planar arm.
///
/// # Panics
/// Never: the bundled parameters are valid.
pub fn robot(name: &str) -> Result<manip_robot::Robot, ModelError> {
    Ok(match name {
        "panda" => crate::panda(),
        "ur5" => crate::ur5(),
        "iiwa14" => crate::iiwa14(),
        "planar3-urdf" => manip_robot::Robot::from_urdf_chain(name, &crate::planar3_urdf())
            .expect("the bundled URDF is valid"),
        "thesis-8link" | "thesis-4link" | "dual-panda" | "panda-hand" => {
            return Err(ModelError::NotSpatial {
                name: name.to_owned(),
            });
        }
        _ => {
            return Err(ModelError::Unknown {
                name: name.to_owned(),
            });
        }
    })
}

/// The bundled arm called `name` (see [`MODELS`]).
///
/// # Errors
/// [`ModelError::Unknown`], listing the valid names.
pub fn load(name: &str) -> Result<BundledArm, ModelError> {
    Ok(match name {
        "thesis-8link" => BundledArm::Planar(crate::thesis_8link()),
        "thesis-4link" => BundledArm::Planar(crate::thesis_4link()),
        "planar3-urdf" => BundledArm::Spatial(crate::planar3_urdf().chain),
        "ur5" => BundledArm::Spatial(crate::ur5_chain()),
        "panda" => BundledArm::Spatial(crate::panda_chain()),
        "iiwa14" => BundledArm::Spatial(crate::iiwa14_chain()),
        "dual-panda" => BundledArm::Tree(crate::dual_panda_tree()),
        "panda-hand" => BundledArm::Tree(crate::panda_hand_tree()),
        _ => {
            return Err(ModelError::Unknown {
                name: name.to_owned(),
            });
        }
    })
}
