//! The desired state a local planner carries from step to step.

use crate::error::{PlanningError, check_length};

/// The planned trajectory's state: desired angles, rates and accelerations
/// (the listing's `qd, dqd, ddqd`), plus the steepest-descent filter's input
/// state (`dqd1`, the raw rate before the low-pass filter; unused by the
/// pseudo-inverse planner).
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerState {
    /// Desired coordinates (rad).
    pub q: Vec<f64>,
    /// Desired rates (rad/s).
    pub dq: Vec<f64>,
    /// Desired accelerations (rad/s²).
    pub ddq: Vec<f64>,
    /// Raw (unfiltered) rate of the previous step (rad/s), Q-S1.
    pub raw_rate: Vec<f64>,
}

impl PlannerState {
    /// At rest at `q` (Q-G4: `dqd0 = 0`, `ddqd0 = 0`, raw rate 0).
    pub fn at_rest(q: &[f64]) -> PlannerState {
        let n = q.len();
        PlannerState {
            q: q.to_vec(),
            dq: vec![0.0; n],
            ddq: vec![0.0; n],
            raw_rate: vec![0.0; n],
        }
    }

    /// Checks that every vector has `dof` finite entries.
    ///
    /// # Errors
    /// [`PlanningError::WrongLength`] or [`PlanningError::NotFinite`] naming
    /// the vector.
    pub fn validate(&self, dof: usize) -> Result<(), PlanningError> {
        check_length("q", &self.q, dof)?;
        check_length("dq", &self.dq, dof)?;
        check_length("ddq", &self.ddq, dof)?;
        check_length("raw_rate", &self.raw_rate, dof)
    }

    /// The first half of a planner step (Q-P9): `q ← q + dq dt + ½ ddq dt²`
    /// with the previous rate and acceleration.
    pub fn advance(&mut self, dt: f64) {
        for ((q, dq), ddq) in self.q.iter_mut().zip(&self.dq).zip(&self.ddq) {
            *q += dq * dt + 0.5 * ddq * dt * dt;
        }
    }

    /// The last part of a step: the new rate, and the acceleration by
    /// difference `ddq = (dq_new − dq_old)/dt`.
    pub fn set_rate(&mut self, dq_new: &[f64], dt: f64) {
        for ((dq, ddq), new) in self.dq.iter_mut().zip(self.ddq.iter_mut()).zip(dq_new) {
            *ddq = (new - *dq) / dt;
            *dq = *new;
        }
    }
}
