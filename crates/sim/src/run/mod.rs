//! Running a scenario: environment → planner → recorder.

use std::path::Path;
use std::time::Instant;

mod plan_file;
mod recorder;
mod thinning;
mod tracking;
mod tracking_recorder;
mod trajectory;

use manip_kinematics::{ArmModel, SpatialChain};
use manip_planning::{
    DualArmPlanner, Environment, Planner, PlannerState, PseudoInversePlanner, SelfCollision,
    SteepestDescentPlanner, StepReport, TreePlanner,
};

use crate::error::{RunFailure, ScenarioError};
use crate::scenario::{ArmSetup, PlannerChoice, Scenario, ScenarioArm};
pub use recorder::{ArmRun, Summary};
use recorder::{Progress, Recorder};
pub use thinning::FIGURE_ROWS;
use tracking::PlanSource;
pub use trajectory::Trajectory;

/// What a tracking run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingRun {
    /// Every control step, or for a run streamed to its files
    /// ([`run_into`]) every `stride`-th step and the last.
    pub record: manip_control::TrackingRecord,
    /// Control steps between consecutive rows of `record` (1: every step).
    pub stride: usize,
    /// Error statistics.
    pub summary: manip_control::TrackingSummary,
    /// Control steps.
    pub steps: usize,
    /// Wall-clock time (s).
    pub wall_seconds: f64,
    /// Whether the controller had joint-torque limits (spatial arms).
    pub torque_limited: bool,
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

fn run_error(step: usize) -> impl Fn(manip_planning::PlanningError) -> ScenarioError {
    move |e| ScenarioError::Run {
        step,
        source: e.into(),
    }
}

/// The number of steps [`run`] takes for `scenario` (planner steps of every
/// arm, then control steps): the total a progress display counts to.
pub fn total_steps(scenario: &Scenario) -> u64 {
    let planning: usize = scenario.arms.iter().map(|a| a.steps).sum();
    let tracking = scenario.tracking.as_ref().map_or(0, |t| t.settings.steps);
    (planning + tracking) as u64
}

/// Runs a scenario, keeping every row in memory: for library callers and
/// runs of moderate length ([`run_into`] streams a run of any length to its
/// files).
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
    run_recording(scenario, None, progress)
}

