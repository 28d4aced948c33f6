//! Running a scenario: environment → planner → recorder.

use std::time::Instant;

use manip_kinematics::{
    ArmModel, SpatialObstacle, Vec2, Vec3, distance_to_points, distance_to_solids,
};
use manip_planning::{DualArmPlanner, PseudoInversePlanner, SteepestDescentPlanner};

use crate::error::ScenarioError;
use crate::scenario::{ArmSetup, PlannerChoice, Scenario, ScenarioArm, limit_violation};

/// The recorded trajectory of one arm: one row per planner step.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Column names (SCENARIO-FORMAT.md).
    pub columns: Vec<String>,
    /// Row-major values; `nearest_link` is −1 without obstacles.
    pub values: Vec<f64>,
    /// Number of coordinates.
    pub dof: usize,
}

impl Trajectory {
    fn new(dof: usize, dets: bool, steps: usize) -> Trajectory {
        let mut columns = vec!["t".to_owned()];
        for prefix in ["q", "dq", "ddq"] {
            columns.extend((0..dof).map(|i| format!("{prefix}{i}")));
        }
        columns.extend(
            ["goal_distance", "clearance", "ee_clearance", "nearest_link"].map(str::to_owned),
        );
        if dets {
            columns.extend(["det1", "det2", "det3"].map(str::to_owned));
        }
        let width = columns.len();
        Trajectory {
            columns,
            values: Vec::with_capacity(width * steps),
            dof,
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.values.len() / self.columns.len()
    }

    /// Row `r`.
    pub fn row(&self, r: usize) -> &[f64] {
        let w = self.columns.len();
        &self.values[r * w..(r + 1) * w]
    }

    /// The values of the column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.columns.iter().position(|x| x == name)?;
        Some((0..self.rows()).map(|r| self.row(r)[c]).collect())
    }
}

/// The summary of one arm's run (SCENARIO-FORMAT.md `summary.json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Planner steps.
    pub steps: usize,
    /// Goal distance after the last step (m).
    pub final_goal_distance: f64,
    /// Smallest goal distance over the run (m).
    pub min_goal_distance: f64,
    /// Smallest link clearance over the run (m); `null` without obstacles.
    pub min_clearance: f64,
    /// Largest |q̇| over joints and steps (rad/s).
    pub max_joint_rate: f64,
    /// Largest excursion beyond the position limits (rad); 0 without limits.
    pub max_limit_violation: f64,
    /// Final goal distance below 1 cm.
    pub reached: bool,
    /// A clearance reached 0.
    pub collided: bool,
    /// Wall-clock time of the run (s).
    pub wall_seconds: f64,
}

/// One arm's recording.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmRun {
    /// The trajectory.
    pub trajectory: Trajectory,
    /// Its summary.
    pub summary: Summary,
}

/// What a tracking run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingRun {
    /// Every control step.
    pub record: manip_control::TrackingRecord,
    /// Error statistics.
    pub summary: manip_control::TrackingSummary,
    /// Control steps.
    pub steps: usize,
    /// Wall-clock time (s).
    pub wall_seconds: f64,
}

/// What a run produced: one recording per planned arm, and the tracking run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// Scenario name.
    pub scenario: String,
    /// One per arm (empty for tracking-only scenarios).
    pub arms: Vec<ArmRun>,
    /// The tracking run, if the scenario has one.
    pub tracking: Option<TrackingRun>,
}

/// Accumulates the summary while recording.
struct Recorder<'a> {
    progress: &'a Progress<'a>,
    /// Whether the trajectory has determinant columns.
    dets: bool,
    trajectory: Trajectory,
    min_goal: f64,
    min_clearance: f64,
    max_rate: f64,
    max_violation: f64,
    last_goal: f64,
}

