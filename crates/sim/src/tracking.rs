//! The `[tracking]` part of a scenario: a geared planar model, a controller,
//! actuator uncertainty and the desired trajectory (a quintic, or the plan of
//! the scenario's planner).

use manip_control::{
    ActuatorUncertainty, ControlLaw, Controller, ControllerModel, NoiseMode, Quintic,
    TrackingRecord, TrackingSettings, TrackingSummary,
};
use manip_dynamics::{GearedPlanarModel, Integrator, Plant};

use crate::error::ScenarioError;
use crate::scenario::ArmSetup;
use crate::scenario_file::{
    ControllerModelSpec, ControllerSpec, DesiredSpec, IntegratorSpec, ModelSpec, NoiseModeSpec,
    PlantSpec, TrackingSpec,
};

/// The desired trajectory of a tracking run.
#[derive(Debug, Clone, PartialEq)]
pub enum DesiredChoice {
    /// A rest-to-rest quintic.
    Quintic(Quintic),
    /// The planner's output, interpolated linearly in time.
    Plan,
}

/// A validated `[tracking]` table.
#[derive(Debug, Clone)]
pub struct TrackingSetup {
    /// The plant model.
    pub model: GearedPlanarModel,
    /// The law.
    pub law: ControlLaw,
    /// λ used to record `s` and `V`.
    pub lambda: f64,
    /// Uncertainty size.
    pub noise: f64,
    /// Uncertainty draw.
    pub noise_mode: NoiseMode,
    /// Generator seed.
    pub seed: u32,
    /// Plant, integrator, dt, steps.
    pub settings: TrackingSettings,
    /// What to track.
    pub desired: DesiredChoice,
    /// Actual start (default: desired at t = 0).
    pub q0: Option<Vec<f64>>,
    /// Actual start rate (default: desired rate at t = 0).
    pub dq0: Option<Vec<f64>>,
}

fn bad(key: &str, message: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        key: format!("tracking.{key}"),
        message: message.into(),
    }
}

fn vector(key: &str, v: &[f64], n: usize) -> Result<Vec<f64>, ScenarioError> {
    if v.len() != n {
        return Err(bad(
            key,
            format!(
                "expected {n} values (one per joint of the tracking model), got {}",
                v.len()
            ),
        ));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(bad(
            &format!("{key}[{i}]"),
            format!("{} is not a finite number", v[i]),
        ));
    }
    Ok(v.to_vec())
}

fn number(key: &str, v: Option<f64>, what: &str) -> Result<f64, ScenarioError> {
    let v = v.ok_or_else(|| bad(key, format!("required for {what}")))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad(key, format!("{v} is not a finite number")))
    }
}

