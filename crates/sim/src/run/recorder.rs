//! Recording a run: the trajectory rows and the summary's running extremes,
//! step by step.

use manip_planning::{PlannerState, PseudoInverseOptions, StepReport, TaskResolver};

use super::Trajectory;
use crate::scenario::{ArmSetup, PlannerChoice, ScenarioArm};

/// The summary of one arm's run (docs/scenario-format.md `summary.json`).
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

/// Accumulates the summary while recording.
pub(super) struct Recorder<'a> {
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
    pub(super) fn new(setup: &ArmSetup, progress: &'a Progress<'a>) -> Recorder<'a> {
        let dets = matches!(
            &setup.planner,
            PlannerChoice::PseudoInverse(
                _,
                PseudoInverseOptions {
                    resolver: TaskResolver::PseudoInverse,
                    ..
                }
            )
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

    pub(super) fn record(
        &mut self,
        arm: &ScenarioArm,
        t: f64,
        state: &PlannerState,
        report: &StepReport,
    ) {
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
        self.max_violation = self.max_violation.max(arm.limit_violation(&state.q));
        self.last_goal = report.goal_distance;
    }

    pub(super) fn finish(self, name: &str, steps: usize, seconds: f64) -> ArmRun {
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
                collided: self.min_clearance <= crate::scenario::COLLISION_TOLERANCE,
                wall_seconds: seconds,
            },
            trajectory: self.trajectory,
        }
    }
}

/// Counts the steps a run has done and reports them, now and then, to a
/// callback (the CLI's progress bar).
pub(super) struct Progress<'a> {
    pub(super) done: std::cell::Cell<u64>,
    pub(super) report: &'a dyn Fn(u64, u64),
    pub(super) total: u64,
}

impl Progress<'_> {
    pub(super) fn advance(&self, steps: u64) {
        let done = self.done.get() + steps;
        self.done.set(done);
        // Every 1024 steps and at the end: the callback costs nothing then.
        if done % 1024 < steps || done == self.total {
            (self.report)(done, self.total);
        }
    }
}
