//! The scenario file schema (`docs/scenario-format.md`): plain serde structs.
//! Unknown keys are errors; absent optional keys take only the defaults the
//! format writes down.
//!
//! One struct or enum per table and choice of the format, each documented:
//! the whole schema in one file (longer than most), so that it reads as the
//! format does.

use serde::Deserialize;

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Scenario name (used in summaries).
    pub name: String,
    /// What the scenario shows.
    #[serde(default)]
    pub description: String,
    /// The arm (single-arm scenarios).
    pub arm: Option<ArmSpec>,
    /// Initial planner state.
    pub initial: Option<InitialSpec>,
    /// The goal.
    pub goal: Option<PointMotionSpec>,
    /// Several goals, each for a frame (instead of `goal`).
    pub goals: Option<Vec<PointMotionSpec>>,
    /// Obstacle points, in order.
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// The planner.
    pub planner: Option<PlannerSpec>,
    /// Tracking control of a geared planar arm.
    pub tracking: Option<TrackingSpec>,
    /// Dual-arm scenarios: one entry per arm.
    pub arms: Option<Vec<DualArmEntry>>,
    /// Dual arm: points per link of each arm seen by the other (default 1).
    pub points_per_link: Option<usize>,
}

/// `[arm]`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ArmSpec {
    /// `planar`, `urdf`, `dh` or a bundled model name.
    pub kind: String,
    /// Planar: `absolute` (default) or `relative`.
    pub angles: Option<AnglesSpec>,
    /// Planar: link lengths (m).
    pub link_lengths: Option<Vec<f64>>,
    /// Planar: base position (m), default `[0, 0]`.
    pub base: Option<Vec<f64>>,
    /// Position limits per coordinate (rad).
    pub position_limits: Option<Vec<[f64; 2]>>,
    /// Velocity limits per coordinate (rad/s).
    pub velocity_limits: Option<Vec<f64>>,
    /// URDF: path relative to the scenario file.
    pub urdf: Option<String>,
    /// URDF: base link.
    pub base_link: Option<String>,
    /// URDF: tip link.
    pub tip_link: Option<String>,
    /// DH: the convention, `standard` or `modified`.
    pub dh_convention: Option<String>,
    /// DH: rows `[a, alpha, d, theta_offset]`.
    pub dh: Option<Vec<[f64; 4]>>,
    /// Spatial arms: capsule radius of every link (m), default 0.
    pub link_radius: Option<f64>,
    /// Spatial arms: frames to add (tool frames, points on links).
    pub frames: Option<Vec<FrameSpec>>,
    /// Spatial arms: keep the arm off itself (default false).
    pub self_collision: Option<bool>,
    /// With `self_collision`: the shapes, `urdf` (default) or `capsules`.
    pub collision: Option<CollisionSpec>,
    /// With `self_collision`: an SRDF file whose `<disable_collisions>`
    /// pairs are not checked (path relative to the scenario file).
    pub srdf: Option<String>,
}

/// `arm.collision`: which shapes the arm checks against itself.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CollisionSpec {
    /// The URDF's `<collision>` elements (the bundled Panda's capsules).
    Urdf,
    /// A capsule of `link_radius` around each link's segment.
    Capsules,
}

/// Angle convention of a planar arm.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum AnglesSpec {
    /// λ, from the world x axis.
    Absolute,
    /// θ, joint angles.
    Relative,
}

/// `[initial]`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Coordinates (rad).
    pub q: Vec<f64>,
    /// Rates (rad/s), default zeros.
    pub dq: Option<Vec<f64>>,
    /// Accelerations (rad/s²), default zeros.
    pub ddq: Option<Vec<f64>>,
    /// Steepest-descent filter input state, default zeros.
    pub raw_rate: Option<Vec<f64>>,
    /// Run even when `q` is outside the arm's position limits (default false).
    pub allow_outside_limits: Option<bool>,
    /// Run even when the arm starts touching an obstacle (default false).
    pub allow_collision: Option<bool>,
}

