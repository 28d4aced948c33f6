#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod active_set;
mod avoidance_task;
mod dense;
mod dual_arm;
mod end_effector_task;
mod environment;
mod error;
mod frame_task;
#[cfg(feature = "qp")]
mod ik;
mod joint_tasks;
mod limits;
mod planar_descent;
mod planner;
mod planner_state;
mod point_position_task;
mod pose_ik;
mod profiles;
mod pseudo_inverse;
mod pseudo_inverse_options;
mod pseudo_inverse_planner;
#[cfg(feature = "qp")]
mod qp;
#[cfg(feature = "qp")]
mod qp_planner;
mod self_collision;
mod small_dense;
mod sns;
mod sns_priority;
mod spatial_scene;
mod steepest_descent;
mod steepest_descent_planner;
mod task;
mod task_priority;
#[cfg(test)]
mod test_random;
mod tree_planner;

pub use active_set::{
    HierarchicalQp, HqpLevel, HqpLevelReport, HqpRelaxation, HqpReport, HqpSettings,
};
pub use avoidance_task::AvoidanceTask;
pub use dual_arm::{
    DualArmPlanner, MAX_POINTS_PER_LINK, arm_as_obstacle_points, obstacle_point_count,
};
pub use end_effector_task::{EndEffectorAvoidance, EndEffectorTask};
pub use environment::{Environment, LinearMotion};
pub use error::PlanningError;
pub use frame_task::{FrameTask, RelativeFrameTask};
#[cfg(feature = "qp")]
pub use ik::{Ik, IkError, IkLimits, IkReport, IkResolver, IkSettings, IkTarget, IkTask, TaskId};
pub use joint_tasks::{JointCenteringTask, PostureTask};
pub use limits::{CollisionDampers, JointLimitRates, LimitKind, LimitRows, RateIntegration};
pub use planner::{Planner, StepReport};
pub use planner_state::PlannerState;
pub use point_position_task::PointPositionTask;
pub use pose_ik::{PoseIk, PoseIkOptions, PoseIkReport};
pub use self_collision::SelfCollision;
pub use sns::{SnsReport, SnsSolver};
pub use sns_priority::{SnsPriority, SnsPriorityReport};
// The thesis' primitives `sat` and `prox`, for the reference tests.
pub use profiles::{
    EndEffectorAvoidLaw, GoalLaw, avoidance_speed, avoidance_velocity, end_effector_avoidance,
    goal_velocity, tustin_lowpass,
};
#[doc(hidden)]
pub use profiles::{prox, sat};
pub use pseudo_inverse::{
    DEFAULT_RANK_TOLERANCES, InverseMethod, InverseReport, InverseScratch, pseudo_inverse,
};
pub use pseudo_inverse_options::{
    EndEffectorObstacleModel, Preset, PseudoInverseGains, PseudoInverseOptions, TaskResolver,
};
pub use pseudo_inverse_planner::{PseudoInversePlanner, PseudoInverseReport};
#[cfg(feature = "qp")]
pub use qp::{QpBackend, QpLevelReport, QpReport, QpResolver, QpSettings, QpStatus};
#[cfg(feature = "qp")]
pub use qp_planner::{QpLevel, QpOptions};
pub use steepest_descent::{
    Fig213Variant, ObstaclePotential, ObstacleTerms, SteepestDescentGains, SteepestDescentOptions,
    steepest_descent_rate,
};
pub use steepest_descent_planner::{SteepestDescentPlanner, SteepestDescentReport};
pub use task::{Task, TaskRows};
pub use task_priority::{LevelReport, NullSpaceUpdate, TaskPriority, TaskPrioritySettings};
pub use tree_planner::{TREE_INVERSE, TreePlanner, TreePlannerReport};
