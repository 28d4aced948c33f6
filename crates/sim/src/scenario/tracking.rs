//! The `[tracking]` part of a scenario: a geared planar model, a controller,
//! actuator uncertainty and the desired trajectory (a quintic, or the plan of
//! the scenario's planner).

use manip_control::{
    ControlLaw, Controller, ControllerModel, NoiseMode, Quintic, TrackingSettings,
};
use manip_dynamics::{GearedPlanarModel, Integrator, Plant};

use super::file::{
    ControllerModelSpec, ControllerSpec, DesiredSpec, IntegratorSpec, ModelSpec, NoiseModeSpec,
    PlantSpec, TrackingSpec,
};
use crate::error::ScenarioError;

impl From<ControllerModelSpec> for ControllerModel {
    fn from(spec: ControllerModelSpec) -> ControllerModel {
        match spec {
            ControllerModelSpec::Listing => ControllerModel::Listing,
            ControllerModelSpec::Effective => ControllerModel::Effective,
        }
    }
}

impl From<PlantSpec> for Plant {
    fn from(spec: PlantSpec) -> Plant {
        match spec {
            PlantSpec::Exact => Plant::Exact,
            PlantSpec::Code => Plant::Code,
        }
    }
}

impl From<IntegratorSpec> for Integrator {
    fn from(spec: IntegratorSpec) -> Integrator {
        match spec {
            IntegratorSpec::Code => Integrator::Code,
            IntegratorSpec::Nystrom => Integrator::Nystrom,
            IntegratorSpec::Rk4 => Integrator::Rk4,
        }
    }
}

impl From<NoiseModeSpec> for NoiseMode {
    fn from(spec: NoiseModeSpec) -> NoiseMode {
        match spec {
            NoiseModeSpec::Code => NoiseMode::Code,
            NoiseModeSpec::Uniform => NoiseMode::Uniform,
            NoiseModeSpec::Gain => NoiseMode::Gain,
        }
    }
}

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

pub(crate) fn bad(key: &str, message: impl Into<String>) -> ScenarioError {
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
    super::finite(&format!("tracking.{key}"), v)?;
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

/// Validates `[tracking]`; `planned_dof` is the coordinate count of the
/// scenario's planned arm, if it has one (for `desired = "plan"`).
pub(crate) fn build_tracking(
    spec: &TrackingSpec,
    planned_dof: Option<usize>,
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
    super::check_steps("tracking.steps", spec.steps)?;
    let controller_model = ControllerModel::from(
        spec.controller_model
            .unwrap_or(ControllerModelSpec::Listing),
    );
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
    Controller::new(law.clone(), n, lambda).map_err(|e| {
        // The law's own checks name the gain: the key of the same name.
        let key = match &e {
            manip_control::ControlError::InvalidSetting { name, .. }
            | manip_control::ControlError::WrongLength { name, .. } => *name,
            manip_control::ControlError::NotFinite { what, .. } => *what,
            _ => "controller",
        };
        bad(key, e.to_string())
    })?;
    let desired = match &spec.desired {
        DesiredSpec::Plan(word) if word == "plan" => {
            let Some(planned_dof) = planned_dof else {
                return Err(bad(
                    "desired",
                    "\"plan\" needs a planner: give [arm], [initial], [goal] and [planner], or a quintic",
                ));
            };
            if planned_dof != n {
                return Err(bad(
                    "desired",
                    format!(
                        "the planned arm has {planned_dof} coordinates, the tracking model {n}"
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
    if !(noise.is_finite() && noise >= 0.0) {
        return Err(bad(
            "noise",
            format!("{noise} must be finite and >= 0 (a fraction of the commanded torque)"),
        ));
    }
    Ok(TrackingSetup {
        settings: TrackingSettings {
            plant: spec.plant.unwrap_or(PlantSpec::Exact).into(),
            integrator: spec.integrator.unwrap_or(IntegratorSpec::Nystrom).into(),
            dt: spec.dt,
            steps: spec.steps,
        },
        model,
        law,
        lambda,
        noise,
        noise_mode: spec.noise_mode.unwrap_or(NoiseModeSpec::Code).into(),
        seed: spec.seed.unwrap_or(1),
        desired,
        q0: spec.q0.as_ref().map(|v| vector("q0", v, n)).transpose()?,
        dq0: spec.dq0.as_ref().map(|v| vector("dq0", v, n)).transpose()?,
    })
}
