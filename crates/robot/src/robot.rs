//! The robot model: an arm's kinematics, rigid-body dynamics, collision
//! capsules and limits in one value.

use std::path::Path;

use manip_dynamics::{ArmDynamics, SpatialDynamics};
use manip_kinematics::{
    ArmModel, CollisionModel, FrameId, FrameReference, JointLimits, MatrixViewMut, Pose3,
    SpatialChain, UrdfChain, UrdfOptions,
};

use crate::{RobotError, RobotWorkspace};
use manip_kinematics::nearest_names;

/// The capsule radius of each link when none is given (m).
pub const DEFAULT_LINK_RADIUS: f64 = 0.05;

/// One arm: its kinematic chain with named frames and joint limits, its
/// rigid-body model when the inertias are known, a capsule radius per link
/// for collision checks, and acceleration limits. Immutable; every query
/// writes into a [`RobotWorkspace`] made once by [`Robot::new_workspace`].
///
/// ```
/// use manip_robot::Robot;
/// let robot = Robot::from_urdf_str("planar", manip_robot::doc_urdf())?;
/// let mut ws = robot.new_workspace();
/// robot.update(&mut ws, &[0.1, 0.2, 0.3])?;
/// let tip = robot.frame("tip")?;
/// assert!(robot.frame_placement(&ws, tip).translation.vector.norm() > 0.0);
/// assert!(robot.frame("tpi").unwrap_err().to_string().contains("tip"));
/// # Ok::<(), manip_robot::RobotError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Robot {
    name: String,
    chain: SpatialChain,
    dynamics: Option<SpatialDynamics>,
    link_radii: Vec<f64>,
    collision: Option<CollisionModel>,
    acceleration_limits: Vec<f64>,
}

impl Robot {
    /// A robot from a kinematic chain alone: links of
    /// [`DEFAULT_LINK_RADIUS`], no acceleration limits, no rigid-body model.
    pub fn new(name: &str, chain: SpatialChain) -> Robot {
        let n = chain.dof();
        Robot {
            name: name.to_owned(),
            chain,
            dynamics: None,
            link_radii: vec![DEFAULT_LINK_RADIUS; n],
            collision: None,
            acceleration_limits: vec![f64::INFINITY; n],
        }
    }

    /// A robot from its rigid-body model (the model's chain is the robot's
    /// kinematics).
    pub fn from_dynamics(name: &str, dynamics: SpatialDynamics) -> Robot {
        let mut robot = Robot::new(name, dynamics.chain().clone());
        robot.dynamics = Some(dynamics);
        robot
    }

    /// A robot from URDF text: the chain from the root to the only leaf,
    /// every link and joint a named frame, the joint limits of the file,
    /// and the rigid-body model from the links' `<inertial>`s (none when no
    /// link has one).
    ///
    /// # Errors
    /// The URDF loader's errors ([`RobotError::Kinematics`]), an invalid
    /// inertia ([`RobotError::Dynamics`]).
    pub fn from_urdf_str(name: &str, urdf: &str) -> Result<Robot, RobotError> {
        let chain = UrdfChain::from_urdf_str(urdf, &UrdfOptions::default())?;
        Robot::from_urdf_chain(name, &chain)
    }

    /// A robot from a URDF file, named after the file's stem (see
    /// [`Robot::from_urdf_str`]).
    ///
    /// # Errors
    /// As [`Robot::from_urdf_str`], naming the path when it cannot be read.
    pub fn from_urdf_file(path: &Path) -> Result<Robot, RobotError> {
        let chain = UrdfChain::from_urdf_file(path, &UrdfOptions::default())?;
        let name = path
            .file_stem()
            .map_or_else(|| "robot".to_owned(), |s| s.to_string_lossy().into_owned());
        Robot::from_urdf_chain(&name, &chain)
    }

    /// A robot from a loaded URDF chain (any base, tip and locked joints).
    ///
    /// # Errors
    /// An invalid inertia ([`RobotError::Dynamics`]).
    pub fn from_urdf_chain(name: &str, urdf: &UrdfChain) -> Result<Robot, RobotError> {
        let has_inertials = urdf
            .bodies
            .iter()
            .flatten()
            .any(|link| link.inertial.is_some());
        let mut robot = Robot::new(name, urdf.chain.clone());
        if has_inertials {
            robot.dynamics = Some(SpatialDynamics::from_urdf(urdf)?);
        }
        Ok(robot)
    }

