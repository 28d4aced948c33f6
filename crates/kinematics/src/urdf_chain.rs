//! Spatial chains loaded from URDF (feature `urdf`).
//!
//! The chain runs from a base link to a tip link. Links joined by `fixed`
//! joints are merged into their moving parent, whether on the base→tip path
//! or off it; movable joints off the path (a gripper's fingers) are locked at
//! zero or at a given position and merged likewise, and listed in the result.
//! A `continuous` joint is a revolute joint without position limits. A mimic,
//! floating, planar or spherical joint on the path is an error naming it.
//! URDF velocity or effort limits of 0 (the format's "unspecified") are read
//! as unbounded.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Rotation3, Translation3, Unit};

use crate::urdf_input::{MAX_URDF_BYTES, check_xml_shape};
use crate::urdf_tree::Tree;
use crate::{
    JointKind, JointLimits, KinematicsError, Mat3, Pose3, SpatialChain, SpatialJoint, Vec3,
};

/// Which part of a URDF tree becomes the chain.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UrdfOptions {
    /// The chain's base link; `None`: the tree's root.
    pub base_link: Option<String>,
    /// The chain's tip link; `None`: the only leaf below the base (an error
    /// lists the leaves when there are several).
    pub tip_link: Option<String>,
    /// Positions (rad or m) for movable joints off the base→tip path; the
    /// others are locked at 0.
    pub locked_positions: Vec<(String, f64)>,
}

/// The `<inertial>` of a URDF link, as written (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UrdfInertial {
    /// Mass (kg).
    pub mass: f64,
    /// The inertial frame (centre of mass, inertia axes) in the link frame.
    pub link_from_inertial: Pose3,
    /// Inertia tensor about the centre of mass in the inertial frame (kg·m²).
    pub inertia: Mat3,
}

/// A URDF link rigidly attached to a body of the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct AttachedLink {
    /// The link's name.
    pub name: String,
    /// The link frame in the body frame.
    pub body_from_link: Pose3,
    /// Its inertial data, if the URDF gives any.
    pub inertial: Option<UrdfInertial>,
    /// Its `<collision>` elements.
    pub collisions: Vec<crate::UrdfCollision>,
}

/// A movable joint off the path, frozen at a position.
#[derive(Debug, Clone, PartialEq)]
pub struct LockedJoint {
    /// The joint's name.
    pub name: String,
    /// Where it is frozen (rad or m).
    pub position: f64,
}

/// A chain loaded from URDF, with what was merged into it.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfChain {
    /// The kinematic chain.
    pub chain: SpatialChain,
    /// The base link's name.
    pub base_link: String,
    /// The tip link's name.
    pub tip_link: String,
    /// For every moving joint, the links that move with its body (its child
    /// link first).
    pub bodies: Vec<Vec<AttachedLink>>,
    /// Links fixed to the base (the base link first); they never move.
    pub base_links: Vec<AttachedLink>,
    /// Movable joints off the path and the positions they were locked at.
    pub locked_joints: Vec<LockedJoint>,
}

/// Parses URDF text.
pub(crate) fn read_urdf_str(text: &str) -> Result<urdf_rs::Robot, KinematicsError> {
    check_xml_shape(text, "<string>")?;
    urdf_rs::read_from_string(text).map_err(|e| KinematicsError::UrdfParse {
        source_name: "<string>".to_owned(),
        message: e.to_string(),
    })
}

/// Reads and parses a URDF file, refusing what is not a regular file or is
/// larger than [`MAX_URDF_BYTES`].
pub(crate) fn read_urdf_file(path: &Path) -> Result<urdf_rs::Robot, KinematicsError> {
    let source_name = path.display().to_string();
    let refuse = |message: String| KinematicsError::UrdfParse {
        source_name: source_name.clone(),
        message,
    };
    let metadata = std::fs::metadata(path).map_err(|e| refuse(e.to_string()))?;
    if !metadata.is_file() {
        return Err(refuse("not a regular file".to_owned()));
    }
    if metadata.len() > MAX_URDF_BYTES as u64 {
        return Err(refuse(format!(
            "{} bytes, more than the {MAX_URDF_BYTES} a URDF may have",
            metadata.len()
        )));
    }
    let text = std::fs::read_to_string(path).map_err(|e| refuse(e.to_string()))?;
    check_xml_shape(&text, &source_name)?;
    urdf_rs::read_from_string(&text).map_err(|e| refuse(e.to_string()))
}

