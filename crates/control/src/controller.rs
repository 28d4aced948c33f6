//! The tracking laws of chapter 3 on the geared planar model.
//!
//! Every law computes generalised forces `u5` on the absolute coordinates and
//! maps them to motor torques `u = UT u5` (GetTransMatrix, Q-Y6); gains are
//! per absolute coordinate.

use manip_dynamics::{GearedPlanarModel, GearedPlanarWorkspace};

use crate::error::{ControlError, check_gains};

/// Which model the model-based laws use (Q-C3, Q-Y4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ControllerModel {
    /// The listing's `M` and `Ch`, without the rotor inertia feed-forward.
    #[default]
    Listing,
    /// The true inertia `H_eff` (and `Ch`).
    Effective,
}

/// A tracking law and its gains.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlLaw {
    /// Sliding surface (eqs. 3.12–3.31, the listing's TorqueOutput):
    /// `s = ė + λ e`, `u5 = M q̈_r + Ch q̇_r − k sat(s/φ)`.
    Sliding {
        /// λ (1/s), scalar as in the listing (Q-C2).
        lambda: f64,
        /// Robust gains `k_i` (N·m).
        k: Vec<f64>,
        /// Initial (or constant) boundary layer `φ_i` (rad/s).
        phi: Vec<f64>,
        /// The listing's adaptive layer `φ ← φ + λ(|s| − φ) dt` (Q-C1); needs λ·dt ≤ 1.
        adaptive_phi: bool,
        /// Model used for `M`.
        model: ControllerModel,
    },
    /// Computed torque (eqs. 3.3–3.6): `u5 = M v + Ch q̇`,
    /// `v = q̈_d − k_D ė − k_P e − k_I ∫e`.
    ComputedTorque {
        /// k_P (1/s²).
        kp: f64,
        /// k_D (1/s).
        kd: f64,
        /// k_I (1/s³).
        ki: f64,
        /// Model used for `M`.
        model: ControllerModel,
    },
    /// Independent PID on every coordinate (eq. 3.1): `u5 = −k_P e − k_D ė − k_I ∫e`.
    Pid {
        /// k_P (N·m/rad).
        kp: f64,
        /// k_D (N·m·s/rad).
        kd: f64,
        /// k_I (N·m/(rad·s)).
        ki: f64,
        /// Anti-windup: the integral of each coordinate is clamped to ±this (rad·s).
        integral_limit: Option<f64>,
    },
}

/// What the desired trajectory asks at this instant.
#[derive(Debug, Clone, Copy)]
pub struct Desired<'a> {
    /// `q_d` (rad).
    pub q: &'a [f64],
    /// `q̇_d` (rad/s).
    pub dq: &'a [f64],
    /// `q̈_d` (rad/s²).
    pub ddq: &'a [f64],
}

/// Anything that turns a desired and a measured state into motor torques:
/// the closed loop ([`crate::run_tracking_with`]) runs any implementation.
/// Outputs are written into the implementor's own buffers (no allocation).
pub trait TrackingController {
    /// Computes the motor torques for the measured `(q, q̇)`; `ws` holds the
    /// plant model at `(q, q̇)`. `dt` (s) advances internal states.
    fn compute(
        &mut self,
        model: &GearedPlanarModel,
        ws: &GearedPlanarWorkspace,
        q: &[f64],
        dq: &[f64],
        desired: Desired<'_>,
        dt: f64,
    ) -> &[f64];

    /// Generalised forces of the last call (N·m).
    fn generalised_forces(&self) -> &[f64];

    /// Motor torques of the last call (N·m).
    fn motor_torques(&self) -> &[f64];

    /// The sliding variable `s = ė + λ e` of the last call (rad/s), for the records.
    fn sliding_variable(&self) -> &[f64];

    /// The boundary layer of the last call (rad/s); zeros when not applicable.
    fn boundary_layer(&self) -> &[f64];

    /// `V = sᵀ M s` of the last call.
    fn lyapunov(&self) -> f64;
}

