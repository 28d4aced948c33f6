//! A validated scenario, ready to run.

use std::path::Path;

use manip_kinematics::{ArmModel, JointLimits, PlanarChain, SpatialChain, TreeArm, VecD};
use manip_planning::{
    LinearMotion, PlannerState, PseudoInverseGains, PseudoInverseOptions, SteepestDescentGains,
    SteepestDescentOptions, TaskResolver,
};

mod arm;
pub mod file;
mod obstacle;
mod planner;
mod self_collision;
pub mod tracking;

use crate::error::{ScenarioError, parse_error};
use arm::build_model;
use file::{ArmSpec, InitialSpec, ObstacleSpec, PlannerSpec, PointMotionSpec, ScenarioFile};
pub use obstacle::ObstacleShape;
use obstacle::build_obstacle;
use planner::build_planner;
pub use self_collision::SelfCollisionSetup;
use self_collision::build_self_collision;
use tracking::{TrackingSetup, build_tracking};

/// The arm of a scenario.
#[derive(Debug, Clone)]
pub enum ScenarioArm {
    /// A planar chain.
    Planar(PlanarChain),
    /// A spatial chain with the capsule radius of its links (m).
    Spatial(SpatialChain, f64),
    /// A spatial tree driven by its goals' frames, with the capsule radius
    /// of its links (m).
    Tree(TreeArm, f64),
}

impl ScenarioArm {
    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        match self {
            ScenarioArm::Planar(a) => a.dof(),
            ScenarioArm::Spatial(a, _) => a.dof(),
            ScenarioArm::Tree(a, _) => a.dof(),
        }
    }

    fn limits(&self) -> &[JointLimits] {
        match self {
            ScenarioArm::Planar(a) => a.joint_limits(),
            ScenarioArm::Spatial(a, _) => a.joint_limits(),
            ScenarioArm::Tree(a, _) => a.joint_limits(),
        }
    }

    /// The first coordinate of `q` outside its position limits, with the
    /// limits.
    pub fn outside_limits(&self, q: &[f64]) -> Option<(usize, f64, JointLimits)> {
        self.limits()
            .iter()
            .zip(q)
            .enumerate()
            .find(|(_, (l, v))| l.position_violation(**v) > 0.0)
            .map(|(i, (l, v))| (i, *v, *l))
    }

    /// The largest excursion of `q` beyond the position limits (rad), 0
    /// inside them.
    pub fn limit_violation(&self, q: &[f64]) -> f64 {
        self.limits()
            .iter()
            .zip(q)
            .map(|(l, &v)| l.position_violation(v))
            .fold(0.0, f64::max)
    }

    fn space(&self) -> usize {
        match self {
            ScenarioArm::Planar(_) => 2,
            ScenarioArm::Spatial(..) | ScenarioArm::Tree(..) => 3,
        }
    }
}

/// Which planner, with its settings.
#[derive(Debug, Clone, PartialEq)]
pub enum PlannerChoice {
    /// The task-priority planner, its tasks resolved by pseudo-inverse or,
    /// for the method `qp`, by QP under limits (the options' `resolver`).
    PseudoInverse(PseudoInverseGains, PseudoInverseOptions),
    /// The steepest-descent planner.
    SteepestDescent(SteepestDescentGains, SteepestDescentOptions),
}

/// A moving point in 2 or 3 dimensions, with an optional ball radius, or
/// (spatial obstacles) a solid that moves with it.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingPoint {
    /// Position at t = 0 (m).
    pub position: Vec<f64>,
    /// Velocity (m/s).
    pub velocity: Vec<f64>,
    /// Radius (m) of a ball, capsule or cylinder; 0 for a point.
    pub radius: f64,
    /// The obstacle's shape (a ball for goals and points).
    pub shape: ObstacleShape,
}

impl MovingPoint {
    /// As a motion in `D` dimensions.
    ///
    /// # Panics
    /// If the point has fewer than `D` coordinates (a validated scenario
    /// gives each point the dimension of its arm).
    pub fn motion<const D: usize>(&self) -> LinearMotion<D> {
        LinearMotion {
            position: VecD::<D>::from_fn(|i, _| self.position[i]),
            velocity: VecD::<D>::from_fn(|i, _| self.velocity[i]),
        }
    }