/// `[goal]`: `x(t) = position + velocity·t`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PointMotionSpec {
    /// Position at t = 0 (m).
    pub position: Vec<f64>,
    /// Velocity (m/s), default zero.
    pub velocity: Option<Vec<f64>>,
    /// Spatial arms: the frame the goal is for (default: the tip).
    pub frame: Option<String>,
}

/// `[[arm.frames]]`: a frame placed on another.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FrameSpec {
    /// Its name.
    pub name: String,
    /// The frame it is placed on.
    pub parent: String,
    /// Its position on the parent (m).
    pub xyz: [f64; 3],
    /// Its roll, pitch, yaw on the parent (rad).
    pub rpy: Option<[f64; 3]>,
}

/// `[[obstacles]]`.
#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Spatial scenarios: the shape, default `ball`.
    pub shape: Option<ShapeSpec>,
    /// Position at t = 0 (m): a ball's or box's centre, a mesh's origin, a
    /// point on a half-space's plane; capsules and cylinders take `from`
    /// and `to` instead.
    pub position: Option<Vec<f64>>,
    /// Velocity (m/s), default zero.
    pub velocity: Option<Vec<f64>>,
    /// Ball, capsule, cylinder: radius (m); a ball's default is 0 (a point).
    pub radius: Option<f64>,
    /// Box: half the side lengths (m).
    pub half_extents: Option<[f64; 3]>,
    /// Box, mesh: roll, pitch, yaw (rad), default zeros.
    pub rpy: Option<[f64; 3]>,
    /// Capsule, cylinder: one end of the axis at t = 0 (m).
    pub from: Option<[f64; 3]>,
    /// Capsule, cylinder: the other end (m).
    pub to: Option<[f64; 3]>,
    /// Half-space: the outward normal of its plane.
    pub normal: Option<[f64; 3]>,
    /// Mesh: an STL or OBJ file (relative to the scenario file), used as
    /// its convex hull.
    pub mesh: Option<String>,
    /// Mesh: scale per axis, default `[1, 1, 1]`.
    pub scale: Option<[f64; 3]>,
}

/// `obstacles.shape`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ShapeSpec {
    /// A ball (or a point, radius 0).
    Ball,
    /// A box.
    Box,
    /// A capsule.
    Capsule,
    /// A cylinder.
    Cylinder,
    /// A half-space (a table top, a wall).
    HalfSpace,
    /// The convex hull of a mesh file.
    Mesh,
}

/// `planner.method`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum MethodSpec {
    /// The task-priority planner.
    PseudoInverse,
    /// The steepest-descent planner.
    SteepestDescent,
    /// The thesis' tasks resolved by QP under joint limits and collision
    /// dampers (`[planner.pseudo_inverse]` gives the task gains).
    Qp,
}

/// `planner.preset`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum PresetSpec {
    /// Fixes what contradicts the thesis' equations (default).
    Corrected,
    /// Reproduces the listing.
    ThesisCode,
}

/// `[planner]`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlannerSpec {
    /// The method.
    pub method: MethodSpec,
    /// The preset, default `corrected`.
    pub preset: Option<PresetSpec>,
    /// Time step (s).
    pub dt: f64,
    /// Number of steps.
    pub steps: usize,
    /// `[planner.pseudo_inverse]`.
    pub pseudo_inverse: Option<PseudoInverseSpec>,
    /// `[planner.steepest_descent]`.
    pub steepest_descent: Option<SteepestDescentSpec>,
    /// `[planner.qp]`.
    pub qp: Option<QpSpec>,
    /// With `arm.self_collision`: the distance (m) within which pairs of
    /// the arm's shapes are acted on; default `dug` (pseudo-inverse) or
    /// `influence_distance` (qp), required for steepest descent.
    pub self_influence: Option<f64>,
}

