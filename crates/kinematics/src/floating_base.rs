//! The floating base's configuration: a position and a unit quaternion,
//! moved along the screw of a local twist.

use nalgebra::{Quaternion, Translation3, UnitQuaternion};

use crate::{KinematicsError, Pose3, Vec3};

/// `M(q)` of a floating base from the first seven coordinates
/// `(x, y, z, qx, qy, qz, qw)`; a quaternion within 1e-6 of unit norm is
/// normalised.
pub(crate) fn base_motion(q: &[f64]) -> Result<Pose3, KinematicsError> {
    let quaternion = Quaternion::new(q[6], q[3], q[4], q[5]);
    let norm = quaternion.norm();
    if (norm - 1.0).abs() > 1e-6 {
        return Err(KinematicsError::InvalidParameter {
            what: "q (the floating base's quaternion qx, qy, qz, qw = q[3..7])",
            index: 3,
            value: norm,
            reason: "its norm must be 1 (within 1e-6)",
        });
    }
    Ok(Pose3::from_parts(
        Translation3::new(q[0], q[1], q[2]),
        UnitQuaternion::new_unchecked(quaternion / norm).to_rotation_matrix(),
    ))
}

/// `q ⊕ (v, ω)` of the floating base's seven coordinates: the position
/// moves by `R exp6(v, ω)`'s translation, the quaternion is multiplied by
/// `exp(ω)` on the right and normalised.
pub(crate) fn integrate_base(q: &[f64], v: &Vec3, w: &Vec3, out: &mut [f64]) {
    let quaternion = UnitQuaternion::new_normalize(Quaternion::new(q[6], q[3], q[4], q[5]));
    let step = exp6(v, w);
    let t = Vec3::new(q[0], q[1], q[2]) + quaternion * step.translation.vector;
    let r = UnitQuaternion::new_normalize(
        (quaternion * UnitQuaternion::from_scaled_axis(*w)).into_inner(),
    );
    out[..7].copy_from_slice(&[t.x, t.y, t.z, r.i, r.j, r.k, r.w]);
}

/// The rigid motion reached in unit time with the constant local twist
/// `(v, ω)`: rotation `exp([ω]×)`, translation `V(ω) v` with
/// `V = I + (1 − cos θ)/θ² [ω]× + (θ − sin θ)/θ³ [ω]×²`, `θ = |ω|`.
pub(crate) fn exp6(v: &Vec3, w: &Vec3) -> Pose3 {
    let theta2 = w.norm_squared();
    let theta = theta2.sqrt();
    // The coefficients of [ω]× and [ω]×², by their series near θ = 0.
    let (a, b) = if theta < 1e-4 {
        (0.5 - theta2 / 24.0, 1.0 / 6.0 - theta2 / 120.0)
    } else {
        let (s, c) = theta.sin_cos();
        ((1.0 - c) / theta2, (theta - s) / (theta2 * theta))
    };
    let wv = w.cross(v);
    let translation = v + wv * a + w.cross(&wv) * b;
    Pose3::from_parts(
        Translation3::from(translation),
        nalgebra::Rotation3::from_scaled_axis(*w),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp6_is_a_pure_translation_without_rotation_and_a_screw_with_it() {
        let m = exp6(&Vec3::new(1.0, 2.0, 3.0), &Vec3::zeros());
        assert_eq!(m.translation.vector, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(m.rotation.angle(), 0.0);
        // A half turn about z with a unit forward speed along x: the point
        // circles to (0, 2/π, 0) after travelling the half circle.
        let m = exp6(&Vec3::x(), &Vec3::new(0.0, 0.0, std::f64::consts::PI));
        let p = m.translation.vector;
        assert!((p - Vec3::new(0.0, 2.0 / std::f64::consts::PI, 0.0)).norm() < 1e-15);
        // Either side of the switch to the series, the translation is the
        // series to the next order.
        let (v, unit) = (Vec3::new(0.3, -0.2, 0.5), Vec3::new(0.6, 0.8, 0.0));
        for theta in [0.99e-4, 1.01e-4] {
            let w = unit * theta;
            let t2 = theta * theta;
            let a = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
            let b = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
            let series = v + w.cross(&v) * a + w.cross(&w.cross(&v)) * b;
            assert!((exp6(&v, &w).translation.vector - series).norm() < 1e-12);
        }
    }

    #[test]
    fn a_quaternion_off_unit_norm_is_refused_and_one_just_off_is_normalised() {
        let mut q = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.1];
        let error = base_motion(&q).unwrap_err().to_string();
        assert!(
            error.contains("quaternion") && error.contains("1.1"),
            "{error}"
        );
        q[6] = 1.0 + 1e-8;
        let r = base_motion(&q).unwrap().rotation;
        assert!((r.matrix() - nalgebra::Matrix3::identity()).norm() < 1e-15);
    }
}
