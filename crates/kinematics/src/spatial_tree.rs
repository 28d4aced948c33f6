//! Kinematic trees: bodies in space joined by revolute and prismatic joints,
//! each body's parent given by index (Pinocchio's parent array), with named
//! frames on any body.

use nalgebra::Translation3;

use crate::floating_base::{base_motion, integrate_base};
use crate::planar_chain::check_limits;
use crate::validate::check_vector;
use crate::{
    Frame, FrameId, FrameParent, FrameReference, JointKind, JointLimits, KinematicsError,
    MatrixViewMut, Pose3, SpatialJoint, Vec3,
};

/// A tree of revolute and prismatic joints in space: several arms on one
/// torso, a hand with fingers. Coordinates are the joints' positions, one
/// per body, in the order of [`SpatialTree::joints`].
///
/// Body `i` is moved by joint `i` and hangs from body `parents()[i]` (or the
/// base, `None`), which comes before it:
/// `world_from_body_i = world_from_parent · parent_from_joint_i · motion_i(q_i)`.
/// A joint moves its body and every body below it, so the Jacobian of a
/// frame on body `k` has a column for each joint on the way from the base
/// to `k` and zeros elsewhere.
///
/// # Examples
/// A torso joint carrying two one-joint arms:
/// ```
/// use manip_kinematics::{FrameReference, Pose3, SpatialJoint, SpatialTree, Vec3};
/// use nalgebra::{DMatrix, Translation3, Unit, Vector3};
/// let z = Unit::new_normalize(Vector3::z());
/// let at = |x, y| Pose3::from_parts(Translation3::new(x, y, 0.0), Default::default());
/// let tree = SpatialTree::new(
///     vec![
///         SpatialJoint::revolute("torso", Pose3::identity(), z),
///         SpatialJoint::revolute("left", at(0.0, 0.5), z),
///         SpatialJoint::revolute("right", at(0.0, -0.5), z),
///     ],
///     vec![None, Some(0), Some(0)],
///     Pose3::identity(),
/// )?
/// .with_frame("left_hand", "left", at(1.0, 0.0))?;
/// let mut ws = tree.new_workspace();
/// tree.update(&mut ws, &[std::f64::consts::FRAC_PI_2, 0.0, 0.0])?;
/// let hand = tree.frame_id("left_hand")?;
/// let p = tree.frame_placement(&ws, hand).translation.vector;
/// assert!((p - Vec3::new(-0.5, 1.0, 0.0)).norm() < 1e-15);
/// let mut j = DMatrix::zeros(6, 3);
/// tree.frame_jacobian(&ws, hand, FrameReference::WorldAligned, j.as_view_mut());
/// assert_eq!(j.column(2).norm(), 0.0); // the right arm's joint does not move the left hand
/// # Ok::<(), manip_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialTree {
    joints: Vec<SpatialJoint>,
    parents: Vec<Option<usize>>,
    world_from_base: Pose3,
    frames: Vec<Frame>,
    /// Each body's joint position is `scale · q[coordinate] + shift`.
    coordinate: Vec<usize>,
    scale: Vec<f64>,
    shift: Vec<f64>,
    /// The mimic relations as given, by body: `(leader, multiplier, offset)`.
    mimics: Vec<Option<(usize, f64, f64)>>,
    /// The independent joints (one per coordinate) and their limits.
    independent: Vec<usize>,
    limits: Vec<JointLimits>,
    /// Whether the base floats (six more velocity coordinates, seven more
    /// configuration coordinates, first).
    floating: bool,
}

/// The configuration-dependent data of a [`SpatialTree`].
#[derive(Debug, Clone)]
pub struct TreeWorkspace {
    world_from_base: Pose3,
    world_from_body: Vec<Pose3>,
    axes: Vec<Vec3>,
}

impl TreeWorkspace {
    /// The base's placement in the world: fixed, or set by the floating
    /// base's coordinates.
    pub fn world_from_base(&self) -> &Pose3 {
        &self.world_from_base
    }