/// `[planner.qp]`: levels, damping, limits and velocity dampers.
#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct QpSpec {
    /// The solver, default `active-set`.
    pub backend: Option<QpBackendSpec>,
    /// Priority order of the task groups, default `["goal", "avoidance"]`.
    pub levels: Option<Vec<QpLevelSpec>>,
    /// Damping of every level, default 1e-6.
    pub damping: Option<f64>,
    /// Position limits → velocity bounds over one step, default 0.5.
    pub limit_gain: Option<f64>,
    /// `d_i` (m), default 0.25.
    pub influence_distance: Option<f64>,
    /// `d_s` (m), default 0.05.
    pub safety_distance: Option<f64>,
    /// `ξ` (m/s), default 1.0.
    pub damper_gain: Option<f64>,
    /// Dampers on this many nearest links, default 3.
    pub dampers: Option<usize>,
}

/// `[planner.qp] backend`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum QpBackendSpec {
    /// The warm-started dual active-set solver.
    ActiveSet,
    /// clarabel's interior-point method.
    Clarabel,
}

/// A level of `[planner.qp]`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum QpLevelSpec {
    /// The end-effector task.
    Goal,
    /// The avoidance tasks.
    Avoidance,
}

/// `[planner.pseudo_inverse]` (docs/thesis-notes.md §4).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PseudoInverseSpec {
    /// Goal gain.
    pub k1: f64,
    /// End-effector avoidance gain.
    pub k2: f64,
    /// Nearest-link avoidance speed (m/s).
    pub k3: f64,
    /// Second-nearest-link avoidance speed (m/s).
    pub k4: f64,
    /// Full-speed distance (m).
    pub dta: f64,
    /// Influence distance (m).
    pub dug: f64,
    /// Accepted, unused (Q-P8).
    pub dsoi: f64,
    /// `eq` | `code`.
    pub null_update: Option<NullUpdateSpec>,
    /// `points` | `polyline`.
    pub ee_obstacle_model: Option<EeModelSpec>,
    /// `sqrt` | `linear`.
    pub goal_law: Option<GoalLawSpec>,
    /// `profile` | `inverse_square`.
    pub ee_avoid_law: Option<EeAvoidLawSpec>,
    /// `closed` | `svd` | `damped` | `adaptive`.
    pub pinv: Option<PinvSpec>,
    /// Closed form threshold, default 1e-9.
    pub det_tol: Option<f64>,
    /// SVD relative tolerance, default 1e-12.
    pub svd_rtol: Option<f64>,
    /// SVD absolute tolerance, default 1e-6.
    pub svd_atol: Option<f64>,
    /// Damped: λ; adaptive: λ_max. Default 0.05.
    pub damping: Option<f64>,
    /// Adaptive: ε, default 0.05.
    pub sigma_threshold: Option<f64>,
}

/// `null_update`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum NullUpdateSpec {
    /// Eq. 2.30.
    Eq,
    /// The listing.
    Code,
}

/// `ee_obstacle_model`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum EeModelSpec {
    /// Isolated points.
    Points,
    /// The polyline through the points.
    Polyline,
}

/// `goal_law`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GoalLawSpec {
    /// `k1/√d (x_g − x_e)`.
    Sqrt,
    /// `k1 (x_g − x_e)`.
    Linear,
}

/// `ee_avoid_law`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum EeAvoidLawSpec {
    /// GetV0 profile.
    Profile,
    /// Eq. 2.36.
    InverseSquare,
}

/// `pinv`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PinvSpec {
    /// The listing's closed form.
    Closed,
    /// Truncated SVD.
    Svd,
    /// Damped least squares.
    Damped,
    /// Variable damping.
    Adaptive,
}

