//! Rigid-body dynamics of a spatial chain: the model (chain, body inertias,
//! joint armature, gravity) and its workspace.
//!
//! Every algorithm works in world coordinates, with spatial vectors taken
//! about the world origin: body `i`'s motion subspace `S_i`, velocity `v_i`
//! and inertia `I_i` are written once per state, and the recursions over
//! the chain only add. `S_i` is constant in body `i`, so `Ṡ_i = v_i × S_i`.

use manip_kinematics::{ArmModel, JointKind, SpatialChain, SpatialWorkspace, UrdfChain, Vec3};
use nalgebra::{DMatrix, Matrix6};

use crate::error::check;
use crate::spatial_algebra::{Spatial, SpatialInertia, cross_motion, spatial};
use crate::{BodyInertia, DynamicsError};

/// Standard gravity pointing down the world z axis (m/s²).
pub const STANDARD_GRAVITY: Vec3 = Vec3::new(0.0, 0.0, -9.81);

/// The dynamic model of a [`SpatialChain`]:
/// `H(q) q̈ + C(q, q̇) q̇ + g(q) = τ`.
///
/// Body `i` (moved by joint `i`) has a [`BodyInertia`] in its own frame;
/// joint `i` has an armature `I_a,i` (a rotor's inertia times the square of
/// its gear ratio) added to `H_ii`, as Pinocchio's `armature`. Gravity is a
/// world vector, [`STANDARD_GRAVITY`] unless set.
///
/// # Examples
/// ```
/// use manip_dynamics::{BodyInertia, SpatialDynamics};
/// use manip_kinematics::{Mat3, Pose3, SpatialChain, SpatialJoint, Vec3};
/// use manip_kinematics::nalgebra::{Translation3, Unit};
/// // A pendulum: 1 kg at 1 m from a horizontal axis.
/// let axis = Unit::new_normalize(-Vec3::y()); // positive q lifts the bob
/// let chain = SpatialChain::new(
///     vec![SpatialJoint::revolute("pivot", Pose3::identity(), axis)],
///     Pose3::identity(),
///     Pose3::from_parts(Translation3::new(1.0, 0.0, 0.0), Default::default()),
/// )?;
/// let bob = BodyInertia::new("bob", 1.0, Vec3::new(1.0, 0.0, 0.0), Mat3::identity() * 1e-3)?;
/// let model = SpatialDynamics::new(chain, vec![bob])?;
/// let mut ws = model.new_workspace();
/// model.crba(&mut ws, &[0.0])?;
/// assert!((ws.mass_matrix[(0, 0)] - 1.001).abs() < 1e-15);
/// model.gravity_torque(&mut ws, &[0.0])?;
/// assert!((ws.gravity[0] - 9.81).abs() < 1e-12); // holding the arm level
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialDynamics {
    chain: SpatialChain,
    bodies: Vec<BodyInertia>,
    armature: Vec<f64>,
    gravity: Vec3,
    /// Rotational inertia of each body about its frame origin, body axes.
    body_rotational: Vec<nalgebra::Matrix3<f64>>,
}

/// Everything that depends on the state, and the results of the last call
/// of each algorithm.
#[derive(Debug, Clone)]
pub struct SpatialDynamicsWorkspace {
    /// Forward kinematics of the last state.
    pub kinematics: SpatialWorkspace,
    /// `H(q)` of the last [`SpatialDynamics::crba`].
    pub mass_matrix: DMatrix<f64>,
    /// `C(q, q̇)` of the last [`SpatialDynamics::coriolis_matrix`].
    pub coriolis: DMatrix<f64>,
    /// `Ḣ(q, q̇)` of the last [`SpatialDynamics::mass_matrix_rate`].
    pub mass_matrix_rate: DMatrix<f64>,
    /// `τ` of the last [`SpatialDynamics::rnea`].
    pub tau: Vec<f64>,
    /// `g(q)` of the last [`SpatialDynamics::gravity_torque`].
    pub gravity: Vec<f64>,
    /// `C q̇ + g` of the last [`SpatialDynamics::nonlinear_effects`].
    pub nonlinear: Vec<f64>,
    /// `q̈` of the last forward-dynamics call.
    pub ddq: Vec<f64>,
    pub(crate) s: Vec<Spatial>,
    pub(crate) sdot: Vec<Spatial>,
    pub(crate) v: Vec<Spatial>,
    pub(crate) inertia: Vec<SpatialInertia>,
    pub(crate) force: Vec<Spatial>,
    pub(crate) mat6: Vec<Matrix6<f64>>,
    pub(crate) vec6: Vec<Spatial>,
    pub(crate) scalars: Vec<f64>,
    pub(crate) integration: Vec<f64>,
}

