//! The thesis' steepest-descent planner (Fig. 2.12, the listing's
//! DesiredTrajectory), for planar arms among obstacle points and spatial arms
//! among solid obstacles.
//!
//! Each step has the same state semantics as the pseudo-inverse planner
//! (Q-P9): advance `q_d` with the previous rate and acceleration; geometry at
//! the advanced `q_d`; the raw rate `u_n` of [`crate::steepest_descent_rate`]; the
//! Tustin filter `q̇_n = ((2 − a dt) q̇_{n−1} + a dt (u_n + u_{n−1}))/(2 + a dt)`
//! with the raw rate kept as persistent state (Q-S1), or `q̇_n = u_n` without
//! filter; `q̈_n = (q̇_n − q̇_{n−1})/dt`.

use manip_kinematics::{
    ArmModel, PlanarChain, PointForce, ProximityWorkspace, SpatialChain, SpatialObstacle, Vec2,
    Vec3, compute_spatial_link_clearances, distance_to_points, distance_to_solids,
    fill_link_clearances_to_points,
};

use crate::SelfCollision;
use crate::error::{PlanningError, check_finite, check_positive};
use crate::planar_descent::planar_steepest_descent_rate;
use crate::planner::check_arm_count;
use crate::profiles::tustin_lowpass;
use crate::spatial_scene::SpatialScene;
use crate::steepest_descent::{ObstacleTerms, ScheduledGoal, scheduled_rate, self_pair_weight};
use crate::{
    Environment, Planner, PlannerState, SteepestDescentGains, SteepestDescentOptions, StepReport,
};

/// What a step found, at the advanced configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteepestDescentReport {
    /// Distance from the end effector to the goal (m).
    pub goal_distance: f64,
    /// Smallest link clearance (m), `+∞` without obstacles.
    pub clearance: f64,
    /// The nearest link, `None` without obstacles.
    pub nearest_link: Option<usize>,
    /// The goal gain of the schedule, `sat(d_eg/d2)` (1 without schedule).
    pub goal_gain: f64,
    /// The obstacle gain of the schedule, `prox(d_eg, d1, d2)`.
    pub obstacle_gain: f64,
}

/// The steepest-descent planner for an arm of dimension `D`.
///
/// The planner borrows its arm and keeps every buffer a step needs, made
/// once in [`SteepestDescentPlanner::new`]: stepping allocates nothing.
///
/// # Examples
/// ```
/// use manip_kinematics::Vec2;
/// use manip_planning::{PlannerState, SteepestDescentGains, SteepestDescentOptions, SteepestDescentPlanner};
/// let arm = manip_models::thesis_8link();
/// let gains = SteepestDescentGains::THESIS_REFERENCE;
/// let mut planner = SteepestDescentPlanner::new(&arm, gains, SteepestDescentOptions::default(), 0.01)?;
/// let mut state = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
/// let (goal, obstacles) = (Vec2::new(0.545, 0.94), [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)]);
/// for _ in 0..600 {
///     planner.step_among_points(&mut state, &goal, &obstacles)?;
/// }
/// assert!(planner.report().goal_distance < 5e-3);
/// # Ok::<(), manip_planning::PlanningError>(())
/// ```
#[derive(Debug, Clone)]
pub struct SteepestDescentPlanner<'a, A: ArmModel<D>, const D: usize> {
    arm: &'a A,
    gains: SteepestDescentGains,
    options: SteepestDescentOptions,
    dt: f64,
    ws: A::Workspace,
    proximity: ProximityWorkspace<D>,
    raw: Vec<f64>,
    forces: Vec<PointForce<D>>,
    /// Scratch of the planar rate in relative angles: each link's obstacle
    /// force and moment.
    loads: Vec<(Vec2, f64)>,
    report: SteepestDescentReport,
    /// The links' capsule radii and the environment's solids (spatial arms).
    scene: SpatialScene,
    step_report: [StepReport; 1],
    /// The arm's own shapes (spatial arms, when given).
    self_collision: Option<SelfCollision>,
}