/// `[planner.steepest_descent]` (docs/thesis-notes.md §5).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SteepestDescentSpec {
    /// Goal gain.
    pub k1: f64,
    /// Obstacle gain.
    pub k2: f64,
    /// Obstacle term off below this goal distance (m).
    pub d1: f64,
    /// Schedules reach 1 here (m).
    pub d2: f64,
    /// Filter bandwidth (rad/s).
    pub a: f64,
    /// A Fig. 2.13 variant `1`–`6` (sets the three switches; explicit
    /// switches below override it).
    pub variant: Option<u8>,
    /// `all_links` | `nearest_link`.
    pub obstacle_terms: Option<ObstacleTermsSpec>,
    /// `code` | `inverse`.
    pub obstacle_potential: Option<ObstaclePotentialSpec>,
    /// Gain schedule, default true.
    pub gain_schedule: Option<bool>,
    /// Low-pass filter, default true.
    pub use_filter: Option<bool>,
}

/// `obstacle_terms`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleTermsSpec {
    /// Eq. 2.44.
    AllLinks,
    /// Eq. 2.42.
    NearestLink,
}

/// `obstacle_potential`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ObstaclePotentialSpec {
    /// The listing's log barrier.
    Code,
    /// The gradient of k2/d.
    Inverse,
}

/// One `[[arms]]` entry of a dual-arm scenario.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DualArmEntry {
    /// The arm.
    pub arm: ArmSpec,
    /// Its initial state.
    pub initial: InitialSpec,
    /// Its goal.
    pub goal: PointMotionSpec,
    /// Its own obstacles (besides the other arm).
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// Its planner (pseudo-inverse).
    pub planner: PlannerSpec,
}

/// `[tracking]`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrackingSpec {
    /// `exact` (default) | `code` (the geared planar model only).
    pub plant: Option<PlantSpec>,
    /// A bundled dynamic model name (`thesis-4link`) or an inline table; none
    /// for a spatial arm, which is tracked on its own rigid-body model.
    pub model: Option<ModelSpec>,
    /// `code` | `nystrom` (default for the geared model) | `rk4` (default for
    /// spatial arms) | `semi_implicit_euler`.
    pub integrator: Option<IntegratorSpec>,
    /// Control period (s).
    pub dt: f64,
    /// Control steps.
    pub steps: usize,
    /// `"plan"` or `{ quintic = { from, to, duration } }`.
    pub desired: DesiredSpec,
    /// `sliding` | `computed-torque` | `pid`, or a `[tracking.controller]`
    /// table with the law and its gains.
    pub controller: ControllerEntry,
    /// Sliding: λ (1/s); also used to record `s` and `V` for the other laws (default 10).
    pub lambda: Option<f64>,
    /// Sliding: robust gains (N·m).
    pub k: Option<Vec<f64>>,
    /// Sliding: boundary layer (rad/s), initial value when adaptive.
    pub phi: Option<Vec<f64>>,
    /// Sliding: the listing's adaptive layer (default true).
    pub adaptive_phi: Option<bool>,
    /// Computed torque / PID: k_P.
    pub kp: Option<f64>,
    /// Computed torque / PID: k_D.
    pub kd: Option<f64>,
    /// Computed torque / PID: k_I (default 0).
    pub ki: Option<f64>,
    /// PID: anti-windup clamp of the integral (rad·s).
    pub integral_limit: Option<f64>,
    /// Model-based laws: `listing` (default, M and Ch) | `effective` (H_eff).
    pub controller_model: Option<ControllerModelSpec>,
    /// Actuator uncertainty (default 0).
    pub noise: Option<f64>,
    /// `code` (default) | `uniform` | `gain`.
    pub noise_mode: Option<NoiseModeSpec>,
    /// Seed of the Microsoft C generator (default 1).
    pub seed: Option<u32>,
    /// Actual start (default: the desired start, eq. 3.13).
    pub q0: Option<Vec<f64>>,
    /// Actual start rate (default: the desired rate at t = 0).
    pub dq0: Option<Vec<f64>>,
    /// Spatial arms: `sampled` (default) | `continuous`.
    pub timing: Option<TimingSpec>,
    /// Spatial arms: joint-torque limits (N·m), one per joint.
    pub torque_limits: Option<Vec<f64>>,
    /// Spatial arms, PID: add the belief model's gravity torques (default true).
    pub gravity_compensation: Option<bool>,
    /// Spatial arms: `articulated` (default) | `cholesky`.
    pub forward_dynamics: Option<ForwardDynamicsSpec>,
    /// Model errors, friction and sensor noise.
    pub uncertainty: Option<UncertaintySpec>,
}

