//! Spatial serial chains of revolute and prismatic joints.

use nalgebra::{Rotation3, Translation3};

use crate::planar_chain::check_limits;
use crate::validate::{check_finite, check_vector};
use crate::{
    ArmModel, JointKind, JointLimits, KinematicsError, MatrixViewMut, PointForce, Pose3,
    SpatialJoint, Vec3,
};

/// The frame in which a 6-row frame Jacobian is expressed (linear rows first).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FrameReference {
    /// Velocity of the frame's origin and angular velocity, both in world
    /// axes (Pinocchio's LOCAL_WORLD_ALIGNED).
    #[default]
    WorldAligned,
    /// The same two vectors in the frame's own axes (Pinocchio's LOCAL).
    Local,
    /// The spatial velocity in the world frame: the angular velocity and the
    /// velocity of the body point passing through the world origin, world
    /// axes (Pinocchio's WORLD). It does not depend on where the frame is
    /// on its body.
    World,
}

/// A serial chain of revolute and prismatic joints in space; coordinates are
/// the relative joint positions.
///
/// Body `i` is moved by joint `i`; its frame is
/// `world_from_body_i = world_from_body_{i−1} · parent_from_joint_i · motion_i(q_i)`
/// (`world_from_body_{−1} = world_from_base`). The tip frame is fixed on the
/// last body. For distance queries link `i` is the segment from the origin of
/// body `i` to the origin of body `i + 1` (the tip for the last one).
///
/// # Examples
/// ```
/// use manip_kinematics::{ArmModel, Pose3, SpatialChain, SpatialJoint, Vec3};
/// use nalgebra::{Translation3, Vector3, Unit};
/// let z = Unit::new_normalize(Vector3::z());
/// let arm = SpatialChain::new(
///     vec![
///         SpatialJoint::revolute("j0", Pose3::identity(), z),
///         SpatialJoint::revolute("j1", Pose3::from_parts(Translation3::new(1.0, 0.0, 0.0), Default::default()), z),
///     ],
///     Pose3::identity(),
///     Pose3::from_parts(Translation3::new(1.0, 0.0, 0.0), Default::default()),
/// )?;
/// let mut ws = arm.new_workspace();
/// arm.update(&mut ws, &[std::f64::consts::FRAC_PI_2, 0.0])?;
/// assert!((arm.tip_position(&ws) - Vec3::new(0.0, 2.0, 0.0)).norm() < 1e-15);
/// # Ok::<(), manip_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialChain {
    joints: Vec<SpatialJoint>,
    world_from_base: Pose3,
    last_from_tip: Pose3,
    limits: Vec<JointLimits>,
    pub(crate) frames: Vec<crate::Frame>,
}

/// The configuration-dependent data of a [`SpatialChain`].
#[derive(Debug, Clone)]
pub struct SpatialWorkspace {
    world_from_body: Vec<Pose3>,
    axes: Vec<Vec3>,
    world_from_tip: Pose3,
}

impl SpatialWorkspace {
    /// `world_from_body_i` for every moving joint, after its motion.
    pub fn world_from_body(&self) -> &[Pose3] {
        &self.world_from_body
    }

    /// Joint axes in world coordinates (unit).
    pub fn world_axes(&self) -> &[Vec3] {
        &self.axes
    }

    /// The tip frame in world coordinates.
    pub fn world_from_tip(&self) -> &Pose3 {
        &self.world_from_tip
    }
}

impl SpatialChain {
    /// A chain from its joints, the base placement in the world and the tip
    /// placement on the last body.
    ///
    /// # Errors
    /// [`KinematicsError::NoJoints`] for an empty list; a non-finite placement
    /// or axis ([`KinematicsError::NotFinite`], [`KinematicsError::ZeroAxis`]);
    /// invalid limits ([`KinematicsError::InvalidParameter`]).
    pub fn new(
        joints: Vec<SpatialJoint>,
        world_from_base: Pose3,
        last_from_tip: Pose3,
    ) -> Result<SpatialChain, KinematicsError> {
        if joints.is_empty() {
            return Err(KinematicsError::NoJoints);
        }
        check_pose("world_from_base", &world_from_base)?;
        check_pose("last_from_tip", &last_from_tip)?;
        for joint in &joints {
            check_pose("parent_from_joint", &joint.parent_from_joint)?;
            let axis = joint.axis.into_inner();
            if !axis.iter().all(|v| v.is_finite()) || (axis.norm() - 1.0).abs() > 1e-9 {
                return Err(KinematicsError::ZeroAxis {
                    joint: joint.name.clone(),
                });
            }
        }
        let limits: Vec<JointLimits> = joints.iter().map(|j| j.limits).collect();
        check_limits(&limits, joints.len())?;
        let frames = crate::frame::default_frames(&joints, &last_from_tip);
        Ok(SpatialChain {
            joints,
            world_from_base,
            last_from_tip,
            limits,
            frames,
        })
    }

