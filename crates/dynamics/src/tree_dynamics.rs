//! Rigid-body dynamics of a kinematic tree: the chain algorithms with each
//! body's parent taken from the tree's parent array.
//!
//! As for chains, everything is in world coordinates about the world
//! origin; a body's velocity and acceleration come from its parent's, and
//! its forces and composite inertias go to its parent. A floating base is
//! one more body, at the root, moved by six motion columns fixed in it.

use manip_kinematics::{FrameParent, JointKind, SpatialTree, TreeWorkspace, Vec3};
use nalgebra::{DMatrix, Matrix6};

use crate::error::check;
use crate::spatial_algebra::{
    InertiaRates, Spatial, SpatialInertia, cross_force, cross_motion, spatial,
};
use crate::tree_mimic::{MimicFold, MimicWorkspace};
use crate::{BodyInertia, DynamicsError, STANDARD_GRAVITY};

/// The dynamic model of a [`SpatialTree`]:
/// `H(q) v̇ + C(q, v) v + g(q) = τ`, one velocity per coordinate (a mimic
/// joint follows its leader and folds into its row and column), and on a
/// floating base six more first: the
/// base's local linear and angular velocity (see
/// [`SpatialTree::with_floating_base`]), whose `τ` is the wrench on the
/// base in its own axes (force, then moment about its origin). Without a
/// floating base `v` is `q̇`.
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
    /// The inertia of the base body (what is fixed to the base), moved by a
    /// floating base, and its rotational inertia about its origin.
    base: BodyInertia,
    base_rotational: nalgebra::Matrix3<f64>,
    /// With mimic joints: the model with a coordinate per joint, whose
    /// results fold into this one's.
    mimic: Option<Box<MimicFold>>,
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
    base: BaseBody,
    mimic: Option<Box<MimicWorkspace>>,
}

/// The floating base's body: its six motion columns, their rates, and what
/// the algorithms gather on it.
#[derive(Debug, Clone)]
struct BaseBody {
    /// Columns: linear then angular unit motions along the base's axes.
    s: Matrix6<f64>,
    sdot: Matrix6<f64>,
    v: Spatial,
    a: Spatial,
    inertia: SpatialInertia,
    force: Spatial,
    composite: SpatialInertia,
    rates: InertiaRates,
    articulated: Matrix6<f64>,
    bias: Spatial,
}

impl TreeDynamics {
    /// A model from a tree and one inertia per body; no armature,
    /// [`STANDARD_GRAVITY`].
    ///
    /// # Errors
    /// [`DynamicsError::WrongLength`] when there is not one body per joint;
    /// [`DynamicsError::InvalidInertia`] for an invalid inertia.
    pub fn new(tree: SpatialTree, bodies: Vec<BodyInertia>) -> Result<TreeDynamics, DynamicsError> {
        let n = tree.joints().len();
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
        let mimic = if tree.has_mimics() {
            let full = TreeDynamics::new(tree.without_mimics(), bodies.clone())?;
            Some(Box::new(MimicFold::new(full, &tree)))
        } else {
            None
        };
        Ok(TreeDynamics {
            tree,
            bodies,
            armature: vec![0.0; n],
            gravity: STANDARD_GRAVITY,
            body_rotational,
            base: BodyInertia::ZERO,
            base_rotational: nalgebra::Matrix3::zeros(),
            mimic,
        })
    }

    /// Applies `change` to the model a mimic tree folds from.
    fn with_full(
        mut self,
        change: impl FnOnce(TreeDynamics) -> Result<TreeDynamics, DynamicsError>,
    ) -> Result<TreeDynamics, DynamicsError> {
        if let Some(fold) = self.mimic.take() {
            let full = change(fold.full)?;
            self.mimic = Some(Box::new(MimicFold::new(full, &self.tree)));
        }
        Ok(self)
    }

    /// The same model with `base` the inertia of the base body (in the
    /// base's frame), which a floating base carries; a fixed base ignores it.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidInertia`] for an invalid inertia.
    pub fn with_base_inertia(mut self, base: BodyInertia) -> Result<TreeDynamics, DynamicsError> {
        base.check("the base", false)?;
        self.base_rotational = base.inertia_about_origin();
        self.base = base;
        self.with_full(|full| full.with_base_inertia(base))
    }

