//! The result of a closest-point query between a link and an obstacle.

use crate::VecD;

/// The closest approach of one link to a set of obstacles.
///
/// With no obstacle the distance is `+∞`, the fraction 0 and the points and
/// direction zero (docs/thesis-notes.md Q-D1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance<const D: usize> {
    /// Distance (m). Negative when a link penetrates a solid obstacle (circle,
    /// ball, box…); 0 on contact.
    pub distance: f64,
    /// The link.
    pub link: usize,
    /// Fraction `s ∈ [0, 1]` along the link's segment of the arm's witness
    /// point (the thesis' `sam`).
    pub fraction: f64,
    /// Witness point on the arm (m): on the link's axis, or on its capsule
    /// surface for a link with a radius.
    pub arm_point: VecD<D>,
    /// Witness point on the obstacle (m).
    pub obstacle_point: VecD<D>,
    /// Unit vector from the arm towards the obstacle (zero when the witness
    /// points coincide). `∂distance/∂(arm point) = −direction`.
    pub direction: VecD<D>,
    /// Index of the nearest obstacle, `None` without obstacles.
    pub obstacle: Option<usize>,
}

impl<const D: usize> Clearance<D> {
    /// The clearance of a link that sees no obstacle.
    pub fn none(link: usize) -> Clearance<D> {
        Clearance {
            distance: f64::INFINITY,
            link,
            fraction: 0.0,
            arm_point: VecD::<D>::zeros(),
            obstacle_point: VecD::<D>::zeros(),
            direction: VecD::<D>::zeros(),
            obstacle: None,
        }
    }

    /// The vector from the arm's witness point to the obstacle's (the thesis'
    /// `xco`).
    pub fn arm_to_obstacle(&self) -> VecD<D> {
        self.obstacle_point - self.arm_point
    }
}

/// The unit vector along `v`, or zero for a zero vector.
#[inline]
pub(crate) fn unit_or_zero<const D: usize>(v: VecD<D>) -> VecD<D> {
    let n = v.norm();
    if n > 0.0 { v / n } else { VecD::<D>::zeros() }
}
