//! Short names for the geometric types used throughout the crate.
//!
//! Everything is `f64` (docs/thesis-notes.md Q-G6: the thesis code is single precision;
//! we are not).

/// The scalar type.
pub type Real = f64;
/// A planar vector or point (m).
pub type Vec2 = nalgebra::Vector2<f64>;
/// A spatial vector or point (m).
pub type Vec3 = nalgebra::Vector3<f64>;
/// A fixed-size vector of dimension `D` (2 for planar arms, 3 for spatial ones).
pub type VecD<const D: usize> = nalgebra::SVector<f64, D>;
/// A 3×3 matrix (rotation or inertia tensor).
pub type Mat3 = nalgebra::Matrix3<f64>;
/// A rigid transform stored as a rotation matrix and a translation.
///
/// Named `a_from_b`, it maps coordinates in frame `b` to frame `a`.
pub type Pose3 = nalgebra::IsometryMatrix3<f64>;
/// A unit vector in space.
pub type UnitVec3 = nalgebra::Unit<nalgebra::Vector3<f64>>;

/// `z × v` for a planar vector: the vector rotated by +90°.
#[inline]
pub(crate) fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// `1/x`, and 0 for `x = 0`: the inverse squared length of a segment with
/// NearPt's `k = 0` for a zero-length one (Q-D2).
#[inline]
pub(crate) fn reciprocal_or_zero(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { 1.0 / x }
}

/// A mutable view of an output matrix with any strides (column-major
/// matrices, their sub-blocks, or row-major buffers): what the Jacobian
/// methods write into. `DMatrix::as_view_mut()` converts to it.
pub type MatrixViewMut<'a> = nalgebra::DMatrixViewMut<'a, f64, nalgebra::Dyn, nalgebra::Dyn>;
