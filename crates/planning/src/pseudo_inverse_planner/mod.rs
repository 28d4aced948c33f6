//! The thesis' pseudo-inverse planner (section 2.2 and its listing's
//! DesiredTrajectory), for planar arms among obstacle points, and for
//! spatial arms among solid obstacles.
//!
//! Each step (Q-P9): advance `q_d` with the previous rate and acceleration;
//! evaluate the geometry at the advanced `q_d` (link clearances, goal
//! distance, end-effector clearance); resolve three priority levels — the
//! end-effector velocity (GetVe), avoidance at the nearest point of the
//! nearest link (GetV0 with `k3`) and of the second-nearest link (`k4`) —
//! into the new rate; difference it into the acceleration.

use manip_kinematics::{ArmModel, PlanarChain, PointClearance, ProximityWorkspace, VecD};

mod steps;

use crate::self_collision::SelfCollision;
use crate::spatial_scene::SpatialScene;

use crate::error::{PlanningError, check_finite, check_positive};
use crate::{
    AvoidanceTask, EndEffectorAvoidance, EndEffectorTask, Environment, PlannerState,
    PseudoInverseGains, PseudoInverseOptions, StepReport, Task, TaskPriority, TaskPrioritySettings,
    TaskResolver, TaskRows,
};

/// What a step found, at the advanced configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PseudoInverseReport<const D: usize = 2> {
    /// Distance from the end effector to the goal `d_eg` (m).
    pub goal_distance: f64,
    /// Smallest link clearance `d_co` (m), `+∞` without obstacles.
    pub clearance: f64,
    /// End-effector clearance `d_eo` per the obstacle model (m).
    pub ee_clearance: f64,
    /// The nearest link (`iam[0]`), `None` without obstacles.
    pub nearest_link: Option<usize>,
    /// `|det(C_i C_iᵀ)|` of the three tasks (0 for a skipped task, Q-P10).
    pub dets: [f64; 3],
    /// Whether each task contributed (closed form above its threshold).
    pub active: [bool; 3],
    /// How many tasks were resolved (1–3).
    pub task_count: usize,
    /// The end effector (m).
    pub tip: VecD<D>,
}

/// The thesis' three-task pseudo-inverse planner, for planar arms among
/// obstacle points and spatial arms among solid obstacles.
///
/// The planner borrows its arm and keeps every buffer a step needs, made
/// once in [`PseudoInversePlanner::new`]: stepping allocates nothing. Its
/// tasks are resolved by the pseudo-inverse recursion or, with
/// [`TaskResolver::Qp`] in the options, by one QP per level under the arm's
/// limits.
///
/// # Examples
/// ```
/// use manip_kinematics::Vec2;
/// use manip_planning::{PlannerState, PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner};
/// let arm = manip_models::thesis_8link();
/// let gains = PseudoInverseGains::THESIS_REFERENCE;
/// let mut planner = PseudoInversePlanner::new(&arm, gains, PseudoInverseOptions::default(), 0.01)?;
/// let mut state = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
/// let goal = Vec2::new(0.545, 0.94);
/// let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
/// for _ in 0..600 {
///     planner.step_among_points(&mut state, &goal, &obstacles)?;
/// }
/// assert!(planner.report().goal_distance < 1e-4);
/// # Ok::<(), manip_planning::PlanningError>(())
/// ```
///
/// The same planner runs spatial arms ([`PseudoInversePlanner<SpatialChain, 3>`]):
/// links are capsules, obstacles solids, every task has three position rows.
/// Through the [`crate::Planner`] trait it takes the goal and obstacles from an
/// [`Environment`].
#[derive(Debug, Clone)]
pub struct PseudoInversePlanner<'a, A: ArmModel<D> = PlanarChain, const D: usize = 2> {
    arm: &'a A,
    gains: PseudoInverseGains,
    options: PseudoInverseOptions,
    dt: f64,
    ws: A::Workspace,
    proximity: ProximityWorkspace<D>,
    solver: TaskPriority,
    tasks: [TaskRows; 3],
    ee: PointClearance<D>,
    report: PseudoInverseReport<D>,
    /// The links' capsule radii and the environment's solids (spatial arms).
    scene: SpatialScene,
    step_report: [StepReport; 1],
    /// The arm's own shapes (spatial arms, when given).
    self_collision: Option<SelfCollision>,
    #[cfg(feature = "qp")]
    qp: Option<Box<crate::qp_planner::QpBackend>>,
}

/// What fills an avoidance task of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum AvoidanceSlot {
    /// The task of the link of this rank by clearance.
    Link(usize),
    /// Rows the step has written already (a self-collision pair).
    Written,
}

