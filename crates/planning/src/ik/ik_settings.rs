//! How the IK front end resolves its tasks: the resolver and the distances
//! it keeps from obstacles.

/// Which resolver an [`crate::Ik`] step uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IkResolver {
    /// Strict priorities by the task-priority recursion; joint limits by
    /// saturation in the null space ([`crate::SnsPriority`]), kept exactly;
    /// obstacle distances as top-priority rows, one at a time while the
    /// rates would shrink them too fast. The fastest while no bound is
    /// reached; each joint held costs two more stack solves. The distances are an
    /// active-set approximation: with several links near one obstacle they
    /// can dip below the safety distance by a part of it.
    TaskPriority,
    /// Strict priorities as a hierarchy of QPs ([`crate::QpResolver`] with
    /// the warm-started active-set backend): limits and distances as
    /// inequalities at every level, kept exactly. The default.
    #[default]
    Qp,
    /// One weighted least-squares QP over every task (levels are ignored;
    /// each task counts by its weight), under the same inequalities: soft
    /// priorities, as mink and pink solve them.
    WeightedLeastSquares,
}

/// The settings of an [`crate::Ik`] problem; the defaults need no tuning
/// for arms of the Panda's size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSettings {
    /// The resolver.
    pub resolver: IkResolver,
    /// Largest damping of the task-priority inverses (m or rad), applied
    /// only near singular configurations.
    pub singularity_damping: f64,
    /// Links keep at least this distance from obstacles (m).
    pub safety_distance: f64,
    /// Obstacles farther than this from a link do not constrain it (m).
    pub influence_distance: f64,
    /// How fast a link may approach an obstacle (or another link) at the
    /// influence distance (m/s); the allowed speed falls linearly to 0 at
    /// the safety distance. Keep it low enough for the joints to brake
    /// within the influence distance at their acceleration limits.
    pub approach_speed: f64,
    /// Most distances constrained in one step, link–obstacle and self pairs
    /// together, the nearest first.
    pub max_distance_constraints: usize,
    /// Keep the robot's collision shapes apart (when it has a collision
    /// model, [`manip_robot::Robot::collision`]).
    pub self_collision: bool,
}

impl Default for IkSettings {
    fn default() -> IkSettings {
        IkSettings {
            resolver: IkResolver::Qp,
            singularity_damping: 0.05,
            safety_distance: 0.01,
            influence_distance: 0.1,
            approach_speed: 0.1,
            max_distance_constraints: 4,
            self_collision: true,
        }
    }
}
