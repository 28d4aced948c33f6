//! The nearest point of a segment to a point (the thesis' NearPt).

use crate::VecD;

/// Where a point projects onto a segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentProjection<const D: usize> {
    /// Fraction `k ∈ [0, 1]` along the segment of the nearest point.
    pub fraction: f64,
    /// The nearest point of the segment (m).
    pub point: VecD<D>,
    /// Distance from the query point to it (m).
    pub distance: f64,
}

/// The nearest point of the segment `start → end` to `p` (NearPt).
///
/// `k = ((p − start)·(end − start)) / |end − start|²` clamped to `[0, 1]`; for
/// a zero-length segment `k = 0`, the distance to the point (Q-D2).
///
/// # Examples
/// ```
/// use manip_kinematics::{project_on_segment, Vec2};
/// let r = project_on_segment(&Vec2::new(0.3, 0.4), &Vec2::zeros(), &Vec2::new(1.0, 0.0));
/// assert!((r.fraction - 0.3).abs() < 1e-15 && (r.distance - 0.4).abs() < 1e-15);
/// ```
#[inline]
pub fn project_on_segment<const D: usize>(
    p: &VecD<D>,
    start: &VecD<D>,
    end: &VecD<D>,
) -> SegmentProjection<D> {
    let along = end - start;
    let length_squared = along.norm_squared();
    let fraction = if length_squared == 0.0 {
        0.0
    } else {
        ((p - start).dot(&along) / length_squared).clamp(0.0, 1.0)
    };
    let point = start + along * fraction;
    SegmentProjection {
        fraction,
        point,
        distance: (point - p).norm(),
    }
}