    /// The position at `t` as a vector of dimension `D`.
    pub fn at<const D: usize>(&self, t: f64) -> VecD<D> {
        self.motion::<D>().at(t)
    }
}

/// One arm with everything its planner needs.
#[derive(Debug, Clone)]
pub struct ArmSetup {
    /// The arm.
    pub arm: ScenarioArm,
    /// Its start.
    pub initial: PlannerState,
    /// Its goal (of the first tip, for a tree).
    pub goal: MovingPoint,
    /// A tree's goals after the first, one per further tip.
    pub more_goals: Vec<MovingPoint>,
    /// Its obstacles, in order.
    pub obstacles: Vec<MovingPoint>,
    /// Its planner.
    pub planner: PlannerChoice,
    /// Time step (s).
    pub dt: f64,
    /// Number of steps.
    pub steps: usize,
    /// Whether the run may start outside the position limits.
    pub allow_outside_limits: bool,
    /// Whether the run may start touching an obstacle or itself.
    pub allow_collision: bool,
    /// The arm's own shapes, when it keeps off itself.
    pub self_collision: Option<SelfCollisionSetup>,
    /// A tree that keeps off itself: the distance (m) within which its own
    /// link pairs are acted on.
    pub tree_self_influence: Option<f64>,
}

/// A clearance at or below this (m) is a collision: contact up to rounding.
pub const COLLISION_TOLERANCE: f64 = 1e-9;

/// A validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Its name.
    pub name: String,
    /// Its description.
    pub description: String,
    /// One arm, or two for the dual-arm set-up.
    pub arms: Vec<ArmSetup>,
    /// Dual arm: points per link each arm sees of the other.
    pub points_per_link: usize,
    /// Tracking control, if the scenario has a `[tracking]` table.
    pub tracking: Option<TrackingSetup>,
}

