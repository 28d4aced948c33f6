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

use manip_kinematics::{
    ArmModel, PlanarChain, PointClearance, ProximityWorkspace, SpatialChain, SpatialObstacle, Vec2,
    Vec3, VecD, compute_link_clearances_to_points, compute_spatial_link_clearances,
    distance_to_points, distance_to_polyline, distance_to_solids,
};

use crate::error::{PlanningError, check_finite, check_non_negative, check_positive};
use crate::profiles::{EndEffectorAvoidLaw, GoalLaw};
use crate::{
    AvoidanceTask, EndEffectorAvoidance, EndEffectorTask, InverseMethod, NullSpaceUpdate,
    PlannerState, Task, TaskPriority, TaskPrioritySettings, TaskRows,
};

/// How the end effector sees the obstacle points (Q-D4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EndEffectorObstacleModel {
    /// The nearest isolated point.
    #[default]
    Points,
    /// The polyline joining the points in order (the listing).
    Polyline,
}

/// The two option presets of THESIS-NOTES.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preset {
    /// Reproduces the listing.
    ThesisCode,
    /// Fixes what contradicts the thesis' own equations (recommended).
    #[default]
    Corrected,
}

/// Options of the pseudo-inverse planner (THESIS-NOTES §4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PseudoInverseOptions {
    /// Q-P2.
    pub null_update: NullSpaceUpdate,
    /// Q-D4.
    pub ee_obstacle_model: EndEffectorObstacleModel,
    /// Q-P7.
    pub goal_law: GoalLaw,
    /// Q-P8.
    pub ee_avoid_law: EndEffectorAvoidLaw,
    /// Q-P3.
    pub inverse: InverseMethod,
}

impl PseudoInverseOptions {
    /// The options of a preset.
    pub fn preset(preset: Preset) -> PseudoInverseOptions {
        let (null_update, ee_obstacle_model) = match preset {
            Preset::ThesisCode => (NullSpaceUpdate::Code, EndEffectorObstacleModel::Polyline),
            Preset::Corrected => (NullSpaceUpdate::Eq, EndEffectorObstacleModel::Points),
        };
        PseudoInverseOptions {
            null_update,
            ee_obstacle_model,
            goal_law: GoalLaw::Sqrt,
            ee_avoid_law: EndEffectorAvoidLaw::Profile,
            inverse: InverseMethod::THESIS,
        }
    }
}

impl Default for PseudoInverseOptions {
    fn default() -> Self {
        PseudoInverseOptions::preset(Preset::Corrected)
    }
}

/// Gains and thresholds of the pseudo-inverse planner (no defaults, Q-G1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PseudoInverseGains {
    /// Goal gain (m^0.5/s for the sqrt law, 1/s for the linear one).
    pub k1: f64,
    /// End-effector avoidance gain (m/s; m³/s for the inverse-square law).
    pub k2: f64,
    /// Full speed of the nearest link's avoidance (m/s).
    pub k3: f64,
    /// Full speed of the second-nearest link's avoidance (m/s).
    pub k4: f64,
    /// Full-speed distance (m).
    pub dta: f64,
    /// Influence distance (m), `> dta`.
    pub dug: f64,
    /// Sphere of influence (m): accepted and unused, as in the listing (Q-P8).
    pub dsoi: f64,
}

impl PseudoInverseGains {
    /// The values of the thesis' 8-link reference scenario (THESIS-NOTES
    /// §11, the values of the reference cases): `k1 = 0.3 m^0.5/s`,
    /// `k2 = k3 = k4 = 0.2 m/s`, `dta = 0.08 m`, `dug = 0.25 m`,
    /// `dsoi = 0.4 m`. Not a default: the thesis gives no gains (Q-G1).
    pub const THESIS_REFERENCE: PseudoInverseGains = PseudoInverseGains {
        k1: 0.3,
        k2: 0.2,
        k3: 0.2,
        k4: 0.2,
        dta: 0.08,
        dug: 0.25,
        dsoi: 0.4,
    };

