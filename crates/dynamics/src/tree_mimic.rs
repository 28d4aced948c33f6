//! The dynamics of a tree with mimic joints: the algorithms run joint by
//! joint on the tree without the mimic relations, and the followers fold
//! into their leaders.
//!
//! With every joint's position `θ = G q + shift` (a follower's row of `G`
//! holds its multiplier in its leader's column), the rates and
//! accelerations map by `G` too, and the reduced model is
//! `H = Gᵀ H_θ G`, `C = Gᵀ C_θ G`, `g = Gᵀ g_θ`, `τ = Gᵀ τ_θ`.

use crate::{DynamicsError, TreeDynamics, TreeDynamicsWorkspace};

/// The map from a mimic tree's coordinates to one per joint, and the model
/// with one coordinate per joint.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MimicFold {
    /// The model of the tree without its mimic relations.
    pub(crate) full: TreeDynamics,
    /// Each joint's `(coordinate, multiplier, offset)`.
    joints: Vec<(usize, f64, f64)>,
    /// The floating base's configuration and velocity coordinates, first
    /// in both.
    base_q: usize,
    base_v: usize,
}

/// The buffers of a [`MimicFold`].
#[derive(Debug, Clone)]
pub(crate) struct MimicWorkspace {
    inner: TreeDynamicsWorkspace,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    /// Scratch for the forward dynamics' solve.
    matrix: Vec<f64>,
}

impl MimicFold {
    pub(crate) fn new(full: TreeDynamics, mimic: &manip_kinematics::SpatialTree) -> MimicFold {
        MimicFold {
            joints: (0..mimic.joints().len())
                .map(|b| mimic.coordinate_of(b))
                .collect(),
            base_q: mimic.base_coordinates(),
            base_v: mimic.base_velocities(),
            full,
        }
    }

    pub(crate) fn new_workspace(&self, dof: usize) -> MimicWorkspace {
        MimicWorkspace {
            inner: self.full.new_workspace(),
            q: vec![0.0; self.full.nq()],
            v: vec![0.0; self.full.dof()],
            a: vec![0.0; self.full.dof()],
            matrix: vec![0.0; dof * dof],
        }
    }

    /// Each joint's position from the coordinates `q`.
    fn expand_q(&self, q: &[f64], out: &mut [f64]) {
        out[..self.base_q].copy_from_slice(&q[..self.base_q]);
        for (i, &(c, m, o)) in self.joints.iter().enumerate() {
            out[self.base_q + i] = m * q[self.base_q + c] + o;
        }
    }

    /// Each joint's rate (or acceleration) from the coordinates' `v`.
    fn expand_v(&self, v: &[f64], out: &mut [f64]) {
        out[..self.base_v].copy_from_slice(&v[..self.base_v]);
        for (i, &(c, m, _)) in self.joints.iter().enumerate() {
            out[self.base_v + i] = m * v[self.base_v + c];
        }
    }

    /// `(coordinate, multiplier)` of velocity coordinate `k` of the full
    /// model.
    fn column(&self, k: usize) -> (usize, f64) {
        if k < self.base_v {
            (k, 1.0)
        } else {
            let (c, m, _) = self.joints[k - self.base_v];
            (self.base_v + c, m)
        }
    }

    /// `out = Gᵀ x` of a joint-space force.
    fn fold_vector(&self, x: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for (k, value) in x.iter().enumerate() {
            let (c, m) = self.column(k);
            out[c] += m * value;
        }
    }

    /// `out = Gᵀ X G` of a joint-space matrix.
    fn fold_matrix(&self, x: &nalgebra::DMatrix<f64>, out: &mut nalgebra::DMatrix<f64>) {
        out.fill(0.0);
        for j in 0..x.ncols() {
            let (cj, mj) = self.column(j);
            for i in 0..x.nrows() {
                let (ci, mi) = self.column(i);
                out[(ci, cj)] += mi * mj * x[(i, j)];
            }
        }
    }

    fn state(&self, ws: &mut MimicWorkspace, q: &[f64], v: Option<&[f64]>, a: Option<&[f64]>) {
        self.expand_q(q, &mut ws.q);
        if let Some(v) = v {
            self.expand_v(v, &mut ws.v);
        }
        if let Some(a) = a {
            self.expand_v(a, &mut ws.a);
        }
    }

    pub(crate) fn crba(
        &self,
        out: &mut TreeDynamicsWorkspace,
        ws: &mut MimicWorkspace,
        q: &[f64],
    ) -> Result<(), DynamicsError> {
        self.state(ws, q, None, None);
        self.full.crba(&mut ws.inner, &ws.q)?;
        self.fold_matrix(&ws.inner.mass_matrix, &mut out.mass_matrix);
        out.kinematics.copy_from(&ws.inner.kinematics);
        Ok(())
    }

    pub(crate) fn rnea(
        &self,
        out: &mut TreeDynamicsWorkspace,
        ws: &mut MimicWorkspace,
        q: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<(), DynamicsError> {
        self.state(ws, q, Some(v), Some(a));
        self.full.rnea(&mut ws.inner, &ws.q, &ws.v, &ws.a)?;
        self.fold_vector(&ws.inner.tau, &mut out.tau);
        out.kinematics.copy_from(&ws.inner.kinematics);
        Ok(())
    }

    pub(crate) fn gravity_torque(
        &self,
        out: &mut TreeDynamicsWorkspace,
        ws: &mut MimicWorkspace,
        q: &[f64],
    ) -> Result<(), DynamicsError> {
        self.state(ws, q, None, None);
        self.full.gravity_torque(&mut ws.inner, &ws.q)?;
        self.fold_vector(&ws.inner.gravity, &mut out.gravity);
        out.kinematics.copy_from(&ws.inner.kinematics);
        Ok(())
    }

    pub(crate) fn coriolis_matrix(
        &self,
        out: &mut TreeDynamicsWorkspace,
        ws: &mut MimicWorkspace,
        q: &[f64],
        v: &[f64],
    ) -> Result<(), DynamicsError> {
        self.state(ws, q, Some(v), None);
        self.full.coriolis_matrix(&mut ws.inner, &ws.q, &ws.v)?;
        self.fold_matrix(&ws.inner.coriolis, &mut out.coriolis);
        out.kinematics.copy_from(&ws.inner.kinematics);
        Ok(())
    }

    /// `v̇` from `H v̇ = τ − (C v + g)`: the reduced mass matrix factored
    /// in place.
    pub(crate) fn forward_dynamics(
        &self,
        out: &mut TreeDynamicsWorkspace,
        ws: &mut MimicWorkspace,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
    ) -> Result<(), DynamicsError> {
        let n = out.ddq.len();
        ws.a.fill(0.0);
        self.state(ws, q, Some(v), None);
        self.full.rnea(&mut ws.inner, &ws.q, &ws.v, &ws.a)?;
        self.fold_vector(&ws.inner.tau, &mut out.ddq);
        for (x, t) in out.ddq.iter_mut().zip(tau) {
            *x = t - *x;
        }
        self.full.crba(&mut ws.inner, &ws.q)?;
        self.fold_matrix(&ws.inner.mass_matrix, &mut out.mass_matrix);
        ws.matrix.copy_from_slice(out.mass_matrix.as_slice());
        crate::cholesky_solve_in_place(&mut ws.matrix, n, &mut out.ddq)?;
        out.kinematics.copy_from(&ws.inner.kinematics);
        Ok(())
    }
}
