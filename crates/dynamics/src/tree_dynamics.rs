//! Rigid-body dynamics of a kinematic tree: the chain algorithms with each
//! body's parent taken from the tree's parent array.
//!
//! As for chains, everything is in world coordinates about the world
//! origin; a body's velocity and acceleration come from its parent's, and
//! its forces and composite inertias go to its parent.

use manip_kinematics::{FrameParent, JointKind, SpatialTree, TreeWorkspace, Vec3};
use nalgebra::{DMatrix, Matrix6};

use crate::error::check;
use crate::spatial_algebra::{
    InertiaRates, Spatial, SpatialInertia, cross_force, cross_motion, spatial,
};
use crate::{BodyInertia, DynamicsError, STANDARD_GRAVITY};

/// The dynamic model of a [`SpatialTree`]:
/// `H(q) q̈ + C(q, q̇) q̇ + g(q) = τ`, one coordinate per body (trees with
/// mimic joints are refused).
///
/// # Examples
/// ```
/// use manip_dynamics::TreeDynamics;
/// let model = TreeDynamics::from_urdf_str(manip_models::DUAL_PANDA_URDF)?;
/// let mut ws = model.new_workspace();
/// let q = [0.1; 15];
/// model.crba(&mut ws, &q)?;
/// // The arms do not couple through the mass matrix, the torso does.
/// assert_eq!(ws.mass_matrix[(3, 10)], 0.0);
/// assert!(ws.mass_matrix[(0, 10)] != 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TreeDynamics {
    tree: SpatialTree,
    bodies: Vec<BodyInertia>,
    armature: Vec<f64>,
    gravity: Vec3,
    body_rotational: Vec<nalgebra::Matrix3<f64>>,
}

/// Everything that depends on the state, and the results of the last call
/// of each algorithm of a [`TreeDynamics`].
#[derive(Debug, Clone)]
pub struct TreeDynamicsWorkspace {
    /// Forward kinematics of the last state.
    pub kinematics: TreeWorkspace,
    /// `H(q)` of the last [`TreeDynamics::crba`].
    pub mass_matrix: DMatrix<f64>,
    /// `C(q, q̇)` of the last [`TreeDynamics::coriolis_matrix`].
    pub coriolis: DMatrix<f64>,
    /// `τ` of the last [`TreeDynamics::rnea`].
    pub tau: Vec<f64>,
    /// `g(q)` of the last [`TreeDynamics::gravity_torque`].
    pub gravity: Vec<f64>,
    /// `q̈` of the last [`TreeDynamics::aba`].
    pub ddq: Vec<f64>,
    s: Vec<Spatial>,
    sdot: Vec<Spatial>,
    v: Vec<Spatial>,
    a: Vec<Spatial>,
    inertia: Vec<SpatialInertia>,
    force: Vec<Spatial>,
    composite: Vec<SpatialInertia>,
    rates: Vec<InertiaRates>,
    mat6: Vec<Matrix6<f64>>,
    vec6: Vec<Spatial>,
    scalars: Vec<f64>,
}

impl TreeDynamics {
    /// A model from a tree and one inertia per body; no armature,
    /// [`STANDARD_GRAVITY`].
    ///
    /// # Errors
    /// [`DynamicsError::WrongLength`] when there is not one body per joint;
    /// [`DynamicsError::InvalidInertia`] for an invalid inertia;
    /// [`DynamicsError::InvalidParameter`] for a tree with mimic joints.
    pub fn new(tree: SpatialTree, bodies: Vec<BodyInertia>) -> Result<TreeDynamics, DynamicsError> {
        let n = tree.joints().len();
        if tree.dof() != n {
            return Err(DynamicsError::InvalidParameter {
                what: "mimic joints",
                index: 0,
                value: (n - tree.dof()) as f64,
                reason: "the tree dynamics need one coordinate per body",
            });
        }
        if bodies.len() != n {
            return Err(DynamicsError::WrongLength {
                what: "bodies",
                expected: n,
                got: bodies.len(),
            });
        }
        for (joint, body) in tree.joints().iter().zip(&bodies) {
            body.check(&joint.name, false)?;
        }
        let body_rotational = bodies
            .iter()
            .map(BodyInertia::inertia_about_origin)
            .collect();
        Ok(TreeDynamics {
            tree,
            bodies,
            armature: vec![0.0; n],
            gravity: STANDARD_GRAVITY,
            body_rotational,
        })
    }

