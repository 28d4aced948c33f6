//! The resolver's matrices, formed on demand for analysis: each level's
//! `C_i` and the null space `B_K` left after the last level.

use nalgebra::DMatrix;

use super::projection::project_rows;
use super::{NullSpaceUpdate, TaskPriority};
use crate::dense::column;
use crate::pseudo_inverse::pseudo_inverse;

impl TaskPriority {
    /// `C_i` of the last solve, written into `out` (m × n). After a solve by
    /// the two-row Gram path (the thesis' case) the rows are formed here, on
    /// a copy of the resolver: this allocates, and is meant for analysis.
    ///
    /// # Panics
    /// If level `i` was not solved or `out` has the wrong shape.
    pub fn task_matrix(&self, i: usize, out: &mut DMatrix<f64>) {
        assert!(i < self.solved, "level {i} was not solved");
        let level = &self.levels[i];
        assert_eq!(out.shape(), (level.rows, self.n), "output shape");
        if !self.explicit {
            // Solved by the Gram path: form the matrices on a copy.
            let mut explicit = self.clone();
            explicit.make_explicit();
            explicit.task_matrix(i, out);
            return;
        }
        for r in 0..level.rows {
            for (c, value) in column(&level.c_t, self.stride, r)[..self.n]
                .iter()
                .enumerate()
            {
                out[(r, c)] = *value;
            }
        }
    }

    /// The null-space matrix `B_K` after all solved levels (n × n), formed
    /// explicitly (this allocates a little scratch and is meant for analysis,
    /// not for the control loop).
    ///
    /// # Panics
    /// If `out` is not n × n.
    pub fn null_space(&mut self, out: &mut DMatrix<f64>) {
        let (n, stride) = (self.n, self.stride);
        assert_eq!(out.shape(), (n, n), "output must be {n} x {n}");
        self.make_explicit();
        let settings = self.settings;
        if settings.null_update == NullSpaceUpdate::Code && self.solved > 0 {
            let last = &mut self.levels[self.solved - 1];
            pseudo_inverse(
                settings.inverse,
                &last.j_t,
                last.rows,
                settings.rank_tolerances,
                &mut self.scratch,
                &mut last.j_pinv,
            );
        }
        // Rows of B: start from I, apply the factors to each row.
        let mut b_t = vec![0.0; stride * n];
        for k in 0..n {
            b_t[k * stride + k] = 1.0;
        }
        let mut coefficients = vec![0.0; self.levels.iter().map(|l| l.rows).max().unwrap_or(0)];
        let mut norms = vec![1.0; n];
        for level in &self.levels[..self.solved] {
            let (basis, basis_pinv) = match settings.null_update {
                NullSpaceUpdate::Eq => (&level.c_t, &level.c_pinv),
                NullSpaceUpdate::Code => (&level.j_t, &level.j_pinv),
            };
            project_rows(
                &mut b_t,
                n,
                basis,
                basis_pinv,
                level.rows,
                stride,
                &mut coefficients,
                &mut norms,
            );
        }
        for r in 0..n {
            for c in 0..n {
                out[(r, c)] = b_t[r * stride + c];
            }
        }
    }
}
