//! # manip
//!
//! Redundant robot arms, from the thesis *Manipulator control with obstacle
//! avoidance using local guidance* and past it: kinematics of planar and
//! spatial chains (code, DH, URDF), local planners that avoid obstacles
//! (task-priority pseudo-inverse, steepest descent), rigid-body dynamics, and
//! tracking controllers. This crate re-exports the workspace's libraries
//! under short names:
//!
//! | module | crate | what |
//! |---|---|---|
//! | [`kinematics`] | `manip-kinematics` | arms, forward kinematics, Jacobians, closest points |
//! | [`dynamics`] | `manip-dynamics` | CRBA, RNEA, Coriolis matrix, ABA; the thesis' geared model; integrators |
//! | [`planning`] | `manip-planning` | tasks, task-priority resolution, the thesis' two planners |
//! | [`control`] | `manip-control` | PID, computed torque, sliding surface, uncertainty, the closed loop |
//! | [`models`] | `manip-models` | bundled arms (thesis arms, UR5, Panda, iiwa) |
//! | [`sim`] | `manip-sim` | scenario files, the runner, CSV/JSON records, SVG plots, the HTML report |
//!
//! The walk below goes from a bundled arm to a planned, tracked and plotted
//! run; every step is a doc test.
//!
//! ## 1. An arm
//!
//! Arms implement [`kinematics::ArmModel`]: a model (lengths, joints) and a
//! workspace it fills at a configuration, so that queries never allocate.
//!
//! ```
//! use manip::kinematics::ArmModel;
//! let arm = manip::models::thesis_4link(); // 4 links in a horizontal plane, absolute angles
//! let mut ws = arm.new_workspace();
//! arm.update(&mut ws, &[0.3, 0.9, 1.5, 2.0])?;
//! let tip = arm.tip_position(&ws);
//! // Absolute angles: the tip is Σ l_i (cos λ_i, sin λ_i).
//! let (l, q) = ([0.25, 0.25, 0.25, 0.15], [0.3, 0.9, 1.5, 2.0]);
//! let x: f64 = (0..4).map(|i| l[i] * f64::cos(q[i])).sum();
//! let y: f64 = (0..4).map(|i| l[i] * f64::sin(q[i])).sum();
//! assert!((tip.x - x).abs() < 1e-15 && (tip.y - y).abs() < 1e-15);
//! # Ok::<(), manip::kinematics::KinematicsError>(())
//! ```
//!
//! ## 2. A plan around an obstacle
//!
//! The thesis' pseudo-inverse planner moves the end effector to the goal
//! (first priority) and pushes the nearest links away from obstacle points
//! (lower priorities, in the null space of the first). Each step advances a
//! [`planning::PlannerState`] (`q`, `q̇`, `q̈` of the desired trajectory).
//! The avoidance task of a short arm often passes near singular
//! configurations, where the thesis' closed-form inverse drives the rates
//! up; the adaptive damped inverse keeps this plan under 1.2 rad/s.
//!
//! ```
//! use manip::kinematics::Vec2;
//! use manip::planning::{InverseMethod, PlannerState, PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner};
//! let gains = PseudoInverseGains { k1: 0.3, k2: 0.2, k3: 0.2, k4: 0.2, dta: 0.05, dug: 0.15, dsoi: 0.4 };
//! let options = PseudoInverseOptions {
//!     inverse: InverseMethod::Adaptive { max_damping: 0.05, threshold: 0.05 },
//!     ..PseudoInverseOptions::default()
//! };
//! let arm = manip::models::thesis_4link();
//! let mut planner = PseudoInversePlanner::new(&arm, gains, options, 0.01)?;
//! let mut state = PlannerState::at_rest(&[0.3, 0.9, 1.5, 2.0]);
//! let (goal, obstacle) = (Vec2::new(0.1, 0.55), [Vec2::new(0.25, 0.45)]);
//! let (mut closest, mut peak) = (f64::INFINITY, 0.0f64);
//! for _ in 0..400 {
//!     let report = planner.step_among_points(&mut state, &goal, &obstacle)?;
//!     closest = closest.min(report.clearance);
//!     peak = state.dq.iter().fold(peak, |p, v| p.max(v.abs()));
//! }
//! assert!(peak < 1.2, "{peak} rad/s");
//! assert!(planner.report().goal_distance < 1e-4 && closest > 0.0);
//! # Ok::<(), manip::planning::PlanningError>(())
//! ```
//!
//! ## 3. Tracking it with the dynamic model
//!
//! The planned `(q, q̇, q̈)` is the desired trajectory of a controller on the
//! arm's dynamics (the thesis' geared 4-link model, with rotors and gears);
//! here the sliding-surface controller, with 30 % actuator uncertainty.
//!
//! ```
//! # use manip::kinematics::Vec2;
//! # use manip::planning::{InverseMethod, PlannerState, PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner};
//! use manip::control::{run_tracking_with, ActuatorUncertainty, ControlLaw, Controller, ControllerModel, NoiseMode, SampledTrajectory, TrackingSettings};
//! use manip::dynamics::{Integrator, Plant};
//! # let gains = PseudoInverseGains { k1: 0.3, k2: 0.2, k3: 0.2, k4: 0.2, dta: 0.05, dug: 0.15, dsoi: 0.4 };
//! # let options = PseudoInverseOptions { inverse: InverseMethod::Adaptive { max_damping: 0.05, threshold: 0.05 }, ..PseudoInverseOptions::default() };
//! # let arm = manip::models::thesis_4link();
//! # let mut planner = PseudoInversePlanner::new(&arm, gains, options, 0.01)?;
//! # let mut state = PlannerState::at_rest(&[0.3, 0.9, 1.5, 2.0]);
//! # let (goal, obstacle) = (Vec2::new(0.1, 0.55), [Vec2::new(0.25, 0.45)]);
//! // Record the plan at the planner's 10 ms period; the controller runs at
//! // 1 ms and reads it interpolated between samples (what `desired = "plan"` does).
//! let mut plan = SampledTrajectory::new(4, 0.01)?;
//! plan.push(&state.q, &state.dq, &state.ddq)?;
//! for _ in 0..400 {
//!     planner.step_among_points(&mut state, &goal, &obstacle)?;
//!     plan.push(&state.q, &state.dq, &state.ddq)?;
//! }
//! let desired = |t: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]| plan.sample(t, q, dq, ddq);
//! let model = manip::models::thesis_4link_dynamics();
//! let law = ControlLaw::Sliding {
//!     lambda: 10.0, k: vec![1.0, 0.8, 0.4, 0.1], phi: vec![0.05; 4], adaptive_phi: false,
//!     model: ControllerModel::Effective,
//! };
//! let mut controller = Controller::new(law, 4, 10.0)?;
//! let mut noise = ActuatorUncertainty::new(0.3, NoiseMode::Uniform, 1);
//! let settings = TrackingSettings { plant: Plant::Exact, integrator: Integrator::Nystrom, dt: 1e-3, steps: 4000 };
//! let (record, summary) = run_tracking_with(&model, &mut controller, &mut noise, &desired, None, None, &settings)?;
//! // 3.5 mm·rad at worst, when the plan starts from rest with a jump in q̇.
//! assert!(summary.max_tracking_error < 0.004, "{}", summary.max_tracking_error);
//! # let _ = record;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## 4. A plot
//!
//! [`sim::line_chart`] turns series into a self-contained SVG with labelled
//! axes and a legend (the `manip` command uses it for every figure).
//!
//! ```
//! use manip::sim::{Chart, Series, line_chart};
//! let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
//! let e: Vec<f64> = t.iter().map(|t| 0.01 * (-3.0 * t).exp()).collect();
//! let chart = Chart { title: "Tracking error", x_label: "t (s)", y_label: "e (rad)", log_y: false };
//! let svg = line_chart(&chart, &[Series { name: "joint 1", x: &t, y: &e }]);
//! assert!(svg.starts_with("<svg") && svg.contains("joint 1"));
//! ```
//!
//! ## 5. Or all of it from a scenario file
//!
//! The same pieces, described in TOML (`docs/scenario-format.md`), run by
//! [`sim::run`] — which is what `manip run FILE` and `manip demo` do, writing
//! `trajectory.csv`, `tracking.csv`, `summary.json` and SVG figures.
//!
//! ```
//! let text = manip::sim::bundled("thesis-track-sliding-60").unwrap().text;
//! let scenario = manip::sim::Scenario::from_toml(text, std::path::Path::new("."))?;
//! let run = manip::sim::run(&scenario)?;
//! let tracking = run.tracking.as_ref().unwrap();
//! assert!(tracking.summary.max_tracking_error < 0.01);
//! let figures = manip::sim::figures(&scenario, &run);
//! assert!(!figures.is_empty());
//! # Ok::<(), manip::sim::ScenarioError>(())
//! ```
//!
//! ## 6. Velocity IK on any arm in ten lines
//!
//! [`robot::Robot`] holds an arm's kinematics, dynamics, link capsules and
//! limits; [`planning::Ik`] takes tasks by priority level, obstacles by
//! name, and keeps the limits (docs/ik.md in the repository is the guide).
//!
//! ```rust
//! use manip::{kinematics::{SpatialObstacle, Vec3}, planning::{Ik, IkTask}};
//!
//! let robot = manip::models::panda(); // kinematics, dynamics, link capsules, limits
//! let mut ik = Ik::new(&robot)?; // hierarchical QP; position, speed and acceleration limits
//! ik.add_task(0, IkTask::position("tip", Vec3::new(0.5, -0.2, 0.3)))?;
//! ik.add_obstacle("ball", SpatialObstacle::ball(Vec3::new(0.35, -0.25, 0.45), 0.06)?)?;
//! let (mut ws, mut q) = (robot.new_workspace(), vec![0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]);
//! for _ in 0..500 {
//!     let report = ik.step(&mut ws, &q, 0.01)?; // joint rates for one 10 ms step
//!     assert!(report.clearance > 0.0 && robot.within_limits(&q));
//!     ik.integrate(&mut q, 0.01)?; // q += dt q̇, within the position limits
//! }
//! assert!(ik.step(&mut ws, &q, 0.01)?.position_error < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! See also `docs/` in the repository: conventions, each planner, dynamics,
//! tracking control and the thesis reproduction.
#![warn(missing_docs)]

/// The guides of `docs/`, whose examples run as doc tests of this crate.
#[cfg(doctest)]
mod guides {
    #[doc = include_str!("../../../docs/task-priority.md")]
    struct TaskPriority;
    #[doc = include_str!("../../../docs/steepest-descent.md")]
    struct SteepestDescent;
    #[doc = include_str!("../../../docs/qp.md")]
    struct Qp;
    #[doc = include_str!("../../../docs/dynamics.md")]
    struct Dynamics;
    #[doc = include_str!("../../../docs/tracking-control.md")]
    struct TrackingControl;
    #[doc = include_str!("../../../docs/conventions.md")]
    struct Conventions;
    #[doc = include_str!("../../../docs/ik.md")]
    struct Ik;
    #[doc = include_str!("../../../docs/collision.md")]
    struct Collision;
}

pub use manip_control as control;
pub use manip_dynamics as dynamics;
pub use manip_kinematics as kinematics;
pub use manip_models as models;
pub use manip_planning as planning;
pub use manip_robot as robot;
pub use manip_sim as sim;

/// The repository README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeDoctests;
