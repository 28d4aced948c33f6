#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod angle_convention;
mod arm_model;
mod clearance;
mod collision_distances;
mod collision_model;
mod dh;
mod error;
mod floating_base;
mod frame;
mod gradients;
mod joint_limits;
mod link_clearances;
mod link_forces;
mod math;
#[cfg(feature = "urdf")]
mod mesh_shapes;
mod names;
mod planar_chain;
mod planar_obstacle;
mod point_clearance;
mod segment_pair;
mod segment_projection;
mod sin_cos;
mod spatial_chain;
mod spatial_joint;
mod spatial_obstacle;
mod spatial_tree;
#[cfg(feature = "urdf")]
mod srdf;
mod tree_arm;
#[cfg(feature = "urdf")]
mod urdf_chain;
mod urdf_collision;
#[cfg(feature = "urdf")]
mod urdf_input;
#[cfg(feature = "urdf")]
mod urdf_shapes;
#[cfg(feature = "urdf")]
mod urdf_spatial_tree;
#[cfg(feature = "urdf")]
mod urdf_tree;
mod validate;

pub use angle_convention::{
    AngleConvention, absolute_forces_from_joint_torques, absolute_from_relative,
    joint_torques_from_absolute_forces, relative_from_absolute,
};
pub use arm_model::{ArmModel, PointForce};
pub use clearance::Clearance;
pub use collision_distances::{CollisionWorkspace, PairDistance};
pub use collision_model::{CollisionModel, CollisionShape};
pub use dh::{DhConvention, DhRow};
pub use error::KinematicsError;
pub use frame::{Frame, FrameId, FrameParent, TIP, rotation_vector};
pub use gradients::{clearance_gradient, goal_distance_gradient};
pub use joint_limits::JointLimits;
pub use link_clearances::{
    ProximityWorkspace, compute_link_clearances, compute_link_clearances_to_points,
    fill_link_clearances_to_points,
};
pub use math::{Mat3, MatrixViewMut, Pose3, Real, UnitVec3, Vec2, Vec3, VecD};
#[cfg(feature = "urdf")]
pub use mesh_shapes::{MeshFallback, MeshOptions};
pub use names::{edit_distance, nearest_names};
pub use planar_chain::{PlanarChain, PlanarWorkspace};
pub use planar_obstacle::PlanarObstacle;
pub use point_clearance::{PointClearance, distance_to_points, distance_to_polyline};
pub use segment_pair::{SegmentPair, closest_points_of_segments};
pub use segment_projection::{SegmentProjection, project_on_segment};
#[doc(hidden)] // shared with manip-dynamics (the geared model); not part of the API
pub use sin_cos::sin_cos;
pub use spatial_chain::{FrameReference, SpatialChain, SpatialWorkspace};
pub use spatial_joint::{JointKind, SpatialJoint};
pub use spatial_obstacle::{
    SpatialObstacle, SpatialShape, compute_spatial_link_clearances, distance_to_solids,
};
pub use spatial_tree::{SpatialTree, TreeWorkspace};
pub use tree_arm::{
    LinkEnd, LinkPairDistance, TreeArm, TreeLink, nearest_segment_pair, segment_pair_distance,
};
#[cfg(feature = "urdf")]
pub use urdf_chain::{AttachedLink, LockedJoint, UrdfChain, UrdfInertial, UrdfOptions};
#[doc(hidden)] // shared with manip-planning (its input checks); not part of the API
pub use urdf_collision::{UrdfCollision, UrdfGeometry};
#[cfg(feature = "urdf")]
pub use urdf_input::{MAX_URDF_BYTES, MAX_URDF_DEPTH};
#[cfg(feature = "urdf")]
pub use urdf_spatial_tree::urdf_link_inertials;
pub use validate::all_finite;

/// Re-exported so users can name the matrix views of the Jacobian methods.
pub use nalgebra;
/// Re-exported for building [`SpatialObstacle`] shapes.
pub use parry3d_f64;