/// Runs a scenario and writes its files into `dir` (created if needed) as
/// it goes: every row of `trajectory.csv` (`trajectory-arm0.csv`,
/// `trajectory-arm1.csv` for two arms) and `tracking.csv` is written when
/// it is produced, and `summary.json` at the end, the same text
/// [`write_run`](crate::write_run) writes for [`run`]'s output. A plan is
/// tracked by reading it back from its file, so memory stays flat however
/// many steps the scenario takes.
///
/// The returned run keeps at most [`FIGURE_ROWS`] rows per arm and of the
/// tracking run (every `stride`-th step and the last), for
/// [`figures`](crate::figures); its summaries cover every step.
///
/// # Errors
/// As [`run`], and [`ScenarioError::Io`] naming a file that could not be
/// written or read back. The files written until then stay in `dir`
/// (an [`OutputDir`](crate::OutputDir) discards them).
pub fn run_into(
    scenario: &Scenario,
    dir: &Path,
    progress: &dyn Fn(u64, u64),
) -> Result<RunOutput, ScenarioError> {
    std::fs::create_dir_all(dir).map_err(|e| ScenarioError::Io {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    let run = run_recording(scenario, Some(dir), progress)?;
    crate::output::write_summary(dir, &run)?;
    Ok(run)
}

/// The file name of arm `k`'s trajectory in a run of `arms` planned arms.
pub(crate) fn trajectory_file(k: usize, arms: usize) -> String {
    if arms == 1 {
        "trajectory.csv".to_owned()
    } else {
        format!("trajectory-arm{k}.csv")
    }
}

/// Runs a scenario, every row kept in memory (`dir` = `None`) or streamed
/// into `dir`.
fn run_recording(
    scenario: &Scenario,
    dir: Option<&Path>,
    progress: &dyn Fn(u64, u64),
) -> Result<RunOutput, ScenarioError> {
    let counter = Progress {
        done: std::cell::Cell::new(0),
        report: progress,
        total: total_steps(scenario),
    };
    let arms = match scenario.arms.len() {
        0 => Vec::new(),
        2 => run_dual(scenario, dir, &counter)?,
        _ => vec![run_single(
            &scenario.name,
            &scenario.arms[0],
            dir,
            &counter,
        )?],
    };
    let tracking = match &scenario.tracking {
        None => None,
        Some(setup) => {
            let start = Instant::now();
            let plan_file = dir.map(|d| d.join(trajectory_file(0, arms.len())));
            let plan = match (arms.first(), &plan_file) {
                (None, _) => None,
                (Some(a), None) => Some(PlanSource::Rows(&a.trajectory, scenario.arms[0].dt)),
                (Some(_), Some(path)) => Some(PlanSource::File(
                    path,
                    scenario.arms[0].dt,
                    scenario.arms[0].steps,
                )),
            };
            let file = dir.map(|d| d.join("tracking.csv"));
            let tracked = tracking::run_tracking(setup, plan, file.as_deref())?;
            counter.advance(setup.settings.steps as u64);
            Some(TrackingRun {
                record: tracked.record,
                stride: tracked.stride,
                summary: tracked.summary,
                steps: setup.settings.steps,
                wall_seconds: start.elapsed().as_secs_f64(),
                torque_limited: matches!(
                    &setup.arm,
                    crate::scenario::tracking::TrackingArm::Spatial(s) if s.torque_limits.is_some()
                ),
            })
        }
    };
    Ok(RunOutput {
        scenario: scenario.name.clone(),
        arms,
        tracking,
    })
}

fn start_failure(message: String) -> ScenarioError {
    ScenarioError::Run {
        step: 0,
        source: RunFailure::State(message),
    }
}

/// Every arm starts within its position limits, unless its scenario allows
/// otherwise.
fn check_start_within_limits(setups: &[&ArmSetup]) -> Result<(), ScenarioError> {
    for (k, setup) in setups.iter().enumerate() {
        if let (false, Some((joint, q, l))) = (
            setup.allow_outside_limits,
            setup.arm.outside_limits(&setup.initial.q),
        ) {
            return Err(start_failure(format!(
                "arm {k}: joint {joint} starts at {q} rad, outside its limits [{}, {}]; \
                 give [initial] allow_outside_limits = true to run from there",
                l.lower, l.upper
            )));
        }
    }
    Ok(())
}

/// No arm starts touching an obstacle (the first step's clearances, at the
/// start configuration for an arm at rest), unless its scenario allows it.
fn check_start_clear(setups: &[&ArmSetup], reports: &[StepReport]) -> Result<(), ScenarioError> {
    for (k, (setup, report)) in setups.iter().zip(reports).enumerate() {
        if !setup.allow_collision && report.clearance <= crate::scenario::COLLISION_TOLERANCE {
            let link = report
                .nearest_link
                .map_or(String::new(), |l| format!("link {l} "));
            return Err(start_failure(format!(
                "arm {k}: {link}starts touching an obstacle (clearance {:e} m); \
                 give [initial] allow_collision = true to run from there",
                report.clearance
            )));
        }
    }
    Ok(())
}

/// Stops a run whose state or geometry stopped being finite, naming the
/// step and the quantity (the planners refuse non-finite rates; this also
/// catches distances that overflowed).
fn check_finite_state(
    step: usize,
    states: &[PlannerState],
    reports: &[StepReport],
) -> Result<(), ScenarioError> {
    for (k, (state, report)) in states.iter().zip(reports).enumerate() {
        let quantities = [
            ("q", state.q.iter().all(|v| v.is_finite())),
            ("goal distance", report.goal_distance.is_finite()),
            ("clearance", !report.clearance.is_nan()),
            (
                "end-effector clearance",
                !report.end_effector_clearance.is_nan(),
            ),
        ];
        if let Some((what, _)) = quantities.iter().find(|(_, ok)| !ok) {
            return Err(ScenarioError::Run {
                step,
                source: RunFailure::State(format!("arm {k}: the {what} is not finite")),
            });
        }
    }
    Ok(())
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

/// What a spatial arm sees: balls, or solids of any shape when the
/// scenario has any besides balls, each moving with its point.
fn spatial_environment(setup: &ArmSetup) -> Result<Environment<3>, ScenarioError> {
    if setup
        .obstacles
        .iter()
        .all(|o| o.shape == crate::scenario::ObstacleShape::Ball)
    {
        return environment::<3>(setup);
    }
    let mut solids = Vec::with_capacity(setup.obstacles.len());
    for (i, o) in setup.obstacles.iter().enumerate() {
        let k = format!("obstacles[{i}]");
        let motion = o.motion::<3>();
        let solid = match o.solid(&k)? {
            Some(solid) => solid,
            None => manip_kinematics::SpatialObstacle::ball(motion.position, o.radius)
                .map_err(|e| ScenarioError::invalid(k, e.to_string()))?,
        };
        solids.push((motion, solid));
    }
    Ok(Environment::with_solids(setup.goal.motion::<3>(), solids))
}

/// A spatial planner's self-collision, when its arm has one.
fn self_collision(
    arm: &SpatialChain,
    setup: &ArmSetup,
) -> Result<Option<SelfCollision>, manip_planning::PlanningError> {
    setup
        .self_collision
        .as_ref()
        .map(|sc| SelfCollision::new(arm, sc.model.clone(), sc.influence))
        .transpose()
}

/// No arm starts in collision with itself, unless its scenario allows it.
fn check_start_off_itself(setups: &[&ArmSetup]) -> Result<(), ScenarioError> {
    for (k, setup) in setups.iter().enumerate() {
        if setup.allow_collision {
            continue;
        }
        let nearest = match (&setup.self_collision, &setup.arm) {
            (Some(sc), ScenarioArm::Spatial(chain, _)) => {
                recorder::nearest_self_pair(chain, &sc.model, &setup.initial.q)?
            }
            (_, ScenarioArm::Tree(arm, radius)) if setup.tree_self_influence.is_some() => {
                recorder::nearest_tree_pair(arm, *radius, &setup.initial.q)?
            }
            _ => None,
        };
        if let Some(pair) = nearest
            && pair.distance <= crate::scenario::COLLISION_TOLERANCE
        {
            return Err(start_failure(format!(
                "arm {k}: starts in collision with itself: `{}` and `{}` overlap by {:.4} m; \
                 give [initial] allow_collision = true to run from there",
                pair.first, pair.second, -pair.distance
            )));
        }
    }
    Ok(())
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
    mut environments: Vec<Environment<D>>,
    dir: Option<&Path>,
    progress: &Progress<'_>,
) -> Result<Vec<ArmRun>, ScenarioError> {
    let start = Instant::now();
    let mut states: Vec<PlannerState> = setups.iter().map(|s| s.initial.clone()).collect();
    let files: Vec<Option<std::path::PathBuf>> = (0..setups.len())
        .map(|k| dir.map(|d| d.join(trajectory_file(k, setups.len()))))
        .collect();
    let mut recorders = setups
        .iter()
        .zip(&files)
        .map(|(s, file)| Recorder::new(s, progress, file.as_deref()))
        .collect::<Result<Vec<_>, _>>()?;
    let (dt, steps) = (setups[0].dt, setups[0].steps);
    check_start_within_limits(setups)?;
    check_start_off_itself(setups)?;
    for n in 0..steps {
        let t = n as f64 * dt;
        for env in &mut environments {
            env.update(t);
        }
        let reports = planner
            .step(&environments, &mut states)
            .map_err(run_error(n))?;
        if n == 0 {
            check_start_clear(setups, reports)?;
        }
        check_finite_state(n, &states, reports)?;
        for (k, report) in reports.iter().enumerate() {
            recorders[k].record(&setups[k].arm, t, &states[k], report)?;
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    recorders
        .into_iter()
        .map(|r| r.finish(name, steps, seconds))
        .collect()
}

fn run_single(
    name: &str,
    setup: &ArmSetup,
    dir: Option<&Path>,
    progress: &Progress<'_>,
) -> Result<ArmRun, ScenarioError> {
    let dt = setup.dt;
    let setups = [setup];
    let mut runs = match (&setup.arm, &setup.planner) {
        (ScenarioArm::Planar(arm), PlannerChoice::PseudoInverse(gains, options)) => {
            let mut planner = PseudoInversePlanner::new(arm, *gains, options.clone(), dt)
                .map_err(run_error(0))?;
            let env = vec![environment::<2>(setup)?];
            drive::<2>(name, &mut planner, &setups, env, dir, progress)?
        }
        (ScenarioArm::Planar(arm), PlannerChoice::SteepestDescent(gains, options)) => {
            let mut planner =
                SteepestDescentPlanner::new(arm, *gains, *options, dt).map_err(run_error(0))?;
            let env = vec![environment::<2>(setup)?];
            drive::<2>(name, &mut planner, &setups, env, dir, progress)?
        }
        (ScenarioArm::Spatial(arm, radius), PlannerChoice::PseudoInverse(gains, options)) => {
            let mut planner = PseudoInversePlanner::new(arm, *gains, options.clone(), dt)
                .and_then(|p| p.with_link_radii(&link_radii(arm, *radius)))
                .and_then(|p| match self_collision(arm, setup)? {
                    Some(sc) => p.with_self_collision(sc),
                    None => Ok(p),
                })
                .map_err(run_error(0))?;
            let env = vec![spatial_environment(setup)?];
            drive::<3>(name, &mut planner, &setups, env, dir, progress)?
        }
        (ScenarioArm::Spatial(arm, radius), PlannerChoice::SteepestDescent(gains, options)) => {
            let mut planner = SteepestDescentPlanner::new(arm, *gains, *options, dt)
                .and_then(|p| p.with_link_radii(&link_radii(arm, *radius)))
                .and_then(|p| {
                    Ok(match self_collision(arm, setup)? {
                        Some(sc) => p.with_self_collision(sc),
                        None => p,
                    })
                })
                .map_err(run_error(0))?;
            let env = vec![spatial_environment(setup)?];
            drive::<3>(name, &mut planner, &setups, env, dir, progress)?
        }
        (ScenarioArm::Tree(arm, radius), PlannerChoice::PseudoInverse(gains, options)) => {
            let mut planner = TreePlanner::new(arm, *gains, options.clone(), dt)
                .and_then(|p| p.with_link_radius(*radius))
                .and_then(|p| p.with_self_influence(setup.tree_self_influence.unwrap_or(0.0)))
                .map_err(run_error(0))?;
            let more = setup
                .more_goals
                .iter()
                .map(crate::scenario::MovingPoint::motion::<3>)
                .collect();
            let env = vec![spatial_environment(setup)?.with_more_goals(more)];
            drive::<3>(name, &mut planner, &setups, env, dir, progress)?
        }
        (ScenarioArm::Tree(..), PlannerChoice::SteepestDescent(..)) => {
            return Err(ScenarioError::Unsupported {
                key: "planner.method".into(),
                message: "a tree plans with method = \"pseudo-inverse\"".into(),
            });
        }
    };
    Ok(runs.remove(0))
}

fn run_dual(
    scenario: &Scenario,
    dir: Option<&Path>,
    progress: &Progress<'_>,
) -> Result<Vec<ArmRun>, ScenarioError> {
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
    let environments = setups
        .iter()
        .map(|s| environment::<2>(s))
        .collect::<Result<Vec<_>, _>>()?;
    drive::<2>(
        &scenario.name,
        &mut dual,
        &setups,
        environments,
        dir,
        progress,
    )
}
