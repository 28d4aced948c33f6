//! A kinematic tree as an arm for the planners: its links are segments
//! between joint origins, its tips the frames the planners drive.

use crate::{
    ArmModel, FrameId, FrameParent, JointLimits, KinematicsError, MatrixViewMut, PointForce,
    SpatialTree, TreeWorkspace, Vec3,
};

/// Where a [`TreeLink`] ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkEnd {
    /// At the origin of a child body's joint.
    Body(usize),
    /// At a tip frame's origin.
    Frame(FrameId),
}

/// One link of a [`TreeArm`]: a segment fixed in body `body`, from its
/// joint's origin to `end`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TreeLink {
    /// The body the segment moves with.
    pub body: usize,
    /// Its far end.
    pub end: LinkEnd,
}

/// The distance between two links of a [`TreeArm`], as capsules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkPairDistance {
    /// The two links ([`TreeArm::links`]), the first one first.
    pub links: (usize, usize),
    /// Their capsules' distance (m), negative for an overlap.
    pub distance: f64,
    /// The closest point of each segment (m).
    pub points: (Vec3, Vec3),
}

/// The capsules of radius `radius` (m) around `segments[a]` and
/// `segments[b]` ([`TreeArm::link_segments`]): their distance and closest
/// points.
///
/// # Panics
/// If `a` or `b` is out of range.
pub fn segment_pair_distance(
    segments: &[(Vec3, Vec3)],
    a: usize,
    b: usize,
    radius: f64,
) -> LinkPairDistance {
    let ((p1, q1), (p2, q2)) = (&segments[a], &segments[b]);
    let pair = crate::closest_points_of_segments(p1, q1, p2, q2);
    LinkPairDistance {
        links: (a, b),
        distance: (pair.second - pair.first).norm() - 2.0 * radius,
        points: (pair.first, pair.second),
    }
}

/// The nearest of `pairs` ([`segment_pair_distance`] of each), `None`
/// without pairs.
///
/// # Panics
/// If a pair's link is out of range.
pub fn nearest_segment_pair(
    segments: &[(Vec3, Vec3)],
    pairs: &[(usize, usize)],
    radius: f64,
) -> Option<LinkPairDistance> {
    pairs
        .iter()
        .map(|&(a, b)| segment_pair_distance(segments, a, b, radius))
        .min_by(|x, y| x.distance.total_cmp(&y.distance))
}

/// A [`SpatialTree`] with tip frames, as an [`ArmModel`]: the planners'
/// view of several arms on one torso, each driven by a frame.
///
/// - **Links** are segments, one from each body's joint origin to each of
///   its children's joint origins and to each tip frame on it (a torso with
///   two arms has a segment to each shoulder), in body order. A body with
///   neither has no link.
/// - **Tips** are the frames the planners drive, one goal each;
///   [`ArmModel::tip_position`] is the first.
/// - Coordinates are the tree's ([`SpatialTree::coordinate_names`]); a
///   floating base is refused (its configuration does not add up from
///   rates).
///
/// # Examples
/// ```
/// use manip_kinematics::{ArmModel, TreeArm};
/// let tree = manip_models::dual_panda_tree();
/// let arm = TreeArm::new(tree, &["left_panda_link8", "right_panda_link8"])?;
/// let mut ws = arm.new_workspace();
/// arm.update(&mut ws, &[0.0; 15])?;
/// let (left, right) = (arm.tip(&ws, 0), arm.tip(&ws, 1));
/// // The arms stand up straight, 0.3 m either side of the torso.
/// assert!((left.y - 0.3).abs() < 1e-12 && (right.y + 0.3).abs() < 1e-12);
/// # Ok::<(), manip_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TreeArm {
    tree: SpatialTree,
    tips: Vec<FrameId>,
    tip_names: Vec<String>,
    links: Vec<TreeLink>,
}