/// The moving joint `joint` (revolute, continuous or prismatic) placed at
/// `parent_from_joint` on its parent body, with its URDF limits.
pub(crate) fn moving_joint(
    joint: &urdf_rs::Joint,
    kind: JointKind,
    parent_from_joint: Pose3,
) -> Result<SpatialJoint, KinematicsError> {
    let axis = unit_axis(joint)?;
    let velocity = positive_or_unbounded(joint, "velocity", joint.limit.velocity)?;
    let effort = positive_or_unbounded(joint, "effort", joint.limit.effort)?;
    let (lower, upper) = match joint.joint_type {
        urdf_rs::JointType::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        _ => position_limits(joint)?,
    };
    Ok(SpatialJoint {
        name: joint.name.clone(),
        kind,
        parent_from_joint,
        axis,
        limits: JointLimits {
            lower,
            upper,
            velocity,
            effort,
        },
    })
}

/// The kind of a moving URDF joint; `None` for a fixed one.
///
/// # Errors
/// [`KinematicsError::UnsupportedJoint`] for floating, planar and spherical
/// joints, with `reason`.
pub(crate) fn moving_kind(
    joint: &urdf_rs::Joint,
    reason: &'static str,
) -> Result<Option<JointKind>, KinematicsError> {
    match joint.joint_type {
        urdf_rs::JointType::Fixed => Ok(None),
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
            Ok(Some(JointKind::Revolute))
        }
        urdf_rs::JointType::Prismatic => Ok(Some(JointKind::Prismatic)),
        _ => Err(KinematicsError::UnsupportedJoint {
            joint: joint.name.clone(),
            kind: joint_kind_name(&joint.joint_type),
            reason,
        }),
    }
}

pub(crate) fn pose_of(origin: &urdf_rs::Pose) -> Pose3 {
    let [x, y, z] = origin.xyz.0;
    let [roll, pitch, yaw] = origin.rpy.0;
    Pose3::from_parts(
        Translation3::new(x, y, z),
        Rotation3::from_euler_angles(roll, pitch, yaw),
    )
}

/// A URDF speed or effort limit: 0 is the format's "unspecified" and reads
/// as unbounded; a negative or non-finite value is an error naming the
/// joint.
fn positive_or_unbounded(
    joint: &urdf_rs::Joint,
    what: &'static str,
    value: f64,
) -> Result<f64, KinematicsError> {
    if value.is_finite() && value >= 0.0 {
        Ok(if value > 0.0 { value } else { f64::INFINITY })
    } else {
        Err(KinematicsError::InvalidJointLimit {
            joint: joint.name.clone(),
            what,
            value,
            reason: "must be finite and >= 0 (0: unspecified)",
        })
    }
}

/// A URDF position limit pair, checked: finite, `lower <= upper`.
fn position_limits(joint: &urdf_rs::Joint) -> Result<(f64, f64), KinematicsError> {
    let (lower, upper) = (joint.limit.lower, joint.limit.upper);
    for (what, value) in [("lower", lower), ("upper", upper)] {
        if !value.is_finite() {
            return Err(KinematicsError::InvalidJointLimit {
                joint: joint.name.clone(),
                what,
                value,
                reason: "must be finite",
            });
        }
    }
    if lower > upper {
        return Err(KinematicsError::InvalidJointLimit {
            joint: joint.name.clone(),
            what: "lower",
            value: lower,
            reason: "must not exceed upper",
        });
    }
    Ok((lower, upper))
}

