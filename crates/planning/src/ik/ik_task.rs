//! What the IK front end asks of the robot: a frame at a pose, a position or
//! an orientation, or the joints at a posture.

use manip_kinematics::nalgebra::Rotation3;
use manip_kinematics::{Pose3, Vec3};

/// Where a task wants its frame (or the joints).
#[derive(Debug, Clone, PartialEq)]
pub enum IkTarget {
    /// The frame's whole pose (6 rows).
    Pose(Pose3),
    /// The frame origin's position (3 rows).
    Position(Vec3),
    /// The frame's orientation (3 rows).
    Orientation(Rotation3<f64>),
    /// Every joint at these positions (one row per joint).
    Posture(Vec<f64>),
}

impl IkTarget {
    /// What kind of target it is, for error messages.
    pub fn kind(&self) -> &'static str {
        match self {
            IkTarget::Pose(_) => "pose",
            IkTarget::Position(_) => "position",
            IkTarget::Orientation(_) => "orientation",
            IkTarget::Posture(_) => "posture",
        }
    }
}

/// One task of an [`crate::Ik`] problem: a target, the frame it applies to,
/// its weight inside its priority level and how fast it closes its error.
///
/// The task asks for the rate `J q̇ = gain · error / dt`: with `gain = 1`
/// (the default) the whole error in one step if the limits allow it; the
/// limits then scale the motion down along the same direction.
#[derive(Debug, Clone, PartialEq)]
pub struct IkTask {
    /// The frame's name (unused by posture tasks).
    pub frame: String,
    /// The target.
    pub target: IkTarget,
    /// The weight of the task's rows inside its level (> 0).
    pub weight: f64,
    /// The fraction of the error closed per step, in (0, 1].
    pub gain: f64,
}

impl IkTask {
    fn on(frame: &str, target: IkTarget) -> IkTask {
        IkTask {
            frame: frame.to_owned(),
            target,
            weight: 1.0,
            gain: 1.0,
        }
    }

    /// Frame `frame` at the pose `target` (world).
    pub fn pose(frame: &str, target: Pose3) -> IkTask {
        IkTask::on(frame, IkTarget::Pose(target))
    }

    /// The origin of frame `frame` at `target` (world, m).
    pub fn position(frame: &str, target: Vec3) -> IkTask {
        IkTask::on(frame, IkTarget::Position(target))
    }

    /// Frame `frame` with the orientation `target` (world).
    pub fn orientation(frame: &str, target: Rotation3<f64>) -> IkTask {
        IkTask::on(frame, IkTarget::Orientation(target))
    }

    /// The joints at `posture` (rad or m), usually at the lowest priority.
    pub fn posture(posture: &[f64]) -> IkTask {
        IkTask::on("", IkTarget::Posture(posture.to_vec()))
    }

    /// The same task with another weight inside its level.
    #[must_use]
    pub fn weight(mut self, weight: f64) -> IkTask {
        self.weight = weight;
        self
    }

    /// The same task closing another fraction of its error per step.
    #[must_use]
    pub fn gain(mut self, gain: f64) -> IkTask {
        self.gain = gain;
        self
    }

    /// Rows the task writes on an arm of `dof` joints.
    pub fn rows(&self, dof: usize) -> usize {
        match self.target {
            IkTarget::Pose(_) => 6,
            IkTarget::Position(_) | IkTarget::Orientation(_) => 3,
            IkTarget::Posture(_) => dof,
        }
    }
}