    /// `world_from_body_i` of every body, after its joint's motion.
    pub fn world_from_body(&self) -> &[Pose3] {
        &self.world_from_body
    }

    /// Joint axes in world coordinates (unit).
    pub fn world_axes(&self) -> &[Vec3] {
        &self.axes
    }

    /// Copies `other` into this workspace without allocating.
    ///
    /// # Panics
    /// If the two are of trees with different numbers of bodies.
    pub fn copy_from(&mut self, other: &TreeWorkspace) {
        self.world_from_base = other.world_from_base;
        self.world_from_body.copy_from_slice(&other.world_from_body);
        self.axes.copy_from_slice(&other.axes);
    }
}

impl SpatialTree {
    /// A tree from its joints (one per body), each body's parent (`None`:
    /// the base; a parent comes before its child) and the base's placement
    /// in the world. Every body has a frame named after its joint.
    ///
    /// # Errors
    /// [`KinematicsError::NoJoints`] for no joints;
    /// [`KinematicsError::MalformedTree`] for a parent list of another
    /// length or a parent that does not come before its child, or two
    /// joints of one name; a non-finite placement or a zero axis; invalid
    /// limits.
    pub fn new(
        joints: Vec<SpatialJoint>,
        parents: Vec<Option<usize>>,
        world_from_base: Pose3,
    ) -> Result<SpatialTree, KinematicsError> {
        if joints.is_empty() {
            return Err(KinematicsError::NoJoints);
        }
        if parents.len() != joints.len() {
            return Err(KinematicsError::MalformedTree(format!(
                "{} joints but {} parents: give one parent per body",
                joints.len(),
                parents.len()
            )));
        }
        for (i, parent) in parents.iter().enumerate() {
            if let Some(p) = parent
                && *p >= i
            {
                return Err(KinematicsError::MalformedTree(format!(
                    "body {i} (joint `{}`) hangs from body {p}, which does not come before it",
                    joints[i].name
                )));
            }
        }
        check_placement("world_from_base", &world_from_base)?;
        for (i, joint) in joints.iter().enumerate() {
            check_placement("parent_from_joint", &joint.parent_from_joint)?;
            let axis = joint.axis.into_inner();
            if !axis.iter().all(|v| v.is_finite()) || (axis.norm() - 1.0).abs() > 1e-9 {
                return Err(KinematicsError::ZeroAxis {
                    joint: joint.name.clone(),
                });
            }
            if joints[..i].iter().any(|j| j.name == joint.name) {
                return Err(KinematicsError::MalformedTree(format!(
                    "two joints are called `{}`",
                    joint.name
                )));
            }
        }
        let limits: Vec<JointLimits> = joints.iter().map(|j| j.limits).collect();
        check_limits(&limits, joints.len())?;
        let n = joints.len();
        let frames = joints
            .iter()
            .enumerate()
            .map(|(i, j)| Frame {
                name: j.name.clone(),
                parent: FrameParent::Body(i),
                placement: Pose3::identity(),
            })
            .collect();
        Ok(SpatialTree {
            joints,
            parents,
            world_from_base,
            frames,
            coordinate: (0..n).collect(),
            scale: vec![1.0; n],
            shift: vec![0.0; n],
            mimics: vec![None; n],
            independent: (0..n).collect(),
            limits,
            floating: false,
        })
    }

    /// The same tree on a floating base (a free-flyer): the base moves
    /// freely in space, placed by seven configuration coordinates before the
    /// joints' and moved by six velocity coordinates before the joints'.
    ///
    /// - Configuration `q = (x, y, z, qx, qy, qz, qw, joints…)`: the
    ///   free-flyer's position and its orientation as a unit quaternion
    ///   (vector part first, as Pinocchio orders it). The base sits at
    ///   `world_from_base = M(q) · P`, `P` the placement given to
    ///   [`SpatialTree::new`] (identity for a URDF tree).
    /// - Velocity `v = (v_x, v_y, v_z, ω_x, ω_y, ω_z, joint rates…)`: the
    ///   free-flyer's linear and angular velocity in its own axes (the
    ///   local frame of `M(q)`), as Pinocchio's free-flyer.
    ///
    /// [`SpatialTree::nq`] counts the configuration, [`SpatialTree::dof`] the
    /// velocity coordinates (and Jacobian columns); [`SpatialTree::integrate`]
    /// moves a configuration along a velocity, [`SpatialTree::neutral`] is
    /// the base at `P` with every joint at 0.
    pub fn with_floating_base(mut self) -> SpatialTree {
        self.floating = true;
        self
    }