impl<'a, A: ArmModel<D>, const D: usize> SteepestDescentPlanner<'a, A, D> {
    /// A planner for `arm` with time step `dt` (s). Spatial links start as
    /// segments (capsules of radius 0); see
    /// [`SteepestDescentPlanner::with_link_radii`].
    ///
    /// # Errors
    /// Invalid gains or time step.
    pub fn new(
        arm: &'a A,
        gains: SteepestDescentGains,
        options: SteepestDescentOptions,
        dt: f64,
    ) -> Result<SteepestDescentPlanner<'a, A, D>, PlanningError> {
        gains.validate()?;
        check_positive("dt", dt)?;
        let n = arm.dof();
        Ok(SteepestDescentPlanner {
            ws: arm.new_workspace(),
            proximity: ProximityWorkspace::new(arm.link_count()),
            raw: vec![0.0; n],
            forces: Vec::with_capacity(arm.link_count() + 1),
            loads: vec![(Vec2::zeros(), 0.0); arm.link_count()],
            scene: SpatialScene::new(arm.link_count()),
            step_report: [StepReport::NONE],
            self_collision: None,
            arm,
            gains,
            options,
            dt,
            report: SteepestDescentReport {
                goal_distance: f64::NAN,
                clearance: f64::INFINITY,
                nearest_link: None,
                goal_gain: 1.0,
                obstacle_gain: 1.0,
            },
        })
    }

    /// The arm.
    pub fn arm(&self) -> &'a A {
        self.arm
    }

    /// The spatial links' capsule radii (m), one per link.
    pub fn link_radii(&self) -> &[f64] {
        &self.scene.link_radii
    }

    /// With links modelled as capsules of `radii` (m, one per link) in the
    /// steps that take an [`Environment`].
    ///
    /// # Errors
    /// A list of the wrong length, or a radius that is negative or not
    /// finite.
    pub fn with_link_radii(
        mut self,
        radii: &[f64],
    ) -> Result<SteepestDescentPlanner<'a, A, D>, PlanningError> {
        crate::planner::check_link_radii(self.arm.link_count(), radii)?;
        self.scene.link_radii.copy_from_slice(radii);
        Ok(self)
    }

    /// The common report of the last step, with the end effector's
    /// clearance `end_effector_clearance` (m).
    fn set_step_report(&mut self, end_effector_clearance: f64) -> &[StepReport] {
        let r = &self.report;
        self.step_report[0] = StepReport {
            goal_distance: r.goal_distance,
            clearance: r.clearance,
            end_effector_clearance,
            nearest_link: r.nearest_link,
            determinants: None,
        };
        &self.step_report
    }

    /// The gains.
    pub fn gains(&self) -> &SteepestDescentGains {
        &self.gains
    }

    /// The options.
    pub fn options(&self) -> &SteepestDescentOptions {
        &self.options
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The report of the last step.
    pub fn report(&self) -> &SteepestDescentReport {
        &self.report
    }

    /// The kinematics of the last step's advanced configuration.
    pub fn workspace(&self) -> &A::Workspace {
        &self.ws
    }

    /// The link clearances of the last step.
    pub fn proximity(&self) -> &ProximityWorkspace<D> {
        &self.proximity
    }

    /// Advances `state` and updates the kinematics (first half of a step).
    fn begin(&mut self, state: &mut PlannerState) -> Result<(), PlanningError> {
        state.validate(self.arm.dof())?;
        state.advance(self.dt);
        self.arm.update(&mut self.ws, &state.q)?;
        Ok(())
    }

    /// Filter and report (second half of a step), once the raw rate is in
    /// `self.raw` and the clearances in `self.proximity`; `goal` is the goal
    /// distance with the schedule there.
    fn finish(
        &mut self,
        state: &mut PlannerState,
        goal: ScheduledGoal,
        has_obstacles: bool,
    ) -> Result<(), PlanningError> {
        check_finite("raw rate", &self.raw)?;
        let (a, dt) = (self.gains.a, self.dt);
        let filter = self.options.use_filter.then_some(a);
        filter_and_set_rate(
            &mut state.dq,
            &mut state.ddq,
            &mut state.raw_rate,
            &self.raw,
            filter,
            dt,
        );
        self.report = SteepestDescentReport {
            goal_distance: goal.distance,
            clearance: self.proximity.min_distance(),
            nearest_link: if has_obstacles {
                Some(self.proximity.order()[0])
            } else {
                None
            },
            goal_gain: goal.goal_gain,
            obstacle_gain: goal.obstacle_gain,
        };
        Ok(())
    }
}

