//! Drive a frame of a spatial chain to a target pose: the full pose, its
//! position or orientation only, or any rows weighted.

use manip_kinematics::{ArmModel, FrameId, FrameReference, Pose3, SpatialChain, rotation_vector};

use crate::{Task, TaskRows};

/// `J q̇ = (k_lin (p_t − p), k_ang log(R_t Rᵀ))` for a frame of the chain:
/// linear rows first, world axes at the frame's origin (the world-aligned
/// frame Jacobian). `weights` scales the six rows (x, y, z, then rotation
/// about x, y, z); a zero weight drops its row.
///
/// # Examples
/// ```
/// use manip_kinematics::{ArmModel, Pose3};
/// use manip_planning::{FrameTask, Task, TaskRows};
/// let arm = manip_models::panda_chain();
/// let mut ws = arm.new_workspace();
/// let q = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];
/// arm.update(&mut ws, &q)?;
/// // The fourth body's frame to a point, position only: three rows.
/// let task = FrameTask::pose(Pose3::translation(0.3, 0.0, 0.5), 1.0, 1.0)
///     .on(arm.frame_id("panda_joint4")?)
///     .position_only();
/// assert_eq!(task.rows(&arm), 3);
/// let mut rows = TaskRows::new(3, 7);
/// task.write(&arm, &ws, &q, &mut rows);
/// # Ok::<(), manip_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameTask {
    /// The target pose of the frame.
    pub target: Pose3,
    /// Position gain (1/s).
    pub linear_gain: f64,
    /// Orientation gain (1/s).
    pub angular_gain: f64,
    /// The frame; `None`: the tip.
    pub frame: Option<FrameId>,
    /// Weights of the rows (x, y, z, rx, ry, rz); 0 drops a row.
    pub weights: [f64; 6],
}

impl FrameTask {
    /// The full pose of the tip frame, every row weighted 1.
    pub fn pose(target: Pose3, linear_gain: f64, angular_gain: f64) -> FrameTask {
        FrameTask {
            target,
            linear_gain,
            angular_gain,
            frame: None,
            weights: [1.0; 6],
        }
    }

    /// The same task on frame `frame` (see `SpatialChain::frame_id`).
    pub fn on(mut self, frame: FrameId) -> FrameTask {
        self.frame = Some(frame);
        self
    }

    /// The same task on the position rows only.
    pub fn position_only(mut self) -> FrameTask {
        self.weights = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
        self
    }

    /// The same task on the orientation rows only.
    pub fn orientation_only(mut self) -> FrameTask {
        self.weights = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        self
    }

    /// The same task with the rows weighted by `weights` (0 drops a row).
    pub fn with_weights(mut self, weights: [f64; 6]) -> FrameTask {
        self.weights = weights;
        self
    }

    fn frame_of(&self, arm: &SpatialChain) -> FrameId {
        self.frame.unwrap_or_else(|| {
            arm.frame_id(manip_kinematics::TIP)
                .expect("every chain has a tip frame")
        })
    }
}

/// Writes the rows of `weights` that are not zero: row `r` of the full
/// six is `(column(j)[r], rate[r])` scaled by `weights[r]`.
fn write_weighted(
    weights: &[f64; 6],
    n: usize,
    rate: [f64; 6],
    mut column: impl FnMut(usize) -> [f64; 6],
    out: &mut TaskRows,
) {
    for j in 0..n {
        let c = column(j);
        let mut row = 0;
        for r in 0..6 {
            if weights[r] != 0.0 {
                out.jacobian[(row, j)] = weights[r] * c[r];
                row += 1;
            }
        }
    }
    let mut row = 0;
    for r in 0..6 {
        if weights[r] != 0.0 {
            out.rate[row] = weights[r] * rate[r];
            row += 1;
        }
    }
}

fn rows_of(weights: &[f64; 6]) -> usize {
    weights.iter().filter(|w| **w != 0.0).count()
}

impl Task<3, SpatialChain> for FrameTask {
    fn rows(&self, _arm: &SpatialChain) -> usize {
        rows_of(&self.weights)
    }

    fn write(
        &self,
        arm: &SpatialChain,
        ws: &<SpatialChain as ArmModel<3>>::Workspace,
        _q: &[f64],
        out: &mut TaskRows,
    ) {
        let id = self.frame_of(arm);
        let pose = arm.frame_placement(ws, id);
        let dp = (self.target.translation.vector - pose.translation.vector) * self.linear_gain;
        let dr =
            rotation_vector(&(self.target.rotation * pose.rotation.inverse())) * self.angular_gain;
        let rate = [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z];
        write_weighted(
            &self.weights,
            arm.dof(),
            rate,
            |j| {
                let (v, w) =
                    arm.frame_jacobian_column(ws, id, &pose, j, FrameReference::WorldAligned);
                [v.x, v.y, v.z, w.x, w.y, w.z]
            },
            out,
        );
    }
}

/// Holds frame `b` at `target` relative to frame `a` (`a_from_b`): two
/// hands holding one object, a tool kept on a part. The rows are the
/// relative motion in `a`'s axes, `R_aᵀ (v_b − v_a − ω_a × (p_b − p_a))` and
/// `R_aᵀ (ω_b − ω_a)`, driven to `k_lin (t* − R_aᵀ (p_b − p_a))` and
/// `k_ang log(R* R_relᵀ)` with `R_rel = R_aᵀ R_b`; `weights` as for
/// [`FrameTask`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeFrameTask {
    /// The reference frame.
    pub a: FrameId,
    /// The frame held relative to it.
    pub b: FrameId,
    /// The target `a_from_b`.
    pub target: Pose3,
    /// Position gain (1/s).
    pub linear_gain: f64,
    /// Orientation gain (1/s).
    pub angular_gain: f64,
    /// Weights of the rows (x, y, z, rx, ry, rz in `a`'s axes); 0 drops a row.
    pub weights: [f64; 6],
}

impl Task<3, SpatialChain> for RelativeFrameTask {
    fn rows(&self, _arm: &SpatialChain) -> usize {
        rows_of(&self.weights)
    }

    fn write(
        &self,
        arm: &SpatialChain,
        ws: &<SpatialChain as ArmModel<3>>::Workspace,
        _q: &[f64],
        out: &mut TaskRows,
    ) {
        let (pa, pb) = (
            arm.frame_placement(ws, self.a),
            arm.frame_placement(ws, self.b),
        );
        let a_from_world = pa.rotation.inverse();
        let r = pb.translation.vector - pa.translation.vector;
        let relative = a_from_world * pb.rotation;
        let dp = (self.target.translation.vector - a_from_world * r) * self.linear_gain;
        let dr = rotation_vector(&(self.target.rotation * relative.inverse())) * self.angular_gain;
        let rate = [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z];
        write_weighted(
            &self.weights,
            arm.dof(),
            rate,
            |j| {
                let world = FrameReference::WorldAligned;
                let (va, wa) = arm.frame_jacobian_column(ws, self.a, &pa, j, world);
                let (vb, wb) = arm.frame_jacobian_column(ws, self.b, &pb, j, world);
                let v = a_from_world * (vb - va - wa.cross(&r));
                let w = a_from_world * (wb - wa);
                [v.x, v.y, v.z, w.x, w.y, w.z]
            },
            out,
        );
    }
}