    /// The model of a URDF: the tree of [`SpatialTree::from_urdf_str`], each
    /// body's inertia the sum of the `<inertial>`s of the links that move
    /// with it (links on the base add nothing).
    ///
    /// # Errors
    /// As [`SpatialTree::from_urdf_str`]; an invalid inertia naming its
    /// link; a tree with mimic joints.
    pub fn from_urdf_str(text: &str) -> Result<TreeDynamics, DynamicsError> {
        let tree = SpatialTree::from_urdf_str(text)?;
        let mut bodies = vec![BodyInertia::ZERO; tree.joints().len()];
        for (link, inertial) in manip_kinematics::urdf_link_inertials(text)? {
            let frame = &tree.frames()[tree.frame_id(&link)?.0];
            let FrameParent::Body(b) = frame.parent else {
                continue;
            };
            let in_link = BodyInertia {
                mass: inertial.mass,
                com: Vec3::zeros(),
                inertia: inertial.inertia,
            }
            .transformed(&inertial.link_from_inertial);
            in_link.check(&link, false)?;
            bodies[b] = bodies[b].combine(&in_link.transformed(&frame.placement));
        }
        TreeDynamics::new(tree, bodies)
    }

    /// The same model with the gravity vector `gravity` (world, m/s²).
    ///
    /// # Errors
    /// A non-finite entry.
    pub fn with_gravity(mut self, gravity: Vec3) -> Result<TreeDynamics, DynamicsError> {
        check("gravity", gravity.as_slice(), 3)?;
        self.gravity = gravity;
        Ok(self)
    }