fn joint_kind_name(kind: &urdf_rs::JointType) -> &'static str {
    match kind {
        urdf_rs::JointType::Revolute => "revolute",
        urdf_rs::JointType::Continuous => "continuous",
        urdf_rs::JointType::Prismatic => "prismatic",
        urdf_rs::JointType::Fixed => "fixed",
        urdf_rs::JointType::Floating => "floating",
        urdf_rs::JointType::Planar => "planar",
        urdf_rs::JointType::Spherical => "spherical",
    }
}

fn unit_axis(joint: &urdf_rs::Joint) -> Result<Unit<Vec3>, KinematicsError> {
    let [x, y, z] = joint.axis.xyz.0;
    let axis = Vec3::new(x, y, z);
    let norm = axis.norm();
    if !norm.is_finite() || norm < 1e-12 {
        return Err(KinematicsError::ZeroAxis {
            joint: joint.name.clone(),
        });
    }
    Ok(Unit::new_unchecked(axis / norm))
}

/// The transform of a joint at position `q`: origin · motion(q).
fn joint_transform(joint: &urdf_rs::Joint, q: f64) -> Result<Pose3, KinematicsError> {
    let origin = pose_of(&joint.origin);
    Ok(match joint.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
            let axis = unit_axis(joint)?;
            origin
                * Pose3::from_parts(
                    Translation3::identity(),
                    Rotation3::from_axis_angle(&axis, q),
                )
        }
        urdf_rs::JointType::Prismatic => {
            let axis = unit_axis(joint)?;
            origin
                * Pose3::from_parts(
                    Translation3::from(axis.into_inner() * q),
                    Rotation3::identity(),
                )
        }
        _ => origin,
    })
}

pub(crate) fn inertial_of(link: &urdf_rs::Link) -> Option<UrdfInertial> {
    let i = &link.inertial.inertia;
    let mass = link.inertial.mass.value;
    let all_zero = mass == 0.0
        && [i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz]
            .iter()
            .all(|v| *v == 0.0);
    if all_zero {
        return None;
    }
    Some(UrdfInertial {
        mass,
        link_from_inertial: pose_of(&link.inertial.origin),
        inertia: Mat3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        ),
    })
}

fn collisions_of(link: &urdf_rs::Link) -> Vec<crate::UrdfCollision> {
    use crate::UrdfGeometry;
    link.collision
        .iter()
        .map(|c| crate::UrdfCollision {
            link_from_collision: pose_of(&c.origin),
            geometry: match &c.geometry {
                urdf_rs::Geometry::Sphere { radius } => UrdfGeometry::Sphere { radius: *radius },
                urdf_rs::Geometry::Box { size } => UrdfGeometry::Box {
                    size: Vec3::from(size.0),
                },
                urdf_rs::Geometry::Cylinder { radius, length } => UrdfGeometry::Cylinder {
                    radius: *radius,
                    length: *length,
                },
                urdf_rs::Geometry::Capsule { radius, length } => UrdfGeometry::Capsule {
                    radius: *radius,
                    length: *length,
                },
                urdf_rs::Geometry::Mesh { filename, scale } => UrdfGeometry::Mesh {
                    filename: filename.clone(),
                    scale: scale.map_or(Vec3::repeat(1.0), |s| Vec3::from(s.0)),
                },
            },
        })
        .collect()
}

impl UrdfChain {
    /// Loads a chain from URDF text.
    ///
    /// # Errors
    /// [`KinematicsError::UrdfParse`] for text that is not URDF, and the
    /// errors of the module documentation for a tree that is not a chain.
    pub fn from_urdf_str(text: &str, options: &UrdfOptions) -> Result<UrdfChain, KinematicsError> {
        UrdfChain::from_robot(&read_urdf_str(text)?, options)
    }

    /// Loads a chain from a URDF file.
    ///
    /// # Errors
    /// [`KinematicsError::UrdfParse`] naming the path when the file cannot be
    /// read or parsed; otherwise as [`UrdfChain::from_urdf_str`].
    pub fn from_urdf_file(
        path: &Path,
        options: &UrdfOptions,
    ) -> Result<UrdfChain, KinematicsError> {
        UrdfChain::from_robot(&read_urdf_file(path)?, options)
    }

