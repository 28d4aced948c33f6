//! Recording a run: the trajectory rows and the summary's running extremes,
//! step by step.

use std::path::Path;

use manip_kinematics::{
    ArmModel, CollisionModel, CollisionWorkspace, SpatialChain, SpatialWorkspace, TreeArm,
    TreeWorkspace, nearest_segment_pair,
};
use manip_planning::{PlannerState, PseudoInverseOptions, StepReport, TaskResolver};

use super::Trajectory;
use super::thinning::{FIGURE_ROWS, Thinning, drop_odd_rows};
use crate::error::ScenarioError;
use crate::output::{CsvFile, push_trajectory_row};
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
    /// Smallest distance between two of the arm's own shapes over the run
    /// (m), negative for an overlap; only with self-collision.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_self_clearance: Option<f64>,
    /// The links of the pair that gave `min_self_clearance`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_self_clearance_pair: Option<[String; 2]>,
    /// Largest |q̇| over joints and steps (rad/s).
    pub max_joint_rate: f64,
    /// Largest excursion beyond the position limits (rad); 0 without limits.
    pub max_limit_violation: f64,
    /// Final goal distance below 1 cm.
    pub reached: bool,
    /// A clearance (to an obstacle, or between the arm's own shapes)
    /// reached 0.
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

/// Records one arm: every row to its CSV file when the run is streamed,
/// the rows that [`Thinning`] keeps in memory, and the summary's running
/// extremes.
pub(super) struct Recorder<'a> {
    progress: &'a Progress<'a>,
    /// Whether the trajectory has determinant columns.
    dets: bool,
    trajectory: Trajectory,
    thinning: Thinning,
    csv: Option<CsvFile>,
    /// The index of the `nearest_link` column (written as an integer).
    link_column: Option<usize>,
    /// The row of the last step, built in place every step.
    row: Vec<f64>,
    /// Steps recorded so far.
    step: usize,
    /// Whether the last step's row is among the kept ones.
    last_kept: bool,
    min_goal: f64,
    min_clearance: f64,
    max_rate: f64,
    max_violation: f64,
    last_goal: f64,
    /// The distances between the arm's own shapes, with self-collision.
    self_monitor: Option<SelfMonitor>,
}

/// Beyond any arm's reach: every pair is measured within it.
const ALL_PAIRS: f64 = 10.0;

/// Measures every pair of an arm's own shapes each step, apart from the
/// planner (which sees only the pairs within its influence distance).
struct SelfMonitor {
    shapes: OwnShapes,
    /// The smallest distance so far and its pair of shapes (of links, for
    /// a tree).
    min: f64,
    min_pair: Option<(usize, usize)>,
}

/// What a [`SelfMonitor`] measures.
enum OwnShapes {
    /// A chain's collision shapes.
    Chain {
        model: CollisionModel,
        ws: SpatialWorkspace,
        pairs: Box<CollisionWorkspace>,
    },
    /// A tree's link capsules of one radius, their pairs and the links'
    /// names.
    Tree {
        ws: TreeWorkspace,
        segments: Vec<(manip_kinematics::Vec3, manip_kinematics::Vec3)>,
        pairs: Vec<(usize, usize)>,
        radius: f64,
        names: Vec<String>,
    },
}

/// A pair of an arm's own shapes by their links' names, and its distance.
pub(super) struct NamedPair {
    pub(super) first: String,
    pub(super) second: String,
    pub(super) distance: f64,
}

/// The nearest pair of `model`'s shapes at `q`.
pub(super) fn nearest_self_pair(
    chain: &SpatialChain,
    model: &CollisionModel,
    q: &[f64],
) -> Result<Option<NamedPair>, ScenarioError> {
    let fail = |e: manip_kinematics::KinematicsError| ScenarioError::Run {
        step: 0,
        source: crate::error::RunFailure::State(e.to_string()),
    };
    let mut ws = chain.new_workspace();
    chain.update(&mut ws, q).map_err(fail)?;
    let mut pairs = model.new_workspace();
    let nearest = model
        .self_distances_all_pairs(chain, &ws, ALL_PAIRS, &mut pairs)
        .map_err(fail)?
        .first()
        .copied();
    Ok(nearest.map(|p| {
        let shapes = model.shapes();
        NamedPair {
            first: shapes[p.shapes.0].link.clone(),
            second: shapes[p.shapes.1].link.clone(),
            distance: p.distance,
        }
    }))
}

