//! The link tree of a URDF: each link's parent joint and children, and the
//! root, checked for duplicate links, several parents and several roots.

use std::collections::HashMap;

use crate::KinematicsError;

/// Parent/child relations of a URDF.
pub(crate) struct Tree<'a> {
    pub(crate) link_index: HashMap<&'a str, usize>,
    pub(crate) parent_joint: Vec<Option<usize>>,
    pub(crate) children: Vec<Vec<usize>>,
    pub(crate) robot: &'a urdf_rs::Robot,
    pub(crate) root: usize,
}

impl<'a> Tree<'a> {
    pub(crate) fn new(robot: &'a urdf_rs::Robot) -> Result<Tree<'a>, KinematicsError> {
        let mut link_index = HashMap::new();
        for (i, link) in robot.links.iter().enumerate() {
            if link_index.insert(link.name.as_str(), i).is_some() {
                return Err(KinematicsError::MalformedTree(format!(
                    "link `{}` is defined twice",
                    link.name
                )));
            }
        }
        let available = || {
            robot
                .links
                .iter()
                .map(|l| l.name.clone())
                .collect::<Vec<_>>()
        };
        let mut parent_joint = vec![None; robot.links.len()];
        let mut children = vec![Vec::new(); robot.links.len()];
        for (j, joint) in robot.joints.iter().enumerate() {
            let parent = *link_index.get(joint.parent.link.as_str()).ok_or_else(|| {
                KinematicsError::UnknownLink {
                    name: joint.parent.link.clone(),
                    available: available(),
                }
            })?;
            let child = *link_index.get(joint.child.link.as_str()).ok_or_else(|| {
                KinematicsError::UnknownLink {
                    name: joint.child.link.clone(),
                    available: available(),
                }
            })?;
            if parent_joint[child].replace(j).is_some() {
                return Err(KinematicsError::MalformedTree(format!(
                    "link `{}` is the child of two joints",
                    joint.child.link
                )));
            }
            children[parent].push(j);
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        if roots.len() != 1 {
            return Err(KinematicsError::MalformedTree(format!(
                "expected one root link, found {} ({})",
                roots.len(),
                roots
                    .iter()
                    .map(|&l| robot.links[l].name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let tree = Tree {
            link_index,
            parent_joint,
            children,
            robot,
            root: roots[0],
        };
        // A cycle would leave some link unreachable from the root.
        for l in 0..robot.links.len() {
            if !tree.is_below(l, tree.root) {
                return Err(KinematicsError::MalformedTree(format!(
                    "link `{}` is on a cycle",
                    robot.links[l].name
                )));
            }
        }
        Ok(tree)
    }

    /// Whether `link` is `ancestor` or below it.
    pub(crate) fn is_below(&self, link: usize, ancestor: usize) -> bool {
        let mut l = link;
        for _ in 0..=self.robot.links.len() {
            if l == ancestor {
                return true;
            }
            match self.parent_joint[l] {
                Some(j) => l = self.link_index[self.robot.joints[j].parent.link.as_str()],
                None => return false,
            }
        }
        false
    }
}