/// `tracking.timing`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TimingSpec {
    /// Once per control period, held.
    Sampled,
    /// At every integrator stage.
    Continuous,
}

/// `tracking.forward_dynamics`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ForwardDynamicsSpec {
    /// The articulated-body algorithm.
    Articulated,
    /// CRBA, RNEA and a Cholesky solve.
    Cholesky,
}

/// `[tracking.uncertainty]`.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Relative error of the belief model's link masses.
    pub mass_error: Option<f64>,
    /// Relative error of the belief model's centres of mass.
    pub com_error: Option<f64>,
    /// Relative error of the belief model's link inertias.
    pub inertia_error: Option<f64>,
    /// `uniform` (default) | `gain`.
    pub error_draw: Option<ErrorDrawSpec>,
    /// Seed of the model-error draws (default 1).
    pub error_seed: Option<u64>,
    /// Plant: Coulomb friction per joint (N·m).
    pub coulomb_friction: Option<Vec<f64>>,
    /// Plant: viscous friction per joint (N·m·s/rad).
    pub viscous_friction: Option<Vec<f64>>,
    /// Sensor noise on the angles (rad, standard deviation).
    pub q_noise: Option<f64>,
    /// Sensor noise on the rates (rad/s, standard deviation).
    pub dq_noise: Option<f64>,
    /// Seed of the sensor noise (default 1).
    pub noise_seed: Option<u64>,
}

/// `tracking.uncertainty.error_draw`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ErrorDrawSpec {
    /// Uniform factors in [1 − e, 1 + e].
    Uniform,
    /// Every factor 1 + e.
    Gain,
}

/// `tracking.model`: a bundled model's name or an inline table.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelSpec {
    /// A bundled model.
    Named(String),
    /// The listing's GetParameter data.
    Inline(InlineModelSpec),
}

/// A string or a table, told apart by the value itself, so that a bad key
/// in the table is reported as such (not as "no variant matched").
impl<'de> Deserialize<'de> for ModelSpec {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        match toml::Value::deserialize(deserializer)? {
            toml::Value::String(name) => Ok(ModelSpec::Named(name)),
            table @ toml::Value::Table(_) => table
                .try_into::<InlineModelSpec>()
                .map(ModelSpec::Inline)
                .map_err(|e| D::Error::custom(e.message())),
            other => Err(D::Error::custom(format!(
                "expected a bundled model name or a [tracking.model] table, got a {}",
                other.type_str()
            ))),
        }
    }
}

/// `[tracking.model]`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InlineModelSpec {
    /// Link lengths (m).
    pub link_lengths: Vec<f64>,
    /// Masses (kg).
    pub masses: Vec<f64>,
    /// Joint to centre of mass (m).
    pub com_distances: Vec<f64>,
    /// Inertias about the joints (kg·m²).
    pub inertias: Vec<f64>,
    /// Rotor inertias (kg·m²).
    pub rotor_inertias: Vec<f64>,
    /// Gear ratios.
    pub gear_ratios: Vec<f64>,
}

/// `tracking.desired`: `"plan"` or `{ quintic = { from, to, duration } }`.
#[derive(Debug, Clone, PartialEq)]
pub enum DesiredSpec {
    /// `"plan"`.
    Plan(String),
    /// `{ quintic = { … } }`.
    Quintic {
        /// The quintic.
        quintic: QuinticSpec,
    },
}

/// The table form of `tracking.desired`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DesiredTable {
    quintic: QuinticSpec,
}

