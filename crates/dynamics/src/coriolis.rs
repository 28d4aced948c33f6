//! The Coriolis matrix of the Christoffel symbols (eq. A.17), its partner
//! `Ḣ`, and the skew-symmetry check, by recursions over the chain.
//!
//! In world coordinates `H = Σ_b J_bᵀ I_b J_b`, where column `j ≤ b` of the
//! body Jacobian `J_b` is `S_j` and `J̇_b` has columns `Ṡ_j = v_j × S_j`;
//! `İ_b = v_b×* I_b − I_b v_b×`. The factorisation
//! `C = Σ_b J_bᵀ (I_b J̇_b + B_b J_b)` with
//! `B_b = ½ (v_b×* I_b − I_b v_b× + (I_b v_b)×̄)` (where `(f)×̄ m = m ×* f`)
//! gives `C q̇` = the velocity terms of RNEA and `Ḣ − 2C` skew, and equals the
//! Christoffel-symbol matrix (Echeandia & Wensing, 2021). Sums over bodies
//! `b ≥ max(i, j)` become composites, so both matrices cost `O(n)` 6 × 6
//! products and `O(n²)` dot products.

use crate::spatial_algebra::{InertiaRates, SpatialInertia};
use crate::{DynamicsError, SpatialDynamics, SpatialDynamicsWorkspace};

impl SpatialDynamics {
    /// `C(q, q̇)` into `ws.coriolis`: `C_ij = Σ_k Γ_ijk q̇_k` with
    /// `Γ_ijk = ½ (∂H_ij/∂q_k + ∂H_ik/∂q_j − ∂H_jk/∂q_i)`.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn coriolis_matrix(
        &self,
        ws: &mut SpatialDynamicsWorkspace,
        q: &[f64],
        dq: &[f64],
    ) -> Result<(), DynamicsError> {
        self.update_state(ws, q, dq)?;
        self.coriolis_from_state(ws);
        Ok(())
    }

    pub(crate) fn coriolis_from_state(&self, ws: &mut SpatialDynamicsWorkspace) {
        let n = self.dof();
        let mut composite = SpatialInertia::ZERO;
        let mut b_composite = InertiaRates::ZERO;
        for j in (0..n).rev() {
            let body = ws.inertia[j];
            composite.add(&body);
            b_composite.add(&InertiaRates::new(&body, &ws.v[j]));
            let (s, sdot) = (ws.s[j], ws.sdot[j]);
            // F1 = Ic S, F2 = Bcᵀ S, F3 = Ic Ṡ + Bc S.
            let f1 = composite.apply(&s);
            let f2 = b_composite.coriolis_transpose_apply(&s);
            let f3 = composite.apply(&sdot) + b_composite.coriolis_apply(&s);
            ws.vec6[3 * j] = f1;
            ws.vec6[3 * j + 1] = f2;
            ws.vec6[3 * j + 2] = f3;
            ws.coriolis[(j, j)] = s.dot(&f3);
            for i in j + 1..n {
                // i > j: C_ij = Ṡ_j·F1_i + S_j·F2_i; C_ji = S_j·F3_i.
                let (f1_i, f2_i, f3_i) = (ws.vec6[3 * i], ws.vec6[3 * i + 1], ws.vec6[3 * i + 2]);
                ws.coriolis[(i, j)] = sdot.dot(&f1_i) + s.dot(&f2_i);
                ws.coriolis[(j, i)] = s.dot(&f3_i);
            }
        }
    }

    /// `Ḣ(q, q̇)` into `ws.mass_matrix_rate`, by its own recursion
    /// (`Ḣ_ij = Ṡ_i·Ic_j S_j + S_i·(Ic_j Ṡ_j + İc_j S_j)` for `i ≤ j`), not
    /// from `C`: it is the independent half of the skew-symmetry check.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn mass_matrix_rate(
        &self,
        ws: &mut SpatialDynamicsWorkspace,
        q: &[f64],
        dq: &[f64],
    ) -> Result<(), DynamicsError> {
        self.update_state(ws, q, dq)?;
        let n = self.dof();
        let mut composite = SpatialInertia::ZERO;
        let mut rate = InertiaRates::ZERO;
        for j in (0..n).rev() {
            let body = ws.inertia[j];
            composite.add(&body);
            rate.add(&InertiaRates::new(&body, &ws.v[j]));
            let g1 = composite.apply(&ws.s[j]);
            let g2 = composite.apply(&ws.sdot[j]) + rate.rate_apply(&ws.s[j]);
            for i in 0..=j {
                let value = ws.sdot[i].dot(&g1) + ws.s[i].dot(&g2);
                ws.mass_matrix_rate[(i, j)] = value;
                ws.mass_matrix_rate[(j, i)] = value;
            }
        }
        Ok(())
    }
}

/// `max |(Ḣ − 2C) + (Ḣ − 2C)ᵀ|` at `(q, q̇)`: zero (to rounding) for a true
/// Coriolis matrix. `Ḣ` and `C` come from independent recursions; both stay
/// in `ws`.
///
/// # Errors
/// Wrong lengths or non-finite inputs.
pub fn skew_symmetry_residual(
    model: &SpatialDynamics,
    ws: &mut SpatialDynamicsWorkspace,
    q: &[f64],
    dq: &[f64],
) -> Result<f64, DynamicsError> {
    model.coriolis_matrix(ws, q, dq)?;
    model.mass_matrix_rate(ws, q, dq)?;
    let n = model.dof();
    let mut worst: f64 = 0.0;
    for i in 0..n {
        for j in 0..n {
            let a = ws.mass_matrix_rate[(i, j)] - 2.0 * ws.coriolis[(i, j)];
            let b = ws.mass_matrix_rate[(j, i)] - 2.0 * ws.coriolis[(j, i)];
            worst = worst.max((a + b).abs());
        }
    }
    Ok(worst)
}
