//! A validated scenario, ready to run.

use std::path::Path;

use manip_kinematics::{
    AngleConvention, ArmModel, DhConvention, DhRow, JointLimits, PlanarChain, Pose3, SpatialChain,
    UrdfChain, UrdfOptions, Vec2, VecD,
};
use manip_planning::{
    EndEffectorAvoidLaw, EndEffectorObstacleModel, Fig213Variant, GoalLaw, InverseMethod,
    LinearMotion, NullSpaceUpdate, ObstaclePotential, ObstacleTerms, PlannerState, Preset,
    PseudoInverseGains, PseudoInverseOptions, QpLevel, QpOptions, SteepestDescentGains,
    SteepestDescentOptions, TaskResolver,
};

use crate::error::{ScenarioError, parse_error};
use crate::scenario_file::{
    AnglesSpec, ArmSpec, EeAvoidLawSpec, EeModelSpec, GoalLawSpec, InitialSpec, MethodSpec,
    NullUpdateSpec, ObstaclePotentialSpec, ObstacleSpec, ObstacleTermsSpec, PinvSpec, PlannerSpec,
    PointMotionSpec, PresetSpec, QpLevelSpec, ScenarioFile,
};

/// The arm of a scenario.
#[derive(Debug, Clone)]
pub enum ScenarioArm {
    /// A planar chain.
    Planar(PlanarChain),
    /// A spatial chain with the capsule radius of its links (m).
    Spatial(SpatialChain, f64),
}

