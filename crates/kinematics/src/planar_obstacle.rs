//! Obstacles in the plane and their distance to a segment.

use crate::clearance::unit_or_zero;
use crate::{Vec2, project_on_segment};

/// An obstacle in the plane.
#[derive(Debug, Clone, PartialEq)]
pub enum PlanarObstacle {
    /// A point (the thesis' obstacle model, Q-D5: no size).
    Point(Vec2),
    /// A segment `(start, end)`.
    Segment(Vec2, Vec2),
    /// A solid disc.
    Circle {
        /// Centre (m).
        center: Vec2,
        /// Radius (m, ≥ 0).
        radius: f64,
    },
    /// Points joined in order by segments; one vertex is a point.
    Polyline(Vec<Vec2>),
}

/// Closest points between a link segment and an obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SegmentWitness {
    pub fraction: f64,
    pub arm_point: Vec2,
    pub obstacle_point: Vec2,
    pub distance: f64,
    pub direction: Vec2,
}

fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Closest points between the link `a0 → a1` and the point `p` (NearPt(p, link)).
pub(crate) fn segment_point(a0: &Vec2, a1: &Vec2, p: &Vec2) -> SegmentWitness {
    let r = project_on_segment(p, a0, a1);
    SegmentWitness {
        fraction: r.fraction,
        arm_point: r.point,
        obstacle_point: *p,
        distance: r.distance,
        direction: unit_or_zero(p - r.point),
    }
}

/// Closest points between the link `a0 → a1` and the segment `b0 → b1`.
pub(crate) fn segment_segment(a0: &Vec2, a1: &Vec2, b0: &Vec2, b1: &Vec2) -> SegmentWitness {
    let da = a1 - a0;
    let db = b1 - b0;
    let denom = cross(da, db);
    if denom != 0.0 {
        let t = cross(b0 - a0, db) / denom;
        let u = cross(b0 - a0, da) / denom;
        if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
            let x = a0 + da * t;
            return SegmentWitness {
                fraction: t,
                arm_point: x,
                obstacle_point: x,
                distance: 0.0,
                direction: Vec2::zeros(),
            };
        }
    }
    // Disjoint: the minimum is attained at an endpoint of one of the two.
    let mut best = segment_point(a0, a1, b0);
    let candidate = segment_point(a0, a1, b1);
    if candidate.distance < best.distance {
        best = candidate;
    }
    for (end, fraction) in [(a0, 0.0), (a1, 1.0)] {
        let r = project_on_segment(end, b0, b1);
        if r.distance < best.distance {
            best = SegmentWitness {
                fraction,
                arm_point: *end,
                obstacle_point: r.point,
                distance: r.distance,
                direction: unit_or_zero(r.point - end),
            };
        }
    }
    best
}

impl PlanarObstacle {
    /// Closest points between the link segment `a0 → a1` and this obstacle.
    pub(crate) fn witness(&self, a0: &Vec2, a1: &Vec2) -> SegmentWitness {
        match self {
            PlanarObstacle::Point(p) => segment_point(a0, a1, p),
            PlanarObstacle::Segment(b0, b1) => segment_segment(a0, a1, b0, b1),
            PlanarObstacle::Circle { center, radius } => {
                let mut w = segment_point(a0, a1, center);
                w.obstacle_point = center - w.direction * *radius;
                w.distance -= radius;
                w
            }
            PlanarObstacle::Polyline(points) => {
                let mut best: Option<SegmentWitness> = None;
                let mut consider = |w: SegmentWitness| {
                    if best.is_none_or(|b| w.distance < b.distance) {
                        best = Some(w);
                    }
                };
                match points.len() {
                    0 => {}
                    1 => consider(segment_point(a0, a1, &points[0])),
                    _ => {
                        for pair in points.windows(2) {
                            consider(segment_segment(a0, a1, &pair[0], &pair[1]));
                        }
                    }
                }
                best.unwrap_or(SegmentWitness {
                    fraction: 0.0,
                    arm_point: Vec2::zeros(),
                    obstacle_point: Vec2::zeros(),
                    distance: f64::INFINITY,
                    direction: Vec2::zeros(),
                })
            }
        }
    }

    /// Checks the obstacle's numbers.
    ///
    /// # Errors
    /// [`crate::KinematicsError::NotFinite`] for a non-finite coordinate,
    /// [`crate::KinematicsError::InvalidParameter`] for a negative radius.
    pub fn validate(&self) -> Result<(), crate::KinematicsError> {
        let finite = |v: &Vec2| crate::validate::check_finite("obstacle", v.as_slice());
        match self {
            PlanarObstacle::Point(p) => finite(p),
            PlanarObstacle::Segment(a, b) => finite(a).and(finite(b)),
            PlanarObstacle::Circle { center, radius } => {
                finite(center)?;
                if radius.is_nan() || *radius < 0.0 || radius.is_infinite() {
                    return Err(crate::KinematicsError::InvalidParameter {
                        what: "obstacle radius",
                        index: 0,
                        value: *radius,
                        reason: "a radius must be finite and >= 0",
                    });
                }
                Ok(())
            }
            PlanarObstacle::Polyline(points) => points.iter().try_for_each(finite),
        }
    }
}