/// The nearest pair of a tree's link capsules at `q`.
pub(super) fn nearest_tree_pair(
    arm: &TreeArm,
    radius: f64,
    q: &[f64],
) -> Result<Option<NamedPair>, ScenarioError> {
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, q).map_err(|e| ScenarioError::Run {
        step: 0,
        source: crate::error::RunFailure::State(e.to_string()),
    })?;
    let mut segments = vec![Default::default(); arm.link_count()];
    arm.link_segments(&ws, &mut segments);
    Ok(
        nearest_segment_pair(&segments, &arm.link_pairs(radius), radius).map(|p| NamedPair {
            first: arm.link_name(p.links.0),
            second: arm.link_name(p.links.1),
            distance: p.distance,
        }),
    )
}

impl SelfMonitor {
    fn new(shapes: OwnShapes) -> SelfMonitor {
        SelfMonitor {
            shapes,
            min: f64::INFINITY,
            min_pair: None,
        }
    }

    /// The nearest pair's distance at `q` (`+∞` without pairs).
    fn measure(&mut self, arm: &ScenarioArm, q: &[f64], step: usize) -> Result<f64, ScenarioError> {
        let fail = |e: manip_kinematics::KinematicsError| ScenarioError::Run {
            step,
            source: crate::error::RunFailure::State(e.to_string()),
        };
        let nearest = match (&mut self.shapes, arm) {
            (OwnShapes::Chain { model, ws, pairs }, ScenarioArm::Spatial(chain, _)) => {
                chain.update(ws, q).map_err(fail)?;
                model
                    .self_distances_all_pairs(chain, ws, ALL_PAIRS, pairs)
                    .map_err(fail)?
                    .first()
                    .map(|p| (p.distance, p.shapes))
            }
            (
                OwnShapes::Tree {
                    ws,
                    segments,
                    pairs,
                    radius,
                    ..
                },
                ScenarioArm::Tree(tree, _),
            ) => {
                tree.update(ws, q).map_err(fail)?;
                tree.link_segments(ws, segments);
                nearest_segment_pair(segments, pairs, *radius).map(|p| (p.distance, p.links))
            }
            _ => None,
        };
        let Some((distance, pair)) = nearest else {
            return Ok(f64::INFINITY);
        };
        if distance < self.min {
            self.min = distance;
            self.min_pair = Some(pair);
        }
        Ok(distance)
    }

    fn pair_names(&self) -> Option<[String; 2]> {
        let (a, b) = self.min_pair?;
        Some(match &self.shapes {
            OwnShapes::Chain { model, .. } => {
                let shapes = model.shapes();
                [shapes[a].link.clone(), shapes[b].link.clone()]
            }
            OwnShapes::Tree { names, .. } => [names[a].clone(), names[b].clone()],
        })
    }
}