/// The end of a step, per entry: the new rate `q̇_n` (the Tustin filter of
/// bandwidth `a` from `q̇_{n−1}`, `u_n`, `u_{n−1}`, or `u_n` without filter),
/// then `q̈_n = (q̇_n − q̇_{n−1})/dt`, then `u_{n−1} ← u_n`. Separate slices,
/// so that the loop vectorises without overlap checks.
fn filter_and_set_rate(
    dq: &mut [f64],
    ddq: &mut [f64],
    raw_prev: &mut [f64],
    raw: &[f64],
    filter: Option<f64>,
    dt: f64,
) {
    let rates = dq.iter_mut().zip(ddq.iter_mut());
    for ((dq, ddq), (u_prev, u)) in rates.zip(raw_prev.iter_mut().zip(raw)) {
        let new = match filter {
            Some(a) => tustin_lowpass(*dq, *u, *u_prev, a, dt),
            None => *u,
        };
        *ddq = (new - *dq) / dt;
        *dq = new;
        *u_prev = *u;
    }
}

impl SteepestDescentPlanner<'_, PlanarChain, 2> {
    /// One step towards `goal` among obstacle points (positions at this
    /// step's time).
    ///
    /// # Errors
    /// A state of the wrong length or with non-finite entries, a non-finite
    /// goal or obstacle, or a non-finite rate.
    pub fn step_among_points(
        &mut self,
        state: &mut PlannerState,
        goal: &Vec2,
        obstacles: &[Vec2],
    ) -> Result<&SteepestDescentReport, PlanningError> {
        check_finite("goal", goal.as_slice())?;
        for p in obstacles {
            check_finite("obstacle", p.as_slice())?;
        }
        self.begin(state)?;
        fill_link_clearances_to_points(self.arm, &self.ws, obstacles, &mut self.proximity);
        // The link order: before the rate where the rate needs the nearest
        // link, otherwise after it (only the report reads it), where it does
        // not hold up the sweep.
        let order_first = self.options.obstacle_terms == ObstacleTerms::NearestLink;
        if order_first {
            self.proximity.sort_links();
        }
        let goal = planar_steepest_descent_rate(
            self.arm,
            &self.ws,
            goal,
            &self.proximity,
            &self.gains,
            self.options,
            &mut self.raw,
            &mut self.loads,
        );
        if !order_first {
            self.proximity.sort_links();
        }
        self.finish(state, goal, !obstacles.is_empty())?;
        Ok(&self.report)
    }
}

