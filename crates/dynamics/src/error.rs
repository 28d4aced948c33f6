//! The error type of the dynamics crate.

use thiserror::Error;

/// Bad model parameters or inputs.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DynamicsError {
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
    /// A value was NaN or infinite where a finite number is required.
    #[error("{what}[{index}] is not finite ({value})")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// Where.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A parameter outside its valid range.
    #[error("{what}[{index}] = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// Its position.
        index: usize,
        /// Its value.
        value: f64,
        /// What is allowed.
        reason: &'static str,
    },
    /// The inertia matrix could not be factored (singular at this state).
    #[error("the inertia matrix is singular at this state")]
    SingularInertia,
    /// A body's inertial parameters are not physical.
    #[error("inertia of {body}: {reason}")]
    InvalidInertia {
        /// The body, link or joint the parameters belong to.
        body: String,
        /// What is wrong.
        reason: String,
    },
    /// The kinematic chain rejected its input.
    #[error(transparent)]
    Kinematics(#[from] manip_kinematics::KinematicsError),
}

pub(crate) fn check(
    what: &'static str,
    values: &[f64],
    expected: usize,
) -> Result<(), DynamicsError> {
    if values.len() != expected {
        return Err(DynamicsError::WrongLength {
            what,
            expected,
            got: values.len(),
        });
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(DynamicsError::NotFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}
