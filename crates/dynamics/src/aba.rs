//! Forward dynamics: the articulated-body algorithm, the Cholesky solve of
//! `H q̈ = τ − C q̇ − g` kept to cross-check it, and integration steps.

use manip_kinematics::Vec3;

use crate::error::check;
use crate::integrators::integrate;
use crate::linear_solve::cholesky_solve_in_place;
use crate::spatial_algebra::{cross_force, cross_motion, spatial};
use crate::{DynamicsError, Integrator, SpatialDynamics, SpatialDynamicsWorkspace};

impl SpatialDynamics {
    /// `q̈` for joint forces `τ` at `(q, q̇)` into `ws.ddq`, by the
    /// articulated-body algorithm in world coordinates.
    ///
    /// Inward, each body's articulated inertia `IA_i` and bias `pA_i` pass
    /// to its parent through the joint: `U = IA S`, `D = S·U + I_a`,
    /// `u = τ − S·pA`, `IA_{i−1} += IA − U Uᵀ/D`,
    /// `pA_{i−1} += pA + (IA − U Uᵀ/D) c + U u/D` with `c = v × S q̇`;
    /// outward, `a_i = a_{i−1} + c_i + S_i q̈_i` with `q̈_i = (u − U·(a_{i−1} + c_i))/D`.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs; [`DynamicsError::SingularInertia`]
    /// when a joint moves no inertia (`D = 0`, a massless tip body without
    /// armature).
    pub fn aba(
        &self,
        ws: &mut SpatialDynamicsWorkspace,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
    ) -> Result<(), DynamicsError> {
        check("tau", tau, self.dof())?;
        self.update_state(ws, q, dq)?;
        let mut ddq = std::mem::take(&mut ws.ddq);
        let result = self.aba_from_state(ws, dq, tau, &mut ddq);
        ws.ddq = ddq;
        result
    }

    pub(crate) fn aba_from_state(
        &self,
        ws: &mut SpatialDynamicsWorkspace,
        dq: &[f64],
        tau: &[f64],
        ddq: &mut [f64],
    ) -> Result<(), DynamicsError> {
        let n = self.dof();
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
            let d = s.dot(&u_vec) + self.armature()[i];
            if d <= 0.0 || !d.is_finite() {
                return Err(DynamicsError::SingularInertia);
            }
            let u = tau[i] - s.dot(&ws.vec6[3 * i]);
            ws.vec6[3 * i + 2] = u_vec;
            ws.scalars[2 * i] = d;
            ws.scalars[2 * i + 1] = u;
            if i > 0 {
                let articulated = ia - u_vec * (u_vec.transpose() / d);
                let bias = ws.vec6[3 * i] + articulated * ws.vec6[3 * i + 1] + u_vec * (u / d);
                ws.mat6[i - 1] += articulated;
                ws.vec6[3 * (i - 1)] += bias;
            }
        }
        let mut a = spatial(Vec3::zeros(), -self.gravity_vector());
        for i in 0..n {
            a += ws.vec6[3 * i + 1];
            let (d, u) = (ws.scalars[2 * i], ws.scalars[2 * i + 1]);
            ddq[i] = (u - ws.vec6[3 * i + 2].dot(&a)) / d;
            a += ws.s[i] * ddq[i];
        }
        if ddq.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(DynamicsError::SingularInertia)
        }
    }

    /// `q̈ = H⁻¹ (τ − C q̇ − g)` into `ws.ddq` by CRBA, RNEA and a Cholesky
    /// factorisation (slower than [`SpatialDynamics::aba`]; kept to cross-check
    /// it). `ws.mass_matrix` and `ws.nonlinear` are updated on the way.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs; [`DynamicsError::SingularInertia`]
    /// when `H` is not positive definite.
    pub fn forward_dynamics_cholesky(
        &self,
        ws: &mut SpatialDynamicsWorkspace,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
    ) -> Result<(), DynamicsError> {
        check("tau", tau, self.dof())?;
        self.update_state(ws, q, dq)?;
        self.mass_matrix_from_positions(ws);
        let mut nonlinear = std::mem::take(&mut ws.nonlinear);
        self.rnea_from_state(ws, dq, None, &mut nonlinear);
        ws.nonlinear = nonlinear;
        let n = self.dof();
        for i in 0..n {
            ws.ddq[i] = tau[i] - ws.nonlinear[i];
        }
        let factor = &mut ws.scalars[..n * n];
        factor.copy_from_slice(ws.mass_matrix.as_slice());
        cholesky_solve_in_place(factor, n, &mut ws.ddq)
    }

    /// One step of length `dt` of `integrator` on `(q, q̇)` with the joint
    /// forces `tau` held constant, accelerations by [`SpatialDynamics::aba`].
    /// Allocation-free.
    ///
    /// # Errors
    /// Wrong lengths, non-finite values or a non-positive `dt`;
    /// [`DynamicsError::SingularInertia`].
    pub fn step(
        &self,
        ws: &mut SpatialDynamicsWorkspace,
        integrator: Integrator,
        dt: f64,
        q: &mut [f64],
        dq: &mut [f64],
        tau: &[f64],
    ) -> Result<(), DynamicsError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(DynamicsError::InvalidParameter {
                what: "dt",
                index: 0,
                value: dt,
                reason: "must be finite and > 0",
            });
        }
        check("q", q, self.dof())?;
        check("dq", dq, self.dof())?;
        check("tau", tau, self.dof())?;
        let n = self.dof();
        let mut scratch = std::mem::take(&mut ws.integration);
        let result = integrate(integrator, n, dt, q, dq, &mut scratch, |qq, vv, out| {
            self.update_state(ws, qq, vv)?;
            self.aba_from_state(ws, vv, tau, out)
        });
        ws.integration = scratch;
        result
    }
}