    /// The same model with joint armature `I_a`, one per joint.
    ///
    /// # Errors
    /// Wrong length, non-finite or negative entries.
    pub fn with_armature(mut self, armature: &[f64]) -> Result<TreeDynamics, DynamicsError> {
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

    /// The kinematic tree.
    pub fn tree(&self) -> &SpatialTree {
        &self.tree
    }

    /// Body inertias, in body frames, one per joint.
    pub fn bodies(&self) -> &[BodyInertia] {
        &self.bodies
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// A workspace sized for this model.
    pub fn new_workspace(&self) -> TreeDynamicsWorkspace {
        let n = self.dof();
        TreeDynamicsWorkspace {
            kinematics: self.tree.new_workspace(),
            mass_matrix: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            tau: vec![0.0; n],
            gravity: vec![0.0; n],
            ddq: vec![0.0; n],
            s: vec![Spatial::zeros(); n],
            sdot: vec![Spatial::zeros(); n],
            v: vec![Spatial::zeros(); n],
            a: vec![Spatial::zeros(); n],
            inertia: vec![SpatialInertia::ZERO; n],
            force: vec![Spatial::zeros(); n],
            composite: vec![SpatialInertia::ZERO; n],
            rates: vec![InertiaRates::ZERO; n],
            mat6: vec![Matrix6::zeros(); n],
            vec6: vec![Spatial::zeros(); 3 * n],
            scalars: vec![0.0; 2 * n],
        }
    }

    /// The acceleration of the base: gravity, as an upward acceleration.
    fn base_acceleration(&self) -> Spatial {
        spatial(Vec3::zeros(), -self.gravity)
    }

    /// Forward kinematics, `S_i` and world inertias at `q`, and with `dq`
    /// the body velocities `v_i` and `Ṡ_i`.
    fn update_state(
        &self,
        ws: &mut TreeDynamicsWorkspace,
        q: &[f64],
        dq: Option<&[f64]>,
    ) -> Result<(), DynamicsError> {
        check("q", q, self.dof())?;
        if let Some(dq) = dq {
            check("dq", dq, self.dof())?;
        }
        self.tree.update(&mut ws.kinematics, q)?;
        let joints = self.tree.joints();
        for i in 0..joints.len() {
            let pose = &ws.kinematics.world_from_body()[i];
            let p = pose.translation.vector;
            let axis = ws.kinematics.world_axes()[i];
            ws.s[i] = match joints[i].kind {
                JointKind::Revolute => spatial(axis, p.cross(&axis)),
                JointKind::Prismatic => spatial(Vec3::zeros(), axis),
            };
            crate::spatial_dynamics::world_inertia(
                &self.bodies[i],
                Some(&self.body_rotational[i]),
                pose,
                &mut ws.inertia[i],
            );
            if let Some(dq) = dq {
                let parent_v = self.tree.parents()[i].map_or(Spatial::zeros(), |p| ws.v[p]);
                let v = parent_v + ws.s[i] * dq[i];
                ws.v[i] = v;
                ws.sdot[i] = cross_motion(&v, &ws.s[i]);
            }
        }
        if dq.is_none() {
            ws.v.fill(Spatial::zeros());
            ws.sdot.fill(Spatial::zeros());
        }
        Ok(())
    }

    /// `H(q)` into `ws.mass_matrix`: `H_ij = S_i · (Ic_j S_j)` for `i` on
    /// the way from `j` to the base, zero for joints on other branches.
    ///
    /// # Errors
    /// Wrong length or non-finite `q`.
    pub fn crba(&self, ws: &mut TreeDynamicsWorkspace, q: &[f64]) -> Result<(), DynamicsError> {
        self.update_state(ws, q, None)?;
        let n = self.dof();
        let parents = self.tree.parents();
        let h = ws.mass_matrix.as_mut_slice();
        h.fill(0.0);
        let (s, composite) = (&ws.s, &mut ws.composite);
        composite.copy_from_slice(&ws.inertia);
        for j in (0..n).rev() {
            let f = composite[j].apply(&s[j]);
            let mut at = Some(j);
            // Column-major storage: (i, j) is h[i + j n].
            while let Some(i) = at {
                let value = s[i].dot(&f);
                h[i + j * n] = value;
                h[j + i * n] = value;
                at = parents[i];
            }
            h[j + j * n] += self.armature[j];
            if let Some(p) = parents[j] {
                let child = composite[j];
                composite[p].add(&child);
            }
        }
        Ok(())
    }

    /// `τ = H q̈ + C q̇ + g` into `ws.tau` (RNEA).
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn rnea(
        &self,
        ws: &mut TreeDynamicsWorkspace,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
    ) -> Result<(), DynamicsError> {
        check("ddq", ddq, self.dof())?;
        self.update_state(ws, q, Some(dq))?;
        let mut tau = std::mem::take(&mut ws.tau);
        self.rnea_from_state(ws, dq, ddq, &mut tau);
        ws.tau = tau;
        Ok(())
    }

    /// `g(q)` into `ws.gravity`: the torques that hold the tree still.
    ///
    /// # Errors
    /// Wrong length or non-finite `q`.
    pub fn gravity_torque(
        &self,
        ws: &mut TreeDynamicsWorkspace,
        q: &[f64],
    ) -> Result<(), DynamicsError> {
        self.update_state(ws, q, None)?;
        let mut out = std::mem::take(&mut ws.gravity);
        // At rest and without acceleration.
        self.rnea_terms(ws, |_| 0.0, |_| 0.0, &mut out);
        ws.gravity = out;
        Ok(())
    }

    fn rnea_from_state(
        &self,
        ws: &mut TreeDynamicsWorkspace,
        dq: &[f64],
        ddq: &[f64],
        tau: &mut [f64],
    ) {
        self.rnea_terms(ws, |i| dq[i], |i| ddq[i], tau);
    }

    /// Outward accelerations and body forces, inward sums and torques.
    fn rnea_terms(
        &self,
        ws: &mut TreeDynamicsWorkspace,
        dq: impl Fn(usize) -> f64,
        ddq: impl Fn(usize) -> f64,
        tau: &mut [f64],
    ) {
        let n = self.dof();
        let parents = self.tree.parents();
        for i in 0..n {
            let parent_a = parents[i].map_or_else(|| self.base_acceleration(), |p| ws.a[p]);
            let vj = ws.s[i] * dq(i);
            ws.a[i] = parent_a + ws.s[i] * ddq(i) + cross_motion(&ws.v[i], &vj);
            let inertia = &ws.inertia[i];
            let momentum = inertia.apply(&ws.v[i]);
            ws.force[i] = inertia.apply(&ws.a[i]) + cross_force(&ws.v[i], &momentum);
        }
        for i in (0..n).rev() {
            tau[i] = ws.s[i].dot(&ws.force[i]) + self.armature[i] * ddq(i);
            if let Some(p) = parents[i] {
                let f = ws.force[i];
                ws.force[p] += f;
            }
        }
    }

    /// `q̈` for joint forces `τ` at `(q, q̇)` into `ws.ddq` (ABA).
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs; [`DynamicsError::SingularInertia`]
    /// when a joint moves no inertia.
    pub fn aba(
        &self,
        ws: &mut TreeDynamicsWorkspace,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
    ) -> Result<(), DynamicsError> {
        check("tau", tau, self.dof())?;
        self.update_state(ws, q, Some(dq))?;
        let n = self.dof();
        let parents = self.tree.parents();
        // mat6[i]: IA_i; vec6[3i..]: pA_i, c_i, U_i; scalars: D_i, u_i.
        for i in 0..n {
            let body = &ws.inertia[i];
            let v = ws.v[i];
            ws.mat6[i] = body.matrix();
            ws.vec6[3 * i] = cross_force(&v, &body.apply(&v));
            ws.vec6[3 * i + 1] = cross_motion(&v, &(ws.s[i] * dq[i]));
        }
        for i in (0..n).rev() {
            let s = ws.s[i];
            let ia = ws.mat6[i];
            let u_vec = ia * s;
            let d = s.dot(&u_vec) + self.armature[i];
            if d <= 0.0 || !d.is_finite() {
                return Err(DynamicsError::SingularInertia);
            }
            let u = tau[i] - s.dot(&ws.vec6[3 * i]);
            ws.vec6[3 * i + 2] = u_vec;
            ws.scalars[2 * i] = d;
            ws.scalars[2 * i + 1] = u;
            if let Some(p) = parents[i] {
                let articulated = ia - u_vec * (u_vec.transpose() / d);
                let bias = ws.vec6[3 * i] + articulated * ws.vec6[3 * i + 1] + u_vec * (u / d);
                ws.mat6[p] += articulated;
                ws.vec6[3 * p] += bias;
            }
        }
        for i in 0..n {
            let parent_a = parents[i].map_or_else(|| self.base_acceleration(), |p| ws.a[p]);
            let a = parent_a + ws.vec6[3 * i + 1];
            let (d, u) = (ws.scalars[2 * i], ws.scalars[2 * i + 1]);
            ws.ddq[i] = (u - ws.vec6[3 * i + 2].dot(&a)) / d;
            ws.a[i] = a + ws.s[i] * ws.ddq[i];
        }
        if ws.ddq.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(DynamicsError::SingularInertia)
        }
    }

    /// `C(q, q̇)` into `ws.coriolis`, the Christoffel-symbol matrix (as
    /// [`crate::SpatialDynamics::coriolis_matrix`], the sums over the bodies
    /// below both joints taken over the tree): `C q̇` is RNEA's velocity
    /// terms and `Ḣ − 2C` is skew.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn coriolis_matrix(
        &self,
        ws: &mut TreeDynamicsWorkspace,
        q: &[f64],
        dq: &[f64],
    ) -> Result<(), DynamicsError> {
        self.update_state(ws, q, Some(dq))?;
        let n = self.dof();
        let parents = self.tree.parents();
        ws.coriolis.fill(0.0);
        ws.composite.copy_from_slice(&ws.inertia);
        for i in 0..n {
            ws.rates[i] = InertiaRates::new(&ws.inertia[i], &ws.v[i]);
        }
        for j in (0..n).rev() {
            let (s, sdot) = (ws.s[j], ws.sdot[j]);
            let (composite, rates) = (ws.composite[j], ws.rates[j]);
            // F1 = Ic S, F2 = Bcᵀ S, F3 = Ic Ṡ + Bc S of the bodies below j.
            let f1 = composite.apply(&s);
            let f2 = rates.coriolis_transpose_apply(&s);
            let f3 = composite.apply(&sdot) + rates.coriolis_apply(&s);
            ws.coriolis[(j, j)] = s.dot(&f3);
            // For each joint i above j: C_ji = Ṡ_i·F1 + S_i·F2, C_ij = S_i·F3.
            let mut at = parents[j];
            while let Some(i) = at {
                ws.coriolis[(j, i)] = ws.sdot[i].dot(&f1) + ws.s[i].dot(&f2);
                ws.coriolis[(i, j)] = ws.s[i].dot(&f3);
                at = parents[i];
            }
            if let Some(p) = parents[j] {
                ws.composite[p].add(&composite);
                ws.rates[p].add(&rates);
            }
        }
        Ok(())
    }
}