impl Scenario {
    /// Parses and validates scenario text; `base_dir` resolves relative
    /// paths (URDF files).
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] with line, column and key for text that does
    /// not match the format; [`ScenarioError::Invalid`] naming the key of a
    /// bad value; [`ScenarioError::Unsupported`] for tracking and QP, which
    /// this version cannot run.
    pub fn from_toml(text: &str, base_dir: &Path) -> Result<Scenario, ScenarioError> {
        let file: ScenarioFile = toml::from_str(text).map_err(|e| parse_error(text, &e))?;
        Scenario::from_file(&file, base_dir).map_err(|e| match e {
            ScenarioError::Invalid { key, message } => {
                let message = match crate::error::locate(text, &key) {
                    Some((line, column)) => format!("{message} (line {line}, column {column})"),
                    None => message,
                };
                ScenarioError::Invalid { key, message }
            }
            other => other,
        })
    }

    /// Reads and validates a scenario file.
    ///
    /// # Errors
    /// As [`Scenario::from_toml`], and [`ScenarioError::Io`] when the file
    /// cannot be read (exit code 2: bad input).
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Invalid {
            key: path.display().to_string(),
            message: format!("cannot read the scenario: {e}"),
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        Scenario::from_toml(&text, base)
    }

    fn from_file(file: &ScenarioFile, base_dir: &Path) -> Result<Scenario, ScenarioError> {
        let tracking_only = file.tracking.is_some() && file.arm.is_none() && file.arms.is_none();
        let arms = if tracking_only {
            for (key, present) in [
                ("initial", file.initial.is_some()),
                ("goal", file.goal.is_some()),
                ("goals", file.goals.is_some()),
                ("planner", file.planner.is_some()),
            ] {
                if present {
                    return Err(ScenarioError::invalid(
                        key,
                        "a tracking-only scenario has no [arm]; give [arm] too, or remove this table",
                    ));
                }
            }
            Vec::new()
        } else if let Some(entries) = &file.arms {
            for key in ["arm", "initial", "goal", "goals", "planner"] {
                let present = match key {
                    "arm" => file.arm.is_some(),
                    "initial" => file.initial.is_some(),
                    "goal" => file.goal.is_some(),
                    "goals" => file.goals.is_some(),
                    _ => file.planner.is_some(),
                };
                if present {
                    return Err(ScenarioError::invalid(
                        key,
                        "a dual-arm scenario gives this inside each [[arms]] entry",
                    ));
                }
            }
            if entries.len() != 2 {
                return Err(ScenarioError::invalid(
                    "arms",
                    format!(
                        "a dual-arm scenario has exactly 2 arms, got {}",
                        entries.len()
                    ),
                ));
            }
            let mut arms = Vec::new();
            for (i, e) in entries.iter().enumerate() {
                let prefix = format!("arms[{i}]");
                let mut obstacles = file.obstacles.clone();
                obstacles.extend(e.obstacles.iter().cloned());
                let setup = build_arm(
                    &prefix,
                    &e.arm,
                    Some(&e.initial),
                    Goals::One(&e.goal),
                    &obstacles,
                    Some(&e.planner),
                    base_dir,
                )?;
                let pseudo_inverse = matches!(
                    &setup.planner,
                    PlannerChoice::PseudoInverse(_, o) if o.resolver == TaskResolver::PseudoInverse
                );
                if !pseudo_inverse || !matches!(setup.arm, ScenarioArm::Planar(_)) {
                    return Err(ScenarioError::Unsupported {
                        key: format!("{prefix}.planner.method"),
                        message: "dual-arm scenarios run two planar pseudo-inverse planners".into(),
                    });
                }
                arms.push(setup);
            }
            if arms[0].dt != arms[1].dt || arms[0].steps != arms[1].steps {
                return Err(ScenarioError::invalid(
                    "arms",
                    "both arms need the same planner.dt and planner.steps",
                ));
            }
            arms
        } else {
            let arm = file.arm.as_ref().ok_or_else(|| {
                ScenarioError::invalid("arm", "missing [arm] table (or [[arms]] for two arms)")
            })?;
            let goals = match (&file.goal, &file.goals) {
                (Some(_), Some(_)) => {
                    return Err(ScenarioError::invalid(
                        "goals",
                        "give [goal] or [[goals]] (one per frame), not both",
                    ));
                }
                (Some(goal), None) => Goals::One(goal),
                (None, Some(goals)) => Goals::Several(goals),
                (None, None) => {
                    return Err(ScenarioError::invalid(
                        "goal",
                        "missing [goal] table (or [[goals]], one per frame)",
                    ));
                }
            };
            vec![build_arm(
                "",
                arm,
                file.initial.as_ref(),
                goals,
                &file.obstacles,
                file.planner.as_ref(),
                base_dir,
            )?]
        };
        let points_per_link = file.points_per_link.unwrap_or(1);
        if !(1..=manip_planning::MAX_POINTS_PER_LINK).contains(&points_per_link) {
            return Err(ScenarioError::invalid(
                "points_per_link",
                format!(
                    "{points_per_link} is outside 1 to {}",
                    manip_planning::MAX_POINTS_PER_LINK
                ),
            ));
        }
        let planned_spec = match &file.arms {
            Some(entries) => entries.first().map(|e| &e.arm),
            None => file.arm.as_ref(),
        };
        let planned = arms
            .first()
            .zip(planned_spec)
            .map(|(a, spec)| tracking::PlannedArm {
                dof: a.arm.dof(),
                spec,
                base_dir,
            });
        let tracking = match &file.tracking {
            Some(spec) => Some(build_tracking(spec, planned)?),
            None => None,
        };
        Ok(Scenario {
            name: file.name.clone(),
            description: file.description.clone(),
            arms,
            points_per_link,
            tracking,
        })
    }
}

/// The most planner or control steps a scenario may ask for.
pub const MAX_STEPS: usize = 10_000_000;

/// `steps` within 1 to [`MAX_STEPS`].
pub(crate) fn check_steps(key: &str, steps: usize) -> Result<(), ScenarioError> {
    if (1..=MAX_STEPS).contains(&steps) {
        Ok(())
    } else {
        Err(ScenarioError::invalid(
            key,
            format!("{steps} is outside 1 to {MAX_STEPS} steps"),
        ))
    }
}

pub(super) fn key(prefix: &str, k: &str) -> String {
    if prefix.is_empty() {
        k.to_owned()
    } else {
        format!("{prefix}.{k}")
    }
}