impl<'a> Recorder<'a> {
    /// A recorder of `setup`'s arm that keeps every row in memory, or with
    /// `file` writes every row there and keeps at most [`FIGURE_ROWS`].
    pub(super) fn new(
        setup: &ArmSetup,
        progress: &'a Progress<'a>,
        file: Option<&Path>,
    ) -> Result<Recorder<'a>, ScenarioError> {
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
        let (thinning, rows) = match file {
            None => (Thinning::every_step(), setup.steps),
            Some(_) => (Thinning::at_most(FIGURE_ROWS), FIGURE_ROWS),
        };
        let self_monitor = match (&setup.self_collision, &setup.arm) {
            (Some(sc), ScenarioArm::Spatial(chain, _)) => {
                Some(SelfMonitor::new(OwnShapes::Chain {
                    ws: chain.new_workspace(),
                    pairs: Box::new(sc.model.new_workspace()),
                    model: sc.model.clone(),
                }))
            }
            (_, ScenarioArm::Tree(arm, radius)) if setup.tree_self_influence.is_some() => {
                Some(SelfMonitor::new(OwnShapes::Tree {
                    ws: arm.new_workspace(),
                    segments: vec![Default::default(); arm.link_count()],
                    pairs: arm.link_pairs(*radius),
                    radius: *radius,
                    names: (0..arm.link_count()).map(|l| arm.link_name(l)).collect(),
                }))
            }
            _ => None,
        };
        let trajectory = Trajectory::new(setup.arm.dof(), dets, self_monitor.is_some(), rows);
        let csv = match file {
            None => None,
            Some(path) => Some(CsvFile::create(path, &trajectory.header())?),
        };
        Ok(Recorder {
            progress,
            dets,
            link_column: trajectory.link_column(),
            row: Vec::with_capacity(trajectory.columns.len()),
            trajectory,
            thinning,
            csv,
            step: 0,
            last_kept: false,
            min_goal: f64::INFINITY,
            min_clearance: f64::INFINITY,
            max_rate: 0.0,
            max_violation: 0.0,
            last_goal: f64::NAN,
            self_monitor,
        })
    }

    pub(super) fn record(
        &mut self,
        arm: &ScenarioArm,
        t: f64,
        state: &PlannerState,
        report: &StepReport,
    ) -> Result<(), ScenarioError> {
        self.progress.advance(1);
        let v = &mut self.row;
        v.clear();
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
        if let Some(monitor) = &mut self.self_monitor {
            v.push(monitor.measure(arm, &state.q, self.step)?);
        }
        if let Some(csv) = &mut self.csv {
            let link = self.link_column;
            csv.write_line(|line| push_trajectory_row(line, &self.row, link))?;
        }
        self.last_kept = self.thinning.keeps(self.step);
        if self.last_kept {
            self.trajectory.values.extend_from_slice(&self.row);
            if self.thinning.full(self.trajectory.rows()) {
                drop_odd_rows(&mut self.trajectory.values, self.trajectory.columns.len());
                self.trajectory.stride = self.thinning.stride();
                self.last_kept = false;
            }
        }
        self.step += 1;
        self.min_goal = self.min_goal.min(report.goal_distance);
        self.min_clearance = self.min_clearance.min(report.clearance);
        self.max_rate = state.dq.iter().fold(self.max_rate, |m, x| m.max(x.abs()));
        self.max_violation = self.max_violation.max(arm.limit_violation(&state.q));
        self.last_goal = report.goal_distance;
        Ok(())
    }

    pub(super) fn finish(
        mut self,
        name: &str,
        steps: usize,
        seconds: f64,
    ) -> Result<ArmRun, ScenarioError> {
        if !self.last_kept && self.step > 0 {
            self.trajectory.values.extend_from_slice(&self.row);
        }
        if let Some(csv) = self.csv {
            csv.finish()?;
        }
        let min_self = self.self_monitor.as_ref().map(|m| m.min);
        let tolerance = crate::scenario::COLLISION_TOLERANCE;
        Ok(ArmRun {
            summary: Summary {
                scenario: name.to_owned(),
                steps,
                final_goal_distance: self.last_goal,
                min_goal_distance: self.min_goal,
                min_clearance: self.min_clearance,
                min_self_clearance: min_self,
                min_self_clearance_pair: self
                    .self_monitor
                    .as_ref()
                    .and_then(SelfMonitor::pair_names),
                max_joint_rate: self.max_rate,
                max_limit_violation: self.max_violation,
                reached: self.last_goal < 0.01,
                collided: self.min_clearance <= tolerance
                    || min_self.is_some_and(|d| d <= tolerance),
                wall_seconds: seconds,
            },
            trajectory: self.trajectory,
        })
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