impl<'a> Recorder<'a> {
    fn new(setup: &ArmSetup, progress: &'a Progress<'a>) -> Recorder<'a> {
        let dets = matches!(setup.planner, PlannerChoice::PseudoInverse(..));
        Recorder {
            progress,
            dets,
            trajectory: Trajectory::new(setup.arm.dof(), dets, setup.steps),
            min_goal: f64::INFINITY,
            min_clearance: f64::INFINITY,
            max_rate: 0.0,
            max_violation: 0.0,
            last_goal: f64::NAN,
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn record(
        &mut self,
        arm: &ScenarioArm,
        t: f64,
        state: &manip_planning::PlannerState,
        goal_distance: f64,
        clearance: f64,
        ee_clearance: f64,
        nearest: Option<usize>,
        dets: Option<[f64; 3]>,
    ) {
        self.progress.advance(1);
        let v = &mut self.trajectory.values;
        v.push(t);
        v.extend_from_slice(&state.q);
        v.extend_from_slice(&state.dq);
        v.extend_from_slice(&state.ddq);
        v.extend_from_slice(&[
            goal_distance,
            clearance,
            ee_clearance,
            nearest.map_or(-1.0, |l| l as f64),
        ]);
        if let (true, Some(d)) = (self.dets, dets) {
            v.extend_from_slice(&d);
        }
        self.min_goal = self.min_goal.min(goal_distance);
        self.min_clearance = self.min_clearance.min(clearance);
        self.max_rate = state.dq.iter().fold(self.max_rate, |m, x| m.max(x.abs()));
        self.max_violation = self.max_violation.max(limit_violation(arm, &state.q));
        self.last_goal = goal_distance;
    }

    /// One step of the task-priority planner (pseudo-inverse or QP).
    fn record_task_priority<const D: usize>(
        &mut self,
        arm: &ScenarioArm,
        t: f64,
        state: &manip_planning::PlannerState,
        r: &manip_planning::PseudoInverseReport<D>,
    ) {
        self.record(
            arm,
            t,
            state,
            r.goal_distance,
            r.clearance,
            r.ee_clearance,
            r.nearest_link,
            Some(r.dets),
        );
    }

    fn finish(self, name: &str, steps: usize, seconds: f64) -> ArmRun {
        ArmRun {
            summary: Summary {
                scenario: name.to_owned(),
                steps,
                final_goal_distance: self.last_goal,
                min_goal_distance: self.min_goal,
                min_clearance: self.min_clearance,
                max_joint_rate: self.max_rate,
                max_limit_violation: self.max_violation,
                reached: self.last_goal < 0.01,
                collided: self.min_clearance <= 0.0,
                wall_seconds: seconds,
            },
            trajectory: self.trajectory,
        }
    }
}

fn run_error(step: usize) -> impl Fn(manip_planning::PlanningError) -> ScenarioError {
    move |e| ScenarioError::Run {
        step,
        message: e.to_string(),
    }
}

/// Counts the steps a run has done and reports them, now and then, to a
/// callback (the CLI's progress bar).
struct Progress<'a> {
    done: std::cell::Cell<u64>,
    report: &'a dyn Fn(u64, u64),
    total: u64,
}

impl Progress<'_> {
    fn advance(&self, steps: u64) {
        let done = self.done.get() + steps;
        self.done.set(done);
        // Every 1024 steps and at the end: the callback costs nothing then.
        if done % 1024 < steps || done == self.total {
            (self.report)(done, self.total);
        }
    }
}

/// The number of steps [`run`] takes for `scenario` (planner steps of every
/// arm, then control steps): the total a progress display counts to.
pub fn total_steps(scenario: &Scenario) -> u64 {
    let planning: usize = scenario.arms.iter().map(|a| a.steps).sum();
    let tracking = scenario.tracking.as_ref().map_or(0, |t| t.settings.steps);
    (planning + tracking) as u64
}

/// Runs a scenario.
///
/// # Errors
/// [`ScenarioError::Run`] if a planner step fails (non-finite rates).
pub fn run(scenario: &Scenario) -> Result<RunOutput, ScenarioError> {
    run_with_progress(scenario, &|_, _| {})
}

/// [`run`], calling `progress(done, total)` every 1024 steps and at the end
/// (`total` is [`total_steps`]; control steps are counted when the tracking
/// run ends).
///
/// # Errors
/// As [`run`].
pub fn run_with_progress(
    scenario: &Scenario,
    progress: &dyn Fn(u64, u64),
) -> Result<RunOutput, ScenarioError> {
    let counter = Progress {
        done: std::cell::Cell::new(0),
        report: progress,
        total: total_steps(scenario),
    };
    let arms = match scenario.arms.len() {
        0 => Vec::new(),
        2 => run_dual(scenario, &counter)?,
        _ => vec![run_single(&scenario.name, &scenario.arms[0], &counter)?],
    };
    let tracking = match &scenario.tracking {
        None => None,
        Some(setup) => {
            let start = Instant::now();
            let plan = arms.first().map(|a| (&a.trajectory, scenario.arms[0].dt));
            let (record, summary) = crate::tracking::run_tracking(setup, plan)?;
            counter.advance(setup.settings.steps as u64);
            Some(TrackingRun {
                record,
                summary,
                steps: setup.settings.steps,
                wall_seconds: start.elapsed().as_secs_f64(),
            })
        }
    };
    Ok(RunOutput {
        scenario: scenario.name.clone(),
        arms,
        tracking,
    })
}