impl TreeArm {
    /// The arm of `tree` driven by the frames `tips` (one goal each).
    ///
    /// # Errors
    /// [`KinematicsError::UnknownFrame`] naming the nearest frames;
    /// [`KinematicsError::MalformedTree`] for no tips, a tip named twice, a
    /// tip on the fixed base (no joint moves it) or a floating base.
    pub fn new(tree: SpatialTree, tips: &[&str]) -> Result<TreeArm, KinematicsError> {
        if tree.has_floating_base() {
            return Err(KinematicsError::MalformedTree(
                "the planners drive trees on a fixed base; this one floats".into(),
            ));
        }
        if tips.is_empty() {
            return Err(KinematicsError::MalformedTree(
                "give at least one tip frame to drive".into(),
            ));
        }
        let mut ids = Vec::with_capacity(tips.len());
        for (k, name) in tips.iter().enumerate() {
            let id = tree.frame_id(name)?;
            if tips[..k].contains(name) {
                return Err(KinematicsError::MalformedTree(format!(
                    "tip frame `{name}` is given twice"
                )));
            }
            if tree.frames()[id.0].parent == FrameParent::Base {
                return Err(KinematicsError::MalformedTree(format!(
                    "tip frame `{name}` is fixed to the base: no joint moves it"
                )));
            }
            ids.push(id);
        }
        let mut links = Vec::new();
        for body in 0..tree.joints().len() {
            for child in (body + 1)..tree.joints().len() {
                if tree.parents()[child] == Some(body) {
                    links.push(TreeLink {
                        body,
                        end: LinkEnd::Body(child),
                    });
                }
            }
            for &id in &ids {
                if tree.frames()[id.0].parent == FrameParent::Body(body) {
                    links.push(TreeLink {
                        body,
                        end: LinkEnd::Frame(id),
                    });
                }
            }
        }
        Ok(TreeArm {
            tree,
            tips: ids,
            tip_names: tips.iter().map(|&t| t.to_owned()).collect(),
            links,
        })
    }

    /// The tree.
    pub fn tree(&self) -> &SpatialTree {
        &self.tree
    }

    /// The tip frames, in order.
    pub fn tips(&self) -> &[FrameId] {
        &self.tips
    }

    /// The tip frames' names, in order.
    pub fn tip_names(&self) -> &[String] {
        &self.tip_names
    }

    /// The links, in order.
    pub fn links(&self) -> &[TreeLink] {
        &self.links
    }

    /// The position of tip `k` (m).
    ///
    /// # Panics
    /// If `k >= tips().len()`.
    pub fn tip(&self, ws: &TreeWorkspace, k: usize) -> Vec3 {
        self.tree
            .frame_placement(ws, self.tips[k])
            .translation
            .vector
    }

    /// The body tip `k` is fixed to.
    ///
    /// # Panics
    /// If `k >= tips().len()`.
    pub fn tip_body(&self, k: usize) -> usize {
        match self.tree.frames()[self.tips[k].0].parent {
            FrameParent::Body(b) => b,
            // `new` refuses tips on the base.
            FrameParent::Base => unreachable!("a tip on the base"),
        }
    }

    /// Whether links `a` and `b` touch through a joint or share a body:
    /// on one body, or on a body and its parent.
    ///
    /// # Panics
    /// If a link is out of range.
    pub fn adjacent(&self, a: usize, b: usize) -> bool {
        let (ba, bb) = (self.links[a].body, self.links[b].body);
        let parents = self.tree.parents();
        ba == bb || parents[ba] == Some(bb) || parents[bb] == Some(ba)
    }

    /// The capsules of links `a` and `b`, of radius `radius` (m): their
    /// distance and closest points.
    ///
    /// # Panics
    /// If a link is out of range.
    pub fn link_pair_distance(
        &self,
        ws: &TreeWorkspace,
        a: usize,
        b: usize,
        radius: f64,
    ) -> LinkPairDistance {
        let segments = [self.link_segment(ws, a), self.link_segment(ws, b)];
        let mut pair = segment_pair_distance(&segments, 0, 1, radius);
        pair.links = (a, b);
        pair
    }

    /// Every link's segment, in order, into `out` (one per link): for
    /// measuring many pairs with [`segment_pair_distance`], each segment
    /// placed once.
    ///
    /// # Panics
    /// If `out` has not one entry per link.
    pub fn link_segments(&self, ws: &TreeWorkspace, out: &mut [(Vec3, Vec3)]) {
        assert_eq!(out.len(), self.links.len(), "one segment per link");
        for (link, slot) in out.iter_mut().enumerate() {
            *slot = self.link_segment(ws, link);
        }
    }

    /// The pairs of links that can collide, as capsules of `radius` (m):
    /// not [`TreeArm::adjacent`], and apart with every joint at 0 (links
    /// that overlap there meet through a joint and would in every pose).
    pub fn link_pairs(&self, radius: f64) -> Vec<(usize, usize)> {
        let mut ws = self.tree.new_workspace();
        let zero = vec![0.0; self.tree.nq()];
        if self.tree.update(&mut ws, &zero).is_err() {
            return Vec::new();
        }
        let mut pairs = Vec::new();
        for a in 0..self.links.len() {
            for b in (a + 1)..self.links.len() {
                if !self.adjacent(a, b) && self.link_pair_distance(&ws, a, b, radius).distance > 0.0
                {
                    pairs.push((a, b));
                }
            }
        }
        pairs
    }

