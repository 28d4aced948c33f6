//! Obstacles in space (parry3d shapes) and their distance to link capsules.

use nalgebra::{Isometry3, Point3, UnitQuaternion};
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, HalfSpace, Shape};

use crate::clearance::unit_or_zero;
use crate::segment_pair::touching_normal;
use crate::{
    ArmModel, Clearance, KinematicsError, PointClearance, Pose3, ProximityWorkspace, Vec3,
    closest_points_of_segments, project_on_segment,
};

/// The shape of a spatial obstacle, in its own frame.
#[derive(Debug, Clone)]
pub enum SpatialShape {
    /// A ball centred at the frame origin.
    Ball(Ball),
    /// A box centred at the frame origin.
    Cuboid(Cuboid),
    /// A capsule (segment swept by a ball).
    Capsule(Capsule),
    /// The convex hull of points.
    ConvexHull(ConvexPolyhedron),
    /// A cylinder along the frame's y axis, centred at its origin.
    Cylinder(Cylinder),
    /// The half-space behind a plane through the frame origin (a table
    /// top, a wall), its outward normal in the frame.
    HalfSpace(HalfSpace),
}

/// A solid obstacle: a shape at a pose.
#[derive(Debug, Clone)]
pub struct SpatialObstacle {
    shape: SpatialShape,
    world_from_shape: Isometry3<f64>,
}

fn check_positive(what: &'static str, value: f64) -> Result<(), KinematicsError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(KinematicsError::InvalidParameter {
            what,
            index: 0,
            value,
            reason: "must be finite and >= 0",
        })
    }
}

fn check_point(what: &'static str, p: &Vec3) -> Result<(), KinematicsError> {
    crate::validate::check_finite(what, p.as_slice())
}

impl SpatialObstacle {
    /// A ball of `radius` (m) at `center`.
    ///
    /// # Errors
    /// Non-finite centre, negative or non-finite radius.
    pub fn ball(center: Vec3, radius: f64) -> Result<SpatialObstacle, KinematicsError> {
        check_point("ball center", &center)?;
        check_positive("ball radius", radius)?;
        Ok(SpatialObstacle {
            shape: SpatialShape::Ball(Ball::new(radius)),
            world_from_shape: Isometry3::translation(center.x, center.y, center.z),
        })
    }

    /// A box with the given half extents (m) at a pose.
    ///
    /// # Errors
    /// Non-finite pose, negative or non-finite half extents.
    pub fn cuboid(
        world_from_box: &Pose3,
        half_extents: Vec3,
    ) -> Result<SpatialObstacle, KinematicsError> {
        for h in half_extents.iter() {
            check_positive("box half extent", *h)?;
        }
        Ok(SpatialObstacle {
            shape: SpatialShape::Cuboid(Cuboid::new(half_extents)),
            world_from_shape: to_isometry(world_from_box)?,
        })
    }

    /// A capsule around the segment `a → b` (world coordinates, m).
    ///
    /// # Errors
    /// Non-finite points, negative or non-finite radius.
    pub fn capsule(a: Vec3, b: Vec3, radius: f64) -> Result<SpatialObstacle, KinematicsError> {
        check_point("capsule end", &a)?;
        check_point("capsule end", &b)?;
        check_positive("capsule radius", radius)?;
        Ok(SpatialObstacle {
            shape: SpatialShape::Capsule(Capsule::new(a.into(), b.into(), radius)),
            world_from_shape: Isometry3::identity(),
        })
    }