/// The spatial obstacles of a scenario: balls of their radii at `t = 0`.
fn balls(points: &[crate::MovingPoint]) -> Result<Vec<SpatialObstacle>, ScenarioError> {
    points
        .iter()
        .map(|o| SpatialObstacle::ball(o.at::<3>(0.0), o.radius))
        .collect::<Result<_, _>>()
        .map_err(|e| ScenarioError::invalid("obstacles", e.to_string()))
}

/// Moves the balls to their centres at time `t` (step `step`).
fn move_balls(
    solids: &mut [SpatialObstacle],
    points: &[crate::MovingPoint],
    t: f64,
    step: usize,
) -> Result<(), ScenarioError> {
    for (s, m) in solids.iter_mut().zip(points) {
        let c: Vec3 = m.at::<3>(t);
        s.set_pose(&manip_kinematics::Pose3::from_parts(
            c.into(),
            Default::default(),
        ))
        .map_err(|e| ScenarioError::Run {
            step,
            message: e.to_string(),
        })?;
    }
    Ok(())
}

/// Planar positions of moving points at time `t`, into a preallocated buffer.
fn positions_at(points: &[crate::MovingPoint], t: f64, out: &mut [Vec2]) {
    for (o, m) in out.iter_mut().zip(points) {
        *o = m.at::<2>(t);
    }
}

/// The task-priority planner of a set-up: resolved by pseudo-inverse, or by
/// QP with the obstacles' velocities for its dampers.
fn task_planner<A: ArmModel<D>, const D: usize>(
    arm: A,
    gains: manip_planning::PseudoInverseGains,
    options: manip_planning::PseudoInverseOptions,
    setup: &ArmSetup,
) -> Result<PseudoInversePlanner<A, D>, ScenarioError> {
    let planner = PseudoInversePlanner::new(arm, gains, options, setup.dt).map_err(run_error(0))?;
    let PlannerChoice::Qp(_, _, qp) = &setup.planner else {
        return Ok(planner);
    };
    let mut planner = planner.with_qp(qp.clone()).map_err(run_error(0))?;
    let velocities: Vec<f64> = setup
        .obstacles
        .iter()
        .flat_map(|o| (0..D).map(|c| o.velocity.get(c).copied().unwrap_or(0.0)))
        .collect();
    planner.set_obstacle_velocities(&velocities);
    Ok(planner)
}

