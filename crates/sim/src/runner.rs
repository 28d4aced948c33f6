//! Running a scenario: environment → planner → recorder.

use std::time::Instant;

use manip_kinematics::{ArmModel, SpatialChain};
use manip_planning::{
    DualArmPlanner, Environment, Planner, PlannerState, PseudoInversePlanner,
    SteepestDescentPlanner, StepReport, TaskResolver,
};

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
        let dets = matches!(
            &setup.planner,
            PlannerChoice::PseudoInverse(_, options) if options.resolver == TaskResolver::PseudoInverse
        );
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

    fn record(&mut self, arm: &ScenarioArm, t: f64, state: &PlannerState, report: &StepReport) {
        self.progress.advance(1);
        let v = &mut self.trajectory.values;
        v.push(t);
        v.extend_from_slice(&state.q);
        v.extend_from_slice(&state.dq);
        v.extend_from_slice(&state.ddq);
        v.extend_from_slice(&[
            report.goal_distance,
            report.clearance,
            report.end_effector_clearance,
            report.nearest_link.map_or(-1.0, |l| l as f64),
        ]);
        if let (true, Some(d)) = (self.dets, report.determinants) {
            v.extend_from_slice(&d);
        }
        self.min_goal = self.min_goal.min(report.goal_distance);
        self.min_clearance = self.min_clearance.min(report.clearance);
        self.max_rate = state.dq.iter().fold(self.max_rate, |m, x| m.max(x.abs()));
        self.max_violation = self.max_violation.max(limit_violation(arm, &state.q));
        self.last_goal = report.goal_distance;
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

/// What arm `setup` sees: its goal and obstacles (points, or balls for a
/// spatial arm), moving linearly.
fn environment<const D: usize>(setup: &ArmSetup) -> Result<Environment<D>, ScenarioError> {
    let balls = setup
        .obstacles
        .iter()
        .map(|o| (o.motion::<D>(), o.radius))
        .collect();
    Environment::with_balls(setup.goal.motion::<D>(), balls)
        .map_err(|e| ScenarioError::invalid("obstacles", e.to_string()))
}

/// The capsule radii of a spatial arm's links.
fn link_radii(arm: &SpatialChain, radius: f64) -> Vec<f64> {
    vec![radius; arm.link_count()]
}

/// Steps `planner` through the scenario's time and records every arm: the
/// one loop every run goes through.
fn drive<const D: usize>(
    name: &str,
    planner: &mut dyn Planner<D>,
    setups: &[&ArmSetup],
    progress: &Progress<'_>,
) -> Result<Vec<ArmRun>, ScenarioError> {
    let start = Instant::now();
    let mut environments = setups
        .iter()
        .map(|s| environment::<D>(s))
        .collect::<Result<Vec<_>, _>>()?;
    let mut states: Vec<PlannerState> = setups.iter().map(|s| s.initial.clone()).collect();
    let mut recorders: Vec<Recorder<'_>> =
        setups.iter().map(|s| Recorder::new(s, progress)).collect();
    let (dt, steps) = (setups[0].dt, setups[0].steps);
    for n in 0..steps {
        let t = n as f64 * dt;
        for env in &mut environments {
            env.update(t);
        }
        let reports = planner
            .step(&environments, &mut states)
            .map_err(run_error(n))?;
        for (k, report) in reports.iter().enumerate() {
            recorders[k].record(&setups[k].arm, t, &states[k], report);
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    Ok(recorders
        .into_iter()
        .map(|r| r.finish(name, steps, seconds))
        .collect())
}

fn run_single(
    name: &str,
    setup: &ArmSetup,
    progress: &Progress<'_>,
) -> Result<ArmRun, ScenarioError> {
    let dt = setup.dt;
    let setups = [setup];
    let mut runs = match (&setup.arm, &setup.planner) {
        (ScenarioArm::Planar(arm), PlannerChoice::PseudoInverse(gains, options)) => {
            let mut planner = PseudoInversePlanner::new(arm, *gains, options.clone(), dt)
                .map_err(run_error(0))?;
            drive::<2>(name, &mut planner, &setups, progress)?
        }
        (ScenarioArm::Planar(arm), PlannerChoice::SteepestDescent(gains, options)) => {
            let mut planner =
                SteepestDescentPlanner::new(arm, *gains, *options, dt).map_err(run_error(0))?;
            drive::<2>(name, &mut planner, &setups, progress)?
        }
        (ScenarioArm::Spatial(arm, radius), PlannerChoice::PseudoInverse(gains, options)) => {
            let mut planner = PseudoInversePlanner::new(arm, *gains, options.clone(), dt)
                .and_then(|p| p.with_link_radii(&link_radii(arm, *radius)))
                .map_err(run_error(0))?;
            drive::<3>(name, &mut planner, &setups, progress)?
        }
        (ScenarioArm::Spatial(arm, radius), PlannerChoice::SteepestDescent(gains, options)) => {
            let mut planner = SteepestDescentPlanner::new(arm, *gains, *options, dt)
                .and_then(|p| p.with_link_radii(&link_radii(arm, *radius)))
                .map_err(run_error(0))?;
            drive::<3>(name, &mut planner, &setups, progress)?
        }
    };
    Ok(runs.remove(0))
}

fn run_dual(scenario: &Scenario, progress: &Progress<'_>) -> Result<Vec<ArmRun>, ScenarioError> {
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
            PseudoInversePlanner::new(arm, *gains, options.clone(), setup.dt)
                .map_err(run_error(0))?,
        );
    }
    let pair: [PseudoInversePlanner<'_>; 2] = planners
        .try_into()
        .map_err(|_| ScenarioError::invalid("arms", "a dual-arm scenario has exactly 2 arms"))?;
    let mut dual = DualArmPlanner::new(pair, scenario.points_per_link).map_err(run_error(0))?;
    let setups: Vec<&ArmSetup> = scenario.arms.iter().collect();
    drive::<2>(&scenario.name, &mut dual, &setups, progress)
}