    /// The same tree with every joint a coordinate of its own: the mimic
    /// relations dropped (for dynamics that work joint by joint and then
    /// fold the followers into their leaders).
    pub fn without_mimics(&self) -> SpatialTree {
        let mut out = self.clone();
        let n = out.joints.len();
        out.mimics = vec![None; n];
        out.coordinate = (0..n).collect();
        out.scale = vec![1.0; n];
        out.shift = vec![0.0; n];
        out.independent = (0..n).collect();
        out.limits = out.joints.iter().map(|j| j.limits).collect();
        out
    }

    /// Whether some joint mimics another.
    pub fn has_mimics(&self) -> bool {
        self.independent.len() != self.joints.len()
    }

    /// Whether the base floats ([`SpatialTree::with_floating_base`]).
    pub fn has_floating_base(&self) -> bool {
        self.floating
    }

    /// The tree of a chain: each body hangs from the one before, with the
    /// chain's joints, limits, base placement and frames (its tip among
    /// them).
    ///
    /// # Errors
    /// As [`SpatialTree::new`] (a chain that was valid makes a valid tree).
    pub fn from_chain(chain: &crate::SpatialChain) -> Result<SpatialTree, KinematicsError> {
        use crate::ArmModel;
        let mut joints = chain.joints().to_vec();
        for (joint, limits) in joints.iter_mut().zip(chain.joint_limits()) {
            joint.limits = *limits;
        }
        let parents = (0..joints.len()).map(|i| i.checked_sub(1)).collect();
        let mut tree = SpatialTree::new(joints, parents, *chain.world_from_base())?;
        for frame in chain.frames() {
            crate::frame::push_frame_if_new(&mut tree.frames, frame.clone());
        }
        Ok(tree)
    }

    /// The same tree with joint `follower` mimicking joint `leader`:
    /// `q_follower = multiplier · q_leader + offset` (a gripper's second
    /// finger). The follower loses its coordinate; a leader may itself
    /// mimic another joint.
    ///
    /// # Errors
    /// [`KinematicsError::UnknownJoint`] for a name that is not a joint of
    /// the tree; [`KinematicsError::MalformedTree`] for a joint that mimics
    /// itself, a cycle of mimics, or a non-finite multiplier or offset.
    pub fn with_mimic(
        mut self,
        follower: &str,
        leader: &str,
        multiplier: f64,
        offset: f64,
    ) -> Result<SpatialTree, KinematicsError> {
        let find = |name: &str| {
            self.joints
                .iter()
                .position(|j| j.name == name)
                .ok_or_else(|| KinematicsError::UnknownJoint {
                    name: name.to_owned(),
                    available: self.joints.iter().map(|j| j.name.clone()).collect(),
                })
        };
        let (f, l) = (find(follower)?, find(leader)?);
        if !(multiplier.is_finite() && offset.is_finite()) {
            return Err(KinematicsError::MalformedTree(format!(
                "joint `{follower}` mimics `{leader}` with multiplier {multiplier} and offset {offset}: both must be finite"
            )));
        }
        self.mimics[f] = Some((l, multiplier, offset));
        self.resolve_mimics()?;
        Ok(self)
    }