    /// The same model on a floating base ([`SpatialTree::with_floating_base`]):
    /// the base body's inertia ([`TreeDynamics::with_base_inertia`]; for a
    /// URDF, its root link's and those fixed to it) moves with it.
    pub fn with_floating_base(mut self) -> TreeDynamics {
        self.tree = self.tree.with_floating_base();
        if let Some(fold) = self.mimic.take() {
            let full = fold.full.with_floating_base();
            self.mimic = Some(Box::new(MimicFold::new(full, &self.tree)));
        }
        self
    }

    /// The inertia of the base body, in the base's frame.
    pub fn base_inertia(&self) -> &BodyInertia {
        &self.base
    }

    /// The model of a URDF: the tree of [`SpatialTree::from_urdf_str`], each
    /// body's inertia the sum of the `<inertial>`s of the links that move
    /// with it; the links fixed to the base make the base body's inertia,
    /// which moves only on a floating base ([`TreeDynamics::with_floating_base`]).
    ///
    /// # Errors
    /// As [`SpatialTree::from_urdf_str`]; an invalid inertia naming its
    /// link.
    pub fn from_urdf_str(text: &str) -> Result<TreeDynamics, DynamicsError> {
        let tree = SpatialTree::from_urdf_str(text)?;
        let mut bodies = vec![BodyInertia::ZERO; tree.joints().len()];
        let mut base = BodyInertia::ZERO;
        for (link, inertial) in manip_kinematics::urdf_link_inertials(text)? {
            let frame = &tree.frames()[tree.frame_id(&link)?.0];
            let on = match frame.parent {
                FrameParent::Body(b) => &mut bodies[b],
                FrameParent::Base => &mut base,
            };
            let in_link = BodyInertia {
                mass: inertial.mass,
                com: Vec3::zeros(),
                inertia: inertial.inertia,
            }
            .transformed(&inertial.link_from_inertial);
            in_link.check(&link, false)?;
            *on = on.combine(&in_link.transformed(&frame.placement));
        }
        TreeDynamics::new(tree, bodies)?.with_base_inertia(base)
    }

    /// The same model with the gravity vector `gravity` (world, m/s²).
    ///
    /// # Errors
    /// A non-finite entry.
    pub fn with_gravity(mut self, gravity: Vec3) -> Result<TreeDynamics, DynamicsError> {
        check("gravity", gravity.as_slice(), 3)?;
        self.gravity = gravity;
        self.with_full(|full| full.with_gravity(gravity))
    }