impl ScenarioArm {
    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        match self {
            ScenarioArm::Planar(a) => a.dof(),
            ScenarioArm::Spatial(a, _) => a.dof(),
        }
    }

    fn limits(&self) -> &[JointLimits] {
        match self {
            ScenarioArm::Planar(a) => a.joint_limits(),
            ScenarioArm::Spatial(a, _) => a.joint_limits(),
        }
    }

    fn space(&self) -> usize {
        match self {
            ScenarioArm::Planar(_) => 2,
            ScenarioArm::Spatial(..) => 3,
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

/// A moving point in 2 or 3 dimensions, with an optional ball radius.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingPoint {
    /// Position at t = 0 (m).
    pub position: Vec<f64>,
    /// Velocity (m/s).
    pub velocity: Vec<f64>,
    /// Radius (m), 0 for a point.
    pub radius: f64,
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
    /// Its goal.
    pub goal: MovingPoint,
    /// Its obstacles, in order.
    pub obstacles: Vec<MovingPoint>,
    /// Its planner.
    pub planner: PlannerChoice,
    /// Time step (s).
    pub dt: f64,
    /// Number of steps.
    pub steps: usize,
}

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
    pub tracking: Option<crate::tracking::TrackingSetup>,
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
        Scenario::from_file(&file, base_dir)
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
            for key in ["arm", "initial", "goal", "planner"] {
                let present = match key {
                    "arm" => file.arm.is_some(),
                    "initial" => file.initial.is_some(),
                    "goal" => file.goal.is_some(),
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
                    Some(&e.goal),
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
            vec![build_arm(
                "",
                arm,
                file.initial.as_ref(),
                file.goal.as_ref(),
                &file.obstacles,
                file.planner.as_ref(),
                base_dir,
            )?]
        };
        let points_per_link = file.points_per_link.unwrap_or(1);
        if points_per_link == 0 {
            return Err(ScenarioError::invalid(
                "points_per_link",
                "must be at least 1",
            ));
        }
        let tracking = match &file.tracking {
            Some(spec) => Some(crate::tracking::build_tracking(spec, arms.first())?),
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

fn key(prefix: &str, k: &str) -> String {
    if prefix.is_empty() {
        k.to_owned()
    } else {
        format!("{prefix}.{k}")
    }
}

fn finite(k: &str, values: &[f64]) -> Result<(), ScenarioError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(ScenarioError::invalid(
            format!("{k}[{i}]"),
            format!("{} is not a finite number", values[i]),
        )),
        None => Ok(()),
    }
}

fn vector(k: &str, values: &[f64], expected: usize, what: &str) -> Result<Vec<f64>, ScenarioError> {
    if values.len() != expected {
        return Err(ScenarioError::invalid(
            k,
            format!("expected {expected} values ({what}), got {}", values.len()),
        ));
    }
    finite(k, values)?;
    Ok(values.to_vec())
}

fn build_arm(
    prefix: &str,
    spec: &ArmSpec,
    initial: Option<&InitialSpec>,
    goal: Option<&PointMotionSpec>,
    obstacles: &[ObstacleSpec],
    planner: Option<&PlannerSpec>,
    base_dir: &Path,
) -> Result<ArmSetup, ScenarioError> {
    let arm = build_model(prefix, spec, base_dir)?;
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
    let goal =
        goal.ok_or_else(|| ScenarioError::invalid(key(prefix, "goal"), "missing [goal] table"))?;
    let goal = moving_point(
        &key(prefix, "goal"),
        &goal.position,
        goal.velocity.as_deref(),
        None,
        dim,
    )?;
    let obstacles = obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| {
            moving_point(
                &key(prefix, &format!("obstacles[{i}]")),
                &o.position,
                o.velocity.as_deref(),
                o.radius,
                dim,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    if dim == 2 && obstacles.iter().any(|o| o.radius != 0.0) {
        return Err(ScenarioError::Unsupported {
            key: key(prefix, "obstacles.radius"),
            message: "planar obstacles are points (THESIS-NOTES Q-D5); inflate dta/dug instead"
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
    if planner.steps == 0 {
        return Err(ScenarioError::invalid(
            format!("{pk}.steps"),
            "must be at least 1",
        ));
    }
    let choice = build_planner(&pk, planner)?;
    Ok(ArmSetup {
        arm,
        initial: state,
        goal,
        obstacles,
        planner: choice,
        dt: planner.dt,
        steps: planner.steps,
    })
}

fn moving_point(
    k: &str,
    position: &[f64],
    velocity: Option<&[f64]>,
    radius: Option<f64>,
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
    let radius = radius.unwrap_or(0.0);
    if !(radius.is_finite() && radius >= 0.0) {
        return Err(ScenarioError::invalid(
            format!("{k}.radius"),
            format!("{radius} must be finite and >= 0"),
        ));
    }
    Ok(MovingPoint {
        position,
        velocity,
        radius,
    })
}

fn limits_of(
    prefix: &str,
    spec: &ArmSpec,
    n: usize,
    base: &[JointLimits],
) -> Result<Vec<JointLimits>, ScenarioError> {
    let mut limits = base.to_vec();
    if let Some(p) = &spec.position_limits {
        if p.len() != n {
            return Err(ScenarioError::invalid(
                key(prefix, "arm.position_limits"),
                format!("expected {n} [lower, upper] pairs, got {}", p.len()),
            ));
        }
        for (i, [lo, hi]) in p.iter().enumerate() {
            if lo.is_nan() || hi.is_nan() || lo > hi {
                return Err(ScenarioError::invalid(
                    key(prefix, &format!("arm.position_limits[{i}]")),
                    format!("[{lo}, {hi}] is not a range"),
                ));
            }
            limits[i].lower = *lo;
            limits[i].upper = *hi;
        }
    }
    if let Some(v) = &spec.velocity_limits {
        let v = vector(
            &key(prefix, "arm.velocity_limits"),
            v,
            n,
            "one per coordinate",
        )?;
        for (i, value) in v.iter().enumerate() {
            if *value <= 0.0 {
                return Err(ScenarioError::invalid(
                    key(prefix, &format!("arm.velocity_limits[{i}]")),
                    "must be > 0",
                ));
            }
            limits[i].velocity = *value;
        }
    }
    Ok(limits)
}

fn build_model(
    prefix: &str,
    spec: &ArmSpec,
    base_dir: &Path,
) -> Result<ScenarioArm, ScenarioError> {
    let kk = |k: &str| key(prefix, k);
    let planar_only = |name: &str, present: bool| -> Result<(), ScenarioError> {
        if present {
            Err(ScenarioError::invalid(
                kk(&format!("arm.{name}")),
                format!("only for kind = \"planar\", not \"{}\"", spec.kind),
            ))
        } else {
            Ok(())
        }
    };
    let radius = spec.link_radius.unwrap_or(0.0);
    if !(radius.is_finite() && radius >= 0.0) {
        return Err(ScenarioError::invalid(
            kk("arm.link_radius"),
            "must be finite and >= 0",
        ));
    }
    let kinematics_error = |k: &str, e: manip_kinematics::KinematicsError| {
        ScenarioError::invalid(kk(k), e.to_string())
    };
    match spec.kind.as_str() {
        "planar" => {
            let lengths = spec.link_lengths.as_ref().ok_or_else(|| {
                ScenarioError::invalid(kk("arm.link_lengths"), "required for a planar arm")
            })?;
            finite(&kk("arm.link_lengths"), lengths)?;
            let base = match &spec.base {
                Some(b) => vector(&kk("arm.base"), b, 2, "x, y")?,
                None => vec![0.0, 0.0],
            };
            let angles = match spec.angles.unwrap_or(AnglesSpec::Absolute) {
                AnglesSpec::Absolute => AngleConvention::Absolute,
                AnglesSpec::Relative => AngleConvention::Relative,
            };
            let arm = PlanarChain::new(lengths, Vec2::new(base[0], base[1]), angles)
                .map_err(|e| kinematics_error("arm.link_lengths", e))?;
            let limits = limits_of(prefix, spec, arm.dof(), arm.joint_limits())?;
            let arm = arm
                .with_limits(&limits)
                .map_err(|e| kinematics_error("arm", e))?;
            Ok(ScenarioArm::Planar(arm))
        }
        "urdf" => {
            planar_only("link_lengths", spec.link_lengths.is_some())?;
            planar_only("angles", spec.angles.is_some())?;
            let file = spec.urdf.as_ref().ok_or_else(|| {
                ScenarioError::invalid(kk("arm.urdf"), "required for kind = \"urdf\"")
            })?;
            let options = UrdfOptions {
                base_link: spec.base_link.clone(),
                tip_link: spec.tip_link.clone(),
                locked_positions: Vec::new(),
            };
            let loaded = UrdfChain::from_urdf_file(&base_dir.join(file), &options)
                .map_err(|e| kinematics_error("arm.urdf", e))?;
            spatial_with_limits(prefix, spec, loaded.chain, radius)
        }
        "dh" => {
            planar_only("link_lengths", spec.link_lengths.is_some())?;
            let rows = spec.dh.as_ref().ok_or_else(|| {
                ScenarioError::invalid(
                    kk("arm.dh"),
                    "required for kind = \"dh\": rows [a, alpha, d, theta_offset]",
                )
            })?;
            let convention = match spec.dh_convention.as_deref().unwrap_or("standard") {
                "standard" => DhConvention::Standard,
                "modified" => DhConvention::Modified,
                other => {
                    return Err(ScenarioError::invalid(
                        kk("arm.dh_convention"),
                        format!("unknown convention `{other}`; valid: standard, modified"),
                    ));
                }
            };
            let rows: Vec<DhRow> = rows
                .iter()
                .enumerate()
                .map(|(i, [a, alpha, d, theta])| {
                    DhRow::revolute(&format!("joint{i}"), *a, *alpha, *d, *theta)
                })
                .collect();
            let chain =
                SpatialChain::from_dh(convention, &rows, Pose3::identity(), Pose3::identity())
                    .map_err(|e| kinematics_error("arm.dh", e))?;
            spatial_with_limits(prefix, spec, chain, radius)
        }
        name => match manip_models::load(name) {
            Ok(manip_models::BundledArm::Planar(arm)) => {
                let arm = match &spec.base {
                    Some(b) => {
                        let b = vector(&kk("arm.base"), b, 2, "x, y")?;
                        PlanarChain::new(
                            arm.link_lengths(),
                            Vec2::new(b[0], b[1]),
                            arm.angle_convention(),
                        )
                        .map_err(|e| kinematics_error("arm.base", e))?
                    }
                    None => arm,
                };
                let limits = limits_of(prefix, spec, arm.dof(), arm.joint_limits())?;
                Ok(ScenarioArm::Planar(
                    arm.with_limits(&limits)
                        .map_err(|e| kinematics_error("arm", e))?,
                ))
            }
            Ok(manip_models::BundledArm::Spatial(chain)) => {
                spatial_with_limits(prefix, spec, chain, radius)
            }
            Err(_) => Err(ScenarioError::invalid(
                kk("arm.kind"),
                format!(
                    "unknown arm kind `{name}`; valid: planar, urdf, dh, or a bundled model ({})",
                    manip_models::MODELS.map(|m| m.name).join(", ")
                ),
            )),
        },
    }
}

fn spatial_with_limits(
    prefix: &str,
    spec: &ArmSpec,
    chain: SpatialChain,
    radius: f64,
) -> Result<ScenarioArm, ScenarioError> {
    if spec.position_limits.is_some() || spec.velocity_limits.is_some() {
        let limits = limits_of(prefix, spec, chain.dof(), chain.joint_limits())?;
        let joints = chain
            .joints()
            .iter()
            .zip(&limits)
            .map(|(j, l)| j.clone().with_limits(*l))
            .collect();
        let chain = SpatialChain::new(joints, *chain.world_from_base(), *chain.last_from_tip())
            .map_err(|e| ScenarioError::invalid(key(prefix, "arm"), e.to_string()))?;
        return Ok(ScenarioArm::Spatial(chain, radius));
    }
    Ok(ScenarioArm::Spatial(chain, radius))
}

fn build_planner(pk: &str, spec: &PlannerSpec) -> Result<PlannerChoice, ScenarioError> {
    let other_table = |name: &str, present: bool| -> Result<(), ScenarioError> {
        if present {
            Err(ScenarioError::invalid(
                format!("{pk}.{name}"),
                format!(
                    "a table for another method than `{:?}` would be unused; remove it",
                    spec.method
                ),
            ))
        } else {
            Ok(())
        }
    };
    let preset = match spec.preset.unwrap_or(PresetSpec::Corrected) {
        PresetSpec::Corrected => Preset::Corrected,
        PresetSpec::ThesisCode => Preset::ThesisCode,
    };
    match spec.method {
        MethodSpec::PseudoInverse => {
            other_table("steepest_descent", spec.steepest_descent.is_some())?;
            other_table("qp", spec.qp.is_some())?;
            let (gains, options) = pseudo_inverse_settings(pk, spec, preset)?;
            Ok(PlannerChoice::PseudoInverse(gains, options))
        }
        MethodSpec::SteepestDescent => {
            other_table("pseudo_inverse", spec.pseudo_inverse.is_some())?;
            other_table("qp", spec.qp.is_some())?;
            let s = spec.steepest_descent.as_ref().ok_or_else(|| {
                ScenarioError::invalid(
                    format!("{pk}.steepest_descent"),
                    "missing table: the gains k1, k2, d1, d2, a are required",
                )
            })?;
            let gains = SteepestDescentGains {
                k1: s.k1,
                k2: s.k2,
                d1: s.d1,
                d2: s.d2,
                a: s.a,
            };
            gains.validate().map_err(|e| {
                ScenarioError::invalid(format!("{pk}.steepest_descent"), e.to_string())
            })?;
            let mut options = match s.variant {
                None => SteepestDescentOptions::default(),
                Some(v) => SteepestDescentOptions::variant(match v {
                    1 => Fig213Variant::V1,
                    2 => Fig213Variant::V2,
                    3 => Fig213Variant::V3,
                    4 => Fig213Variant::V4,
                    5 => Fig213Variant::V5,
                    6 => Fig213Variant::V6,
                    other => {
                        return Err(ScenarioError::invalid(
                            format!("{pk}.steepest_descent.variant"),
                            format!("{other}: the Fig. 2.13 variants are 1 to 6"),
                        ));
                    }
                }),
            };
            if let Some(v) = s.obstacle_terms {
                options.obstacle_terms = match v {
                    ObstacleTermsSpec::AllLinks => ObstacleTerms::AllLinks,
                    ObstacleTermsSpec::NearestLink => ObstacleTerms::NearestLink,
                };
            }
            if let Some(v) = s.obstacle_potential {
                options.obstacle_potential = match v {
                    ObstaclePotentialSpec::Code => ObstaclePotential::Code,
                    ObstaclePotentialSpec::Inverse => ObstaclePotential::Inverse,
                };
            }
            if let Some(v) = s.gain_schedule {
                options.gain_schedule = v;
            }
            if let Some(v) = s.use_filter {
                options.use_filter = v;
            }
            Ok(PlannerChoice::SteepestDescent(gains, options))
        }
        MethodSpec::Qp => {
            other_table("steepest_descent", spec.steepest_descent.is_some())?;
            let (gains, mut options) = pseudo_inverse_settings(pk, spec, preset)?;
            // Every key of [planner.qp] has a written default; no table takes them all.
            let empty = crate::scenario_file::QpSpec::default();
            let q = spec.qp.as_ref().unwrap_or(&empty);
            let defaults = QpOptions::default();
            let qp = QpOptions {
                levels: match &q.levels {
                    None => defaults.levels.clone(),
                    Some(levels) => levels
                        .iter()
                        .map(|l| match l {
                            QpLevelSpec::Goal => QpLevel::Goal,
                            QpLevelSpec::Avoidance => QpLevel::Avoidance,
                        })
                        .collect(),
                },
                damping: q.damping.unwrap_or(defaults.damping),
                limit_gain: q.limit_gain.unwrap_or(defaults.limit_gain),
                influence_distance: q.influence_distance.unwrap_or(defaults.influence_distance),
                safety_distance: q.safety_distance.unwrap_or(defaults.safety_distance),
                damper_gain: q.damper_gain.unwrap_or(defaults.damper_gain),
                dampers: q.dampers.unwrap_or(defaults.dampers),
            };
            qp.validate()
                .map_err(|e| ScenarioError::invalid(format!("{pk}.qp"), e.to_string()))?;
            options.resolver = TaskResolver::Qp(qp);
            Ok(PlannerChoice::PseudoInverse(gains, options))
        }
    }
}

/// The task gains and options of `[planner.pseudo_inverse]` (the
/// pseudo-inverse and QP methods share them).
fn pseudo_inverse_settings(
    pk: &str,
    spec: &PlannerSpec,
    preset: Preset,
) -> Result<(PseudoInverseGains, PseudoInverseOptions), ScenarioError> {
    let p = spec.pseudo_inverse.as_ref().ok_or_else(|| {
        ScenarioError::invalid(
            format!("{pk}.pseudo_inverse"),
            "missing table: the gains k1..k4, dta, dug, dsoi are required",
        )
    })?;
    let gains = PseudoInverseGains {
        k1: p.k1,
        k2: p.k2,
        k3: p.k3,
        k4: p.k4,
        dta: p.dta,
        dug: p.dug,
        dsoi: p.dsoi,
    };
    gains
        .validate()
        .map_err(|e| ScenarioError::invalid(format!("{pk}.pseudo_inverse"), e.to_string()))?;
    let mut options = PseudoInverseOptions::preset(preset);
    if let Some(v) = p.null_update {
        options.null_update = match v {
            NullUpdateSpec::Eq => NullSpaceUpdate::Eq,
            NullUpdateSpec::Code => NullSpaceUpdate::Code,
        };
    }
    if let Some(v) = p.ee_obstacle_model {
        options.ee_obstacle_model = match v {
            EeModelSpec::Points => EndEffectorObstacleModel::Points,
            EeModelSpec::Polyline => EndEffectorObstacleModel::Polyline,
        };
    }
    if let Some(v) = p.goal_law {
        options.goal_law = match v {
            GoalLawSpec::Sqrt => GoalLaw::Sqrt,
            GoalLawSpec::Linear => GoalLaw::Linear,
        };
    }
    if let Some(v) = p.ee_avoid_law {
        options.ee_avoid_law = match v {
            EeAvoidLawSpec::Profile => EndEffectorAvoidLaw::Profile,
            EeAvoidLawSpec::InverseSquare => EndEffectorAvoidLaw::InverseSquare,
        };
    }
    let damping = p.damping.unwrap_or(0.05);
    options.inverse = match p.pinv.unwrap_or(PinvSpec::Closed) {
        PinvSpec::Closed => InverseMethod::Closed {
            det_tol: p.det_tol.unwrap_or(1e-9),
        },
        PinvSpec::Svd => InverseMethod::Svd {
            rtol: p.svd_rtol.unwrap_or(1e-12),
            atol: p.svd_atol.unwrap_or(1e-6),
        },
        PinvSpec::Damped => InverseMethod::Damped { damping },
        PinvSpec::Adaptive => InverseMethod::Adaptive {
            max_damping: damping,
            threshold: p.sigma_threshold.unwrap_or(0.05),
        },
    };
    options
        .inverse
        .validate()
        .map_err(|e| ScenarioError::invalid(format!("{pk}.pseudo_inverse"), e.to_string()))?;
    Ok((gains, options))
}

pub(crate) fn limit_violation(arm: &ScenarioArm, q: &[f64]) -> f64 {
    arm.limits()
        .iter()
        .zip(q)
        .map(|(l, &v)| l.position_violation(v))
        .fold(0.0, f64::max)
}
