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
    if all_finite(values) {
        return Ok(());
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(KinematicsError::NotFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Whether every entry is finite, in one branch-free pass that vectorises:
/// `v · 0` is 0 for a finite `v` and NaN for an infinite or NaN one, so the
/// sum of them is 0 exactly when every entry is finite. The input checks of
/// the step functions use it before they search for the offending entry.
///
/// ```
/// assert!(manip_kinematics::all_finite(&[1.0, -2.0, 0.0]));
/// assert!(!manip_kinematics::all_finite(&[1.0, f64::INFINITY]));
/// assert!(!manip_kinematics::all_finite(&[f64::NAN]));
/// ```
#[inline]
pub fn all_finite(values: &[f64]) -> bool {
    let (blocks, rest) = values.as_chunks::<4>();
    let mut acc = [0.0f64; 4];
    for b in blocks {
        for k in 0..4 {
            acc[k] += b[k] * 0.0;
        }
    }
    let tail: f64 = rest.iter().map(|v| v * 0.0).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail == 0.0
}