fn run_single(
    name: &str,
    setup: &ArmSetup,
    progress: &Progress<'_>,
) -> Result<ArmRun, ScenarioError> {
    let start = Instant::now();
    let mut recorder = Recorder::new(setup, progress);
    let mut state = setup.initial.clone();
    let dt = setup.dt;
    match (&setup.arm, &setup.planner) {
        (
            ScenarioArm::Planar(arm),
            PlannerChoice::PseudoInverse(gains, options) | PlannerChoice::Qp(gains, options, _),
        ) => {
            let mut planner = task_planner(arm.clone(), *gains, *options, setup)?;
            let mut obstacles = vec![Vec2::zeros(); setup.obstacles.len()];
            for n in 0..setup.steps {
                let t = n as f64 * dt;
                positions_at(&setup.obstacles, t, &mut obstacles);
                let r = *planner
                    .step(&mut state, &setup.goal.at::<2>(t), &obstacles)
                    .map_err(run_error(n))?;
                recorder.record_task_priority(&setup.arm, t, &state, &r);
            }
        }
        (ScenarioArm::Planar(arm), PlannerChoice::SteepestDescent(gains, options)) => {
            let mut planner = SteepestDescentPlanner::new(arm.clone(), *gains, *options, dt)
                .map_err(run_error(0))?;
            let mut obstacles = vec![Vec2::zeros(); setup.obstacles.len()];
            for n in 0..setup.steps {
                let t = n as f64 * dt;
                positions_at(&setup.obstacles, t, &mut obstacles);
                let r = *planner
                    .step(&mut state, &setup.goal.at::<2>(t), &obstacles)
                    .map_err(run_error(n))?;
                let tip = arm.tip_position(planner.workspace());
                let ee = distance_to_points(&tip, &obstacles).distance;
                recorder.record(
                    &setup.arm,
                    t,
                    &state,
                    r.goal_distance,
                    r.clearance,
                    ee,
                    r.nearest_link,
                    None,
                );
            }
        }
        (ScenarioArm::Spatial(arm, radius), PlannerChoice::SteepestDescent(gains, options)) => {
            let mut planner = SteepestDescentPlanner::new(arm.clone(), *gains, *options, dt)
                .map_err(run_error(0))?;
            let radii = vec![*radius; arm.link_count()];
            let mut solids = balls(&setup.obstacles)?;
            for n in 0..setup.steps {
                let t = n as f64 * dt;
                move_balls(&mut solids, &setup.obstacles, t, n)?;
                let r = *planner
                    .step(&mut state, &setup.goal.at::<3>(t), &solids, &radii)
                    .map_err(run_error(n))?;
                let tip = arm.tip_position(planner.workspace());
                let ee = distance_to_solids(&tip, &solids).distance;
                recorder.record(
                    &setup.arm,
                    t,
                    &state,
                    r.goal_distance,
                    r.clearance,
                    ee,
                    r.nearest_link,
                    None,
                );
            }
        }
        (
            ScenarioArm::Spatial(arm, radius),
            PlannerChoice::PseudoInverse(gains, options) | PlannerChoice::Qp(gains, options, _),
        ) => {
            let mut planner = task_planner(arm.clone(), *gains, *options, setup)?;
            let radii = vec![*radius; arm.link_count()];
            let mut solids = balls(&setup.obstacles)?;
            for n in 0..setup.steps {
                let t = n as f64 * dt;
                move_balls(&mut solids, &setup.obstacles, t, n)?;
                let r = *planner
                    .step(&mut state, &setup.goal.at::<3>(t), &solids, &radii)
                    .map_err(run_error(n))?;
                recorder.record_task_priority(&setup.arm, t, &state, &r);
            }
        }
    }
    Ok(recorder.finish(name, setup.steps, start.elapsed().as_secs_f64()))
}

fn run_dual(scenario: &Scenario, progress: &Progress<'_>) -> Result<Vec<ArmRun>, ScenarioError> {
    let start = Instant::now();
    let mut planners = Vec::new();
    for setup in &scenario.arms {
        let (ScenarioArm::Planar(arm), PlannerChoice::PseudoInverse(gains, options)) =
            (&setup.arm, &setup.planner)
        else {
            return Err(ScenarioError::Unsupported {
                key: "arms".into(),
                message: "dual-arm scenarios run two planar pseudo-inverse planners".into(),
            });
        };
        planners.push(
            PseudoInversePlanner::new(arm.clone(), *gains, *options, setup.dt)
                .map_err(run_error(0))?,
        );
    }
    let right = planners.pop().expect("two planners");
    let left = planners.pop().expect("two planners");
    let mut dual =
        DualArmPlanner::new([left, right], scenario.points_per_link).map_err(run_error(0))?;
    let mut states = [
        scenario.arms[0].initial.clone(),
        scenario.arms[1].initial.clone(),
    ];
    let mut recorders = [
        Recorder::new(&scenario.arms[0], progress),
        Recorder::new(&scenario.arms[1], progress),
    ];
    let mut extra = [
        vec![Vec2::zeros(); scenario.arms[0].obstacles.len()],
        vec![Vec2::zeros(); scenario.arms[1].obstacles.len()],
    ];
    let (dt, steps) = (scenario.arms[0].dt, scenario.arms[0].steps);
    for n in 0..steps {
        let t = n as f64 * dt;
        for (k, setup) in scenario.arms.iter().enumerate() {
            positions_at(&setup.obstacles, t, &mut extra[k]);
        }
        let goals = [
            scenario.arms[0].goal.at::<2>(t),
            scenario.arms[1].goal.at::<2>(t),
        ];
        let reports = dual
            .step(&mut states, [&goals[0], &goals[1]], [&extra[0], &extra[1]])
            .map_err(run_error(n))?;
        for k in 0..2 {
            let r = &reports[k];
            recorders[k].record(
                &scenario.arms[k].arm,
                t,
                &states[k],
                r.goal_distance,
                r.clearance,
                r.ee_clearance,
                r.nearest_link,
                Some(r.dets),
            );
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let [a, b] = recorders;
    Ok(vec![
        a.finish(&scenario.name, steps, seconds),
        b.finish(&scenario.name, steps, seconds),
    ])
}