    /// A cylinder of `radius` (m) around the segment `a → b` (world
    /// coordinates, m), flat at both ends.
    ///
    /// # Errors
    /// Non-finite points or ends that coincide, negative or non-finite
    /// radius.
    pub fn cylinder(a: Vec3, b: Vec3, radius: f64) -> Result<SpatialObstacle, KinematicsError> {
        check_point("cylinder end", &a)?;
        check_point("cylinder end", &b)?;
        check_positive("cylinder radius", radius)?;
        let axis = b - a;
        let length = axis.norm();
        if !(length > 0.0 && length.is_finite()) {
            return Err(KinematicsError::InvalidParameter {
                what: "cylinder length",
                index: 0,
                value: length,
                reason: "the two ends must differ",
            });
        }
        // parry's cylinder runs along its local y axis.
        let rotation = UnitQuaternion::rotation_between(&Vec3::y(), &(axis / length))
            .unwrap_or_else(|| {
                UnitQuaternion::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI)
            });
        let middle = (a + b) / 2.0;
        Ok(SpatialObstacle {
            shape: SpatialShape::Cylinder(Cylinder::new(length / 2.0, radius)),
            world_from_shape: Isometry3::from_parts(middle.into(), rotation),
        })
    }

    /// The half-space behind the plane through `point` with the outward
    /// `normal` (world coordinates; the normal need not be unit): a table
    /// top is `half_space(top_centre, Vec3::z())`.
    ///
    /// # Errors
    /// A non-finite point or normal, or a zero normal.
    pub fn half_space(point: Vec3, normal: Vec3) -> Result<SpatialObstacle, KinematicsError> {
        check_point("half-space point", &point)?;
        check_point("half-space normal", &normal)?;
        let Some(normal) = nalgebra::Unit::try_new(normal, 0.0) else {
            return Err(KinematicsError::InvalidParameter {
                what: "half-space normal",
                index: 0,
                value: 0.0,
                reason: "must not be zero",
            });
        };
        Ok(SpatialObstacle {
            shape: SpatialShape::HalfSpace(HalfSpace::new(normal)),
            world_from_shape: Isometry3::translation(point.x, point.y, point.z),
        })
    }

    /// The convex hull of `points` (world coordinates, m).
    ///
    /// # Errors
    /// Non-finite points, or points whose hull has no volume
    /// ([`KinematicsError::InvalidParameter`]).
    pub fn convex_hull(points: &[Vec3]) -> Result<SpatialObstacle, KinematicsError> {
        for p in points {
            check_point("hull point", p)?;
        }
        let flat = KinematicsError::InvalidParameter {
            what: "hull points",
            index: 0,
            value: points.len() as f64,
            reason: "the points must span a volume (at least 4 points not in a plane)",
        };
        if !spans_volume(points) {
            return Err(flat);
        }
        let vertices: Vec<Point3<f64>> = points.iter().map(|p| Point3::from(*p)).collect();
        let hull = ConvexPolyhedron::from_convex_hull(&vertices).ok_or(flat)?;
        Ok(SpatialObstacle {
            shape: SpatialShape::ConvexHull(hull),
            world_from_shape: Isometry3::identity(),
        })
    }

    /// The shape.
    pub fn shape(&self) -> &SpatialShape {
        &self.shape
    }

    /// Moves the obstacle to a new pose (for moving obstacles; no allocation).
    ///
    /// # Errors
    /// A non-finite pose.
    pub fn set_pose(&mut self, world_from_shape: &Pose3) -> Result<(), KinematicsError> {
        self.world_from_shape = to_isometry(world_from_shape)?;
        Ok(())
    }

    /// The obstacle's pose.
    pub fn pose(&self) -> Pose3 {
        Pose3::from_parts(
            self.world_from_shape.translation,
            self.world_from_shape.rotation.to_rotation_matrix(),
        )
    }

    fn parry_shape(&self) -> &dyn Shape {
        match &self.shape {
            SpatialShape::Ball(s) => s,
            SpatialShape::Cuboid(s) => s,
            SpatialShape::Capsule(s) => s,
            SpatialShape::ConvexHull(s) => s,
            SpatialShape::Cylinder(s) => s,
            SpatialShape::HalfSpace(s) => s,
        }
    }

    /// Closest points between the capsule of radius `radius` around the
    /// segment `a → b` and this obstacle.
    ///
    /// Capsule and half-space obstacles are handled in closed form (also when
    /// they overlap the link or a segment crosses). For the other shapes, penetration (negative distance) is resolved by parry's
    /// EPA, which allocates; separated shapes are handled without
    /// allocation. A
    /// segment end or radius that is not finite gives a NaN distance (and
    /// no query), which the planners refuse as a non-finite result.
    pub fn clearance_to_capsule(
        &self,
        link: usize,
        a: &Vec3,
        b: &Vec3,
        radius: f64,
    ) -> Clearance<3> {
        if !(a.iter().chain(b.iter()).all(|v| v.is_finite()) && radius.is_finite()) {
            return Clearance {
                distance: f64::NAN,
                link,
                fraction: 0.0,
                arm_point: *a,
                obstacle_point: *a,
                direction: Vec3::zeros(),
                obstacle: None,
            };
        }
        if let SpatialShape::Capsule(obstacle) = &self.shape {
            return self.capsule_pair(link, a, b, radius, obstacle);
        }
        if let SpatialShape::HalfSpace(plane) = &self.shape {
            return self.capsule_plane(link, a, b, radius, plane);
        }
        let capsule = Capsule::new((*a).into(), (*b).into(), radius);
        let identity = Isometry3::identity();
        let shape = self.parry_shape();
        let (arm_point, obstacle_point, distance, direction) = match query::closest_points(
            &identity,
            &capsule,
            &self.world_from_shape,
            shape,
            f64::MAX,
        ) {
            Ok(ClosestPoints::WithinMargin(p1, p2)) => {
                let (p1, p2) = (p1.coords, p2.coords);
                (p1, p2, (p2 - p1).norm(), unit_or_zero(p2 - p1))
            }
            _ => match query::contact(&identity, &capsule, &self.world_from_shape, shape, 0.0) {
                // EPA can stop at once when the origin lies on a face of its
                // first simplex (a link through a cylinder's axis), with no
                // depth: take the overlap along its normal instead.
                Ok(Some(c)) if c.dist >= 0.0 => {
                    let n = c.normal1.into_inner();
                    let depth = self.overlap_along(&n, a, b, radius);
                    (c.point1.coords, c.point1.coords + n * -depth, -depth, n)
                }
                Ok(Some(c)) => (
                    c.point1.coords,
                    c.point2.coords,
                    c.dist,
                    c.normal1.into_inner(),
                ),
                _ => (*a, *a, 0.0, Vec3::zeros()),
            },
        };
        let fraction = project_on_segment(&arm_point, a, b).fraction;
        Clearance {
            distance,
            link,
            fraction,
            arm_point,
            obstacle_point,
            direction,
            obstacle: None,
        }
    }
}

