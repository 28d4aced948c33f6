//! The thesis' end-effector task: move to the goal, away from the nearest
//! obstacle (eq. 2.36, the listing's GetVe).

use manip_kinematics::{ArmModel, VecD};

use crate::profiles::{EndEffectorAvoidLaw, GoalLaw, end_effector_avoidance, goal_velocity};
use crate::{Task, TaskRows};

/// The end-effector's obstacle term of GetVe: the vector from the end
/// effector to its nearest obstacle point and the gains of the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndEffectorAvoidance<const D: usize> {
    /// End effector → nearest obstacle point (m), the listing's `xde`.
    pub to_obstacle: VecD<D>,
    /// Its length `d_eo` (m); `+∞` without obstacles.
    pub distance: f64,
    /// Gain `k2` (m/s for the profile law, m³/s for the inverse square).
    pub k2: f64,
    /// Full-speed distance `dta` (m).
    pub dta: f64,
    /// Influence distance `dug` (m).
    pub dug: f64,
    /// The law.
    pub law: EndEffectorAvoidLaw,
}

/// Level 1 of the thesis planner: `J_e q̇ = v_e` with
/// `v_e = goal term + k2 · avoidance term` (Q-P7, Q-P8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndEffectorTask<const D: usize> {
    /// The goal position now (m).
    pub goal: VecD<D>,
    /// Goal gain `k1` (m^0.5/s for the sqrt law, 1/s for the linear one).
    pub k1: f64,
    /// The goal law.
    pub goal_law: GoalLaw,
    /// The obstacle term, `None` to leave it out.
    pub avoidance: Option<EndEffectorAvoidance<D>>,
}

impl<const D: usize> EndEffectorTask<D> {
    /// The task velocity `v_e` for an end effector at `tip` (m/s).
    pub fn velocity(&self, tip: &VecD<D>) -> VecD<D> {
        let mut v = goal_velocity(tip, &self.goal, self.k1, self.goal_law);
        if let Some(a) = &self.avoidance {
            v += end_effector_avoidance(&a.to_obstacle, a.distance, a.k2, a.dta, a.dug, a.law);
        }
        v
    }
}

impl<const D: usize, A: ArmModel<D>> Task<D, A> for EndEffectorTask<D> {
    fn rows(&self, _arm: &A) -> usize {
        D
    }

    fn write(&self, arm: &A, ws: &A::Workspace, _q: &[f64], out: &mut TaskRows) {
        let tip = arm.tip_position(ws);
        arm.point_jacobian(ws, arm.link_count() - 1, &tip, out.jacobian_mut());
        out.rate.copy_from_slice(self.velocity(&tip).as_slice());
    }
}
