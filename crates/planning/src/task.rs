//! Tasks: at a configuration, a Jacobian `J` (m × n) and a desired rate `ṗ`
//! (m).

use manip_kinematics::ArmModel;
use manip_kinematics::MatrixViewMut;
use nalgebra::{DMatrix, DVector};

/// The rows one task contributes: `J q̇ = ṗ` is what it asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskRows {
    /// `J`, m × n.
    pub jacobian: DMatrix<f64>,
    /// `ṗ`, m.
    pub rate: DVector<f64>,
}

impl TaskRows {
    /// Zeroed rows for a task of `rows` rows on `dof` coordinates.
    pub fn new(rows: usize, dof: usize) -> TaskRows {
        TaskRows {
            jacobian: DMatrix::zeros(rows, dof),
            rate: DVector::zeros(rows),
        }
    }

    /// Number of rows `m`.
    pub fn rows(&self) -> usize {
        self.rate.len()
    }

    /// Number of coordinates `n`.
    pub fn dof(&self) -> usize {
        self.jacobian.ncols()
    }

    /// `J` as a view for the Jacobian methods of
    /// [`manip_kinematics::ArmModel`] to write into.
    pub fn jacobian_mut(&mut self) -> MatrixViewMut<'_> {
        self.jacobian.as_view_mut()
    }

    /// `|J q̇ − ṗ|`: how far the rate `qdot` is from what the task asks.
    ///
    /// # Panics
    /// If `qdot` does not have one entry per column.
    pub fn residual(&self, qdot: &[f64]) -> f64 {
        assert_eq!(qdot.len(), self.dof(), "qdot length");
        (0..self.rows())
            .map(|r| {
                let row: f64 = (0..qdot.len())
                    .map(|c| self.jacobian[(r, c)] * qdot[c])
                    .sum();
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
