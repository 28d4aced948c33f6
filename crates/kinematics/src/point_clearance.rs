//! Distance from one point (typically the end effector) to obstacle points,
//! either isolated or joined into a polyline (docs/thesis-notes.md Q-D4).

use crate::clearance::unit_or_zero;
use crate::{Vec2, VecD, project_on_segment};

/// The nearest obstacle point to a query point (planar `D = 2`, or spatial
/// `D = 3` against solid obstacles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointClearance<const D: usize = 2> {
    /// Distance (m); `+∞` without obstacles, negative inside a solid.
    pub distance: f64,
    /// The nearest obstacle point (m); zero without obstacles.
    pub obstacle_point: VecD<D>,
    /// Vector from the query point to it (the thesis' `xde`); zero without
    /// obstacles.
    pub to_obstacle: VecD<D>,
    /// Unit vector of `to_obstacle` (zero when it is zero).
    pub direction: VecD<D>,
    /// Index of the nearest point (isolated points), of the nearest
    /// segment's first vertex (polyline) or of the nearest solid; `None`
    /// without obstacles.
    pub index: Option<usize>,
}

impl<const D: usize> PointClearance<D> {
    /// Nothing in sight.
    pub fn none() -> PointClearance<D> {
        PointClearance {
            distance: f64::INFINITY,
            obstacle_point: VecD::<D>::zeros(),
            to_obstacle: VecD::<D>::zeros(),
            direction: VecD::<D>::zeros(),
            index: None,
        }
    }
}

impl PointClearance<2> {
    /// Nothing in sight.
    pub const NONE: PointClearance<2> = PointClearance {
        distance: f64::INFINITY,
        obstacle_point: Vec2::new(0.0, 0.0),
        to_obstacle: Vec2::new(0.0, 0.0),
        direction: Vec2::new(0.0, 0.0),
        index: None,
    };

    fn at(p: &Vec2, obstacle_point: Vec2, index: usize) -> PointClearance {
        let to_obstacle = obstacle_point - p;
        PointClearance {
            distance: to_obstacle.norm(),
            obstacle_point,
            to_obstacle,
            direction: unit_or_zero(to_obstacle),
            index: Some(index),
        }
    }
}

/// The nearest of isolated obstacle points to `p`; the first one wins ties.
pub fn distance_to_points(p: &Vec2, points: &[Vec2]) -> PointClearance {
    let mut best = PointClearance::NONE;
    for (i, o) in points.iter().enumerate() {
        let c = PointClearance::at(p, *o, i);
        if c.distance < best.distance {
            best = c;
        }
    }
    best
}

/// The nearest point of the polyline joining `points` in order (the listing's
/// DistBetweenEndAndObstacle); a single point is a one-vertex polyline; the
/// first segment wins ties.
pub fn distance_to_polyline(p: &Vec2, points: &[Vec2]) -> PointClearance {
    if points.len() < 2 {
        return distance_to_points(p, points);
    }
    let mut best = PointClearance::NONE;
    for (i, pair) in points.windows(2).enumerate() {
        let r = project_on_segment(p, &pair[0], &pair[1]);
        if r.distance < best.distance {
            best = PointClearance::at(p, r.point, i);
        }
    }
    best
}