/// A string or a table, told apart by the value itself (as [`ModelSpec`]).
impl<'de> Deserialize<'de> for DesiredSpec {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        match toml::Value::deserialize(deserializer)? {
            toml::Value::String(word) => Ok(DesiredSpec::Plan(word)),
            table @ toml::Value::Table(_) => table
                .try_into::<DesiredTable>()
                .map(|t| DesiredSpec::Quintic { quintic: t.quintic })
                .map_err(|e| D::Error::custom(e.message())),
            other => Err(D::Error::custom(format!(
                "expected \"plan\" or {{ quintic = {{ from, to, duration }} }}, got a {}",
                other.type_str()
            ))),
        }
    }
}

/// A rest-to-rest quintic.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct QuinticSpec {
    /// Start (rad).
    pub from: Vec<f64>,
    /// End (rad).
    pub to: Vec<f64>,
    /// Move time (s).
    pub duration: f64,
}

/// `tracking.plant`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PlantSpec {
    /// Lagrangian.
    Exact,
    /// The listing's dyn.
    Code,
}

/// `tracking.integrator`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorSpec {
    /// The listing's RungeKutta.
    Code,
    /// A&S 25.5.20.
    Nystrom,
    /// Classical RK4.
    Rk4,
    /// Semi-implicit Euler.
    SemiImplicitEuler,
}

/// `tracking.controller`: the law's name (its gains then are keys of
/// `[tracking]`), or a `[tracking.controller]` table.
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerEntry {
    /// `controller = "sliding"`.
    Law(ControllerSpec),
    /// `[tracking.controller]`.
    Table(ControllerTable),
}

/// A string or a table, told apart by the value itself (as [`ModelSpec`]).
impl<'de> Deserialize<'de> for ControllerEntry {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        match toml::Value::deserialize(deserializer)? {
            word @ toml::Value::String(_) => word
                .try_into::<ControllerSpec>()
                .map(ControllerEntry::Law)
                .map_err(|e| D::Error::custom(e.message())),
            table @ toml::Value::Table(_) => table
                .try_into::<ControllerTable>()
                .map(ControllerEntry::Table)
                .map_err(|e| D::Error::custom(e.message())),
            other => Err(D::Error::custom(format!(
                "expected a law (\"sliding\", \"computed-torque\", \"pid\") or a [tracking.controller] table, got a {}",
                other.type_str()
            ))),
        }
    }
}

impl ControllerEntry {
    /// The law.
    pub fn law(&self) -> ControllerSpec {
        match self {
            ControllerEntry::Law(law) => *law,
            ControllerEntry::Table(table) => table.law,
        }
    }
}

/// `[tracking.controller]`: the law and its gains, the same keys with the
/// same meaning as in `[tracking]` (each gain given in one place only).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControllerTable {
    /// `sliding` | `computed-torque` | `pid`.
    pub law: ControllerSpec,
    /// λ (1/s).
    pub lambda: Option<f64>,
    /// Sliding: robust gains (N·m).
    pub k: Option<Vec<f64>>,
    /// Sliding: boundary layer (rad/s).
    pub phi: Option<Vec<f64>>,
    /// Sliding: the adaptive layer.
    pub adaptive_phi: Option<bool>,
    /// k_P.
    pub kp: Option<f64>,
    /// k_D.
    pub kd: Option<f64>,
    /// k_I.
    pub ki: Option<f64>,
    /// PID: anti-windup clamp (rad·s).
    pub integral_limit: Option<f64>,
    /// Spatial arms, PID: gravity compensation.
    pub gravity_compensation: Option<bool>,
    /// Spatial arms: joint-torque limits (N·m).
    pub torque_limits: Option<Vec<f64>>,
}

/// `tracking.controller`'s law.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerSpec {
    /// Sliding surface.
    Sliding,
    /// Computed torque.
    ComputedTorque,
    /// PID.
    Pid,
}

/// `tracking.controller_model`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ControllerModelSpec {
    /// M and Ch of the listing.
    Listing,
    /// H_eff.
    Effective,
}

/// `tracking.noise_mode`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum NoiseModeSpec {
    /// Integer division (the listing).
    Code,
    /// Uniform draw.
    Uniform,
    /// Constant gain.
    Gain,
}
