//! The error type of the planning crate.

use manip_kinematics::KinematicsError;
use thiserror::Error;

/// What can go wrong when configuring or running a planner.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PlanningError {
    /// A setting is outside its valid range.
    #[error("{name} = {value} is invalid: {reason}")]
    InvalidSetting {
        /// The setting's name, as in the scenario files.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        reason: &'static str,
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
    /// A non-finite number in an input, or produced by a step.
    #[error("{what}[{index}] is not finite ({value})")]
    NotFinite {
        /// Which quantity.
        what: &'static str,
        /// Where.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The kinematics rejected an input.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The QP solver failed on a level (not infeasibility, which is handled).
    #[error("QP level {level}: {message}")]
    Solver {
        /// The priority level (0-based).
        level: usize,
        /// The solver's status.
        message: String,
    },
}

pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<(), PlanningError> {
    if manip_kinematics::all_finite(values) {
        return Ok(());
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(PlanningError::NotFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

pub(crate) fn check_length(
    what: &'static str,
    values: &[f64],
    expected: usize,
) -> Result<(), PlanningError> {
    if values.len() == expected {
        check_finite(what, values)
    } else {
        Err(PlanningError::WrongLength {
            what,
            expected,
            got: values.len(),
        })
    }
}

/// `Ok` when `value` is finite and `> 0`.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<(), PlanningError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PlanningError::InvalidSetting {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// `Ok` when `value` is finite and `>= 0`.
pub(crate) fn check_non_negative(name: &'static str, value: f64) -> Result<(), PlanningError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(PlanningError::InvalidSetting {
            name,
            value,
            reason: "must be finite and >= 0",
        })
    }
}

/// Refuses an obstacle point that is not finite (a solid placed there would
/// keep its last pose).
pub(crate) fn check_finite_points(points: &[manip_kinematics::Vec3]) -> Result<(), PlanningError> {
    for p in points {
        check_finite("obstacle position", p.as_slice())?;
    }
    Ok(())
}