    /// The same robot with this rigid-body model.
    ///
    /// # Errors
    /// [`RobotError::WrongLength`] when the model has another number of
    /// joints.
    pub fn with_dynamics(mut self, dynamics: SpatialDynamics) -> Result<Robot, RobotError> {
        if dynamics.dof() != self.dof() {
            return Err(RobotError::WrongLength {
                what: "rigid-body model joints",
                expected: self.dof(),
                got: dynamics.dof(),
            });
        }
        self.dynamics = Some(dynamics);
        Ok(self)
    }

    /// The same robot with these capsule radii, one per link (m, ≥ 0).
    ///
    /// # Errors
    /// A wrong count, or a negative or non-finite radius naming its joint.
    pub fn with_link_radii(mut self, radii: &[f64]) -> Result<Robot, RobotError> {
        self.check_per_joint("link radii", radii, |r| r.is_finite() && r >= 0.0)?;
        self.link_radii = radii.to_vec();
        Ok(self)
    }

    /// The same robot with this collision model for self-collision checks
    /// (its shapes on this robot's bodies: from the URDF with
    /// [`CollisionModel::from_urdf`], or the link capsules with
    /// [`CollisionModel::capsules`]).
    ///
    /// # Errors
    /// [`RobotError::WrongLength`] when a shape sits on a body the robot
    /// does not have.
    pub fn with_collision(mut self, model: CollisionModel) -> Result<Robot, RobotError> {
        if let Some(body) = model.shapes().iter().filter_map(|s| s.body).max()
            && body >= self.dof()
        {
            return Err(RobotError::WrongLength {
                what: "collision model bodies",
                expected: self.dof(),
                got: body + 1,
            });
        }
        self.collision = Some(model);
        Ok(self)
    }

    /// The collision model for self-collision checks, if the robot has one.
    pub fn collision(&self) -> Option<&CollisionModel> {
        self.collision.as_ref()
    }

    /// The same robot with acceleration limits, one per joint (rad/s² or
    /// m/s², > 0; `f64::INFINITY` for none).
    ///
    /// # Errors
    /// A wrong count, or a limit that is not > 0 naming its joint.
    pub fn with_acceleration_limits(mut self, limits: &[f64]) -> Result<Robot, RobotError> {
        self.check_per_joint("acceleration limit", limits, |a| a > 0.0)?;
        self.acceleration_limits = limits.to_vec();
        Ok(self)
    }