    /// The joints, base to tip.
    pub fn joints(&self) -> &[SpatialJoint] {
        &self.joints
    }

    /// Joint names, base to tip.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.joints.iter().map(|j| j.name.as_str())
    }

    /// Where the chain's base sits in the world.
    pub fn world_from_base(&self) -> &Pose3 {
        &self.world_from_base
    }

    /// The tip frame on the last body.
    pub fn last_from_tip(&self) -> &Pose3 {
        &self.last_from_tip
    }

    /// The same chain (frames included) with other joint limits, one per
    /// joint.
    ///
    /// # Errors
    /// [`KinematicsError::WrongLength`] or invalid limits
    /// ([`KinematicsError::InvalidParameter`]).
    pub fn with_joint_limits(
        mut self,
        limits: &[JointLimits],
    ) -> Result<SpatialChain, KinematicsError> {
        check_limits(limits, self.joints.len())?;
        for (joint, l) in self.joints.iter_mut().zip(limits) {
            joint.limits = *l;
        }
        self.limits = limits.to_vec();
        Ok(self)
    }

    /// The same chain placed elsewhere in the world.
    pub fn with_base(mut self, world_from_base: Pose3) -> SpatialChain {
        self.world_from_base = world_from_base;
        self
    }

    /// The same chain with another tip frame on the last body.
    pub fn with_tip(mut self, last_from_tip: Pose3) -> SpatialChain {
        self.last_from_tip = last_from_tip;
        if let Some(tip) = self.frames.iter_mut().find(|f| f.name == crate::frame::TIP) {
            tip.placement = last_from_tip;
        }
        self
    }

    /// Writes the `6 × dof` Jacobian of a frame rigidly attached to body
    /// `link`, whose current world pose is `world_from_frame`: rows
    /// `(v, ω)`, linear first, in `reference` axes. `v` is the velocity of the
    /// frame's origin.
    ///
    /// # Panics
    /// If `link >= dof()` or `out` is not `6 × dof()`.
    pub fn frame_jacobian(
        &self,
        ws: &SpatialWorkspace,
        link: usize,
        world_from_frame: &Pose3,
        reference: FrameReference,
        mut out: MatrixViewMut<'_>,
    ) {
        let n = self.joints.len();
        assert!(link < n, "link {link} out of range (arm has {n} bodies)");
        assert_eq!(out.shape(), (6, n), "frame Jacobian must be 6 x {n}");
        let p = world_from_frame.translation.vector;
        let frame_from_world = world_from_frame.rotation.inverse();
        for j in 0..n {
            let (mut v, mut w) = if j <= link {
                self.column(ws, j, &p)
            } else {
                (Vec3::zeros(), Vec3::zeros())
            };
            match reference {
                FrameReference::WorldAligned => {}
                FrameReference::Local => {
                    v = frame_from_world * v;
                    w = frame_from_world * w;
                }
                // The velocity of the point at the world origin.
                FrameReference::World => v -= w.cross(&p),
            }
            for r in 0..3 {
                out[(r, j)] = v[r];
                out[(r + 3, j)] = w[r];
            }
        }
    }

    /// The 6 × dof Jacobian of the tip frame (see [`SpatialChain::frame_jacobian`]).
    ///
    /// # Panics
    /// If `out` is not `6 × dof()`.
    pub fn tip_jacobian(
        &self,
        ws: &SpatialWorkspace,
        reference: FrameReference,
        out: MatrixViewMut<'_>,
    ) {
        let tip = ws.world_from_tip;
        self.frame_jacobian(ws, self.joints.len() - 1, &tip, reference, out);
    }

    /// Linear and angular parts of column `j` for the world point `p`.
    #[inline]
    pub(crate) fn column(&self, ws: &SpatialWorkspace, j: usize, p: &Vec3) -> (Vec3, Vec3) {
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

/// `r · Rot(axis, angle)`, with a fast path for the common z axis (every DH
/// joint): only two columns change.
// Forced inline: both forward-kinematics loops (chains and trees) call it
// once per body, and a call costs a sizeable part of the loop.
#[allow(clippy::inline_always)]
#[inline(always)]
pub(crate) fn rotate_about(
    r: &Rotation3<f64>,
    axis: &crate::UnitVec3,
    angle: f64,
) -> Rotation3<f64> {
    if axis.x == 0.0 && axis.y == 0.0 && axis.z == 1.0 {
        let (s, c) = crate::sin_cos(angle);
        let m = r.matrix();
        let (c0, c1) = (m.column(0).into_owned(), m.column(1).into_owned());
        let mut out = *m;
        out.set_column(0, &(c0 * c + c1 * s));
        out.set_column(1, &(c1 * c - c0 * s));
        Rotation3::from_matrix_unchecked(out)
    } else {
        r * Rotation3::from_axis_angle(axis, angle)
    }
}

fn check_pose(what: &'static str, pose: &Pose3) -> Result<(), KinematicsError> {
    check_finite(what, pose.translation.vector.as_slice())?;
    check_finite(what, pose.rotation.matrix().as_slice())
}

impl ArmModel<3> for SpatialChain {
    type Workspace = SpatialWorkspace;

    fn dof(&self) -> usize {
        self.joints.len()
    }

    fn link_count(&self) -> usize {
        self.joints.len()
    }

    fn new_workspace(&self) -> SpatialWorkspace {
        let n = self.joints.len();
        SpatialWorkspace {
            world_from_body: vec![Pose3::identity(); n],
            axes: vec![Vec3::z(); n],
            world_from_tip: Pose3::identity(),
        }
    }

    fn update(&self, ws: &mut SpatialWorkspace, q: &[f64]) -> Result<(), KinematicsError> {
        check_vector("q", q, self.joints.len())?;
        let mut world_from_parent = self.world_from_base;
        for (i, joint) in self.joints.iter().enumerate() {
            let world_from_joint = world_from_parent * joint.parent_from_joint;
            let world_from_body = match joint.kind {
                JointKind::Revolute => Pose3::from_parts(
                    world_from_joint.translation,
                    rotate_about(&world_from_joint.rotation, &joint.axis, q[i]),
                ),
                JointKind::Prismatic => {
                    let shift = world_from_joint.rotation * (joint.axis.into_inner() * q[i]);
                    Pose3::from_parts(
                        Translation3::from(world_from_joint.translation.vector + shift),
                        world_from_joint.rotation,
                    )
                }
            };
            // The axis is fixed by its own motion, so it is the same before and after.
            ws.axes[i] = world_from_joint.rotation * joint.axis.into_inner();
            ws.world_from_body[i] = world_from_body;
            world_from_parent = world_from_body;
        }
        ws.world_from_tip = world_from_parent * self.last_from_tip;
        Ok(())
    }

    fn link_segment(&self, ws: &SpatialWorkspace, link: usize) -> (Vec3, Vec3) {
        let start = ws.world_from_body[link].translation.vector;
        let end = if link + 1 < self.joints.len() {
            ws.world_from_body[link + 1].translation.vector
        } else {
            ws.world_from_tip.translation.vector
        };
        (start, end)
    }

    fn tip_position(&self, ws: &SpatialWorkspace) -> Vec3 {
        ws.world_from_tip.translation.vector
    }

    fn point_jacobian(
        &self,
        ws: &SpatialWorkspace,
        link: usize,
        point: &Vec3,
        mut out: MatrixViewMut<'_>,
    ) {
        let n = self.joints.len();
        assert!(link < n, "link {link} out of range (arm has {n} bodies)");
        assert_eq!(out.shape(), (3, n), "point Jacobian must be 3 x {n}");
        for j in 0..n {
            let v = if j <= link {
                self.column(ws, j, point).0
            } else {
                Vec3::zeros()
            };
            for r in 0..3 {
                out[(r, j)] = v[r];
            }
        }
    }

    fn jacobian_transpose_mul(
        &self,
        ws: &SpatialWorkspace,
        link: usize,
        point: &Vec3,
        f: &Vec3,
        out: &mut [f64],
    ) {
        let n = self.joints.len();
        assert!(link < n, "link {link} out of range (arm has {n} bodies)");
        assert_eq!(out.len(), n, "output must have {n} entries");
        for j in 0..n {
            out[j] = if j <= link {
                self.column(ws, j, point).0.dot(f)
            } else {
                0.0
            };
        }
    }

    fn generalised_forces(&self, ws: &SpatialWorkspace, forces: &[PointForce<3>], out: &mut [f64]) {
        let n = self.joints.len();
        assert_eq!(out.len(), n, "output must have {n} entries");
        // Column j is b_j × (p − o_j) (revolute) or b_j (prismatic) for points on
        // bodies j and beyond: Σ (b_j × (p − o_j))·f = b_j · (Σ p × f − o_j × Σ f).
        let mut on_link = crate::link_forces::LinkForces::new(forces, n);
        let mut force_sum = Vec3::zeros();
        let mut moment_sum = Vec3::zeros();
        for j in (0..n).rev() {
            let (force_on, moment_on) = on_link.sum(j, Vec3::zeros(), Vec3::zeros(), |f| {
                (f.force, f.point.cross(&f.force))
            });
            force_sum += force_on;
            moment_sum += moment_on;
            let axis = ws.axes[j];
            out[j] = match self.joints[j].kind {
                JointKind::Revolute => {
                    let origin = ws.world_from_body[j].translation.vector;
                    axis.dot(&(moment_sum - origin.cross(&force_sum)))
                }
                JointKind::Prismatic => axis.dot(&force_sum),
            };
        }
    }

    fn joint_limits(&self) -> &[JointLimits] {
        &self.limits
    }
}