impl SteepestDescentPlanner<'_, SpatialChain, 3> {
    /// With self-collision: each step measures the pairs of
    /// `self_collision`'s shapes nearer than its influence distance `d_i`
    /// and adds each pair's potential gradient to the rate, with the
    /// obstacle gain `k2` and the gain schedule of the obstacle terms: the
    /// weight of the obstacle potential less its value at `d_i`
    /// (`k2 (1/d − 1/d_i)` for the code potential), so a pair's push fades
    /// out as it leaves `d_i`.
    #[must_use]
    pub fn with_self_collision(mut self, self_collision: SelfCollision) -> Self {
        let extra = 2 * self_collision.capacity();
        self.forces.reserve(extra);
        self.self_collision = Some(self_collision);
        self
    }

    /// The self-collision model and the pairs it measured at the last step.
    pub fn self_collision(&self) -> Option<&SelfCollision> {
        self.self_collision.as_ref()
    }

    /// One step of a spatial arm towards `goal` among solid obstacles, its
    /// links modelled as capsules of `link_radii` (m).
    ///
    /// # Errors
    /// As the planar step; a radii list of the wrong length.
    pub fn step_among_solids(
        &mut self,
        state: &mut PlannerState,
        goal: &Vec3,
        obstacles: &[SpatialObstacle],
        link_radii: &[f64],
    ) -> Result<&SteepestDescentReport, PlanningError> {
        check_finite("goal", goal.as_slice())?;
        crate::error::check_length("link_radii", link_radii, self.arm.link_count())?;
        self.begin(state)?;
        compute_spatial_link_clearances(
            self.arm,
            &self.ws,
            link_radii,
            obstacles,
            &mut self.proximity,
        );
        if let Some(sc) = self.self_collision.as_mut() {
            sc.measure(self.arm, &self.ws)?;
        }
        let (k2, potential) = (self.gains.k2, self.options.obstacle_potential);
        let self_collision = self.self_collision.as_ref();
        let goal = scheduled_rate(
            self.arm,
            &self.ws,
            goal,
            &self.proximity,
            &self.gains,
            self.options,
            &mut self.raw,
            &mut self.forces,
            &mut |obstacle_gain, forces| {
                if let Some(sc) = self_collision {
                    let influence = sc.influence();
                    let weight = |d| self_pair_weight(d, influence, obstacle_gain, k2, potential);
                    sc.push_forces(weight, forces);
                }
            },
        );
        self.finish(state, goal, !obstacles.is_empty())?;
        Ok(&self.report)
    }
}

impl Planner<2> for SteepestDescentPlanner<'_, PlanarChain, 2> {
    fn dof(&self, arm: usize) -> usize {
        assert!(arm == 0, "arm {arm} of a single-arm planner");
        self.arm.dof()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn step(
        &mut self,
        environments: &[Environment<2>],
        states: &mut [PlannerState],
    ) -> Result<&[StepReport], PlanningError> {
        check_arm_count(1, environments, states)?;
        let env = &environments[0];
        self.step_among_points(&mut states[0], &env.goal(), env.obstacles())?;
        let tip = self.arm.tip_position(&self.ws);
        let ee = distance_to_points(&tip, env.obstacles()).distance;
        Ok(self.set_step_report(ee))
    }

    fn reports(&self) -> &[StepReport] {
        &self.step_report
    }
}

impl Planner<3> for SteepestDescentPlanner<'_, SpatialChain, 3> {
    fn dof(&self, arm: usize) -> usize {
        assert!(arm == 0, "arm {arm} of a single-arm planner");
        self.arm.dof()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn step(
        &mut self,
        environments: &[Environment<3>],
        states: &mut [PlannerState],
    ) -> Result<&[StepReport], PlanningError> {
        check_arm_count(1, environments, states)?;
        let env = &environments[0];
        // The scene is moved out for the step, which borrows the planner.
        let mut scene = std::mem::take(&mut self.scene);
        let result = scene.update(env).and_then(|()| {
            let (solids, radii) = (scene.solids(env), &scene.link_radii);
            self.step_among_solids(&mut states[0], &env.goal(), solids, radii)
                .map(|_| ())
        });
        let tip = self.arm.tip_position(&self.ws);
        let ee = distance_to_solids(&tip, scene.solids(env)).distance;
        self.scene = scene;
        result?;
        Ok(self.set_step_report(ee))
    }

    fn reports(&self) -> &[StepReport] {
        &self.step_report
    }
}