/// A law with its state (boundary layer, integral) and its outputs.
#[derive(Debug, Clone)]
pub struct Controller {
    law: ControlLaw,
    lambda_for_s: f64,
    /// Sliding variable `s = ė + λ e` of the last call (recorded for every law).
    pub s: Vec<f64>,
    /// Boundary layer used by the last call (sliding; zeros otherwise).
    pub phi: Vec<f64>,
    /// Integral of the position error.
    pub integral: Vec<f64>,
    /// Generalised forces of the last call (N·m).
    pub generalised: Vec<f64>,
    /// Motor torques of the last call (N·m).
    pub motor: Vec<f64>,
    /// The robust term `−k sat(s/φ)` of the last sliding call.
    pub robust: Vec<f64>,
    /// `V = sᵀ M s` of the last call (GetV, Q-Y5).
    pub lyapunov: f64,
    reference: Vec<f64>,
    reference_rate: Vec<f64>,
    belief: Option<(GearedPlanarModel, GearedPlanarWorkspace)>,
}

/// `sat(s/φ)`, and `sgn(s)` (with `sgn(0) = 0`) for `φ ≤ 0` (Q-C1).
pub fn sat_over(s: f64, phi: f64) -> f64 {
    if phi > 0.0 {
        (s / phi).clamp(-1.0, 1.0)
    } else if s > 0.0 {
        1.0
    } else if s < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Controller {
    /// A controller for `n` coordinates. `lambda_for_s` is the λ used to
    /// record `s` and `V` for laws other than sliding.
    ///
    /// # Errors
    /// Gains of the wrong length or out of range (λ·dt ≤ 1 is checked by the
    /// closed loop, which knows dt).
    pub fn new(law: ControlLaw, n: usize, lambda_for_s: f64) -> Result<Controller, ControlError> {
        check_gains(&law, n)?;
        let phi = match &law {
            ControlLaw::Sliding { phi, .. } => phi.clone(),
            _ => vec![0.0; n],
        };
        Ok(Controller {
            lambda_for_s: match &law {
                ControlLaw::Sliding { lambda, .. } => *lambda,
                _ => lambda_for_s,
            },
            law,
            s: vec![0.0; n],
            phi,
            integral: vec![0.0; n],
            generalised: vec![0.0; n],
            motor: vec![0.0; n],
            robust: vec![0.0; n],
            lyapunov: 0.0,
            reference: vec![0.0; n],
            reference_rate: vec![0.0; n],
            belief: None,
        })
    }

    /// The same controller computing with its own model of the arm (for
    /// example [`GearedPlanarModel::with_parameter_errors`] of the plant):
    /// `M`, `Ch`, `H_eff`, `UT` and `V` then come from this model at the
    /// measured state, whatever workspace `compute` is given.
    ///
    /// # Errors
    /// [`ControlError::WrongLength`] if the model has another number of
    /// coordinates than the controller.
    pub fn with_model(mut self, model: GearedPlanarModel) -> Result<Controller, ControlError> {
        if model.dof() != self.s.len() {
            return Err(ControlError::WrongLength {
                name: "controller model",
                expected: self.s.len(),
                got: model.dof(),
            });
        }
        let ws = model.new_workspace();
        self.belief = Some((model, ws));
        Ok(self)
    }

    /// The law.
    pub fn law(&self) -> &ControlLaw {
        &self.law
    }

    /// Computes the motor torques for the measured `(q, q̇)`; `ws` must hold
    /// the model at `(q, q̇)` (after `GearedPlanarModel::update`). `dt` (s)
    /// advances the adaptive layer and the integral.
    ///
    /// # Panics
    /// If a model set with [`Controller::with_model`] has another size than
    /// the state.
    pub fn compute(
        &mut self,
        model: &GearedPlanarModel,
        ws: &GearedPlanarWorkspace,
        q: &[f64],
        dq: &[f64],
        desired: Desired<'_>,
        dt: f64,
    ) -> &[f64] {
        let mut belief = self.belief.take();
        let (model, ws) = match &mut belief {
            Some((own, own_ws)) => {
                // The measured state is finite (the plant produced it); a
                // failure here would be a length mismatch, a programmer error.
                own.update(own_ws, q, dq)
                    .expect("controller model of the plant's size");
                (&*own, &*own_ws)
            }
            None => (model, ws),
        };
        self.compute_with(model, ws, q, dq, desired, dt);
        self.belief = belief;
        &self.motor
    }

    fn compute_with(
        &mut self,
        model: &GearedPlanarModel,
        ws: &GearedPlanarWorkspace,
        q: &[f64],
        dq: &[f64],
        desired: Desired<'_>,
        dt: f64,
    ) {
        let n = model.dof();
        let lambda = self.lambda_for_s;
        for i in 0..n {
            // UpdateError: s = (q̇ − q̇_d) + λ (q − q_d).
            self.s[i] = (dq[i] - desired.dq[i]) + lambda * (q[i] - desired.q[i]);
        }
        let matrix = |m: ControllerModel| match m {
            ControllerModel::Listing => ws.inertia(),
            ControllerModel::Effective => ws.effective_inertia(),
        };
        match &self.law {
            ControlLaw::Sliding {
                lambda,
                k,
                adaptive_phi,
                model: which,
                ..
            } => {
                if *adaptive_phi {
                    // main(): explicit Euler of φ̇ = λ(|s| − φ), before the torque.
                    for i in 0..n {
                        self.phi[i] += (lambda * self.s[i].abs() - lambda * self.phi[i]) * dt;
                    }
                }
                let mm = matrix(*which);
                for i in 0..n {
                    self.reference[i] = desired.ddq[i] - lambda * (dq[i] - desired.dq[i]);
                    self.reference_rate[i] = desired.dq[i] - lambda * (q[i] - desired.q[i]);
                    self.robust[i] = -k[i] * sat_over(self.s[i], self.phi[i]);
                }
                for i in 0..n {
                    let inertia: f64 = (0..n).map(|j| mm[i * n + j] * self.reference[j]).sum();
                    let coriolis: f64 = (0..n)
                        .map(|j| ws.coriolis_matrix()[i * n + j] * self.reference_rate[j])
                        .sum();
                    self.generalised[i] = inertia + coriolis + self.robust[i];
                }
            }
            ControlLaw::ComputedTorque {
                kp,
                kd,
                ki,
                model: which,
            } => {
                let mm = matrix(*which);
                for i in 0..n {
                    self.integral[i] += (q[i] - desired.q[i]) * dt;
                    self.reference[i] = desired.ddq[i]
                        - kd * (dq[i] - desired.dq[i])
                        - kp * (q[i] - desired.q[i])
                        - ki * self.integral[i];
                }
                for i in 0..n {
                    let inertia: f64 = (0..n).map(|j| mm[i * n + j] * self.reference[j]).sum();
                    // h = Ch q̇ with the measured rate (Q-C3).
                    self.generalised[i] = inertia + ws.coriolis_forces()[i];
                }
            }
            ControlLaw::Pid {
                kp,
                kd,
                ki,
                integral_limit,
            } => {
                for i in 0..n {
                    let e = q[i] - desired.q[i];
                    self.integral[i] += e * dt;
                    if let Some(limit) = integral_limit {
                        self.integral[i] = self.integral[i].clamp(-limit, *limit);
                    }
                    self.generalised[i] =
                        -kp * e - kd * (dq[i] - desired.dq[i]) - ki * self.integral[i];
                }
            }
        }
        let ut = model.ut();
        for i in 0..n {
            self.motor[i] = (0..n).map(|j| ut[i * n + j] * self.generalised[j]).sum();
        }
        self.lyapunov = model.lyapunov(ws, &self.s);
    }
}

impl TrackingController for Controller {
    fn compute(
        &mut self,
        model: &GearedPlanarModel,
        ws: &GearedPlanarWorkspace,
        q: &[f64],
        dq: &[f64],
        desired: Desired<'_>,
        dt: f64,
    ) -> &[f64] {
        Controller::compute(self, model, ws, q, dq, desired, dt)
    }

    fn generalised_forces(&self) -> &[f64] {
        &self.generalised
    }

    fn motor_torques(&self) -> &[f64] {
        &self.motor
    }

    fn sliding_variable(&self) -> &[f64] {
        &self.s
    }

    fn boundary_layer(&self) -> &[f64] {
        &self.phi
    }

    fn lyapunov(&self) -> f64 {
        self.lyapunov
    }
}