impl SpatialObstacle {
    /// Two capsules in closed form: the distance of their segments less
    /// both radii (negative when they overlap, as deep as the radii reach
    /// past the segments' distance), along the line of the segments'
    /// closest points, or normal to both segments where they touch.
    fn capsule_pair(
        &self,
        link: usize,
        a: &Vec3,
        b: &Vec3,
        radius: f64,
        obstacle: &Capsule,
    ) -> Clearance<3> {
        let (c, d) = (
            (self.world_from_shape * obstacle.segment.a).coords,
            (self.world_from_shape * obstacle.segment.b).coords,
        );
        let pair = closest_points_of_segments(a, b, &c, &d);
        let between = pair.second - pair.first;
        let gap = between.norm();
        let direction = if gap > 0.0 {
            between / gap
        } else {
            touching_normal(&(b - a), &(d - c))
        };
        Clearance {
            distance: gap - radius - obstacle.radius,
            link,
            fraction: pair.s,
            arm_point: pair.first + direction * radius,
            obstacle_point: pair.second - direction * obstacle.radius,
            direction,
            obstacle: None,
        }
    }

    /// How far the capsule around `a → b` and this solid overlap along the
    /// unit `n` (from the capsule towards the solid): the support of the
    /// capsule along `n` plus the solid's along `−n`, the shift along `−n`
    /// that separates them.
    fn overlap_along(&self, n: &Vec3, a: &Vec3, b: &Vec3, radius: f64) -> f64 {
        let capsule = a.dot(n).max(b.dot(n)) + radius;
        let solid = self.parry_shape().as_support_map().map_or(0.0, |s| {
            let back = -*n;
            s.support_point(&self.world_from_shape, &back)
                .coords
                .dot(&back)
        });
        capsule + solid
    }

    /// A capsule and a half-space in closed form: the height above the plane
    /// of the segment's lower end, less the radius (negative below), along
    /// the inward normal. A segment parallel to the plane touches it at its
    /// middle.
    fn capsule_plane(
        &self,
        link: usize,
        a: &Vec3,
        b: &Vec3,
        radius: f64,
        plane: &HalfSpace,
    ) -> Clearance<3> {
        let normal = self.world_from_shape.rotation * plane.normal.into_inner();
        let origin = self.world_from_shape.translation.vector;
        let (ha, hb) = (normal.dot(&(a - origin)), normal.dot(&(b - origin)));
        let fraction = if ha < hb {
            0.0
        } else if hb < ha {
            1.0
        } else {
            0.5
        };
        let nearest = a + (b - a) * fraction;
        let height = ha.min(hb);
        Clearance {
            distance: height - radius,
            link,
            fraction,
            arm_point: nearest - normal * radius,
            obstacle_point: nearest - normal * height,
            direction: -normal,
            obstacle: None,
        }
    }

