//! A whole URDF as a [`SpatialTree`]: every moving joint a body, every link
//! and fixed joint a frame.

use std::path::Path;

use crate::urdf_chain::{
    inertial_of, moving_joint, moving_kind, pose_of, read_urdf_file, read_urdf_str,
};
use crate::urdf_tree::Tree;
use crate::{Frame, FrameParent, KinematicsError, Pose3, SpatialTree, UrdfInertial};

/// The `<inertial>` of every URDF link that has one, by link name, in the
/// file's order: with [`SpatialTree::frame_id`] of the link, what a tree's
/// rigid-body model is made of.
///
/// # Errors
/// [`KinematicsError::UrdfParse`] for text that is not URDF.
pub fn urdf_link_inertials(text: &str) -> Result<Vec<(String, UrdfInertial)>, KinematicsError> {
    let robot = read_urdf_str(text)?;
    Ok(robot
        .links
        .iter()
        .filter_map(|l| inertial_of(l).map(|i| (l.name.clone(), i)))
        .collect())
}

impl SpatialTree {
    /// The tree of a URDF text (see [`SpatialTree::from_urdf_robot`]).
    ///
    /// # Errors
    /// [`KinematicsError::UrdfParse`] for text that is not URDF; otherwise
    /// as [`SpatialTree::from_urdf_robot`].
    pub fn from_urdf_str(text: &str) -> Result<SpatialTree, KinematicsError> {
        SpatialTree::from_urdf_robot(&read_urdf_str(text)?)
    }

    /// The tree of a URDF file.
    ///
    /// # Errors
    /// [`KinematicsError::UrdfParse`] naming the path when the file cannot
    /// be read or parsed; otherwise as [`SpatialTree::from_urdf_robot`].
    pub fn from_urdf_file(path: &Path) -> Result<SpatialTree, KinematicsError> {
        SpatialTree::from_urdf_robot(&read_urdf_file(path)?)
    }

    /// The whole tree of a parsed URDF, from its root link (the base):
    /// every revolute, continuous and prismatic joint is a body, in
    /// depth-first order from the root (children in the URDF's order);
    /// fixed joints join their links to the body above. Every link and
    /// every joint is a frame (a joint's at its child link). A `<mimic>`
    /// joint follows its leader ([`SpatialTree::with_mimic`]; multiplier 1
    /// and offset 0 unless given) and has no coordinate of its own.
    ///
    /// # Errors
    /// [`KinematicsError::MalformedTree`] for a link defined twice, a link
    /// with two parents (a closed loop), two roots or a cycle of mimics;
    /// [`KinematicsError::UnsupportedJoint`] naming a floating, planar or
    /// spherical joint; [`KinematicsError::UnknownJoint`] for a mimic of a
    /// joint that does not move; invalid limits or axes, naming the joint;
    /// [`KinematicsError::NoJoints`] for a URDF without moving joints.
    pub fn from_urdf_robot(robot: &urdf_rs::Robot) -> Result<SpatialTree, KinematicsError> {
        let tree = Tree::new(robot)?;
        let mut joints = Vec::new();
        let mut parents = Vec::new();
        let mut frames = Vec::new();
        // (link, its body, body_from_link), depth first from the root.
        let mut stack = vec![(tree.root, None, Pose3::identity())];
        while let Some((link, body, body_from_link)) = stack.pop() {
            let parent = body.map_or(FrameParent::Base, FrameParent::Body);
            frames.push(Frame {
                name: robot.links[link].name.clone(),
                parent,
                placement: body_from_link,
            });
            // Pushed in reverse, so children come off the stack in order.
            for &j in tree.children[link].iter().rev() {
                let joint = &robot.joints[j];
                let child = tree.link_index[joint.child.link.as_str()];
                let kind = moving_kind(
                    joint,
                    "a tree has revolute, continuous, prismatic and fixed joints; for a floating base, load the URDF from the floating joint's child link down and call `SpatialTree::with_floating_base`",
                )?;
                match kind {
                    None => stack.push((child, body, body_from_link * pose_of(&joint.origin))),
                    Some(kind) => {
                        let placement = body_from_link * pose_of(&joint.origin);
                        joints.push(moving_joint(joint, kind, placement)?);
                        parents.push(body);
                        stack.push((child, Some(joints.len() - 1), Pose3::identity()));
                    }
                }
            }
        }
        let mut out = SpatialTree::new(joints, parents, Pose3::identity())?;
        for joint in &robot.joints {
            if let (Some(mimic), true) =
                (&joint.mimic, joint.joint_type != urdf_rs::JointType::Fixed)
            {
                out = out.with_mimic(
                    &joint.name,
                    &mimic.joint,
                    mimic.multiplier.unwrap_or(1.0),
                    mimic.offset.unwrap_or(0.0),
                )?;
            }
        }
        for frame in frames {
            out.push_frame_if_new(frame);
        }
        for joint in &robot.joints {
            if let Ok(child) = out.frame_id(&joint.child.link) {
                let on = out.frames()[child.0].clone();
                out.push_frame_if_new(Frame {
                    name: joint.name.clone(),
                    ..on
                });
            }
        }
        Ok(out)
    }
}
