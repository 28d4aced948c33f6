//! The error type of the IK front end.

use manip_robot::RobotError;
use thiserror::Error;

use crate::PlanningError;

/// What can go wrong when building or stepping an [`crate::Ik`].
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum IkError {
    /// A value is outside its valid range.
    #[error("{name} = {value} is invalid: {reason}")]
    InvalidSetting {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        reason: &'static str,
    },
    /// A non-finite number in an input.
    #[error("{what}[{index}] is not finite ({value})")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// Where.
        index: usize,
        /// The value.
        value: f64,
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
    /// No obstacle, joint or task has this name or id.
    #[error("no {what} `{name}`; the nearest are: {}", if nearest.is_empty() { "(none)".to_owned() } else { nearest.join(", ") })]
    Unknown {
        /// `obstacle`, `joint` or `task`.
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The names there are, nearest first.
        nearest: Vec<String>,
    },
    /// An obstacle of this name exists already.
    #[error("an obstacle `{name}` exists already")]
    DuplicateObstacle {
        /// The name.
        name: String,
    },
    /// A new target of another kind than the task's.
    #[error("task {task} has a {expected} target, not a {given} one")]
    TargetKind {
        /// The task's id.
        task: usize,
        /// The task's kind of target.
        expected: &'static str,
        /// The kind given.
        given: &'static str,
    },
    /// The robot model refused an input (an unknown frame, a bad state).
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// A resolver refused its input or failed.
    #[error(transparent)]
    Planning(#[from] PlanningError),
}
