//! The closest points of two segments, and the signed distance of two
//! capsules built on them.

use crate::{Vec3, VecD};

/// The closest points of two segments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentPair<const D: usize> {
    /// Fraction along the first segment of its closest point.
    pub s: f64,
    /// Fraction along the second segment of its closest point.
    pub t: f64,
    /// The closest point of the first segment (m).
    pub first: VecD<D>,
    /// The closest point of the second segment (m).
    pub second: VecD<D>,
}

/// The closest points of the segments `p1 → q1` and `p2 → q2`: minimise
/// `|p1 + s (q1 − p1) − p2 − t (q2 − p2)|` over `s, t ∈ [0, 1]` (for
/// parallel segments, one of the closest pairs; a zero-length segment is
/// its point).
///
/// # Examples
/// ```
/// use manip_kinematics::{closest_points_of_segments, Vec3};
/// let pair = closest_points_of_segments(
///     &Vec3::new(-1.0, 0.0, 0.0), &Vec3::new(1.0, 0.0, 0.0),
///     &Vec3::new(0.5, -1.0, 2.0), &Vec3::new(0.5, 1.0, 2.0),
/// );
/// assert_eq!((pair.s, pair.t), (0.75, 0.5));
/// assert_eq!((pair.second - pair.first).norm(), 2.0);
/// ```
pub fn closest_points_of_segments<const D: usize>(
    p1: &VecD<D>,
    q1: &VecD<D>,
    p2: &VecD<D>,
    q2: &VecD<D>,
) -> SegmentPair<D> {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let (s, t) = if a == 0.0 && e == 0.0 {
        (0.0, 0.0)
    } else if a == 0.0 {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e == 0.0 {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            // The unclamped optimum on the first segment, then the second
            // segment's nearest point to it, re-clamped against the first.
            let b = d1.dot(&d2);
            let denominator = a * e - b * b;
            let s = if denominator > 0.0 {
                ((b * f - c * e) / denominator).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let t = (b * s + f) / e;
            if t < 0.0 {
                ((-c / a).clamp(0.0, 1.0), 0.0)
            } else if t > 1.0 {
                (((b - c) / a).clamp(0.0, 1.0), 1.0)
            } else {
                (s, t)
            }
        }
    };
    SegmentPair {
        s,
        t,
        first: p1 + d1 * s,
        second: p2 + d2 * t,
    }
}

/// A unit vector normal to `u` (and to `v` when they are not parallel):
/// the separating direction of two segments that touch.
pub(crate) fn touching_normal(u: &Vec3, v: &Vec3) -> Vec3 {
    let across = u.cross(v);
    if across.norm() > 1e-12 * u.norm() * v.norm() && across.norm() > 0.0 {
        return across.normalize();
    }
    // Parallel (or a point): any normal of the one that has a direction.
    let axis = if u.norm() > 0.0 { *u } else { *v };
    if axis.norm() == 0.0 {
        return Vec3::z();
    }
    let least = axis.iamin();
    let mut other = Vec3::zeros();
    other[least] = 1.0;
    axis.cross(&other).normalize()
}

#[cfg(test)]
mod tests {
    use super::{closest_points_of_segments, touching_normal};
    use crate::Vec3;

    /// The closest pair by brute force over a grid of both fractions.
    fn brute_force(p1: &Vec3, q1: &Vec3, p2: &Vec3, q2: &Vec3) -> f64 {
        let mut best = f64::INFINITY;
        for i in 0..=400 {
            for j in 0..=400 {
                let (s, t) = (f64::from(i) / 400.0, f64::from(j) / 400.0);
                let d = (p1 + (q1 - p1) * s - p2 - (q2 - p2) * t).norm();
                best = best.min(d);
            }
        }
        best
    }

    #[test]
    fn matches_a_brute_force_search() {
        let segments = [
            (
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.5, 1.0, 0.3],
                [0.5, -1.0, 0.3],
            ),
            (
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [2.0, 1.0, 0.0],
                [3.0, 1.0, 0.0],
            ),
            (
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.2, 0.5, 0.0],
                [0.9, 0.5, 0.0],
            ),
            (
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 0.0],
                [0.2, 0.5, 0.0],
                [0.9, 0.5, 0.0],
            ),
            (
                [0.3, 0.3, 0.3],
                [0.3, 0.3, 0.3],
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 0.0],
            ),
            (
                [0.1, -0.4, 0.2],
                [0.7, 0.9, -0.3],
                [-0.5, 0.2, 0.8],
                [0.4, 0.1, -0.6],
            ),
            (
                [0.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [-1.0, -1.0, 0.0],
                [-0.5, -0.5, 0.0],
            ),
        ];
        for (p1, q1, p2, q2) in segments {
            let (p1, q1, p2, q2) = (p1.into(), q1.into(), p2.into(), q2.into());
            let pair = closest_points_of_segments(&p1, &q1, &p2, &q2);
            let distance = (pair.second - pair.first).norm();
            assert!(
                (distance - brute_force(&p1, &q1, &p2, &q2)).abs() < 1e-5,
                "{p1:?} {q1:?} {p2:?} {q2:?}"
            );
            assert!((0.0..=1.0).contains(&pair.s) && (0.0..=1.0).contains(&pair.t));
        }
    }

    #[test]
    fn touching_normals_are_unit_and_normal() {
        for (u, v) in [
            (Vec3::x(), Vec3::y()),
            (Vec3::x(), Vec3::x() * 2.0),
            (Vec3::new(0.3, -0.2, 0.9), Vec3::zeros()),
            (Vec3::zeros(), Vec3::zeros()),
        ] {
            let n = touching_normal(&u, &v);
            assert!(
                (n.norm() - 1.0).abs() < 1e-15
                    && n.dot(&u).abs() < 1e-15
                    && n.dot(&v).abs() < 1e-15
            );
        }
    }
}
