//! Tasks: at a configuration, a Jacobian `J` (m × n) and a desired rate `ṗ`
//! (m).

use manip_kinematics::ArmModel;
use nalgebra::{DMatrixView, DMatrixViewMut, DVector, Dyn};

/// The rows one task contributes: `J q̇ = ṗ` is what it asks for.
///
/// `J` is stored row by row, so that each row is a contiguous slice for the
/// resolvers; [`TaskRows::jacobian`] and [`TaskRows::jacobian_mut`] give it as
/// an ordinary m × n matrix view.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskRows {
    rows: usize,
    cols: usize,
    /// Row-major `J`.
    data: Vec<f64>,
    /// `ṗ`, m.
    pub rate: DVector<f64>,
}

impl TaskRows {
    /// Zeroed rows for a task of `rows` rows on `dof` coordinates.
    pub fn new(rows: usize, dof: usize) -> TaskRows {
        TaskRows {
            rows,
            cols: dof,
            data: vec![0.0; rows * dof],
            rate: DVector::zeros(rows),
        }
    }

    /// Number of rows `m`.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of coordinates `n`.
    pub fn dof(&self) -> usize {
        self.cols
    }

    /// `J` as an m × n view.
    pub fn jacobian(&self) -> DMatrixView<'_, f64, Dyn, Dyn> {
        DMatrixView::from_slice_with_strides_generic(
            &self.data,
            Dyn(self.rows),
            Dyn(self.cols),
            Dyn(self.cols),
            Dyn(1),
        )
    }

    /// `J` as a mutable m × n view (what [`manip_kinematics::ArmModel`]'s
    /// Jacobian methods write into).
    pub fn jacobian_mut(&mut self) -> DMatrixViewMut<'_, f64, Dyn, Dyn> {
        DMatrixViewMut::from_slice_with_strides_generic(
            &mut self.data,
            Dyn(self.rows),
            Dyn(self.cols),
            Dyn(self.cols),
            Dyn(1),
        )
    }

    /// Row `r` of `J`.
    ///
    /// # Panics
    /// If `r >= rows()`.
    pub fn row(&self, r: usize) -> &[f64] {
        &self.data[r * self.cols..(r + 1) * self.cols]
    }

    /// Row `r` of `J`, mutable.
    ///
    /// # Panics
    /// If `r >= rows()`.
    pub fn row_mut(&mut self, r: usize) -> &mut [f64] {
        &mut self.data[r * self.cols..(r + 1) * self.cols]
    }

    /// `J` row by row (row-major), `m · n` values.
    pub fn jacobian_rows(&self) -> &[f64] {
        &self.data
    }

    /// `|J q̇ − ṗ|`: how far the rate `qdot` is from what the task asks.
    ///
    /// # Panics
    /// If `qdot` does not have one entry per column.
    pub fn residual(&self, qdot: &[f64]) -> f64 {
        assert_eq!(qdot.len(), self.cols, "qdot length");
        (0..self.rows)
            .map(|r| {
                let row: f64 = self.row(r).iter().zip(qdot).map(|(j, v)| j * v).sum();
                (row - self.rate[r]).powi(2)
            })
            .sum::<f64>()
            .sqrt()
    }
}

/// Something an arm should do, written as rows `J q̇ = ṗ` at the arm's
/// current configuration (the workspace after `update`).
///
/// Implement it for your own tasks; the bundled ones are in this crate
/// ([`crate::EndEffectorTask`], [`crate::AvoidanceTask`],
/// [`crate::PointPositionTask`], [`crate::FrameTask`], [`crate::PostureTask`],
/// [`crate::JointCenteringTask`]).
pub trait Task<const D: usize, A: ArmModel<D>> {
    /// Number of rows the task writes.
    fn rows(&self, arm: &A) -> usize;

    /// Writes `J` and `ṗ` into `out` (already sized `rows × dof`) for the
    /// configuration `q` that `ws` was last updated with.
    fn write(&self, arm: &A, ws: &A::Workspace, q: &[f64], out: &mut TaskRows);
}