    /// Checks the values.
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] naming the bad value.
    pub fn validate(&self) -> Result<(), PlanningError> {
        check_non_negative("k1", self.k1)?;
        check_non_negative("k2", self.k2)?;
        check_non_negative("k3", self.k3)?;
        check_non_negative("k4", self.k4)?;
        check_non_negative("dta", self.dta)?;
        check_positive("dug", self.dug)?;
        if self.dug <= self.dta {
            return Err(PlanningError::InvalidSetting {
                name: "dug",
                value: self.dug,
                reason: "the influence distance dug must exceed dta",
            });
        }
        check_non_negative("dsoi", self.dsoi)
    }
}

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

/// The thesis' three-task pseudo-inverse planner for a planar arm.
///
/// # Examples
/// ```
/// use manip_kinematics::Vec2;
/// use manip_planning::{PlannerState, PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner};
/// let gains = PseudoInverseGains::THESIS_REFERENCE;
/// let mut planner = PseudoInversePlanner::new(manip_models::thesis_8link(), gains, PseudoInverseOptions::default(), 0.01)?;
/// let mut state = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
/// let goal = Vec2::new(0.545, 0.94);
/// let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
/// for _ in 0..600 {
///     planner.step(&mut state, &goal, &obstacles)?;
/// }
/// assert!(planner.report().goal_distance < 1e-4);
/// # Ok::<(), manip_planning::PlanningError>(())
/// ```
///
/// The same planner runs spatial arms ([`PseudoInversePlanner<SpatialChain, 3>`]):
/// links are capsules, obstacles solids, every task has three position rows.
#[derive(Debug, Clone)]
pub struct PseudoInversePlanner<A: ArmModel<D> = PlanarChain, const D: usize = 2> {
    arm: A,
    gains: PseudoInverseGains,
    options: PseudoInverseOptions,
    dt: f64,
    ws: A::Workspace,
    proximity: ProximityWorkspace<D>,
    solver: TaskPriority,
    tasks: [TaskRows; 3],
    ee: PointClearance<D>,
    report: PseudoInverseReport<D>,
    #[cfg(feature = "qp")]
    qp: Option<Box<crate::qp_planner::QpBackend>>,
}