    /// A name for link `link`: its body's joint, and where it ends.
    ///
    /// # Panics
    /// If `link` is out of range.
    pub fn link_name(&self, link: usize) -> String {
        let l = self.links[link];
        let joints = self.tree.joints();
        match l.end {
            LinkEnd::Body(child) => format!("{}→{}", joints[l.body].name, joints[child].name),
            LinkEnd::Frame(id) => {
                format!("{}→{}", joints[l.body].name, self.tree.frames()[id.0].name)
            }
        }
    }

    /// Calls `column(c, scale, v)` for every coordinate `c` that moves a
    /// point `p` of body `body`, with `v` its linear velocity per unit
    /// rate of the joint (a mimic joint's times its multiplier, `scale`).
    fn for_each_column(
        &self,
        ws: &TreeWorkspace,
        body: usize,
        p: &Vec3,
        mut column: impl FnMut(usize, Vec3),
    ) {
        self.tree
            .for_each_joint_column(ws, body, p, |c, v, _| column(c, v));
    }

    /// Writes the `3 × dof` Jacobian of the world point `p` fixed to body
    /// `body` (linear velocity, world axes) into `out`.
    ///
    /// # Panics
    /// If `body` is out of range or `out` is not `3 × dof`.
    pub fn body_point_jacobian(
        &self,
        ws: &TreeWorkspace,
        body: usize,
        p: &Vec3,
        mut out: MatrixViewMut<'_>,
    ) {
        out.fill(0.0);
        self.add_body_point_jacobian(ws, body, p, 1.0, out);
    }

    /// Adds `weight` times the Jacobian of [`TreeArm::body_point_jacobian`]
    /// to `out` (`weight = −1` for a relative velocity).
    ///
    /// # Panics
    /// If `body` is out of range or `out` is not `3 × dof`.
    pub fn add_body_point_jacobian(
        &self,
        ws: &TreeWorkspace,
        body: usize,
        p: &Vec3,
        weight: f64,
        mut out: MatrixViewMut<'_>,
    ) {
        let n = self.tree.dof();
        assert_eq!(out.shape(), (3, n), "point Jacobian must be 3 x {n}");
        self.for_each_column(ws, body, p, |c, v| {
            for r in 0..3 {
                out[(r, c)] += weight * v[r];
            }
        });
    }
}

impl ArmModel<3> for TreeArm {
    type Workspace = TreeWorkspace;

    fn dof(&self) -> usize {
        self.tree.dof()
    }

    fn link_count(&self) -> usize {
        self.links.len()
    }

    fn new_workspace(&self) -> TreeWorkspace {
        self.tree.new_workspace()
    }

    fn update(&self, ws: &mut TreeWorkspace, q: &[f64]) -> Result<(), KinematicsError> {
        self.tree.update(ws, q)
    }

    fn link_segment(&self, ws: &TreeWorkspace, link: usize) -> (Vec3, Vec3) {
        let l = self.links[link];
        let start = ws.world_from_body()[l.body].translation.vector;
        let end = match l.end {
            LinkEnd::Body(child) => ws.world_from_body()[child].translation.vector,
            LinkEnd::Frame(id) => self.tree.frame_placement(ws, id).translation.vector,
        };
        (start, end)
    }

    fn tip_position(&self, ws: &TreeWorkspace) -> Vec3 {
        self.tip(ws, 0)
    }

    fn point_jacobian(
        &self,
        ws: &TreeWorkspace,
        link: usize,
        point: &Vec3,
        out: MatrixViewMut<'_>,
    ) {
        self.body_point_jacobian(ws, self.links[link].body, point, out);
    }

    fn jacobian_transpose_mul(
        &self,
        ws: &TreeWorkspace,
        link: usize,
        point: &Vec3,
        f: &Vec3,
        out: &mut [f64],
    ) {
        assert_eq!(out.len(), self.tree.dof(), "one entry per coordinate");
        out.fill(0.0);
        self.for_each_column(ws, self.links[link].body, point, |c, v| out[c] += v.dot(f));
    }

    fn generalised_forces(&self, ws: &TreeWorkspace, forces: &[PointForce<3>], out: &mut [f64]) {
        assert_eq!(out.len(), self.tree.dof(), "one entry per coordinate");
        out.fill(0.0);
        for force in forces {
            let body = self.links[force.link].body;
            self.for_each_column(ws, body, &force.point, |c, v| {
                out[c] += v.dot(&force.force);
            });
        }
    }

    fn joint_limits(&self) -> &[JointLimits] {
        self.tree.joint_limits()
    }
}
