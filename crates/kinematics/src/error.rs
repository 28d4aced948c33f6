//! The error type of the kinematics crate.

use thiserror::Error;

/// What can go wrong when building an arm or evaluating it on user data.
///
/// Every variant names the offending item so that a message is enough to fix
/// the input.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A vector had the wrong number of entries.
    #[error("{what}: expected {expected} values, got {got}")]
    WrongLength {
        /// Which input (for example `"q"` or `"link_lengths"`).
        what: &'static str,
        /// The length the model needs.
        expected: usize,
        /// The length that was given.
        got: usize,
    },
    /// A value was NaN or infinite where a finite number is required.
    #[error("{what}[{index}] is not finite ({value})")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// The position of the bad value.
        index: usize,
        /// The bad value.
        value: f64,
    },
    /// A model parameter is outside its valid range.
    #[error("{what}[{index}] = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// Its position.
        index: usize,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A URDF joint's `<limit>` has a value no joint can have.
    #[error("joint `{joint}`: limit {what} = {value} is invalid: {reason}")]
    InvalidJointLimit {
        /// The joint.
        joint: String,
        /// Which attribute: `velocity`, `effort`, `lower` or `upper`.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        reason: &'static str,
    },
    /// An arm needs at least one moving joint.
    #[error("an arm needs at least one joint")]
    NoJoints,
    /// A joint axis of zero length.
    #[error("joint `{joint}` has a zero-length axis")]
    ZeroAxis {
        /// The joint's name.
        joint: String,
    },
    /// The URDF text could not be read or parsed.
    #[error("cannot read URDF {source_name}: {message}")]
    UrdfParse {
        /// File path, or `<string>` for in-memory text.
        source_name: String,
        /// The parser's message.
        message: String,
    },
    /// A link name that the URDF does not contain.
    #[error("unknown link `{name}`; links are: {}", available.join(", "))]
    UnknownLink {
        /// The name asked for.
        name: String,
        /// The links of the URDF.
        available: Vec<String>,
    },
    /// A joint name that the URDF does not contain (or that cannot be locked).
    #[error("unknown joint `{name}`; joints are: {}", available.join(", "))]
    UnknownJoint {
        /// The name asked for.
        name: String,
        /// The candidate joints.
        available: Vec<String>,
    },
    /// Two collision shapes whose distance parry cannot measure.
    #[error(
        "the collision shapes of links `{first}` and `{second}` cannot be measured against each other"
    )]
    UnmeasurablePair {
        /// The first shape's link.
        first: String,
        /// The second shape's link.
        second: String,
    },
    /// A collision mesh that cannot be found or read.
    #[error("link `{link}`: cannot read collision mesh `{path}`: {message}")]
    MeshRead {
        /// The link's name.
        link: String,
        /// The mesh file, as the URDF names it and where it was looked for.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// An obstacle mesh that cannot be read, or whose hull has no volume.
    #[error("cannot use obstacle mesh `{path}`: {message}")]
    ObstacleMesh {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// A URDF collision primitive with a size it cannot have.
    #[error("link `{link}`: collision {what} = {value} must be finite and > 0")]
    InvalidCollision {
        /// The link's name.
        link: String,
        /// Which size.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// An SRDF file that cannot be read.
    #[error("SRDF: {message}")]
    SrdfParse {
        /// What is wrong, with the position.
        message: String,
    },
    /// No frame has this name.
    #[error("no frame `{name}`; the nearest are: {}", available.join(", "))]
    UnknownFrame {
        /// The name asked for.
        name: String,
        /// The frames whose names are nearest to it, nearest first (at
        /// most five).
        available: Vec<String>,
    },
    /// A frame of this name exists already.
    #[error("a frame `{name}` exists already")]
    DuplicateFrame {
        /// The name.
        name: String,
    },
    /// The tip link is not a descendant of the base link.
    #[error("link `{tip}` is not below link `{base}` in the URDF tree")]
    NoPath {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// A joint kind the chain cannot represent, on the base→tip path.
    #[error("joint `{joint}` on the base-to-tip path is {kind}, which is not supported: {reason}")]
    UnsupportedJoint {
        /// The joint's name.
        joint: String,
        /// Its kind (`mimic`, `floating`, `planar`, `spherical`).
        kind: &'static str,
        /// What to do instead.
        reason: &'static str,
    },
    /// The URDF tree is malformed (a link with two parents, a cycle, no root).
    #[error("malformed URDF tree: {0}")]
    MalformedTree(String),
}