pub(crate) fn build_tracking(
    spec: &TrackingSpec,
    planned: Option<&ArmSetup>,
) -> Result<TrackingSetup, ScenarioError> {
    let model = match &spec.model {
        ModelSpec::Named(name) if name == "thesis-4link" => manip_models::thesis_4link_dynamics(),
        ModelSpec::Named(name) => {
            return Err(bad(
                "model",
                format!(
                    "unknown dynamic model `{name}`; bundled: thesis-4link, or give a [tracking.model] table"
                ),
            ));
        }
        ModelSpec::Inline(m) => GearedPlanarModel::new(
            &m.link_lengths,
            &m.masses,
            &m.com_distances,
            &m.inertias,
            &m.rotor_inertias,
            &m.gear_ratios,
        )
        .map_err(|e| bad("model", e.to_string()))?,
    };
    let n = model.dof();
    if !(spec.dt.is_finite() && spec.dt > 0.0) {
        return Err(bad(
            "dt",
            format!("{} must be a finite time step > 0", spec.dt),
        ));
    }
    if spec.steps == 0 {
        return Err(bad("steps", "must be at least 1"));
    }
    let controller_model = match spec
        .controller_model
        .unwrap_or(ControllerModelSpec::Listing)
    {
        ControllerModelSpec::Listing => ControllerModel::Listing,
        ControllerModelSpec::Effective => ControllerModel::Effective,
    };
    let lambda = match spec.lambda {
        Some(l) if !(l.is_finite() && l > 0.0) => {
            return Err(bad("lambda", format!("{l} must be finite and > 0")));
        }
        Some(l) => l,
        None if spec.controller == ControllerSpec::Sliding => {
            return Err(bad("lambda", "required for the sliding controller"));
        }
        None => 10.0,
    };
    let law = match spec.controller {
        ControllerSpec::Sliding => {
            let k = vector(
                "k",
                spec.k
                    .as_ref()
                    .ok_or_else(|| bad("k", "required for the sliding controller"))?,
                n,
            )?;
            let phi = vector(
                "phi",
                spec.phi
                    .as_ref()
                    .ok_or_else(|| bad("phi", "required for the sliding controller"))?,
                n,
            )?;
            let adaptive_phi = spec.adaptive_phi.unwrap_or(true);
            if adaptive_phi && lambda * spec.dt > 1.0 {
                return Err(bad(
                    "lambda",
                    "the adaptive boundary layer needs lambda·dt <= 1 (Q-C1)",
                ));
            }
            ControlLaw::Sliding {
                lambda,
                k,
                phi,
                adaptive_phi,
                model: controller_model,
            }
        }
        ControllerSpec::ComputedTorque => ControlLaw::ComputedTorque {
            kp: number("kp", spec.kp, "computed torque")?,
            kd: number("kd", spec.kd, "computed torque")?,
            ki: spec.ki.unwrap_or(0.0),
            model: controller_model,
        },
        ControllerSpec::Pid => ControlLaw::Pid {
            kp: number("kp", spec.kp, "PID")?,
            kd: number("kd", spec.kd, "PID")?,
            ki: spec.ki.unwrap_or(0.0),
            integral_limit: spec.integral_limit,
        },
    };
    Controller::new(law.clone(), n, lambda).map_err(|e| bad("controller", e.to_string()))?;
    let desired = match &spec.desired {
        DesiredSpec::Plan(word) if word == "plan" => {
            let Some(arm) = planned else {
                return Err(bad(
                    "desired",
                    "\"plan\" needs a planner: give [arm], [initial], [goal] and [planner], or a quintic",
                ));
            };
            if arm.arm.dof() != n {
                return Err(bad(
                    "desired",
                    format!(
                        "the planned arm has {} coordinates, the tracking model {n}",
                        arm.arm.dof()
                    ),
                ));
            }
            DesiredChoice::Plan
        }
        DesiredSpec::Plan(other) => {
            return Err(bad(
                "desired",
                format!("`{other}`: expected \"plan\" or {{ quintic = {{ from, to, duration }} }}"),
            ));
        }
        DesiredSpec::Quintic { quintic } => {
            if !(quintic.duration.is_finite() && quintic.duration > 0.0) {
                return Err(bad("desired.quintic.duration", "must be finite and > 0"));
            }
            DesiredChoice::Quintic(Quintic {
                start: vector("desired.quintic.from", &quintic.from, n)?,
                end: vector("desired.quintic.to", &quintic.to, n)?,
                duration: quintic.duration,
            })
        }
    };
    let noise = spec.noise.unwrap_or(0.0);
    if !noise.is_finite() {
        return Err(bad("noise", "must be finite"));
    }
    Ok(TrackingSetup {
        settings: TrackingSettings {
            plant: match spec.plant.unwrap_or(PlantSpec::Exact) {
                PlantSpec::Exact => Plant::Exact,
                PlantSpec::Code => Plant::Code,
            },
            integrator: match spec.integrator.unwrap_or(IntegratorSpec::Nystrom) {
                IntegratorSpec::Code => Integrator::Code,
                IntegratorSpec::Nystrom => Integrator::Nystrom,
                IntegratorSpec::Rk4 => Integrator::Rk4,
            },
            dt: spec.dt,
            steps: spec.steps,
        },
        model,
        law,
        lambda,
        noise,
        noise_mode: match spec.noise_mode.unwrap_or(NoiseModeSpec::Code) {
            NoiseModeSpec::Code => NoiseMode::Code,
            NoiseModeSpec::Uniform => NoiseMode::Uniform,
            NoiseModeSpec::Gain => NoiseMode::Gain,
        },
        seed: spec.seed.unwrap_or(1),
        desired,
        q0: spec.q0.as_ref().map(|v| vector("q0", v, n)).transpose()?,
        dq0: spec.dq0.as_ref().map(|v| vector("dq0", v, n)).transpose()?,
    })
}

