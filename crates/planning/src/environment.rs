//! Goal and obstacles moving in time (the thesis' OutsideCondition, Q-E1).

use manip_kinematics::{Pose3, SpatialObstacle, Vec3, VecD};

/// A point moving at constant velocity: `x(t) = position + velocity · t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearMotion<const D: usize> {
    /// Position at `t = 0` (m).
    pub position: VecD<D>,
    /// Velocity (m/s).
    pub velocity: VecD<D>,
}

impl<const D: usize> LinearMotion<D> {
    /// A point at rest.
    pub fn fixed(position: VecD<D>) -> LinearMotion<D> {
        LinearMotion {
            position,
            velocity: VecD::<D>::zeros(),
        }
    }

    /// The position at time `t` (s).
    #[inline]
    pub fn at(&self, t: f64) -> VecD<D> {
        self.position + self.velocity * t
    }
}

/// What a planner sees at one time: the goal and the obstacles, with their
/// positions at the current time kept in preallocated buffers.
///
/// An obstacle is a point (radius 0) or a ball around a moving centre, or
/// (spatial arms) any solid: a box, capsule, cylinder, half-space or convex
/// hull ([`Environment::with_solids`]). Planar planners see the centres as
/// the thesis' obstacle points; spatial planners see balls or the solids.
/// Positions follow OutsideCondition (linear motion, evaluated at
/// `t = n·dt` before step `n`), or any user motion through
/// [`Environment::update_with`]; a solid moves with its point, keeping its
/// orientation.
///
/// # Examples
/// ```
/// use manip_kinematics::Vec2;
/// use manip_planning::{Environment, LinearMotion};
/// let goal = LinearMotion::fixed(Vec2::new(0.5, 0.9));
/// let obstacle = LinearMotion { position: Vec2::new(0.8, 0.7), velocity: Vec2::new(-0.1, 0.0) };
/// let mut env = Environment::new(goal, vec![obstacle]);
/// env.update(2.0);
/// assert_eq!(env.obstacles()[0], Vec2::new(0.8 - 0.2, 0.7));
/// ```
#[derive(Debug, Clone)]
pub struct Environment<const D: usize> {
    goal_motion: LinearMotion<D>,
    obstacle_motions: Vec<LinearMotion<D>>,
    radii: Vec<f64>,
    time: f64,
    goal: VecD<D>,
    obstacles: Vec<VecD<D>>,
    /// The solids at their current poses (empty unless made with
    /// [`Environment::with_solids`]).
    solids: Vec<SpatialObstacle>,
    /// The solids' poses at `t = 0`, when their points are at their
    /// motions' starts.
    solid_poses: Vec<Pose3>,
    /// The goals after the first (for the further tips of a tree), and
    /// every goal now, the first one first.
    more_goal_motions: Vec<LinearMotion<D>>,
    goals: Vec<VecD<D>>,
}

impl<const D: usize> Environment<D> {
    /// An environment with a goal and obstacle points, evaluated at `t = 0`.
    pub fn new(goal: LinearMotion<D>, obstacles: Vec<LinearMotion<D>>) -> Environment<D> {
        let radii = vec![0.0; obstacles.len()];
        Environment::from_parts(goal, obstacles, radii)
    }

    /// An environment with a goal and balls: `(motion of the centre, radius
    /// in m)` each, evaluated at `t = 0`.
    ///
    /// # Errors
    /// [`crate::PlanningError::InvalidSetting`] for a radius that is
    /// negative or not finite.
    pub fn with_balls(
        goal: LinearMotion<D>,
        balls: Vec<(LinearMotion<D>, f64)>,
    ) -> Result<Environment<D>, crate::PlanningError> {
        let (motions, radii): (Vec<_>, Vec<_>) = balls.into_iter().unzip();
        for r in &radii {
            crate::error::check_non_negative("obstacle radius", *r)?;
        }
        Ok(Environment::from_parts(goal, motions, radii))
    }

    fn from_parts(
        goal: LinearMotion<D>,
        obstacles: Vec<LinearMotion<D>>,
        radii: Vec<f64>,
    ) -> Environment<D> {
        let positions = obstacles.iter().map(|o| o.position).collect();
        let mut env = Environment {
            goal: goal.position,
            time: 0.0,
            goal_motion: goal,
            obstacle_motions: obstacles,
            radii,
            obstacles: positions,
            solids: Vec::new(),
            solid_poses: Vec::new(),
            more_goal_motions: Vec::new(),
            goals: vec![goal.position],
        };
        env.update(0.0);
        env
    }

    /// The same environment with more goals, one for each further tip of a
    /// tree ([`crate::TreePlanner`]): [`Environment::goals`] gives the first
    /// goal and then these, in order.
    pub fn with_more_goals(mut self, goals: Vec<LinearMotion<D>>) -> Environment<D> {
        self.more_goal_motions = goals;
        self.goals
            .resize(1 + self.more_goal_motions.len(), self.goal);
        let t = self.time;
        self.update(t);
        self
    }

    /// Every goal now (m): [`Environment::goal`], then those of
    /// [`Environment::with_more_goals`].
    pub fn goals(&self) -> &[VecD<D>] {
        &self.goals
    }