impl<A: ArmModel<D>, const D: usize> PseudoInversePlanner<A, D> {
    /// A planner for `arm` with time step `dt` (s).
    ///
    /// # Errors
    /// Invalid gains, options or time step.
    pub fn new(
        arm: A,
        gains: PseudoInverseGains,
        options: PseudoInverseOptions,
        dt: f64,
    ) -> Result<PseudoInversePlanner<A, D>, PlanningError> {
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
        Ok(PseudoInversePlanner {
            ws: arm.new_workspace(),
            proximity: ProximityWorkspace::new(arm.link_count()),
            tasks: [
                TaskRows::new(D, n),
                TaskRows::new(D, n),
                TaskRows::new(D, n),
            ],
            arm,
            gains,
            options,
            dt,
            solver,
            ee: PointClearance::none(),
            #[cfg(feature = "qp")]
            qp: None,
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

    /// The same planner with its tasks resolved by the QP resolver (the
    /// scenario method `qp`): the levels of `options` (end-effector task,
    /// avoidance tasks) in priority order, under the arm's joint position
    /// and velocity limits and velocity dampers at every link's closest
    /// point. The determinants of the report are then 0.
    ///
    /// # Errors
    /// Invalid options; clarabel refusing the problem structure.
    #[cfg(feature = "qp")]
    pub fn with_qp(
        mut self,
        options: crate::QpOptions,
    ) -> Result<PseudoInversePlanner<A, D>, PlanningError> {
        let backend =
            crate::qp_planner::QpBackend::new(options, D, self.arm.dof(), self.arm.link_count())?;
        self.qp = Some(Box::new(backend));
        Ok(self)
    }

    /// The QP options, when the planner resolves by QP.
    #[cfg(feature = "qp")]
    pub fn qp_options(&self) -> Option<&crate::QpOptions> {
        self.qp.as_ref().map(|b| b.options())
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
    /// QP's velocity dampers; zero when never set. Only the QP uses them.
    #[cfg(feature = "qp")]
    pub fn set_obstacle_velocities(&mut self, velocities: &[f64]) {
        if let Some(b) = self.qp.as_mut() {
            b.set_obstacle_velocities(velocities);
        }
    }

    /// The arm.
    pub fn arm(&self) -> &A {
        &self.arm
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

    /// With a QP backend: resolves the first `count` tasks under the limits,
    /// sets the new rate and returns `true`; without one, `false`.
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
        let qdot = backend.solve(
            &self.arm,
            &self.ws,
            &state.q,
            &state.dq,
            self.dt,
            &self.proximity,
            have_obstacles,
            &self.tasks[..count],
        )?;
        check_finite("dq", qdot)?;
        state.set_rate(qdot, self.dt);
        Ok(true)
    }

    /// Without the `qp` feature there is no QP backend.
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
    fn resolve(
        &mut self,
        state: &mut PlannerState,
        goal: &VecD<D>,
        have_obstacles: bool,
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
        end_effector.write(&self.arm, &self.ws, &state.q, &mut self.tasks[0]);
        // Q-P10: no obstacles, no avoidance tasks; one link, no second one.
        let mut count = 1;
        if have_obstacles {
            for (rank, vmax) in [(0, g.k3), (1, g.k4)] {
                if rank < self.arm.link_count() {
                    let task = AvoidanceTask {
                        clearance: *self.proximity.nearest(rank),
                        vmax,
                        dta: g.dta,
                        dug: g.dug,
                    };
                    task.write(&self.arm, &self.ws, &state.q, &mut self.tasks[count]);
                    count += 1;
                }
            }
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
}

impl PseudoInversePlanner<PlanarChain, 2> {
    /// One planner step: advances `state` (Q-P9) towards `goal` among the
    /// obstacle points (positions at this step's time, Q-E1).
    ///
    /// # Errors
    /// A state of the wrong length or with non-finite entries, a non-finite
    /// goal or obstacle, or a non-finite rate produced by the step.
    pub fn step(
        &mut self,
        state: &mut PlannerState,
        goal: &Vec2,
        obstacles: &[Vec2],
    ) -> Result<&PseudoInverseReport, PlanningError> {
        state.validate(self.arm.dof())?;
        check_finite("goal", goal.as_slice())?;
        for p in obstacles {
            check_finite("obstacle", p.as_slice())?;
        }
        state.advance(self.dt);
        self.arm.update(&mut self.ws, &state.q)?;
        compute_link_clearances_to_points(&self.arm, &self.ws, obstacles, &mut self.proximity);
        let tip = self.arm.tip_position(&self.ws);
        self.ee = match self.options.ee_obstacle_model {
            EndEffectorObstacleModel::Points => distance_to_points(&tip, obstacles),
            EndEffectorObstacleModel::Polyline => distance_to_polyline(&tip, obstacles),
        };
        self.resolve(state, goal, !obstacles.is_empty())
    }
}

impl PseudoInversePlanner<SpatialChain, 3> {
    /// One step of a spatial arm towards `goal` among solid obstacles (poses
    /// at this step's time), its links modelled as capsules of `link_radii`
    /// (m). The end effector's clearance is its distance to the nearest solid
    /// (`ee_obstacle_model` does not apply).
    ///
    /// # Errors
    /// As the planar step; a radii list of the wrong length.
    pub fn step(
        &mut self,
        state: &mut PlannerState,
        goal: &Vec3,
        obstacles: &[SpatialObstacle],
        link_radii: &[f64],
    ) -> Result<&PseudoInverseReport<3>, PlanningError> {
        state.validate(self.arm.dof())?;
        check_finite("goal", goal.as_slice())?;
        crate::error::check_length("link_radii", link_radii, self.arm.link_count())?;
        state.advance(self.dt);
        self.arm.update(&mut self.ws, &state.q)?;
        compute_spatial_link_clearances(
            &self.arm,
            &self.ws,
            link_radii,
            obstacles,
            &mut self.proximity,
        );
        let tip = self.arm.tip_position(&self.ws);
        self.ee = distance_to_solids(&tip, obstacles);
        self.resolve(state, goal, !obstacles.is_empty())
    }
}