    /// The same model with joint armature `I_a`, one per joint (none for a
    /// floating base).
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
        self.with_full(|full| full.with_armature(armature))
    }

    /// The kinematic tree.
    pub fn tree(&self) -> &SpatialTree {
        &self.tree
    }

    /// Body inertias, in body frames, one per joint.
    pub fn bodies(&self) -> &[BodyInertia] {
        &self.bodies
    }

    /// Number of velocity coordinates (the size of `H`, `v`, `v̇` and `τ`).
    pub fn dof(&self) -> usize {
        self.tree.dof()
    }

    /// Number of configuration coordinates ([`SpatialTree::nq`]).
    pub fn nq(&self) -> usize {
        self.tree.nq()
    }

    /// A workspace sized for this model.
    pub fn new_workspace(&self) -> TreeDynamicsWorkspace {
        let n = self.dof();
        let bodies = self.bodies.len();
        TreeDynamicsWorkspace {
            kinematics: self.tree.new_workspace(),
            mass_matrix: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            tau: vec![0.0; n],
            gravity: vec![0.0; n],
            ddq: vec![0.0; n],
            s: vec![Spatial::zeros(); bodies],
            sdot: vec![Spatial::zeros(); bodies],
            v: vec![Spatial::zeros(); bodies],
            a: vec![Spatial::zeros(); bodies],
            inertia: vec![SpatialInertia::ZERO; bodies],
            force: vec![Spatial::zeros(); bodies],
            composite: vec![SpatialInertia::ZERO; bodies],
            rates: vec![InertiaRates::ZERO; bodies],
            mat6: vec![Matrix6::zeros(); bodies],
            vec6: vec![Spatial::zeros(); 3 * bodies],
            scalars: vec![0.0; 2 * bodies],
            base: BaseBody {
                s: Matrix6::zeros(),
                sdot: Matrix6::zeros(),
                v: Spatial::zeros(),
                a: Spatial::zeros(),
                inertia: SpatialInertia::ZERO,
                force: Spatial::zeros(),
                composite: SpatialInertia::ZERO,
                rates: InertiaRates::ZERO,
                articulated: Matrix6::zeros(),
                bias: Spatial::zeros(),
            },
            mimic: self.mimic.as_ref().map(|m| Box::new(m.new_workspace(n))),
        }
    }

    /// Runs `run` on a mimic tree's fold, with the workspace's buffers for
    /// it.
    fn folded(
        &self,
        ws: &mut TreeDynamicsWorkspace,
        run: impl FnOnce(
            &MimicFold,
            &mut TreeDynamicsWorkspace,
            &mut MimicWorkspace,
        ) -> Result<(), DynamicsError>,
    ) -> Result<(), DynamicsError> {
        let (Some(fold), Some(mut buffers)) = (self.mimic.as_ref(), ws.mimic.take()) else {
            return Err(DynamicsError::WrongLength {
                what: "workspace (made by another model's new_workspace)",
                expected: self.dof(),
                got: ws.tau.len(),
            });
        };
        let result = run(fold, ws, &mut buffers);
        ws.mimic = Some(buffers);
        result
    }

    /// The velocity coordinates before the joints': 6 on a floating base.
    fn offset(&self) -> usize {
        self.tree.base_velocities()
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
        check("q", q, self.nq())?;
        if let Some(dq) = dq {
            check("dq", dq, self.dof())?;
        }
        self.tree.update(&mut ws.kinematics, q)?;
        let o = self.offset();
        let base_v = if self.tree.has_floating_base() {
            self.update_base(ws, dq);
            ws.base.v
        } else {
            Spatial::zeros()
        };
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
                let parent_v = self.tree.parents()[i].map_or(base_v, |p| ws.v[p]);
                let v = parent_v + ws.s[i] * dq[o + i];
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

    /// A floating base's motion columns, their rates, its world inertia
    /// and (with `dq`) its velocity, at the placement the kinematics hold.
    #[inline(never)]
    fn update_base(&self, ws: &mut TreeDynamicsWorkspace, dq: Option<&[f64]>) {
        let m = self.tree.floating_placement(&ws.kinematics);
        let origin = m.translation.vector;
        let base = &mut ws.base;
        for k in 0..3 {
            let axis = m.rotation.matrix().column(k).into_owned();
            base.s.set_column(k, &spatial(Vec3::zeros(), axis));
            base.s
                .set_column(k + 3, &spatial(axis, origin.cross(&axis)));
        }
        crate::spatial_dynamics::world_inertia(
            &self.base,
            Some(&self.base_rotational),
            ws.kinematics.world_from_base(),
            &mut base.inertia,
        );
        base.v = match dq {
            Some(dq) => base.s * Spatial::from_column_slice(&dq[..6]),
            None => Spatial::zeros(),
        };
        for k in 0..6 {
            let rate = cross_motion(&base.v, &base.s.column(k).into_owned());
            base.sdot.set_column(k, &rate);
        }
    }

    /// `H(q)` into `ws.mass_matrix`: `H_ij = S_i · (Ic_j S_j)` for `i` on
    /// the way from `j` to the base, zero for joints on other branches.
    ///
    /// # Errors
    /// Wrong length or non-finite `q`.
    pub fn crba(&self, ws: &mut TreeDynamicsWorkspace, q: &[f64]) -> Result<(), DynamicsError> {
        if self.mimic.is_some() {
            check("q", q, self.nq())?;
            return self.folded(ws, |fold, out, buffers| fold.crba(out, buffers, q));
        }
        self.update_state(ws, q, None)?;
        let n = self.dof();
        let o = self.offset();
        let parents = self.tree.parents();
        let h = ws.mass_matrix.as_mut_slice();
        h.fill(0.0);
        let (s, composite, base) = (&ws.s, &mut ws.composite, &mut ws.base);
        composite.copy_from_slice(&ws.inertia);
        base.composite = base.inertia;
        for j in (0..self.bodies.len()).rev() {
            let f = composite[j].apply(&s[j]);
            let mut at = Some(j);
            let cj = o + j;
            // Column-major storage: (i, j) is h[i + j n].
            while let Some(i) = at {
                let value = s[i].dot(&f);
                let ci = o + i;
                h[ci + cj * n] = value;
                h[cj + ci * n] = value;
                at = parents[i];
            }
            h[cj + cj * n] += self.armature[j];
            if let Some(p) = parents[j] {
                let child = composite[j];
                composite[p].add(&child);
            } else if o > 0 {
                base.composite.add(&composite[j]);
            }
            // Every joint hangs below a floating base's six columns.
            for k in 0..o {
                let value = base.s.column(k).dot(&f);
                h[k + cj * n] = value;
                h[cj + k * n] = value;
            }
        }
        for l in 0..o {
            let f = base.composite.apply(&base.s.column(l).into_owned());
            for k in 0..o {
                h[k + l * n] = base.s.column(k).dot(&f);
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
        if self.mimic.is_some() {
            check("q", q, self.nq())?;
            check("dq", dq, self.dof())?;
            return self.folded(ws, |fold, out, buffers| fold.rnea(out, buffers, q, dq, ddq));
        }
        self.update_state(ws, q, Some(dq))?;
        let mut tau = std::mem::take(&mut ws.tau);
        self.rnea_terms(ws, |k| dq[k], |k| ddq[k], &mut tau);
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
        if self.mimic.is_some() {
            check("q", q, self.nq())?;
            return self.folded(ws, |fold, out, buffers| {
                fold.gravity_torque(out, buffers, q)
            });
        }
        self.update_state(ws, q, None)?;
        let mut out = std::mem::take(&mut ws.gravity);
        // At rest and without acceleration.
        self.rnea_terms(ws, |_| 0.0, |_| 0.0, &mut out);
        ws.gravity = out;
        Ok(())
    }

    /// Outward accelerations and body forces, inward sums and torques;
    /// `dq(k)` and `ddq(k)` give velocity coordinate `k`'s rate and
    /// acceleration.
    fn rnea_terms(
        &self,
        ws: &mut TreeDynamicsWorkspace,
        dq: impl Fn(usize) -> f64,
        ddq: impl Fn(usize) -> f64,
        tau: &mut [f64],
    ) {
        let o = self.offset();
        let parents = self.tree.parents();
        // A floating base's acceleration has no velocity term (v × v = 0).
        let mut base_a = self.base_acceleration();
        for k in 0..o {
            base_a += ws.base.s.column(k) * ddq(k);
        }
        if o > 0 {
            let base = &mut ws.base;
            base.a = base_a;
            let momentum = base.inertia.apply(&base.v);
            base.force = base.inertia.apply(&base_a) + cross_force(&base.v, &momentum);
        }
        for i in 0..self.bodies.len() {
            let parent_a = parents[i].map_or(base_a, |p| ws.a[p]);
            let vj = ws.s[i] * dq(o + i);
            ws.a[i] = parent_a + ws.s[i] * ddq(o + i) + cross_motion(&ws.v[i], &vj);
            let inertia = &ws.inertia[i];
            let momentum = inertia.apply(&ws.v[i]);
            ws.force[i] = inertia.apply(&ws.a[i]) + cross_force(&ws.v[i], &momentum);
        }
        for i in (0..self.bodies.len()).rev() {
            tau[o + i] = ws.s[i].dot(&ws.force[i]) + self.armature[i] * ddq(o + i);
            let f = ws.force[i];
            match parents[i] {
                Some(p) => ws.force[p] += f,
                None if o > 0 => ws.base.force += f,
                None => {}
            }
        }
        for k in 0..o {
            tau[k] = ws.base.s.column(k).dot(&ws.base.force);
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
        if self.mimic.is_some() {
            check("q", q, self.nq())?;
            check("dq", dq, self.dof())?;
            return self.folded(ws, |fold, out, buffers| {
                fold.forward_dynamics(out, buffers, q, dq, tau)
            });
        }
        self.update_state(ws, q, Some(dq))?;
        let n = self.bodies.len();
        let o = self.offset();
        let parents = self.tree.parents();
        // mat6[i]: IA_i; vec6[3i..]: pA_i, c_i, U_i; scalars: D_i, u_i.
        for i in 0..n {
            let body = &ws.inertia[i];
            let v = ws.v[i];
            ws.mat6[i] = body.matrix();
            ws.vec6[3 * i] = cross_force(&v, &body.apply(&v));
            ws.vec6[3 * i + 1] = cross_motion(&v, &(ws.s[i] * dq[o + i]));
        }
        if o > 0 {
            let base = &mut ws.base;
            base.articulated = base.inertia.matrix();
            base.bias = cross_force(&base.v, &base.inertia.apply(&base.v));
        }
        for i in (0..n).rev() {
            let s = ws.s[i];
            let ia = ws.mat6[i];
            let u_vec = ia * s;
            let d = s.dot(&u_vec) + self.armature[i];
            if d <= 0.0 || !d.is_finite() {
                return Err(DynamicsError::SingularInertia);
            }
            let u = tau[o + i] - s.dot(&ws.vec6[3 * i]);
            ws.vec6[3 * i + 2] = u_vec;
            ws.scalars[2 * i] = d;
            ws.scalars[2 * i + 1] = u;
            if parents[i].is_none() && o == 0 {
                continue;
            }
            let articulated = ia - u_vec * (u_vec.transpose() / d);
            let bias = ws.vec6[3 * i] + articulated * ws.vec6[3 * i + 1] + u_vec * (u / d);
            if let Some(p) = parents[i] {
                ws.mat6[p] += articulated;
                ws.vec6[3 * p] += bias;
            } else {
                ws.base.articulated += articulated;
                ws.base.bias += bias;
            }
        }
        let mut base_a = self.base_acceleration();
        if o > 0 {
            // f_b = IA_b a_b + pA_b with a_b = a_0 + S_b v̇_b, and S_bᵀ f_b = τ_b.
            let base = &mut ws.base;
            let st_ia = base.s.transpose() * base.articulated;
            let lhs = st_ia * base.s;
            let rhs = Spatial::from_column_slice(&tau[..6])
                - st_ia * base_a
                - base.s.transpose() * base.bias;
            let accel = lhs
                .cholesky()
                .ok_or(DynamicsError::SingularInertia)?
                .solve(&rhs);
            ws.ddq[..6].copy_from_slice(accel.as_slice());
            base_a += base.s * accel;
            base.a = base_a;
        }
        for i in 0..n {
            let parent_a = parents[i].map_or(base_a, |p| ws.a[p]);
            let a = parent_a + ws.vec6[3 * i + 1];
            let (d, u) = (ws.scalars[2 * i], ws.scalars[2 * i + 1]);
            ws.ddq[o + i] = (u - ws.vec6[3 * i + 2].dot(&a)) / d;
            ws.a[i] = a + ws.s[i] * ws.ddq[o + i];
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
        if self.mimic.is_some() {
            check("q", q, self.nq())?;
            check("dq", dq, self.dof())?;
            return self.folded(ws, |fold, out, buffers| {
                fold.coriolis_matrix(out, buffers, q, dq)
            });
        }
        self.update_state(ws, q, Some(dq))?;
        let n = self.bodies.len();
        let o = self.offset();
        let parents = self.tree.parents();
        ws.coriolis.fill(0.0);
        ws.composite.copy_from_slice(&ws.inertia);
        for i in 0..n {
            ws.rates[i] = InertiaRates::new(&ws.inertia[i], &ws.v[i]);
        }
        ws.base.composite = ws.base.inertia;
        ws.base.rates = InertiaRates::new(&ws.base.inertia, &ws.base.v);
        for j in (0..n).rev() {
            let (s, sdot) = (ws.s[j], ws.sdot[j]);
            let (composite, rates) = (ws.composite[j], ws.rates[j]);
            // F1 = Ic S, F2 = Bcᵀ S, F3 = Ic Ṡ + Bc S of the bodies below j.
            let f1 = composite.apply(&s);
            let f2 = rates.coriolis_transpose_apply(&s);
            let f3 = composite.apply(&sdot) + rates.coriolis_apply(&s);
            let cj = o + j;
            ws.coriolis[(cj, cj)] = s.dot(&f3);
            // For each joint i above j: C_ji = Ṡ_i·F1 + S_i·F2, C_ij = S_i·F3.
            let mut at = parents[j];
            while let Some(i) = at {
                ws.coriolis[(cj, o + i)] = ws.sdot[i].dot(&f1) + ws.s[i].dot(&f2);
                ws.coriolis[(o + i, cj)] = ws.s[i].dot(&f3);
                at = parents[i];
            }
            // A floating base's columns are above every joint.
            for k in 0..o {
                let (sk, sdk) = (ws.base.s.column(k), ws.base.sdot.column(k));
                ws.coriolis[(cj, k)] = sdk.dot(&f1) + sk.dot(&f2);
                ws.coriolis[(k, cj)] = sk.dot(&f3);
            }
            match parents[j] {
                Some(p) => {
                    ws.composite[p].add(&composite);
                    ws.rates[p].add(&rates);
                }
                None if o > 0 => {
                    ws.base.composite.add(&composite);
                    ws.base.rates.add(&rates);
                }
                None => {}
            }
        }
        // The base's own columns, all on one body: C_kl = S_k·(Ic Ṡ_l + Bc S_l).
        let base = &ws.base;
        for l in 0..o {
            let (sl, sdl) = (
                base.s.column(l).into_owned(),
                base.sdot.column(l).into_owned(),
            );
            let f3 = base.composite.apply(&sdl) + base.rates.coriolis_apply(&sl);
            for k in 0..o {
                ws.coriolis[(k, l)] = base.s.column(k).dot(&f3);
            }
        }
        Ok(())
    }
}
