//! The mass matrix by the composite-rigid-body algorithm.

use crate::{DynamicsError, SpatialDynamics, SpatialDynamicsWorkspace};

impl SpatialDynamics {
    /// `H(q)` into `ws.mass_matrix` (symmetric, armature on the diagonal).
    ///
    /// With `Ic_j = Σ_{b ≥ j} I_b` the composite inertia of bodies `j…n−1`,
    /// `H_ij = S_i · (Ic_j S_j)` for `i ≤ j`.
    ///
    /// # Errors
    /// Wrong length or non-finite `q`.
    pub fn crba(&self, ws: &mut SpatialDynamicsWorkspace, q: &[f64]) -> Result<(), DynamicsError> {
        self.update_positions(ws, q)?;
        self.mass_matrix_from_positions(ws);
        Ok(())
    }

    /// CRBA on the positions already in `ws`.
    pub(crate) fn mass_matrix_from_positions(&self, ws: &mut SpatialDynamicsWorkspace) {
        let n = self.dof();
        let mut composite = crate::spatial_algebra::SpatialInertia::ZERO;
        for j in (0..n).rev() {
            composite.add(&ws.inertia[j]);
            ws.composite[j] = composite;
            let f = composite.apply(&ws.s[j]);
            for i in 0..j {
                let h = ws.s[i].dot(&f);
                ws.mass_matrix[(i, j)] = h;
                ws.mass_matrix[(j, i)] = h;
            }
            ws.mass_matrix[(j, j)] = ws.s[j].dot(&f) + self.armature()[j];
        }
    }
}
