//! What one IK step found.

/// What an [`crate::Ik`] step found. The errors are those of the
/// configuration the step started from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IkReport {
    /// Largest position error of the pose and position tasks (m).
    pub position_error: f64,
    /// Largest orientation error of the pose and orientation tasks (rad).
    pub orientation_error: f64,
    /// Smallest link clearance to an obstacle (m; `+∞` without obstacles).
    pub clearance: f64,
    /// Smallest distance between the robot's own collision shapes of the
    /// pairs checked (m; `+∞` when none is within the influence distance).
    pub self_clearance: f64,
    /// Link–obstacle distances held at their bound this step.
    pub active_distance_constraints: usize,
    /// Joints held at a rate bound (task-priority resolver).
    pub saturated_joints: usize,
    /// Priority levels met in full (task-priority resolver; all of them
    /// for the QP resolvers).
    pub levels_met: usize,
    /// The scale of the first level not met in full (1 when all were).
    pub scale: f64,
}