    /// Distance from the point `p` to this solid (negative inside, as deep as
    /// the nearest surface point), with that surface point.
    pub fn clearance_to_point(&self, p: &Vec3) -> (f64, Vec3) {
        let projection =
            self.parry_shape()
                .project_point(&self.world_from_shape, &Point3::from(*p), false);
        let surface = projection.point.coords;
        let gap = (surface - p).norm();
        if projection.is_inside {
            (-gap, surface)
        } else {
            (gap, surface)
        }
    }

    /// The distance between the axis-aligned box `lo`–`hi` and the
    /// obstacle's bounding box, 0 when they overlap; when positive, a lower
    /// bound of the distance between the obstacle and anything in the box.
    fn box_gap(&self, lo: &Vec3, hi: &Vec3) -> f64 {
        let bounds = self.parry_shape().compute_aabb(&self.world_from_shape);
        let (mins, maxs) = (bounds.mins.coords, bounds.maxs.coords);
        (0..3)
            .map(|i| (mins[i] - hi[i]).max(lo[i] - maxs[i]).max(0.0).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

/// The nearest of the solids to the point `p`; the first one wins ties.
pub fn distance_to_solids(p: &Vec3, obstacles: &[SpatialObstacle]) -> PointClearance<3> {
    let mut best = PointClearance::none();
    for (i, o) in obstacles.iter().enumerate() {
        let (distance, surface) = o.clearance_to_point(p);
        if distance < best.distance {
            // Inside, the nearest surface point lies outward: point the
            // vector into the solid, as it points to the solid outside, so
            // that moving against it always leads out.
            let to_obstacle = if distance < 0.0 {
                p - surface
            } else {
                surface - p
            };
            best = PointClearance {
                distance,
                obstacle_point: surface,
                to_obstacle,
                direction: unit_or_zero(to_obstacle),
                index: Some(i),
            };
        }
    }
    best
}

/// Whether the points' scatter has three non-negligible principal extents.
fn spans_volume(points: &[Vec3]) -> bool {
    if points.len() < 4 {
        return false;
    }
    let mean = points.iter().sum::<Vec3>() / points.len() as f64;
    let scatter = points
        .iter()
        .map(|p| (p - mean) * (p - mean).transpose())
        .sum::<crate::Mat3>();
    let eigen = scatter.symmetric_eigenvalues();
    let largest = eigen.max();
    largest > 0.0 && eigen.min() > 1e-12 * largest
}

fn to_isometry(pose: &Pose3) -> Result<Isometry3<f64>, KinematicsError> {
    check_point("pose translation", &pose.translation.vector)?;
    crate::validate::check_finite("pose rotation", pose.rotation.matrix().as_slice())?;
    Ok(Isometry3::from_parts(
        pose.translation,
        UnitQuaternion::from_rotation_matrix(&pose.rotation),
    ))
}

/// Fills `out` with the clearance of every link of a spatial arm, modelled as
/// a capsule of `link_radii[i]` (m; 0 for a bare segment) around its segment,
/// to the obstacles; the first strictly nearer obstacle wins ties.
///
/// # Panics
/// If `link_radii` or `out` do not match the arm's link count.
pub fn compute_spatial_link_clearances<A: ArmModel<3>>(
    arm: &A,
    ws: &A::Workspace,
    link_radii: &[f64],
    obstacles: &[SpatialObstacle],
    out: &mut ProximityWorkspace<3>,
) {
    let n = arm.link_count();
    assert_eq!(link_radii.len(), n, "one radius per link");
    assert_eq!(out.clearances().len(), n, "proximity workspace size");
    for (link, slot) in out.clearances_mut().iter_mut().enumerate() {
        let (a, b) = arm.link_segment(ws, link);
        let r = Vec3::repeat(link_radii[link]);
        let (lo, hi) = (a.inf(&b) - r, a.sup(&b) + r);
        let mut best = Clearance::none(link);
        for (index, obstacle) in obstacles.iter().enumerate() {
            // A gap between the boxes around the capsule and the obstacle
            // bounds their distance from below (overlapping boxes bound
            // nothing: the shapes may overlap): an obstacle that cannot be
            // strictly nearer is not measured (the result is the same).
            if best.distance.is_finite() {
                let gap = obstacle.box_gap(&lo, &hi);
                if gap > 0.0 && gap >= best.distance {
                    continue;
                }
            }
            let mut c = obstacle.clearance_to_capsule(link, &a, &b, link_radii[link]);
            if c.distance < best.distance {
                c.obstacle = Some(index);
                best = c;
            }
        }
        *slot = best;
    }
    out.sort_links();
}