    /// Each body's coordinate, scale and shift from the mimic relations.
    fn resolve_mimics(&mut self) -> Result<(), KinematicsError> {
        let n = self.joints.len();
        // Follow each body's leaders to an independent joint.
        let mut root_of = vec![(0usize, 1.0, 0.0); n];
        for b in 0..n {
            let (mut at, mut scale, mut shift) = (b, 1.0, 0.0);
            let mut path = vec![b];
            while let Some((leader, m, o)) = self.mimics[at] {
                // θ_at = m θ_leader + o, so θ_b = scale (m θ_leader + o) + shift.
                shift += scale * o;
                scale *= m;
                at = leader;
                if path.contains(&at) {
                    let names: Vec<&str> = path
                        .iter()
                        .chain(std::iter::once(&at))
                        .map(|&k| self.joints[k].name.as_str())
                        .collect();
                    return Err(KinematicsError::MalformedTree(format!(
                        "mimic cycle: {}",
                        names.join(" → ")
                    )));
                }
                path.push(at);
            }
            root_of[b] = (at, scale, shift);
        }
        self.independent = (0..n).filter(|&b| self.mimics[b].is_none()).collect();
        self.limits = self
            .independent
            .iter()
            .map(|&b| self.joints[b].limits)
            .collect();
        for b in 0..n {
            let (root, scale, shift) = root_of[b];
            self.coordinate[b] = self
                .independent
                .iter()
                .position(|&k| k == root)
                .unwrap_or(0);
            self.scale[b] = scale;
            self.shift[b] = shift;
        }
        Ok(())
    }

    /// Number of velocity coordinates (Jacobian columns): one per body,
    /// less the mimic joints, and six for a floating base.
    pub fn dof(&self) -> usize {
        self.base_velocities() + self.independent.len()
    }

    /// Number of configuration coordinates: [`SpatialTree::dof`], or seven
    /// for the floating base where it has six velocities.
    pub fn nq(&self) -> usize {
        self.base_coordinates() + self.independent.len()
    }

    /// The floating base's configuration coordinates: 7 or 0.
    pub fn base_coordinates(&self) -> usize {
        if self.floating { 7 } else { 0 }
    }

    /// The floating base's velocity coordinates: 6 or 0.
    pub fn base_velocities(&self) -> usize {
        if self.floating { 6 } else { 0 }
    }

