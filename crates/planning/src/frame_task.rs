//! Drive the tip frame of a spatial chain to a target pose (6 rows).

use manip_kinematics::{ArmModel, FrameReference, Pose3, SpatialChain};

use crate::{Task, TaskRows};

/// `J_tip q̇ = (k_lin (p_t − p), k_ang log(R_t Rᵀ))`: linear rows first, world
/// axes at the tip (the world-aligned tip Jacobian).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameTask {
    /// The target pose of the tip frame.
    pub target: Pose3,
    /// Position gain (1/s).
    pub linear_gain: f64,
    /// Orientation gain (1/s).
    pub angular_gain: f64,
}

impl Task<3, SpatialChain> for FrameTask {
    fn rows(&self, _arm: &SpatialChain) -> usize {
        6
    }

    fn write(
        &self,
        arm: &SpatialChain,
        ws: &<SpatialChain as ArmModel<3>>::Workspace,
        _q: &[f64],
        out: &mut TaskRows,
    ) {
        arm.tip_jacobian(ws, FrameReference::WorldAligned, out.jacobian_mut());
        let tip = ws.world_from_tip();
        let dp = (self.target.translation.vector - tip.translation.vector) * self.linear_gain;
        let dr = (self.target.rotation * tip.rotation.inverse()).scaled_axis() * self.angular_gain;
        for i in 0..3 {
            out.rate[i] = dp[i];
            out.rate[i + 3] = dr[i];
        }
    }
}