/// The largest magnitude of a length, position, angle, rate or inertia in a
/// scenario (m, rad, m/s, rad/s, kg, kg·m²): plausible for any arm, and far
/// from where the computations overflow.
pub const MAX_MAGNITUDE: f64 = 1e6;

/// Every value finite and at most [`MAX_MAGNITUDE`] in magnitude.
pub(crate) fn finite(k: &str, values: &[f64]) -> Result<(), ScenarioError> {
    match values
        .iter()
        .position(|v| !(v.is_finite() && v.abs() <= MAX_MAGNITUDE))
    {
        Some(i) if values[i].is_finite() => Err(ScenarioError::invalid(
            format!("{k}[{i}]"),
            format!(
                "{} is larger in magnitude than the {MAX_MAGNITUDE:e} a scenario takes",
                values[i]
            ),
        )),
        Some(i) => Err(ScenarioError::invalid(
            format!("{k}[{i}]"),
            format!("{} is not a finite number", values[i]),
        )),
        None => Ok(()),
    }
}

pub(super) fn vector(
    k: &str,
    values: &[f64],
    expected: usize,
    what: &str,
) -> Result<Vec<f64>, ScenarioError> {
    if values.len() != expected {
        return Err(ScenarioError::invalid(
            k,
            format!("expected {expected} values ({what}), got {}", values.len()),
        ));
    }
    finite(k, values)?;
    Ok(values.to_vec())
}