    /// The motions of the goals after the first.
    pub fn more_goal_motions(&self) -> &[LinearMotion<D>] {
        &self.more_goal_motions
    }

    fn place_goals(&mut self) {
        self.goals[0] = self.goal;
        for (g, m) in self.goals[1..].iter_mut().zip(&self.more_goal_motions) {
            *g = m.at(self.time);
        }
    }

    /// Moves everything to time `t` along its linear motion.
    pub fn update(&mut self, t: f64) {
        self.time = t;
        self.goal = self.goal_motion.at(t);
        for (x, m) in self.obstacles.iter_mut().zip(&self.obstacle_motions) {
            *x = m.at(t);
        }
        self.place_goals();
        self.place_solids();
    }

    /// Moves everything to time `t` with a user motion: `motion(t, goal,
    /// obstacles)` overwrites the positions in place (no allocation); the
    /// solids follow their points, the further goals their linear motions.
    pub fn update_with(
        &mut self,
        t: f64,
        mut motion: impl FnMut(f64, &mut VecD<D>, &mut [VecD<D>]),
    ) {
        self.time = t;
        motion(t, &mut self.goal, &mut self.obstacles);
        self.place_goals();
        self.place_solids();
    }

    /// Moves each solid by its point's displacement since `t = 0`. A point
    /// that is not finite leaves its solid where it was; the planners
    /// refuse such a point.
    fn place_solids(&mut self) {
        for (k, (solid, pose)) in self.solids.iter_mut().zip(&self.solid_poses).enumerate() {
            let moved = self.obstacles[k] - self.obstacle_motions[k].position;
            let shift = Vec3::from_fn(|i, _| if i < D { moved[i] } else { 0.0 });
            let mut placed = *pose;
            placed.translation.vector += shift;
            // Only a non-finite shift fails, and the planner reports it.
            let _ = solid.set_pose(&placed);
        }
    }

    /// The time of the last update (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The goal position now (m).
    pub fn goal(&self) -> VecD<D> {
        self.goal
    }

    /// The obstacle points (ball centres) now (m), in order.
    pub fn obstacles(&self) -> &[VecD<D>] {
        &self.obstacles
    }

    /// The obstacles' radii (m), in order; 0 for a point.
    pub fn radii(&self) -> &[f64] {
        &self.radii
    }

    /// Overwrites the obstacle points (for example with another arm's
    /// joints); their number must not change. Solids follow their points.
    ///
    /// # Panics
    /// If `points.len()` differs from the number of obstacles.
    pub fn set_obstacles(&mut self, points: &[VecD<D>]) {
        self.obstacles.copy_from_slice(points);
        self.place_solids();
    }

    /// The solid obstacles at their current poses, in order: empty for an
    /// environment of points or balls.
    pub fn solids(&self) -> &[SpatialObstacle] {
        &self.solids
    }

    /// The goal's motion.
    pub fn goal_motion(&self) -> &LinearMotion<D> {
        &self.goal_motion
    }

    /// The obstacles' motions (their velocities feed the QP's velocity
    /// dampers).
    pub fn obstacle_motions(&self) -> &[LinearMotion<D>] {
        &self.obstacle_motions
    }
}

impl Environment<3> {
    /// An environment with a goal and solid obstacles: `(motion, solid)`
    /// each, the solid given at its pose at `t = 0` and moved by its
    /// motion's displacement (`velocity · t`) from then on. The motion's
    /// position is the obstacle's point (its centre, say), which the
    /// reports and [`Environment::obstacles`] give.
    ///
    /// # Examples
    /// A table top 0.4 m above the floor and a box sliding along it:
    /// ```
    /// use manip_kinematics::{Pose3, SpatialObstacle, Vec3};
    /// use manip_planning::{Environment, LinearMotion};
    /// let table = SpatialObstacle::half_space(Vec3::new(0.0, 0.0, 0.4), Vec3::z())?;
    /// let centre = Vec3::new(0.5, 0.0, 0.5);
    /// let box_ = SpatialObstacle::cuboid(&Pose3::translation(0.5, 0.0, 0.5), Vec3::new(0.05, 0.05, 0.1))?;
    /// let sliding = LinearMotion { position: centre, velocity: Vec3::new(0.0, 0.1, 0.0) };
    /// let goal = LinearMotion::fixed(Vec3::new(0.4, 0.3, 0.6));
    /// let mut env = Environment::with_solids(goal,
    ///     vec![(LinearMotion::fixed(Vec3::new(0.0, 0.0, 0.4)), table), (sliding, box_)]);
    /// env.update(2.0);
    /// assert!((env.solids()[1].pose().translation.vector - Vec3::new(0.5, 0.2, 0.5)).norm() < 1e-15);
    /// # Ok::<(), manip_kinematics::KinematicsError>(())
    /// ```
    pub fn with_solids(
        goal: LinearMotion<3>,
        solids: Vec<(LinearMotion<3>, SpatialObstacle)>,
    ) -> Environment<3> {
        let (motions, solids): (Vec<_>, Vec<_>) = solids.into_iter().unzip();
        let radii = vec![0.0; motions.len()];
        let mut env = Environment::from_parts(goal, motions, radii);
        env.solid_poses = solids.iter().map(SpatialObstacle::pose).collect();
        env.solids = solids;
        env.update(0.0);
        env
    }
}