    /// Builds the chain from a parsed robot.
    ///
    /// # Errors
    /// See the module documentation.
    pub fn from_robot(
        robot: &urdf_rs::Robot,
        options: &UrdfOptions,
    ) -> Result<UrdfChain, KinematicsError> {
        let tree = Tree::new(robot)?;
        let link_names = || {
            robot
                .links
                .iter()
                .map(|l| l.name.clone())
                .collect::<Vec<_>>()
        };
        let base =
            match &options.base_link {
                Some(name) => *tree.link_index.get(name.as_str()).ok_or_else(|| {
                    KinematicsError::UnknownLink {
                        name: name.clone(),
                        available: link_names(),
                    }
                })?,
                None => tree.root,
            };
        let tip = if let Some(name) = &options.tip_link {
            *tree
                .link_index
                .get(name.as_str())
                .ok_or_else(|| KinematicsError::UnknownLink {
                    name: name.clone(),
                    available: link_names(),
                })?
        } else {
            let leaves: Vec<usize> = (0..robot.links.len())
                .filter(|&l| tree.children[l].is_empty() && tree.is_below(l, base))
                .collect();
            if leaves.len() != 1 {
                return Err(KinematicsError::MalformedTree(format!(
                    "no tip link given and the tree below `{}` has {} leaves ({}); name the tip",
                    robot.links[base].name,
                    leaves.len(),
                    leaves
                        .iter()
                        .map(|&l| robot.links[l].name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
            leaves[0]
        };
        if !tree.is_below(tip, base) {
            return Err(KinematicsError::NoPath {
                base: robot.links[base].name.clone(),
                tip: robot.links[tip].name.clone(),
            });
        }
        // The path, as joint indices from base to tip.
        let mut path = Vec::new();
        let mut link = tip;
        while link != base {
            let Some(joint) = tree.parent_joint[link] else {
                return Err(KinematicsError::NoPath {
                    base: robot.links[base].name.clone(),
                    tip: robot.links[tip].name.clone(),
                });
            };
            path.push(joint);
            link = tree.link_index[robot.joints[joint].parent.link.as_str()];
        }
        path.reverse();

        // Which body each link of the path belongs to (None: the base).
        let mut body_of_link: HashMap<usize, Option<usize>> = HashMap::new();
        body_of_link.insert(base, None);
        let mut joints = Vec::new();
        let mut pending = Pose3::identity();
        let mut body_from_path_link: HashMap<usize, Pose3> = HashMap::new();
        body_from_path_link.insert(base, Pose3::identity());
        for &j in &path {
            let joint = &robot.joints[j];
            let child = tree.link_index[joint.child.link.as_str()];
            let kind = moving_kind(
                joint,
                "a chain has only revolute, continuous, prismatic and fixed joints; choose a base below it",
            )?;
            match kind {
                None => {
                    pending *= pose_of(&joint.origin);
                    let body = body_of_link[&tree.link_index[joint.parent.link.as_str()]];
                    body_of_link.insert(child, body);
                    body_from_path_link.insert(child, pending);
                }
                Some(kind) => {
                    if joint.mimic.is_some() {
                        return Err(KinematicsError::UnsupportedJoint {
                            joint: joint.name.clone(),
                            kind: "mimic",
                            reason: "a mimic joint couples coordinates, which a serial chain cannot represent; load the URDF as a SpatialTree",
                        });
                    }
                    joints.push(moving_joint(joint, kind, pending * pose_of(&joint.origin))?);
                    pending = Pose3::identity();
                    body_of_link.insert(child, Some(joints.len() - 1));
                    body_from_path_link.insert(child, Pose3::identity());
                }
            }
        }
        if joints.is_empty() {
            return Err(KinematicsError::NoJoints);
        }
        let chain = SpatialChain::new(joints, Pose3::identity(), pending)?;

        // Off-path links: attach each to the body of its nearest path ancestor.
        let mut locked_joints = Vec::new();
        let movable_off_path: Vec<String> = robot
            .joints
            .iter()
            .enumerate()
            .filter(|(j, joint)| !path.contains(j) && joint.joint_type != urdf_rs::JointType::Fixed)
            .map(|(_, joint)| joint.name.clone())
            .collect();
        for (name, _) in &options.locked_positions {
            if !movable_off_path.contains(name) {
                return Err(KinematicsError::UnknownJoint {
                    name: name.clone(),
                    available: movable_off_path.clone(),
                });
            }
        }
        let mut bodies: Vec<Vec<AttachedLink>> = vec![Vec::new(); chain.joints().len()];
        let mut base_links = Vec::new();
        // Depth-first from every path link into the branches that leave the path.
        let mut stack: Vec<(usize, Option<usize>, Pose3)> = Vec::new();
        for (&link, &body) in &body_of_link {
            stack.clear();
            stack.push((link, body, body_from_path_link[&link]));
            while let Some((l, body, body_from_l)) = stack.pop() {
                let attached = AttachedLink {
                    name: robot.links[l].name.clone(),
                    body_from_link: body_from_l,
                    inertial: inertial_of(&robot.links[l]),
                    collisions: collisions_of(&robot.links[l]),
                };
                match body {
                    Some(b) => bodies[b].push(attached),
                    None => base_links.push(attached),
                }
                for &j in &tree.children[l] {
                    if path.contains(&j) {
                        continue;
                    }
                    let joint = &robot.joints[j];
                    let q = if joint.joint_type == urdf_rs::JointType::Fixed {
                        0.0
                    } else {
                        let q = options
                            .locked_positions
                            .iter()
                            .find(|(n, _)| *n == joint.name)
                            .map_or(0.0, |(_, q)| *q);
                        locked_joints.push(LockedJoint {
                            name: joint.name.clone(),
                            position: q,
                        });
                        q
                    };
                    let child = tree.link_index[joint.child.link.as_str()];
                    stack.push((child, body, body_from_l * joint_transform(joint, q)?));
                }
            }
        }
        // Deterministic order: the child link of each body (or the base link) first, then by name.
        let sort = |links: &mut Vec<AttachedLink>, first: &str| {
            links.sort_by(|a, b| {
                (a.name != first)
                    .cmp(&(b.name != first))
                    .then(a.name.cmp(&b.name))
            });
        };
        sort(&mut base_links, &robot.links[base].name);
        for (b, links) in bodies.iter_mut().enumerate() {
            let first = path
                .iter()
                .map(|&j| &robot.joints[j])
                .filter(|j| j.joint_type != urdf_rs::JointType::Fixed)
                .nth(b)
                .map(|j| j.child.link.clone())
                .unwrap_or_default();
            sort(links, &first);
        }
        locked_joints.sort_by(|a, b| a.name.cmp(&b.name));
        // Every link is a frame, and so is every joint, at its child link.
        let mut chain = chain;
        let link_frames = base_links
            .iter()
            .map(|l| (l, crate::FrameParent::Base))
            .chain(bodies.iter().enumerate().flat_map(|(b, links)| {
                links.iter().map(move |l| (l, crate::FrameParent::Body(b)))
            }));
        for (link, parent) in link_frames {
            chain.push_frame_if_new(crate::Frame {
                name: link.name.clone(),
                parent,
                placement: link.body_from_link,
            });
        }
        for joint in &robot.joints {
            if let Ok(child) = chain.frame_id(&joint.child.link) {
                let on = chain.frames()[child.0].clone();
                chain.push_frame_if_new(crate::Frame {
                    name: joint.name.clone(),
                    ..on
                });
            }
        }
        Ok(UrdfChain {
            chain,
            base_link: robot.links[base].name.clone(),
            tip_link: robot.links[tip].name.clone(),
            bodies,
            base_links,
            locked_joints,
        })
    }
}

impl TryFrom<&urdf_rs::Robot> for UrdfChain {
    type Error = KinematicsError;

    /// The chain from the root to the only leaf, with off-path joints at zero.
    fn try_from(robot: &urdf_rs::Robot) -> Result<UrdfChain, KinematicsError> {
        UrdfChain::from_robot(robot, &UrdfOptions::default())
    }
}
