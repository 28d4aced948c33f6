//! The error type of the robot model.

use manip_dynamics::DynamicsError;
use manip_kinematics::KinematicsError;
use thiserror::Error;

/// What can go wrong when building or querying a [`crate::Robot`].
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum RobotError {
    /// No frame has this name.
    #[error("robot `{robot}` has no frame `{name}`; the nearest are: {}", nearest.join(", "))]
    UnknownFrame {
        /// The robot's name.
        robot: String,
        /// The name asked for.
        name: String,
        /// The frames whose names are closest to it, nearest first.
        nearest: Vec<String>,
    },
    /// A vector had the wrong number of entries.
    #[error("{what}: expected {expected} values, got {got}")]
    WrongLength {
        /// Which input.
        what: &'static str,
        /// The expected length.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// A value is outside its valid range.
    #[error("{what} of joint `{joint}` = {value} is invalid: {reason}")]
    InvalidJointValue {
        /// Which quantity.
        what: &'static str,
        /// The joint's name.
        joint: String,
        /// The value.
        value: f64,
        /// What is allowed.
        reason: &'static str,
    },
    /// A joint's position limits are the wrong way round.
    #[error("joint `{joint}`: lower limit {lower} is above the upper limit {upper}")]
    InvertedLimits {
        /// The joint's name.
        joint: String,
        /// The lower limit.
        lower: f64,
        /// The upper limit.
        upper: f64,
    },
    /// The robot has no rigid-body model.
    #[error(
        "robot `{robot}` has no rigid-body model (no link has an <inertial>, or none was given)"
    )]
    NoDynamics {
        /// The robot's name.
        robot: String,
    },
    /// The kinematics rejected an input.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The dynamics rejected an input.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
}