/// The goal table of an arm: `[goal]`, or `[[goals]]` (one per frame).
#[derive(Clone, Copy)]
enum Goals<'a> {
    One(&'a PointMotionSpec),
    Several(&'a [PointMotionSpec]),
}

fn build_arm(
    prefix: &str,
    spec: &ArmSpec,
    initial: Option<&InitialSpec>,
    goals: Goals<'_>,
    obstacles: &[ObstacleSpec],
    planner: Option<&PlannerSpec>,
    base_dir: &Path,
) -> Result<ArmSetup, ScenarioError> {
    let arm = build_model(prefix, spec, base_dir, matches!(goals, Goals::Several(_)))?;
    let n = arm.dof();
    let dim = arm.space();
    let initial = initial
        .ok_or_else(|| ScenarioError::invalid(key(prefix, "initial"), "missing [initial] table"))?;
    let q = vector(
        &key(prefix, "initial.q"),
        &initial.q,
        n,
        "one per coordinate of the arm",
    )?;
    let optional = |k: &str, v: &Option<Vec<f64>>| -> Result<Vec<f64>, ScenarioError> {
        match v {
            Some(v) => vector(&key(prefix, k), v, n, "one per coordinate of the arm"),
            None => Ok(vec![0.0; n]),
        }
    };
    let state = PlannerState {
        q,
        dq: optional("initial.dq", &initial.dq)?,
        ddq: optional("initial.ddq", &initial.ddq)?,
        raw_rate: optional("initial.raw_rate", &initial.raw_rate)?,
    };
    let (arm, goal, more_goals) = match goals {
        Goals::One(goal) => {
            let arm = match (&goal.frame, arm) {
                (Some(frame), ScenarioArm::Tree(tree, radius)) => {
                    let at = key(prefix, "goal.frame");
                    arm::tree_arm(&at, tree.tree().clone(), &[(at.clone(), frame)], radius)?
                }
                (Some(frame), arm) => arm::tipped_at(prefix, arm, frame)?,
                (None, ScenarioArm::Tree(..)) => {
                    return Err(ScenarioError::invalid(
                        key(prefix, "goal.frame"),
                        format!(
                            "the `{}` tree has several tips: name the frame the goal is for (or give [[goals]], one per frame)",
                            spec.kind
                        ),
                    ));
                }
                (None, arm) => arm,
            };
            let goal = moving_point(
                &key(prefix, "goal"),
                &goal.position,
                goal.velocity.as_deref(),
                dim,
            )?;
            (arm, goal, Vec::new())
        }
        Goals::Several(goals) => {
            let at = key(prefix, "goals");
            if goals.is_empty() {
                return Err(ScenarioError::invalid(at, "give at least one goal"));
            }
            let mut frames = Vec::with_capacity(goals.len());
            let mut points = Vec::with_capacity(goals.len());
            for (i, g) in goals.iter().enumerate() {
                let gk = format!("{at}[{i}]");
                let frame = g.frame.as_ref().ok_or_else(|| {
                    ScenarioError::invalid(
                        format!("{gk}.frame"),
                        "each of several goals names the frame it is for",
                    )
                })?;
                frames.push((format!("{gk}.frame"), frame));
                points.push(moving_point(&gk, &g.position, g.velocity.as_deref(), dim)?);
            }
            let arm = match arm {
                ScenarioArm::Tree(tree, radius) => {
                    arm::tree_arm(&at, tree.tree().clone(), &frames, radius)?
                }
                ScenarioArm::Spatial(chain, radius) => {
                    let tree = manip_kinematics::SpatialTree::from_chain(&chain)
                        .map_err(|e| ScenarioError::invalid(key(prefix, "arm"), e.to_string()))?;
                    arm::tree_arm(&at, tree, &frames, radius)?
                }
                ScenarioArm::Planar(_) => {
                    return Err(ScenarioError::invalid(
                        at,
                        "a planar arm has one goal, for its tip: give [goal]",
                    ));
                }
            };
            let first = points.remove(0);
            (arm, first, points)
        }
    };
    let obstacles = obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| build_obstacle(&key(prefix, &format!("obstacles[{i}]")), o, dim, base_dir))
        .collect::<Result<Vec<_>, _>>()?;
    if dim == 2 && obstacles.iter().any(|o| o.radius != 0.0) {
        return Err(ScenarioError::Unsupported {
            key: key(prefix, "obstacles.radius"),
            message:
                "planar obstacles are points (docs/thesis-notes.md Q-D5); inflate dta/dug instead"
                    .into(),
        });
    }
    let planner = planner
        .ok_or_else(|| ScenarioError::invalid(key(prefix, "planner"), "missing [planner] table"))?;
    let pk = key(prefix, "planner");
    if !(planner.dt.is_finite() && planner.dt > 0.0) {
        return Err(ScenarioError::invalid(
            format!("{pk}.dt"),
            format!("{} must be a finite time step > 0", planner.dt),
        ));
    }
    check_steps(&format!("{pk}.steps"), planner.steps)?;
    let choice = build_planner(&pk, planner)?;
    if matches!(arm, ScenarioArm::Tree(..))
        && !matches!(
            &choice,
            PlannerChoice::PseudoInverse(_, o) if o.resolver == TaskResolver::PseudoInverse
        )
    {
        return Err(ScenarioError::Unsupported {
            key: format!("{pk}.method"),
            message:
                "a tree (several goals, or a bundled tree) plans with method = \"pseudo-inverse\""
                    .into(),
        });
    }
    let (self_collision, tree_self_influence) = match &arm {
        ScenarioArm::Tree(..) => (
            None,
            self_collision::tree_self_influence(prefix, spec, planner, &choice)?,
        ),
        _ => (
            build_self_collision(prefix, spec, &arm, planner, &choice, base_dir)?,
            None,
        ),
    };
    Ok(ArmSetup {
        arm,
        initial: state,
        goal,
        more_goals,
        obstacles,
        planner: choice,
        dt: planner.dt,
        steps: planner.steps,
        allow_outside_limits: initial.allow_outside_limits.unwrap_or(false),
        allow_collision: initial.allow_collision.unwrap_or(false),
        self_collision,
        tree_self_influence,
    })
}

fn moving_point(
    k: &str,
    position: &[f64],
    velocity: Option<&[f64]>,
    dim: usize,
) -> Result<MovingPoint, ScenarioError> {
    let position = vector(
        &format!("{k}.position"),
        position,
        dim,
        "one per space dimension",
    )?;
    let velocity = match velocity {
        Some(v) => vector(&format!("{k}.velocity"), v, dim, "one per space dimension")?,
        None => vec![0.0; dim],
    };
    Ok(MovingPoint {
        position,
        velocity,
        radius: 0.0,
        shape: ObstacleShape::Ball,
    })
}