impl<'a, A: ArmModel<D>, const D: usize> PseudoInversePlanner<'a, A, D> {
    /// A planner for `arm` with time step `dt` (s). Spatial links start as
    /// segments (capsules of radius 0); see
    /// [`PseudoInversePlanner::with_link_radii`].
    ///
    /// # Errors
    /// Invalid gains, options or time step; with the QP resolver, clarabel
    /// refusing the problem structure.
    pub fn new(
        arm: &'a A,
        gains: PseudoInverseGains,
        options: PseudoInverseOptions,
        dt: f64,
    ) -> Result<PseudoInversePlanner<'a, A, D>, PlanningError> {
        gains.validate()?;
        check_positive("dt", dt)?;
        let n = arm.dof();
        let settings = TaskPrioritySettings {
            null_update: options.null_update,
            inverse: options.inverse,
            // The planner reports determinants and activity only.
            singular_values: false,
            ..TaskPrioritySettings::default()
        };
        let solver = TaskPriority::new(n, &[D, D, D], settings)?;
        #[cfg(feature = "qp")]
        let qp = match &options.resolver {
            TaskResolver::PseudoInverse => None,
            TaskResolver::Qp(qp) => Some(Box::new(crate::qp_planner::QpBackend::new(
                qp.clone(),
                D,
                n,
                arm.link_count(),
                0,
            )?)),
        };
        Ok(PseudoInversePlanner {
            ws: arm.new_workspace(),
            proximity: ProximityWorkspace::new(arm.link_count()),
            tasks: [
                TaskRows::new(D, n),
                TaskRows::new(D, n),
                TaskRows::new(D, n),
            ],
            scene: SpatialScene::new(arm.link_count()),
            arm,
            gains,
            options,
            dt,
            solver,
            ee: PointClearance::none(),
            step_report: [StepReport::NONE],
            self_collision: None,
            #[cfg(feature = "qp")]
            qp,
            report: PseudoInverseReport {
                goal_distance: f64::NAN,
                clearance: f64::INFINITY,
                ee_clearance: f64::INFINITY,
                nearest_link: None,
                dets: [0.0; 3],
                active: [false; 3],
                task_count: 0,
                tip: VecD::<D>::zeros(),
            },
        })
    }

    /// The QP resolver's report of the last step (which limit rows had to
    /// be relaxed), when the planner resolves by QP.
    #[cfg(feature = "qp")]
    pub fn qp_report(&self) -> Option<&crate::QpReport> {
        self.qp.as_ref().map(|b| b.report())
    }

    /// The limit rows of the last step, when the planner resolves by QP.
    #[cfg(feature = "qp")]
    pub fn qp_limits(&self) -> Option<&crate::LimitRows> {
        self.qp.as_ref().map(|b| b.limits())
    }

    /// Obstacle velocities (m/s, `D` values per obstacle in order) for the
    /// QP's velocity dampers, for the steps that take obstacles directly
    /// (`step_among_*`; a [`crate::Planner::step`] takes them from the
    /// environment's motions); zero when never set. Only the QP uses them.
    #[cfg(feature = "qp")]
    pub fn set_obstacle_velocities(&mut self, velocities: &[f64]) {
        if let Some(b) = self.qp.as_mut() {
            b.set_obstacle_velocities(velocities);
        }
    }

    /// Copies the obstacle velocities of `env` into the QP's dampers.
    #[cfg(feature = "qp")]
    fn take_obstacle_velocities(&mut self, env: &Environment<D>) {
        if let Some(b) = self.qp.as_mut() {
            b.set_obstacle_motions(env.obstacle_motions());
        }
    }

    #[cfg(not(feature = "qp"))]
    #[allow(clippy::unused_self)]
    fn take_obstacle_velocities(&mut self, _env: &Environment<D>) {}

    /// The arm.
    pub fn arm(&self) -> &'a A {
        self.arm
    }

    /// The gains.
    pub fn gains(&self) -> &PseudoInverseGains {
        &self.gains
    }

    /// The options.
    pub fn options(&self) -> &PseudoInverseOptions {
        &self.options
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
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
    ) -> Result<PseudoInversePlanner<'a, A, D>, PlanningError> {
        crate::planner::check_link_radii(self.arm.link_count(), radii)?;
        self.scene.link_radii.copy_from_slice(radii);
        Ok(self)
    }

    /// With a QP resolution: resolves the first `count` tasks under the
    /// limits, sets the new rate and returns `true`; otherwise `false`.
    #[cfg(feature = "qp")]
    fn resolve_by_qp(
        &mut self,
        state: &mut PlannerState,
        have_obstacles: bool,
        count: usize,
    ) -> Result<bool, PlanningError> {
        let Some(backend) = self.qp.as_mut() else {
            return Ok(false);
        };
        let no_rows = nalgebra::DMatrix::zeros(0, 0);
        let self_rows = self
            .self_collision
            .as_ref()
            .map_or((&no_rows, &[][..]), SelfCollision::damper_rows);
        let qdot = backend.solve(
            self.arm,
            &self.ws,
            &state.q,
            &state.dq,
            self.dt,
            &self.proximity,
            have_obstacles,
            &self.tasks[..count],
            self_rows,
        )?;
        check_finite("dq", qdot)?;
        state.set_rate(qdot, self.dt);
        Ok(true)
    }

    /// Without the `qp` feature there is no QP resolution.
    #[cfg(not(feature = "qp"))]
    #[allow(clippy::unused_self, clippy::unnecessary_wraps)]
    fn resolve_by_qp(
        &mut self,
        _state: &mut PlannerState,
        _have_obstacles: bool,
        _count: usize,
    ) -> Result<bool, PlanningError> {
        Ok(false)
    }

    /// The half of a step after the geometry: the three tasks at the advanced
    /// configuration, their resolution, the new rate and the report.
    /// The avoidance tasks of a step without self-collision: the nearest
    /// and second-nearest links (Q-P10: none without obstacles, no second
    /// one on a one-link arm).
    fn link_slots(&self, have_obstacles: bool) -> ([AvoidanceSlot; 2], usize) {
        let count = if have_obstacles {
            self.arm.link_count().min(2)
        } else {
            0
        };
        ([AvoidanceSlot::Link(0), AvoidanceSlot::Link(1)], count)
    }

    fn resolve(
        &mut self,
        state: &mut PlannerState,
        goal: &VecD<D>,
        have_obstacles: bool,
        slots: ([AvoidanceSlot; 2], usize),
    ) -> Result<&PseudoInverseReport<D>, PlanningError> {
        let tip = self.arm.tip_position(&self.ws);
        let g = self.gains;
        let end_effector = EndEffectorTask {
            goal: *goal,
            k1: g.k1,
            goal_law: self.options.goal_law,
            avoidance: Some(EndEffectorAvoidance {
                to_obstacle: self.ee.to_obstacle,
                distance: self.ee.distance,
                k2: g.k2,
                dta: g.dta,
                dug: g.dug,
                law: self.options.ee_avoid_law,
            }),
        };
        end_effector.write(self.arm, &self.ws, &state.q, &mut self.tasks[0]);
        let (slots, avoidance) = slots;
        let mut count = 1;
        for (slot, vmax) in slots.iter().zip([g.k3, g.k4]).take(avoidance) {
            if let AvoidanceSlot::Link(rank) = *slot {
                let task = AvoidanceTask {
                    clearance: *self.proximity.nearest(rank),
                    vmax,
                    dta: g.dta,
                    dug: g.dug,
                };
                task.write(self.arm, &self.ws, &state.q, &mut self.tasks[count]);
            }
            count += 1;
        }
        let mut dets = [0.0; 3];
        let mut active = [false; 3];
        if self.resolve_by_qp(state, have_obstacles, count)? {
            active[..count].fill(true);
        } else {
            let qdot = self.solver.solve(&self.tasks[..count]);
            check_finite("dq", qdot)?;
            state.set_rate(qdot, self.dt);
            for (i, r) in self.solver.reports().enumerate() {
                dets[i] = r.inverse.det;
                active[i] = r.inverse.active;
            }
        }
        self.report = PseudoInverseReport {
            goal_distance: (goal - tip).norm(),
            clearance: self.proximity.min_distance(),
            ee_clearance: self.ee.distance,
            nearest_link: if have_obstacles {
                Some(self.proximity.order()[0])
            } else {
                None
            },
            dets,
            active,
            task_count: count,
            tip,
        };
        Ok(&self.report)
    }

    /// The report of the last step.
    pub fn report(&self) -> &PseudoInverseReport<D> {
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

    /// The end-effector clearance of the last step.
    pub fn end_effector_clearance(&self) -> &PointClearance<D> {
        &self.ee
    }

    /// The task rows of the last step (level `i`, 0-based).
    pub fn task(&self, i: usize) -> &TaskRows {
        &self.tasks[i]
    }

    /// The resolver, with the per-level reports and task matrices of the last
    /// step.
    pub fn solver(&self) -> &TaskPriority {
        &self.solver
    }

    /// The last step's report in the form every planner gives
    /// ([`crate::Planner::reports`]).
    pub(crate) fn common_report(&self) -> StepReport {
        let r = &self.report;
        StepReport {
            goal_distance: r.goal_distance,
            clearance: r.clearance,
            end_effector_clearance: r.ee_clearance,
            nearest_link: r.nearest_link,
            determinants: matches!(self.options.resolver, TaskResolver::PseudoInverse)
                .then_some(r.dets),
        }
    }

    /// Stores and returns [`PseudoInversePlanner::common_report`].
    fn set_step_report(&mut self) -> &[StepReport] {
        self.step_report[0] = self.common_report();
        &self.step_report
    }
}