    /// The same robot with other joint limits, one per joint.
    ///
    /// # Errors
    /// A wrong count; [`RobotError::InvertedLimits`] naming the joint whose
    /// lower limit is above its upper; a NaN or non-positive speed limit.
    pub fn with_joint_limits(mut self, limits: &[JointLimits]) -> Result<Robot, RobotError> {
        if limits.len() != self.dof() {
            return Err(RobotError::WrongLength {
                what: "joint limits",
                expected: self.dof(),
                got: limits.len(),
            });
        }
        for (l, name) in limits.iter().zip(self.chain.joint_names()) {
            if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
                return Err(RobotError::InvertedLimits {
                    joint: name.to_owned(),
                    lower: l.lower,
                    upper: l.upper,
                });
            }
            for (what, value) in [("velocity limit", l.velocity), ("effort limit", l.effort)] {
                if value.is_nan() || value <= 0.0 {
                    return Err(RobotError::InvalidJointValue {
                        what,
                        joint: name.to_owned(),
                        value,
                        reason: "must be > 0 (f64::INFINITY for none)",
                    });
                }
            }
        }
        self.chain = self.chain.with_joint_limits(limits)?;
        if let Some(dynamics) = self.dynamics.take() {
            self.dynamics = Some(dynamics.with_joint_limits(limits)?);
        }
        Ok(self)
    }

    /// The same robot with a frame `name` at `parent_from_frame` on the
    /// frame `parent` (a tool centre point, a camera).
    ///
    /// # Errors
    /// An unknown parent ([`RobotError::UnknownFrame`] with the nearest
    /// names), a name taken already, a non-finite placement.
    pub fn with_frame(
        mut self,
        name: &str,
        parent: &str,
        parent_from_frame: Pose3,
    ) -> Result<Robot, RobotError> {
        self.frame(parent)?;
        self.chain = self.chain.with_frame(name, parent, parent_from_frame)?;
        Ok(self)
    }

    fn check_per_joint(
        &self,
        what: &'static str,
        values: &[f64],
        valid: impl Fn(f64) -> bool,
    ) -> Result<(), RobotError> {
        if values.len() != self.dof() {
            return Err(RobotError::WrongLength {
                what,
                expected: self.dof(),
                got: values.len(),
            });
        }
        for (&value, name) in values.iter().zip(self.chain.joint_names()) {
            if !valid(value) {
                return Err(RobotError::InvalidJointValue {
                    what,
                    joint: name.to_owned(),
                    value,
                    reason: "out of range",
                });
            }
        }
        Ok(())
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// The kinematic chain (frames, joints, limits).
    pub fn chain(&self) -> &SpatialChain {
        &self.chain
    }

    /// The rigid-body model.
    ///
    /// # Errors
    /// [`RobotError::NoDynamics`] when the robot has none.
    pub fn dynamics(&self) -> Result<&SpatialDynamics, RobotError> {
        self.dynamics
            .as_ref()
            .ok_or_else(|| RobotError::NoDynamics {
                robot: self.name.clone(),
            })
    }

    /// The joints' names, in coordinate order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.chain.joint_names()
    }

    /// The joint limits (position, velocity, effort), one per joint.
    pub fn joint_limits(&self) -> &[JointLimits] {
        self.chain.joint_limits()
    }

    /// The acceleration limits, one per joint (`f64::INFINITY`: none).
    pub fn acceleration_limits(&self) -> &[f64] {
        &self.acceleration_limits
    }

    /// The capsule radius of each link (m).
    pub fn link_radii(&self) -> &[f64] {
        &self.link_radii
    }

    /// The frame called `name` (every URDF link and joint, `tip`, and the
    /// frames added with [`Robot::with_frame`]).
    ///
    /// # Errors
    /// [`RobotError::UnknownFrame`] with the nearest names.
    pub fn frame(&self, name: &str) -> Result<FrameId, RobotError> {
        self.chain
            .frame_id(name)
            .map_err(|_| RobotError::UnknownFrame {
                robot: self.name.clone(),
                name: name.to_owned(),
                nearest: nearest_names(
                    name,
                    self.chain.frames().iter().map(|f| f.name.as_str()),
                    4,
                ),
            })
    }

    /// The middle of each joint's position range (0 for a joint without
    /// finite limits).
    pub fn neutral(&self) -> Vec<f64> {
        self.joint_limits()
            .iter()
            .map(|l| {
                if l.lower.is_finite() && l.upper.is_finite() {
                    0.5 * (l.lower + l.upper)
                } else {
                    0.0_f64.clamp(l.lower, l.upper)
                }
            })
            .collect()
    }

    /// Whether every coordinate of `q` is within its position limits.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        q.len() == self.dof()
            && q.iter()
                .zip(self.joint_limits())
                .all(|(v, l)| *v >= l.lower && *v <= l.upper)
    }

    /// `q ← q + dt q̇`, each coordinate kept within its position limits.
    ///
    /// # Errors
    /// Wrong lengths, non-finite values or a `dt` that is not finite.
    pub fn integrate(&self, q: &mut [f64], qdot: &[f64], dt: f64) -> Result<(), RobotError> {
        self.check_state("q", q)?;
        self.check_state("q̇", qdot)?;
        if !dt.is_finite() {
            return Err(RobotError::Kinematics(
                manip_kinematics::KinematicsError::NotFinite {
                    what: "dt",
                    index: 0,
                    value: dt,
                },
            ));
        }
        for ((v, r), l) in q.iter_mut().zip(qdot).zip(self.joint_limits()) {
            *v = (*v + dt * r).clamp(l.lower, l.upper);
        }
        Ok(())
    }

    fn check_state(&self, what: &'static str, values: &[f64]) -> Result<(), RobotError> {
        if values.len() != self.dof() {
            return Err(RobotError::WrongLength {
                what,
                expected: self.dof(),
                got: values.len(),
            });
        }
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(RobotError::Kinematics(
                manip_kinematics::KinematicsError::NotFinite {
                    what,
                    index,
                    value: values[index],
                },
            ));
        }
        Ok(())
    }

    /// A workspace for this robot (the only allocation; queries then
    /// allocate nothing).
    pub fn new_workspace(&self) -> RobotWorkspace {
        RobotWorkspace {
            kinematics: self.chain.new_workspace(),
            dynamics: self.dynamics.as_ref().map(SpatialDynamics::new_workspace),
        }
    }

    /// Forward kinematics at `q`: fills `ws` for the frame queries.
    ///
    /// # Errors
    /// Wrong length or non-finite `q`.
    pub fn update(&self, ws: &mut RobotWorkspace, q: &[f64]) -> Result<(), RobotError> {
        self.chain.update(&mut ws.kinematics, q)?;
        Ok(())
    }

    /// The world pose of `frame` at the configuration of the last
    /// [`Robot::update`].
    ///
    /// # Panics
    /// If `frame` is not one of this robot's frames.
    pub fn frame_placement(&self, ws: &RobotWorkspace, frame: FrameId) -> Pose3 {
        self.chain.frame_placement(&ws.kinematics, frame)
    }

    /// The `6 × dof` Jacobian of `frame` (linear rows first) in `reference`
    /// axes, at the configuration of the last [`Robot::update`].
    ///
    /// # Panics
    /// If `frame` is not one of this robot's frames or `out` is not
    /// `6 × dof`.
    pub fn frame_jacobian(
        &self,
        ws: &RobotWorkspace,
        frame: FrameId,
        reference: FrameReference,
        out: MatrixViewMut<'_>,
    ) {
        self.chain
            .frame_id_jacobian(&ws.kinematics, frame, reference, out);
    }

    /// The joint-space inertia matrix `H(q)`, row-major `n × n`.
    ///
    /// # Errors
    /// [`RobotError::NoDynamics`]; wrong lengths or non-finite input.
    pub fn mass_matrix(
        &self,
        ws: &mut RobotWorkspace,
        q: &[f64],
        out: &mut [f64],
    ) -> Result<(), RobotError> {
        let (model, dws) = self.dynamics_parts(ws)?;
        Ok(model.mass_matrix(dws, q, out)?)
    }

    /// The gravity torques `g(q)`.
    ///
    /// # Errors
    /// [`RobotError::NoDynamics`]; wrong lengths or non-finite input.
    pub fn gravity(
        &self,
        ws: &mut RobotWorkspace,
        q: &[f64],
        out: &mut [f64],
    ) -> Result<(), RobotError> {
        let (model, dws) = self.dynamics_parts(ws)?;
        Ok(model.gravity(dws, q, out)?)
    }

    /// Inverse dynamics `τ = H q̈ + C q̇ + g`.
    ///
    /// # Errors
    /// [`RobotError::NoDynamics`]; wrong lengths or non-finite input.
    pub fn inverse_dynamics(
        &self,
        ws: &mut RobotWorkspace,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        out: &mut [f64],
    ) -> Result<(), RobotError> {
        let (model, dws) = self.dynamics_parts(ws)?;
        Ok(model.inverse_dynamics(dws, q, dq, ddq, out)?)
    }

    /// Forward dynamics `q̈ = H⁻¹ (τ − C q̇ − g)`.
    ///
    /// # Errors
    /// [`RobotError::NoDynamics`]; wrong lengths, non-finite input, a
    /// singular inertia.
    pub fn forward_dynamics(
        &self,
        ws: &mut RobotWorkspace,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        out: &mut [f64],
    ) -> Result<(), RobotError> {
        let (model, dws) = self.dynamics_parts(ws)?;
        Ok(model.forward_dynamics(dws, q, dq, tau, out)?)
    }

    fn dynamics_parts<'w>(
        &self,
        ws: &'w mut RobotWorkspace,
    ) -> Result<
        (
            &SpatialDynamics,
            &'w mut manip_dynamics::SpatialDynamicsWorkspace,
        ),
        RobotError,
    > {
        let model = self.dynamics()?;
        let dws = ws.dynamics.as_mut().ok_or_else(|| RobotError::NoDynamics {
            robot: self.name.clone(),
        })?;
        Ok((model, dws))
    }
}
