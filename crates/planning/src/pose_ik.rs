//! Position IK to a target pose: damped least-squares steps on a frame's
//! pose error, joint position limits, and restarts from random
//! configurations within the limits until the tolerances are met or the
//! budget is spent.

use std::time::{Duration, Instant};

use manip_kinematics::nalgebra::{DMatrix, Matrix6, Vector6};
use manip_kinematics::{
    ArmModel, FrameId, FrameReference, Pose3, SpatialChain, SpatialWorkspace, rotation_vector,
};

use crate::error::{PlanningError, check_finite};

/// How [`PoseIk::solve`] searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseIkOptions {
    /// Position tolerance (m).
    pub position_tolerance: f64,
    /// Orientation tolerance (rad).
    pub orientation_tolerance: f64,
    /// Iterations per attempt.
    pub max_iterations: usize,
    /// Attempts from random configurations after the first (from `q0`).
    pub restarts: usize,
    /// Damping of the least-squares step (m or rad; larger is steadier and
    /// slower near singularities).
    pub damping: f64,
    /// Largest change of a joint in one iteration (rad or m).
    pub max_step: f64,
    /// Seed of the restarts' configurations.
    pub seed: u64,
    /// Wall-clock budget; `None`: iterations only.
    pub time_budget: Option<Duration>,
}

impl Default for PoseIkOptions {
    fn default() -> PoseIkOptions {
        PoseIkOptions {
            position_tolerance: 1e-4,
            orientation_tolerance: 1e-3,
            max_iterations: 40,
            restarts: 100,
            damping: 1e-3,
            max_step: 0.3,
            seed: 1,
            time_budget: None,
        }
    }
}

/// What a solve found.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PoseIkReport {
    /// Whether both tolerances were met.
    pub success: bool,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Attempts made (1 + restarts used).
    pub attempts: usize,
    /// Position error of the returned configuration (m).
    pub position_error: f64,
    /// Orientation error of the returned configuration (rad).
    pub orientation_error: f64,
}

/// The buffers of a pose IK on one chain (allocated once).
#[derive(Debug, Clone)]
pub struct PoseIk {
    ws: SpatialWorkspace,
    jacobian: DMatrix<f64>,
    q: Vec<f64>,
    best: Vec<f64>,
    step: Vec<f64>,
}

/// SplitMix64 (Steele, Lea and Flood 2014): the restarts' draws.
fn next_unit(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

impl PoseIk {
    /// Buffers for `chain`.
    pub fn new(chain: &SpatialChain) -> PoseIk {
        let n = chain.dof();
        PoseIk {
            ws: chain.new_workspace(),
            jacobian: DMatrix::zeros(6, n),
            q: vec![0.0; n],
            best: vec![0.0; n],
            step: vec![0.0; n],
        }
    }

    /// The configuration of the last solve (the best one found).
    pub fn solution(&self) -> &[f64] {
        &self.best
    }

    /// Puts frame `frame` of `chain` at `target`, from `q0` first and then
    /// from random configurations within the position limits (joints
    /// without finite limits draw in `[−π, π]`). Every iterate stays within
    /// the limits. The best configuration found is [`PoseIk::solution`].
    ///
    /// # Errors
    /// Wrong length or non-finite `q0`, a non-finite target or bad options
    /// ([`PlanningError::InvalidSetting`]).
    pub fn solve(
        &mut self,
        chain: &SpatialChain,
        frame: FrameId,
        target: &Pose3,
        q0: &[f64],
        options: &PoseIkOptions,
    ) -> Result<PoseIkReport, PlanningError> {
        let n = chain.dof();
        if q0.len() != n {
            return Err(PlanningError::WrongLength {
                what: "q0",
                expected: n,
                got: q0.len(),
            });
        }
        check_finite("q0", q0)?;
        check_finite("target", target.translation.vector.as_slice())?;
        check_finite("target", target.rotation.matrix().as_slice())?;
        for (name, value) in [
            ("position_tolerance", options.position_tolerance),
            ("orientation_tolerance", options.orientation_tolerance),
            ("damping", options.damping),
            ("max_step", options.max_step),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PlanningError::InvalidSetting {
                    name,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        let started = Instant::now();
        let limits = chain.joint_limits();
        let mut rng = options.seed;
        let mut report = PoseIkReport {
            position_error: f64::INFINITY,
            orientation_error: f64::INFINITY,
            ..PoseIkReport::default()
        };
        let mut best_cost = f64::INFINITY;
        for attempt in 0..=options.restarts {
            if attempt == 0 {
                self.q.copy_from_slice(q0);
            } else {
                for (q, l) in self.q.iter_mut().zip(limits) {
                    let (lo, hi) = if l.lower.is_finite() && l.upper.is_finite() {
                        (l.lower, l.upper)
                    } else {
                        (-std::f64::consts::PI, std::f64::consts::PI)
                    };
                    *q = lo + (hi - lo) * next_unit(&mut rng);
                }
            }
            for (q, l) in self.q.iter_mut().zip(limits) {
                *q = q.clamp(l.lower, l.upper);
            }
            report.attempts = attempt + 1;
            for _ in 0..options.max_iterations {
                chain.update(&mut self.ws, &self.q)?;
                let pose = chain.frame_placement(&self.ws, frame);
                let dp = target.translation.vector - pose.translation.vector;
                let dr = rotation_vector(&(target.rotation * pose.rotation.inverse()));
                let (pe, oe) = (dp.norm(), dr.norm());
                let cost = pe / options.position_tolerance + oe / options.orientation_tolerance;
                if cost < best_cost {
                    best_cost = cost;
                    self.best.copy_from_slice(&self.q);
                    report.position_error = pe;
                    report.orientation_error = oe;
                }
                if pe <= options.position_tolerance && oe <= options.orientation_tolerance {
                    report.success = true;
                    return Ok(report);
                }
                if options.time_budget.is_some_and(|b| started.elapsed() > b) {
                    return Ok(report);
                }
                report.iterations += 1;
                // q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ e, then at most max_step a joint.
                chain.frame_id_jacobian(
                    &self.ws,
                    frame,
                    FrameReference::WorldAligned,
                    self.jacobian.as_view_mut(),
                );
                let e = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
                let mut gram = Matrix6::identity() * options.damping.powi(2);
                for r in 0..6 {
                    for c in 0..6 {
                        gram[(r, c)] += (0..n)
                            .map(|k| self.jacobian[(r, k)] * self.jacobian[(c, k)])
                            .sum::<f64>();
                    }
                }
                let Some(y) = gram.cholesky().map(|ch| ch.solve(&e)) else {
                    break;
                };
                let mut largest: f64 = 0.0;
                for k in 0..n {
                    self.step[k] = (0..6).map(|r| self.jacobian[(r, k)] * y[r]).sum();
                    largest = largest.max(self.step[k].abs());
                }
                let shrink = if largest > options.max_step {
                    options.max_step / largest
                } else {
                    1.0
                };
                for k in 0..n {
                    self.q[k] =
                        (self.q[k] + shrink * self.step[k]).clamp(limits[k].lower, limits[k].upper);
                }
            }
        }
        Ok(report)
    }
}