impl SpatialDynamics {
    /// A model from a chain and one inertia per body (base to tip); no
    /// armature, [`STANDARD_GRAVITY`].
    ///
    /// # Errors
    /// [`DynamicsError::WrongLength`] when there is not one body per joint;
    /// [`DynamicsError::InvalidInertia`] for a negative or non-finite mass or
    /// an inertia that is not symmetric positive semi-definite.
    pub fn new(
        chain: SpatialChain,
        bodies: Vec<BodyInertia>,
    ) -> Result<SpatialDynamics, DynamicsError> {
        let n = chain.dof();
        if bodies.len() != n {
            return Err(DynamicsError::WrongLength {
                what: "bodies",
                expected: n,
                got: bodies.len(),
            });
        }
        for (joint, body) in chain.joints().iter().zip(&bodies) {
            body.check(&joint.name, false)?;
        }
        let body_rotational = bodies
            .iter()
            .map(BodyInertia::inertia_about_origin)
            .collect();
        Ok(SpatialDynamics {
            chain,
            bodies,
            armature: vec![0.0; n],
            gravity: STANDARD_GRAVITY,
            body_rotational,
        })
    }

    /// The model of a chain loaded from URDF: each body's inertia is the sum
    /// of the `<inertial>`s of the links that move with it (fixed links and
    /// locked joints merged); links without `<inertial>` add nothing.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidInertia`] naming the link whose mass is
    /// negative or whose inertia is not positive semi-definite.
    pub fn from_urdf(urdf: &UrdfChain) -> Result<SpatialDynamics, DynamicsError> {
        let mut bodies = Vec::with_capacity(urdf.bodies.len());
        for links in &urdf.bodies {
            let mut body = BodyInertia::ZERO;
            for link in links {
                let Some(inertial) = &link.inertial else {
                    continue;
                };
                let in_link = BodyInertia {
                    mass: inertial.mass,
                    com: Vec3::zeros(),
                    inertia: inertial.inertia,
                }
                .transformed(&inertial.link_from_inertial);
                in_link.check(&link.name, false)?;
                body = body.combine(&in_link.transformed(&link.body_from_link));
            }
            bodies.push(body);
        }
        SpatialDynamics::new(urdf.chain.clone(), bodies)
    }

    /// The same model with the gravity vector `gravity` (world, m/s²).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] for a non-finite entry.
    pub fn with_gravity(mut self, gravity: Vec3) -> Result<SpatialDynamics, DynamicsError> {
        check("gravity", gravity.as_slice(), 3)?;
        self.gravity = gravity;
        Ok(self)
    }

    /// The same model with joint armature `I_a` (kg·m² or kg), one per joint.
    ///
    /// # Errors
    /// Wrong length, non-finite or negative entries.
    pub fn with_armature(mut self, armature: &[f64]) -> Result<SpatialDynamics, DynamicsError> {
        check("armature", armature, self.armature.len())?;
        if let Some(i) = armature.iter().position(|a| *a < 0.0) {
            return Err(DynamicsError::InvalidParameter {
                what: "armature",
                index: i,
                value: armature[i],
                reason: "must be >= 0",
            });
        }
        self.armature.copy_from_slice(armature);
        Ok(self)
    }

    /// The same model with rotors: armature `I_rotor,i · n_i²` for rotor
    /// inertias `I_rotor` and gear ratios `n` (joint speed × n = rotor speed).
    ///
    /// # Errors
    /// Wrong lengths, non-finite values, negative rotor inertias.
    pub fn with_rotors(
        self,
        rotor_inertias: &[f64],
        gear_ratios: &[f64],
    ) -> Result<SpatialDynamics, DynamicsError> {
        let n = self.armature.len();
        check("rotor_inertias", rotor_inertias, n)?;
        check("gear_ratios", gear_ratios, n)?;
        let armature: Vec<f64> = rotor_inertias
            .iter()
            .zip(gear_ratios)
            .map(|(i, r)| i * r * r)
            .collect();
        self.with_armature(&armature)
    }

    /// The same model with other joint limits (inertias, armature and
    /// gravity as they are).
    ///
    /// # Errors
    /// As [`SpatialChain::with_joint_limits`].
    pub fn with_joint_limits(
        mut self,
        limits: &[manip_kinematics::JointLimits],
    ) -> Result<SpatialDynamics, DynamicsError> {
        self.chain = self.chain.with_joint_limits(limits)?;
        Ok(self)
    }

    /// The kinematic chain.
    pub fn chain(&self) -> &SpatialChain {
        &self.chain
    }

    /// Body inertias, base to tip, in body frames.
    pub fn bodies(&self) -> &[BodyInertia] {
        &self.bodies
    }

    /// Joint armature.
    pub fn armature(&self) -> &[f64] {
        &self.armature
    }

