//! Scalar laws of the thesis planners: saturation, the proximity smoothstep,
//! the avoidance speed profile of Fig. 2.1(b) (GetV0) and the end-effector
//! velocity (GetVe).

use manip_kinematics::VecD;

/// `sat(x)`: `x` clipped to `[−1, 1]` (eq. 3.31, the listing's `sat`).
#[inline]
pub fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

/// `prox(d, d1, d2)`: 0 below `d1`, the smoothstep `3x² − 2x³` with
/// `x = (d − d1)/(d2 − d1)` between, 1 from `d2` on (Fig. 2.11b).
#[inline]
pub fn prox(d: f64, d1: f64, d2: f64) -> f64 {
    if d <= d1 {
        0.0
    } else if d >= d2 {
        1.0
    } else {
        let x = (d - d1) / (d2 - d1);
        x * x * (3.0 - 2.0 * x)
    }
}

/// The speed of the avoidance profile (GetV0's `alpha`, Fig. 2.1b): `vmax`
/// below `dta`, `vmax (d − dug)²/(dug − dta)²` between, 0 from `dug` on
/// (Q-P8: the listing leaves `d == dug` undefined; it is 0 here).
#[inline]
pub fn avoidance_speed(d: f64, vmax: f64, dta: f64, dug: f64) -> f64 {
    if d < dta {
        vmax
    } else if d < dug {
        let r = (d - dug) / (dug - dta);
        vmax * r * r
    } else {
        0.0
    }
}

/// GetV0: the avoidance velocity `−speed · x1/|x1|` for `x1` pointing from
/// the arm to the obstacle, `d` its length; zero when `|x1| = 0` (Q-P8).
#[inline]
pub fn avoidance_velocity<const D: usize>(
    arm_to_obstacle: &VecD<D>,
    d: f64,
    vmax: f64,
    dta: f64,
    dug: f64,
) -> VecD<D> {
    let norm = arm_to_obstacle.norm();
    if norm == 0.0 {
        return VecD::<D>::zeros();
    }
    arm_to_obstacle * (-avoidance_speed(d, vmax, dta, dug) / norm)
}

/// How the end-effector velocity pulls towards the goal (Q-P7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GoalLaw {
    /// The listing's GetVe: `k1/√d · (x_g − x_e)`, speed `k1 √d` (zero at the goal).
    #[default]
    Sqrt,
    /// Eq. 2.36: `k1 (x_g − x_e)`.
    Linear,
}

/// How the end-effector velocity pushes away from the nearest obstacle (Q-P8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EndEffectorAvoidLaw {
    /// The listing: `k2 · GetV0(x_de, d_eo, 1, dta, dug)`.
    #[default]
    Profile,
    /// Eq. 2.36: `k2 · unit(x_e − obstacle)/d_eo²`.
    InverseSquare,
}

/// The goal term of GetVe / eq. 2.36 (m/s).
#[inline]
pub fn goal_velocity<const D: usize>(
    tip: &VecD<D>,
    goal: &VecD<D>,
    k1: f64,
    law: GoalLaw,
) -> VecD<D> {
    let to_goal = goal - tip;
    match law {
        GoalLaw::Sqrt => {
            let d = to_goal.norm();
            if d == 0.0 {
                VecD::<D>::zeros()
            } else {
                to_goal * (k1 / d.sqrt())
            }
        }
        GoalLaw::Linear => to_goal * k1,
    }
}

/// The end-effector avoidance term of GetVe / eq. 2.36 (m/s), from the vector
/// `to_obstacle` (end effector → nearest obstacle point) of length `d`.
#[inline]
pub fn end_effector_avoidance<const D: usize>(
    to_obstacle: &VecD<D>,
    d: f64,
    k2: f64,
    dta: f64,
    dug: f64,
    law: EndEffectorAvoidLaw,
) -> VecD<D> {
    match law {
        EndEffectorAvoidLaw::Profile => avoidance_velocity(to_obstacle, d, 1.0, dta, dug) * k2,
        EndEffectorAvoidLaw::InverseSquare => {
            if d > 0.0 && d.is_finite() {
                to_obstacle * (-k2 / (d * d * d))
            } else {
                VecD::<D>::zeros()
            }
        }
    }
}

/// One step of the Tustin (bilinear) discretisation of `a/(s + a)` (the
/// steepest-descent listing's low-pass filter, Q-S1):
/// `y = (2 − a dt)/(2 + a dt) y_prev + a dt (u + u_prev)/(2 + a dt)`.
#[inline]
pub fn tustin_lowpass(y_prev: f64, u: f64, u_prev: f64, a: f64, dt: f64) -> f64 {
    let ad = a * dt;
    ((2.0 - ad) * y_prev + ad * (u + u_prev)) / (2.0 + ad)
}
