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
        let s = &ws.s[..n];
        let h = ws.mass_matrix.as_mut_slice();
        let mut composite = crate::spatial_algebra::SpatialInertia::ZERO;
        for j in (0..n).rev() {
            composite.add(&ws.inertia[j]);
            let f = composite.apply(&s[j]);
            // Column j (column-major storage), rows 0..=j; mirrored into row j.
            for (i, s_i) in s[..=j].iter().enumerate() {
                let value = s_i.dot(&f);
                h[i + j * n] = value;
                h[j + i * n] = value;
            }
            h[j + j * n] += self.armature()[j];
        }
    }
}