    /// The configuration with every joint at 0 and a floating base at its
    /// fixed placement (identity quaternion).
    pub fn neutral(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.nq()];
        if self.floating {
            q[6] = 1.0;
        }
        q
    }

    /// `out = q ⊕ v dt`: the joints move by `v dt`, a floating base along
    /// the screw of its local velocity (`M(q) · exp(v dt)`, its quaternion
    /// normalised).
    ///
    /// # Errors
    /// Lengths other than [`SpatialTree::nq`] (`q`, `out`) and
    /// [`SpatialTree::dof`] (`v`), non-finite values, a base quaternion that
    /// is not unit (see [`SpatialTree::update`]).
    pub fn integrate(
        &self,
        q: &[f64],
        v: &[f64],
        dt: f64,
        out: &mut [f64],
    ) -> Result<(), KinematicsError> {
        check_vector("q", q, self.nq())?;
        check_vector("v", v, self.dof())?;
        crate::validate::check_finite("dt", &[dt])?;
        if out.len() != self.nq() {
            return Err(KinematicsError::WrongLength {
                what: "out",
                expected: self.nq(),
                got: out.len(),
            });
        }
        let (nb, vb) = (self.base_coordinates(), self.base_velocities());
        if self.floating {
            base_motion(q)?;
            integrate_base(
                q,
                &(Vec3::new(v[0], v[1], v[2]) * dt),
                &(Vec3::new(v[3], v[4], v[5]) * dt),
                out,
            );
        }
        for (k, o) in out[nb..].iter_mut().enumerate() {
            *o = q[nb + k] + v[vb + k] * dt;
        }
        Ok(())
    }

    /// The joints, one per body, parents first.
    pub fn joints(&self) -> &[SpatialJoint] {
        &self.joints
    }

    /// The names of the coordinates, in order: the joints that mimic none.
    pub fn coordinate_names(&self) -> impl Iterator<Item = &str> {
        self.independent
            .iter()
            .map(|&b| self.joints[b].name.as_str())
    }

    /// Body `body`'s joint position is `scale · q[coordinate] + shift`:
    /// `(coordinate, scale, shift)`, `(its own, 1, 0)` for a joint that
    /// mimics none.
    pub fn coordinate_of(&self, body: usize) -> (usize, f64, f64) {
        (self.coordinate[body], self.scale[body], self.shift[body])
    }

    /// Each body's parent body (`None`: the base).
    pub fn parents(&self) -> &[Option<usize>] {
        &self.parents
    }

    /// The independent joints' limits, in coordinate order.
    pub fn joint_limits(&self) -> &[JointLimits] {
        &self.limits
    }

    /// The base's placement in the world.
    pub fn world_from_base(&self) -> &Pose3 {
        &self.world_from_base
    }

    /// The bodies no other body hangs from: the tips of the branches.
    pub fn leaves(&self) -> Vec<usize> {
        (0..self.joints.len())
            .filter(|&b| !self.parents.contains(&Some(b)))
            .collect()
    }

    /// Whether joint `j` moves body `body`: `j` is `body` or one of the
    /// bodies on its way to the base.
    pub fn supports(&self, j: usize, body: usize) -> bool {
        let mut at = Some(body);
        while let Some(b) = at {
            if b == j {
                return true;
            }
            if b < j {
                return false;
            }
            at = self.parents[b];
        }
        false
    }

    /// Every named frame: one per body, named after its joint; for a URDF
    /// tree every link and fixed joint; then the ones added with
    /// [`SpatialTree::with_frame`].
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The frame called `name`.
    ///
    /// # Errors
    /// [`KinematicsError::UnknownFrame`] naming the nearest frames.
    pub fn frame_id(&self, name: &str) -> Result<FrameId, KinematicsError> {
        crate::frame::find_frame(&self.frames, name)
    }

    /// The same tree with a frame `name` placed at `parent_from_frame` on
    /// the frame `parent`.
    ///
    /// # Errors
    /// [`KinematicsError::UnknownFrame`] for an unknown parent,
    /// [`KinematicsError::DuplicateFrame`] for a name already taken, a
    /// non-finite placement.
    pub fn with_frame(
        mut self,
        name: &str,
        parent: &str,
        parent_from_frame: Pose3,
    ) -> Result<SpatialTree, KinematicsError> {
        crate::frame::add_frame(&mut self.frames, name, parent, parent_from_frame)?;
        Ok(self)
    }

    /// Adds a frame unless one of that name exists.
    #[cfg(feature = "urdf")]
    pub(crate) fn push_frame_if_new(&mut self, frame: Frame) {
        crate::frame::push_frame_if_new(&mut self.frames, frame);
    }

    /// Buffers for [`SpatialTree::update`].
    pub fn new_workspace(&self) -> TreeWorkspace {
        let n = self.joints.len();
        TreeWorkspace {
            world_from_base: self.world_from_base,
            world_from_body: vec![Pose3::identity(); n],
            axes: vec![Vec3::z(); n],
        }
    }

    /// Places every body for the configuration `q` ([`SpatialTree::nq`]
    /// values; no allocation).
    ///
    /// # Errors
    /// `q` of the wrong length or not finite; a floating base's quaternion
    /// whose norm is off 1 by more than 1e-6 (one within is normalised).
    pub fn update(&self, ws: &mut TreeWorkspace, q: &[f64]) -> Result<(), KinematicsError> {
        check_vector("q", q, self.nq())?;
        ws.world_from_base = if self.floating {
            base_motion(q)? * self.world_from_base
        } else {
            self.world_from_base
        };
        let q = &q[self.base_coordinates()..];
        let plain = self.independent.len() == self.joints.len();
        for (i, joint) in self.joints.iter().enumerate() {
            let position = if plain {
                q[i]
            } else {
                self.scale[i] * q[self.coordinate[i]] + self.shift[i]
            };
            let world_from_parent = match self.parents[i] {
                Some(p) => ws.world_from_body[p],
                None => ws.world_from_base,
            };
            let world_from_joint = world_from_parent * joint.parent_from_joint;
            let a = joint.axis.into_inner();
            let axis = if a.x == 0.0 && a.y == 0.0 && a.z == 1.0 {
                world_from_joint.rotation.matrix().column(2).into_owned()
            } else {
                world_from_joint.rotation * a
            };
            ws.world_from_body[i] = match joint.kind {
                JointKind::Revolute => Pose3::from_parts(
                    world_from_joint.translation,
                    crate::spatial_chain::rotate_about(
                        &world_from_joint.rotation,
                        &joint.axis,
                        position,
                    ),
                ),
                JointKind::Prismatic => Pose3::from_parts(
                    Translation3::from(world_from_joint.translation.vector + axis * position),
                    world_from_joint.rotation,
                ),
            };
            ws.axes[i] = axis;
        }
        Ok(())
    }

    /// The world placement of frame `id` at the configuration `ws` holds.
    ///
    /// # Panics
    /// If `id` is not a frame of this tree.
    pub fn frame_placement(&self, ws: &TreeWorkspace, id: FrameId) -> Pose3 {
        let frame = &self.frames[id.0];
        match frame.parent {
            FrameParent::Base => ws.world_from_base * frame.placement,
            FrameParent::Body(b) => ws.world_from_body[b] * frame.placement,
        }
    }

    /// The floating base's placement `M(q)` at the configuration `ws`
    /// holds: the frame its velocity is expressed in (the base's placement
    /// without the fixed `P`; the identity without a floating base).
    pub fn floating_placement(&self, ws: &TreeWorkspace) -> Pose3 {
        ws.world_from_base * self.world_from_base.inverse()
    }

    /// Writes the `6 × dof` Jacobian of frame `id`: rows `(v, ω)`, linear
    /// first, in `reference` axes ([`FrameReference`]); `v` is the velocity
    /// of the frame's origin. Joints that do not move the frame's body give
    /// zero columns; a mimic joint adds its column, times its multiplier,
    /// to its leader's. A floating base's six columns come first and move
    /// every frame.
    ///
    /// # Panics
    /// If `id` is not a frame of this tree or `out` is not `6 × dof()`.
    pub fn frame_jacobian(
        &self,
        ws: &TreeWorkspace,
        id: FrameId,
        reference: FrameReference,
        mut out: MatrixViewMut<'_>,
    ) {
        let n = self.dof();
        assert_eq!(out.shape(), (6, n), "frame Jacobian must be 6 x {n}");
        let world_from_frame = self.frame_placement(ws, id);
        let body = match self.frames[id.0].parent {
            FrameParent::Base => None,
            FrameParent::Body(b) => Some(b),
        };
        let p = world_from_frame.translation.vector;
        let frame_from_world = world_from_frame.rotation.inverse();
        let express = |mut v: Vec3, mut w: Vec3| {
            match reference {
                FrameReference::WorldAligned => {}
                FrameReference::Local => {
                    v = frame_from_world * v;
                    w = frame_from_world * w;
                }
                FrameReference::World => v -= w.cross(&p),
            }
            (v, w)
        };
        if self.floating {
            let m = self.floating_placement(ws);
            let r = m.rotation;
            let arm = p - m.translation.vector;
            for k in 0..3 {
                let axis = r.matrix().column(k).into_owned();
                let (v, w) = express(axis, Vec3::zeros());
                let (vr, wr) = express(axis.cross(&arm), axis);
                for row in 0..3 {
                    out[(row, k)] = v[row];
                    out[(row + 3, k)] = w[row];
                    out[(row, k + 3)] = vr[row];
                    out[(row + 3, k + 3)] = wr[row];
                }
            }
        }
        let mut out = out.columns_mut(self.base_velocities(), self.independent.len());
        let plain = self.independent.len() == self.joints.len();
        if !plain {
            out.fill(0.0);
        }
        for j in 0..self.joints.len() {
            let (v, w) = match body {
                Some(b) if self.supports(j, b) => {
                    let (v, w) = self.column(ws, j, &p);
                    express(v, w)
                }
                _ if plain => (Vec3::zeros(), Vec3::zeros()),
                _ => continue,
            };
            if plain {
                for r in 0..3 {
                    out[(r, j)] = v[r];
                    out[(r + 3, j)] = w[r];
                }
            } else {
                let (c, scale) = (self.coordinate[j], self.scale[j]);
                for r in 0..3 {
                    out[(r, c)] += scale * v[r];
                    out[(r + 3, c)] += scale * w[r];
                }
            }
        }
    }

    /// The spatial velocity `(v, ω)` of frame `id` at the velocity `v`
    /// ([`SpatialTree::dof`] values), in `reference`: its Jacobian times `v`,
    /// without forming it (no allocation).
    ///
    /// # Panics
    /// If `id` is not a frame of this tree or `v` has not `dof()` entries.
    pub fn frame_velocity(
        &self,
        ws: &TreeWorkspace,
        id: FrameId,
        v: &[f64],
        reference: FrameReference,
    ) -> (Vec3, Vec3) {
        assert_eq!(v.len(), self.dof(), "one velocity per coordinate");
        let world_from_frame = self.frame_placement(ws, id);
        let p = world_from_frame.translation.vector;
        let (mut linear, mut angular) = (Vec3::zeros(), Vec3::zeros());
        let offset = self.base_velocities();
        if self.floating {
            let m = self.floating_placement(ws);
            let w = m.rotation * Vec3::new(v[3], v[4], v[5]);
            linear +=
                m.rotation * Vec3::new(v[0], v[1], v[2]) + w.cross(&(p - m.translation.vector));
            angular += w;
        }
        if let FrameParent::Body(b) = self.frames[id.0].parent {
            self.for_each_joint_column(ws, b, &p, |c, cv, cw| {
                linear += cv * v[offset + c];
                angular += cw * v[offset + c];
            });
        }
        match reference {
            FrameReference::WorldAligned => (linear, angular),
            FrameReference::Local => {
                let frame_from_world = world_from_frame.rotation.inverse();
                (frame_from_world * linear, frame_from_world * angular)
            }
            FrameReference::World => (linear - angular.cross(&p), angular),
        }
    }

    /// Calls `column(c, v, ω)` for each joint that moves body `body`, from
    /// it to the base: `c` is the joint's coordinate among the joints' (a
    /// floating base's come before them) and `(v, ω)` its column for the
    /// world point `p`, times its multiplier for a mimic joint.
    pub(crate) fn for_each_joint_column(
        &self,
        ws: &TreeWorkspace,
        body: usize,
        p: &Vec3,
        mut column: impl FnMut(usize, Vec3, Vec3),
    ) {
        let mut at = Some(body);
        while let Some(j) = at {
            let (c, scale, _) = self.coordinate_of(j);
            let (v, w) = self.column(ws, j, p);
            column(c, v * scale, w * scale);
            at = self.parents[j];
        }
    }

    /// Linear and angular parts of column `j` for the world point `p`.
    fn column(&self, ws: &TreeWorkspace, j: usize, p: &Vec3) -> (Vec3, Vec3) {
        let axis = ws.axes[j];
        match self.joints[j].kind {
            JointKind::Revolute => {
                let origin = ws.world_from_body[j].translation.vector;
                (axis.cross(&(p - origin)), axis)
            }
            JointKind::Prismatic => (axis, Vec3::zeros()),
        }
    }
}

fn check_placement(what: &'static str, pose: &Pose3) -> Result<(), KinematicsError> {
    crate::validate::check_finite(what, pose.translation.vector.as_slice())?;
    crate::validate::check_finite(what, pose.rotation.matrix().as_slice())
}