/// Runs the tracking part; `plan` is the planner's trajectory for
/// `desired = "plan"` (row-major q, dq, ddq per planner step, and its dt).
pub(crate) fn run_tracking(
    setup: &TrackingSetup,
    plan: Option<(&crate::Trajectory, f64)>,
) -> Result<(TrackingRecord, TrackingSummary), ScenarioError> {
    let n = setup.model.dof();
    let mut controller = Controller::new(setup.law.clone(), n, setup.lambda)
        .map_err(|e| bad("controller", e.to_string()))?;
    let mut uncertainty = ActuatorUncertainty::new(setup.noise, setup.noise_mode, setup.seed);
    let quintic = match &setup.desired {
        DesiredChoice::Quintic(q) => q.clone(),
        DesiredChoice::Plan => {
            let (trajectory, dt) = plan.ok_or_else(|| bad("desired", "no plan to track"))?;
            return run_plan(setup, &mut controller, &mut uncertainty, trajectory, dt);
        }
    };
    let (mut q0, mut dq0, mut ddq0) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    quintic.sample(0.0, &mut q0, &mut dq0, &mut ddq0);
    let q0 = setup.q0.clone().unwrap_or(q0);
    let dq0 = setup.dq0.clone().unwrap_or(dq0);
    manip_control::run_tracking(
        &setup.model,
        &mut controller,
        &mut uncertainty,
        &quintic,
        &q0,
        &dq0,
        &setup.settings,
    )
    .map_err(|e| ScenarioError::Run {
        step: 0,
        message: e.to_string(),
    })
}

/// Tracks the plan: the planner's `q, q̇, q̈` interpolated linearly in time
/// (record `k` is the plan at `t = k·dt_plan`), held at its last `q` with
/// zero rates after its end.
fn run_plan(
    setup: &TrackingSetup,
    controller: &mut Controller,
    uncertainty: &mut ActuatorUncertainty,
    plan: &crate::Trajectory,
    plan_dt: f64,
) -> Result<(TrackingRecord, TrackingSummary), ScenarioError> {
    let n = setup.model.dof();
    let rows = plan.rows();
    let sample = |t: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]| {
        let x = t / plan_dt;
        let k = (x.floor().max(0.0) as usize).min(rows - 1);
        if k + 1 >= rows {
            q.copy_from_slice(&plan.row(rows - 1)[1..=n]);
            dq.fill(0.0);
            ddq.fill(0.0);
            return;
        }
        let w = x - k as f64;
        let (a, b) = (plan.row(k), plan.row(k + 1));
        for i in 0..n {
            q[i] = a[1 + i] + w * (b[1 + i] - a[1 + i]);
            dq[i] = a[1 + n + i] + w * (b[1 + n + i] - a[1 + n + i]);
            ddq[i] = a[1 + 2 * n + i] + w * (b[1 + 2 * n + i] - a[1 + 2 * n + i]);
        }
    };
    manip_control::run_tracking_with(
        &setup.model,
        controller,
        uncertainty,
        &sample,
        setup.q0.as_deref(),
        setup.dq0.as_deref(),
        &setup.settings,
    )
    .map_err(|e| ScenarioError::Run {
        step: 0,
        message: e.to_string(),
    })
}
