//! The tracking part of a run: the controller on the plant, tracking a
//! quintic or the planner's plan.

use manip_control::{ActuatorUncertainty, Controller, TrackingRecord, TrackingSummary};

use super::Trajectory;
use crate::error::ScenarioError;
use crate::scenario::tracking::{DesiredChoice, TrackingSetup, bad};

/// Runs the tracking part; `plan` is the planner's trajectory for
/// `desired = "plan"` (row-major q, dq, ddq per planner step, and its dt).
pub(crate) fn run_tracking(
    setup: &TrackingSetup,
    plan: Option<(&Trajectory, f64)>,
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
    .map_err(tracking_failure)
}

/// Tracks the plan: the planner's `q, q̇, q̈` interpolated linearly in time
/// (record `k` is the plan at `t = k·dt_plan`), held at its last `q` with
/// zero rates after its end.
fn run_plan(
    setup: &TrackingSetup,
    controller: &mut Controller,
    uncertainty: &mut ActuatorUncertainty,
    plan: &Trajectory,
    plan_dt: f64,
) -> Result<(TrackingRecord, TrackingSummary), ScenarioError> {
    let plan = plan.sampled(plan_dt, setup.model.dof())?;
    let sample = |t: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]| {
        plan.sample(t, q, dq, ddq);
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
    .map_err(tracking_failure)
}

/// A failed tracking run: the control step it failed at (0 when it failed
/// before the first).
fn tracking_failure(error: manip_control::ControlError) -> ScenarioError {
    ScenarioError::Run {
        step: error.step().unwrap_or(0),
        source: error.into(),
    }
}
