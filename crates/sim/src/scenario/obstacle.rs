//! `[[obstacles]]`: points, balls and the solids of spatial scenarios, each
//! with the keys of its shape and no others.

use std::path::Path;

use manip_kinematics::nalgebra::{Rotation3, Translation3};
use manip_kinematics::{Pose3, SpatialObstacle, Vec3};

use super::file::{ObstacleSpec, ShapeSpec};
use super::{MovingPoint, finite, vector};
use crate::error::ScenarioError;

/// The shape of an obstacle, at its pose at `t = 0`; it moves with its point.
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleShape {
    /// A ball of the point's radius (a point for radius 0).
    Ball,
    /// A box centred at the point.
    Box {
        /// Half the side lengths (m).
        half_extents: [f64; 3],
        /// Roll, pitch, yaw (rad).
        rpy: [f64; 3],
    },
    /// A capsule around the segment `from → to`, of the point's radius.
    Capsule {
        /// One end (m).
        from: [f64; 3],
        /// The other end (m).
        to: [f64; 3],
    },
    /// A cylinder around `from → to`, of the point's radius.
    Cylinder {
        /// One end (m).
        from: [f64; 3],
        /// The other end (m).
        to: [f64; 3],
    },
    /// The half-space behind the plane through the point.
    HalfSpace {
        /// The plane's outward normal.
        normal: [f64; 3],
    },
    /// A convex hull: its vertices in world coordinates at `t = 0`.
    Mesh {
        /// The file, as the scenario names it.
        file: String,
        /// The hull's points (m).
        vertices: Vec<[f64; 3]>,
    },
}

impl MovingPoint {
    /// The obstacle as a solid at its pose at `t = 0`, `None` for a ball
    /// (the planners measure balls from the point and radius).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the obstacle when its shape cannot
    /// be made (a validated scenario's obstacles always can).
    pub fn solid(&self, k: &str) -> Result<Option<SpatialObstacle>, ScenarioError> {
        let v = |a: &[f64; 3]| Vec3::new(a[0], a[1], a[2]);
        let p = |i: usize| self.position.get(i).copied().unwrap_or(0.0);
        let centre = Vec3::new(p(0), p(1), p(2));
        let made = match &self.shape {
            ObstacleShape::Ball => return Ok(None),
            ObstacleShape::Box { half_extents, rpy } => {
                let pose = Pose3::from_parts(
                    Translation3::from(centre),
                    Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
                );
                SpatialObstacle::cuboid(&pose, v(half_extents))
            }
            ObstacleShape::Capsule { from, to } => {
                SpatialObstacle::capsule(v(from), v(to), self.radius)
            }
            ObstacleShape::Cylinder { from, to } => {
                SpatialObstacle::cylinder(v(from), v(to), self.radius)
            }
            ObstacleShape::HalfSpace { normal } => SpatialObstacle::half_space(centre, v(normal)),
            ObstacleShape::Mesh { vertices, .. } => {
                let points: Vec<Vec3> = vertices.iter().map(v).collect();
                SpatialObstacle::convex_hull(&points)
            }
        };
        made.map(Some)
            .map_err(|e| ScenarioError::invalid(k, e.to_string()))
    }
}

