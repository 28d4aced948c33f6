//! The plant of the geared model: its accelerations under motor torques
//! (the listing's `dyn` or the Lagrangian), and one integrator step.

use super::{GearedPlanarModel, GearedPlanarWorkspace, Plant};
use crate::error::{DynamicsError, check};
use crate::linear_solve::solve_in_place;

impl GearedPlanarModel {
    /// One plant evaluation: accelerations for motor torques `u` (N·m) at
    /// `(λ, λ̇)`; `ddq_m` is the acceleration the code plant uses for the
    /// rotor reaction (ignored by the exact plant). Results in `ws`:
    /// `acceleration`, `joint_torques`, `generalised_forces` and `h` (the
    /// other matrices are left as the last [`GearedPlanarModel::update`] set
    /// them).
    ///
    /// # Errors
    /// Wrong lengths, non-finite values, a singular inertia matrix.
    pub fn acceleration(
        &self,
        ws: &mut GearedPlanarWorkspace,
        plant: Plant,
        q: &[f64],
        dq: &[f64],
        u: &[f64],
        ddq_m: &[f64],
    ) -> Result<(), DynamicsError> {
        self.check_inputs(q, dq, u, ddq_m)?;
        self.evaluate(ws, plant, q, dq, u, ddq_m)
    }

    fn evaluate(
        &self,
        ws: &mut GearedPlanarWorkspace,
        plant: Plant,
        q: &[f64],
        dq: &[f64],
        u: &[f64],
        ddq_m: &[f64],
    ) -> Result<(), DynamicsError> {
        if plant == Plant::Exact {
            // The symmetric H_eff: an unrolled Cholesky solve for small arms.
            match self.n {
                1 => return self.exact_fixed::<1>(ws, q, dq, u),
                2 => return self.exact_fixed::<2>(ws, q, dq, u),
                3 => return self.exact_fixed::<3>(ws, q, dq, u),
                4 => return self.exact_fixed::<4>(ws, q, dq, u),
                5 => return self.exact_fixed::<5>(ws, q, dq, u),
                6 => return self.exact_fixed::<6>(ws, q, dq, u),
                7 => return self.exact_fixed::<7>(ws, q, dq, u),
                8 => return self.exact_fixed::<8>(ws, q, dq, u),
                _ => {}
            }
        }
        let n = self.n;
        self.plant_matrices(ws, plant, q, dq);
        match plant {
            Plant::Code => {
                for i in 0..n {
                    let reaction: f64 = (0..n).map(|j| self.m1[i * n + j] * ddq_m[j]).sum();
                    ws.joint_torques[i] = self.gear_ratios[i] * (u[i] - reaction);
                }
            }
            Plant::Exact => {
                for i in 0..n {
                    ws.joint_torques[i] = self.gear_ratios[i] * u[i];
                }
            }
        }
        for i in 0..n {
            let next = if i + 1 < n {
                ws.joint_torques[i + 1]
            } else {
                0.0
            };
            ws.generalised_forces[i] = ws.joint_torques[i] - next;
            ws.acceleration[i] = ws.generalised_forces[i] - ws.h[i];
        }
        solve_in_place(&mut ws.lu, n, &mut ws.acceleration)
    }

    /// The exact plant for `N = n` links on stack arrays: `H_eff`, `h`, the
    /// torques, and `q̈` by a Cholesky solve (`H_eff` is symmetric positive
    /// definite), with the same results in `ws` as the general path.
    fn exact_fixed<const N: usize>(
        &self,
        ws: &mut GearedPlanarWorkspace,
        q: &[f64],
        dq: &[f64],
        u: &[f64],
    ) -> Result<(), DynamicsError> {
        // The first stage of a step evaluates at the angles the last update
        // saw: reuse their sines and cosines.
        let (mut sin, mut cos) = ([0.0; N], [0.0; N]);
        let cached = ws.trig_q[..N] == q[..N];
        for i in 0..N {
            (sin[i], cos[i]) = if cached {
                (ws.trig[2 * i], ws.trig[2 * i + 1])
            } else {
                manip_kinematics::sin_cos(q[i])
            };
        }
        let mut h = [[0.0; N]; N];
        let mut bias = [0.0; N];
        for i in 0..N {
            let mut sum = 0.0;
            for j in 0..N {
                let k = i * N + j;
                let p = self.p0[k];
                h[i][j] = self.h_eff_constant[k] + p * (cos[i] * cos[j] + sin[i] * sin[j]);
                // P0 has a zero diagonal: the j = i term vanishes on its own.
                sum += p * (sin[i] * cos[j] - cos[i] * sin[j]) * dq[j] * dq[j];
            }
            bias[i] = sum;
        }
        let mut x = [0.0; N];
        for i in 0..N {
            ws.joint_torques[i] = self.gear_ratios[i] * u[i];
        }
        for i in 0..N {
            let next = if i + 1 < N {
                self.gear_ratios[i + 1] * u[i + 1]
            } else {
                0.0
            };
            let force = ws.joint_torques[i] - next;
            ws.generalised_forces[i] = force;
            ws.h[i] = bias[i];
            x[i] = force - bias[i];
        }
        // H = L Lᵀ in the lower triangle, then L y = x, Lᵀ q̈ = y.
        for j in 0..N {
            let mut d = h[j][j];
            for k in 0..j {
                d -= h[j][k] * h[j][k];
            }
            if !(d > 0.0 && d.is_finite()) {
                return Err(DynamicsError::SingularInertia);
            }
            let d = d.sqrt();
            h[j][j] = d;
            for i in j + 1..N {
                let mut v = h[i][j];
                for k in 0..j {
                    v -= h[i][k] * h[j][k];
                }
                h[i][j] = v / d;
            }
        }
        for i in 0..N {
            let mut v = x[i];
            for k in 0..i {
                v -= h[i][k] * x[k];
            }
            x[i] = v / h[i][i];
        }
        for i in (0..N).rev() {
            let mut v = x[i];
            for k in i + 1..N {
                v -= h[k][i] * x[k];
            }
            x[i] = v / h[i][i];
        }
        ws.acceleration[..N].copy_from_slice(&x);
        Ok(())
    }

    /// Lengths and finiteness of a plant evaluation's inputs.
    fn check_inputs(
        &self,
        q: &[f64],
        dq: &[f64],
        u: &[f64],
        ddq_m: &[f64],
    ) -> Result<(), DynamicsError> {
        check("q", q, self.n)?;
        check("dq", dq, self.n)?;
        check("u", u, self.n)?;
        check("ddq_m", ddq_m, self.n)
    }

    /// One integration step of length `dt` with the motor torques `u` and
    /// the rotor-reaction acceleration `ddq_m` held constant (Q-R1).
    ///
    /// # Errors
    /// Wrong lengths, non-finite values, a singular inertia matrix.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &self,
        ws: &mut GearedPlanarWorkspace,
        integrator: crate::Integrator,
        plant: Plant,
        dt: f64,
        q: &mut [f64],
        dq: &mut [f64],
        u: &[f64],
        ddq_m: &[f64],
    ) -> Result<(), DynamicsError> {
        self.check_inputs(q, dq, u, ddq_m)?;
        let n = self.n;
        let mut rk = std::mem::take(&mut ws.rk);
        let result =
            crate::integrators::integrate(integrator, n, dt, q, dq, &mut rk, |qq, vv, out| {
                self.evaluate(ws, plant, qq, vv, u, ddq_m)?;
                out.copy_from_slice(&ws.acceleration);
                Ok(())
            });
        ws.rk = rk;
        result
    }
}