    /// The gravity vector (world).
    pub fn gravity_vector(&self) -> Vec3 {
        self.gravity
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// A workspace sized for this model.
    pub fn new_workspace(&self) -> SpatialDynamicsWorkspace {
        let n = self.dof();
        SpatialDynamicsWorkspace {
            kinematics: self.chain.new_workspace(),
            mass_matrix: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            mass_matrix_rate: DMatrix::zeros(n, n),
            tau: vec![0.0; n],
            gravity: vec![0.0; n],
            nonlinear: vec![0.0; n],
            ddq: vec![0.0; n],
            s: vec![Spatial::zeros(); n],
            sdot: vec![Spatial::zeros(); n],
            v: vec![Spatial::zeros(); n],
            inertia: vec![SpatialInertia::ZERO; n],
            force: vec![Spatial::zeros(); n],
            mat6: vec![Matrix6::zeros(); 2 * n],
            vec6: vec![Spatial::zeros(); 3 * n],
            scalars: vec![0.0; (2 * n).max(n * n)],
            integration: vec![0.0; 10 * n],
        }
    }

    /// Forward kinematics, motion subspaces and world inertias at `q`.
    pub(crate) fn update_positions(
        &self,
        ws: &mut SpatialDynamicsWorkspace,
        q: &[f64],
    ) -> Result<(), DynamicsError> {
        self.update_geometry(ws, q, true)
    }

    /// Forward kinematics, `S_i`, masses and first moments, and the
    /// rotational inertias when `rotational` (gravity needs none).
    pub(crate) fn update_geometry(
        &self,
        ws: &mut SpatialDynamicsWorkspace,
        q: &[f64],
        rotational: bool,
    ) -> Result<(), DynamicsError> {
        check("q", q, self.dof())?;
        self.chain.update(&mut ws.kinematics, q)?;
        let joints = self.chain.joints();
        let poses = ws.kinematics.world_from_body();
        let axes = ws.kinematics.world_axes();
        for i in 0..joints.len() {
            let pose = &poses[i];
            let p = pose.translation.vector;
            let axis = axes[i];
            ws.s[i] = match joints[i].kind {
                JointKind::Revolute => spatial(axis, p.cross(&axis)),
                JointKind::Prismatic => spatial(Vec3::zeros(), axis),
            };
            let rotational = rotational.then_some(&self.body_rotational[i]);
            world_inertia(&self.bodies[i], rotational, pose, &mut ws.inertia[i]);
        }
        Ok(())
    }

    /// [`SpatialDynamics::update_positions`] and body velocities `v_i`, `Ṡ_i`.
    pub(crate) fn update_state(
        &self,
        ws: &mut SpatialDynamicsWorkspace,
        q: &[f64],
        dq: &[f64],
    ) -> Result<(), DynamicsError> {
        check("dq", dq, self.dof())?;
        self.update_positions(ws, q)?;
        let mut v = Spatial::zeros();
        for i in 0..self.dof() {
            v += ws.s[i] * dq[i];
            ws.v[i] = v;
            ws.sdot[i] = cross_motion(&v, &ws.s[i]);
        }
        Ok(())
    }

    /// Kinetic energy `½ q̇ᵀ H q̇` with `H` from the last [`SpatialDynamics::crba`].
    ///
    /// # Errors
    /// Wrong length or non-finite `dq`.
    pub fn kinetic_energy(
        &self,
        ws: &SpatialDynamicsWorkspace,
        dq: &[f64],
    ) -> Result<f64, DynamicsError> {
        check("dq", dq, self.dof())?;
        let n = self.dof();
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                sum += dq[i] * ws.mass_matrix[(i, j)] * dq[j];
            }
        }
        Ok(0.5 * sum)
    }

    /// Potential energy `−Σ m_i g·c_i` (J) at the last positions set.
    pub fn potential_energy(&self, ws: &SpatialDynamicsWorkspace) -> f64 {
        -ws.inertia
            .iter()
            .map(|b| self.gravity.dot(&b.first_moment))
            .sum::<f64>()
    }
}

/// Writes into `out` the inertia about the world origin, world axes, of
/// `body` placed at `pose`: mass and first moment, and with `rotational`
/// (the body's rotational inertia about its origin, body axes) the
/// rotational part; gravity needs none.
pub(crate) fn world_inertia(
    body: &BodyInertia,
    rotational: Option<&nalgebra::Matrix3<f64>>,
    pose: &manip_kinematics::Pose3,
    out: &mut SpatialInertia,
) {
    let p = pose.translation.vector;
    let r = pose.rotation.matrix();
    let h = r * (body.com * body.mass);
    out.mass = body.mass;
    out.first_moment = h + p * body.mass;
    if let Some(about_origin) = rotational {
        // I_o about the world origin from I_b about the body origin:
        // R I_b Rᵀ − [R h]×[p]× − [p]×[R h]× − m [p]×²
        // = R I_b Rᵀ + (2 p·h + m |p|²) 1 − p (h + m p)ᵀ − h pᵀ.
        let rotated = r * about_origin * r.transpose();
        let hm = h + p * body.mass;
        let diagonal = 2.0 * p.dot(&h) + body.mass * p.norm_squared();
        out.rotational = rotated - p * hm.transpose() - h * p.transpose()
            + nalgebra::Matrix3::from_diagonal_element(diagonal);
    }
}