/// Validates obstacle `k` of a scenario in `dim` dimensions; `base_dir`
/// resolves a mesh file.
pub(super) fn build_obstacle(
    k: &str,
    spec: &ObstacleSpec,
    dim: usize,
    base_dir: &Path,
) -> Result<MovingPoint, ScenarioError> {
    let shape_kind = spec.shape.unwrap_or(ShapeSpec::Ball);
    if dim == 2 && shape_kind != ShapeSpec::Ball {
        return Err(ScenarioError::Unsupported {
            key: format!("{k}.shape"),
            message: "planar obstacles are points (docs/thesis-notes.md Q-D5)".into(),
        });
    }
    let given = [
        ("radius", spec.radius.is_some()),
        ("half_extents", spec.half_extents.is_some()),
        ("rpy", spec.rpy.is_some()),
        ("from", spec.from.is_some()),
        ("to", spec.to.is_some()),
        ("normal", spec.normal.is_some()),
        ("mesh", spec.mesh.is_some()),
        ("scale", spec.scale.is_some()),
        ("position", spec.position.is_some()),
    ];
    let (name, keys): (&str, &[&str]) = match shape_kind {
        ShapeSpec::Ball => ("ball", &["position", "radius"]),
        ShapeSpec::Box => ("box", &["position", "half_extents", "rpy"]),
        ShapeSpec::Capsule => ("capsule", &["from", "to", "radius"]),
        ShapeSpec::Cylinder => ("cylinder", &["from", "to", "radius"]),
        ShapeSpec::HalfSpace => ("half-space", &["position", "normal"]),
        ShapeSpec::Mesh => ("mesh", &["position", "mesh", "rpy", "scale"]),
    };
    if let Some((extra, _)) = given.iter().find(|(key, on)| *on && !keys.contains(key)) {
        return Err(ScenarioError::invalid(
            format!("{k}.{extra}"),
            format!(
                "not a key of a {name} obstacle (its keys: {}, velocity)",
                keys.join(", ")
            ),
        ));
    }
    let required = |key: &str, present: bool| -> Result<(), ScenarioError> {
        if present {
            Ok(())
        } else {
            Err(ScenarioError::invalid(
                format!("{k}.{key}"),
                format!("required for a {name} obstacle"),
            ))
        }
    };
    let triple = |key: &str, value: &Option<[f64; 3]>| -> Result<[f64; 3], ScenarioError> {
        required(key, value.is_some())?;
        let value = value.unwrap_or_default();
        finite(&format!("{k}.{key}"), &value)?;
        Ok(value)
    };
    let radius = spec.radius.unwrap_or(0.0);
    finite(&format!("{k}.radius"), &[radius])?;
    if radius < 0.0 {
        return Err(ScenarioError::invalid(
            format!("{k}.radius"),
            format!("{radius} must be finite and >= 0"),
        ));
    }
    let (shape, position) = match shape_kind {
        ShapeSpec::Ball => (ObstacleShape::Ball, None),
        ShapeSpec::Box => {
            let half_extents = triple("half_extents", &spec.half_extents)?;
            let rpy = spec.rpy.unwrap_or_default();
            finite(&format!("{k}.rpy"), &rpy)?;
            (ObstacleShape::Box { half_extents, rpy }, None)
        }
        ShapeSpec::Capsule | ShapeSpec::Cylinder => {
            required("radius", spec.radius.is_some())?;
            let from = triple("from", &spec.from)?;
            let to = triple("to", &spec.to)?;
            let middle = (0..3).map(|i| f64::midpoint(from[i], to[i])).collect();
            let shape = if shape_kind == ShapeSpec::Capsule {
                ObstacleShape::Capsule { from, to }
            } else {
                ObstacleShape::Cylinder { from, to }
            };
            (shape, Some(middle))
        }
        ShapeSpec::HalfSpace => {
            let normal = triple("normal", &spec.normal)?;
            (ObstacleShape::HalfSpace { normal }, None)
        }
        ShapeSpec::Mesh => {
            required("mesh", spec.mesh.is_some())?;
            required("position", spec.position.is_some())?;
            let file = spec.mesh.clone().unwrap_or_default();
            let rpy = spec.rpy.unwrap_or_default();
            finite(&format!("{k}.rpy"), &rpy)?;
            let scale = spec.scale.unwrap_or([1.0; 3]);
            finite(&format!("{k}.scale"), &scale)?;
            let origin = spec.position.clone().unwrap_or_default();
            let origin = vector(&format!("{k}.position"), &origin, 3, "x, y, z")?;
            let pose = Pose3::from_parts(
                Translation3::new(origin[0], origin[1], origin[2]),
                Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
            );
            let hull = SpatialObstacle::convex_mesh(
                &base_dir.join(&file),
                &Vec3::new(scale[0], scale[1], scale[2]),
                &pose,
            )
            .map_err(|e| ScenarioError::invalid(format!("{k}.mesh"), e.to_string()))?;
            let vertices = match hull.shape() {
                manip_kinematics::SpatialShape::ConvexHull(h) => {
                    h.points().iter().map(|p| [p.x, p.y, p.z]).collect()
                }
                _ => Vec::new(),
            };
            (ObstacleShape::Mesh { file, vertices }, None)
        }
    };
    let position = match (position, &spec.position) {
        (Some(middle), _) => middle,
        (None, Some(p)) => vector(&format!("{k}.position"), p, dim, "one per space dimension")?,
        (None, None) => {
            return Err(ScenarioError::invalid(
                format!("{k}.position"),
                format!("required for a {name} obstacle"),
            ));
        }
    };
    let velocity = match &spec.velocity {
        Some(v) => vector(&format!("{k}.velocity"), v, dim, "one per space dimension")?,
        None => vec![0.0; dim],
    };
    let point = MovingPoint {
        position,
        velocity,
        radius,
        shape,
    };
    // Refuse a shape parry cannot make (a zero normal, a flat hull) now.
    point.solid(k)?;
    Ok(point)
}
