//! Input checks shared by the models.

use crate::KinematicsError;

/// Checks length and finiteness of a user vector.
pub(crate) fn check_vector(
    what: &'static str,
    values: &[f64],
    expected: usize,
) -> Result<(), KinematicsError> {
    if values.len() != expected {
        return Err(KinematicsError::WrongLength {
            what,
            expected,
            got: values.len(),
        });
    }
    check_finite(what, values)
}

/// Checks that every entry is finite.
pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<(), KinematicsError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(KinematicsError::NotFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}
