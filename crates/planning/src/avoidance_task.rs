//! The thesis' obstacle-avoidance task at the closest point of a link
//! (Fig. 2.1, the listing's GetV0).

use manip_kinematics::{ArmModel, Clearance};

use crate::profiles::avoidance_velocity;
use crate::{Task, TaskRows};

/// Move the closest point of a link away from its nearest obstacle with the
/// speed profile of Fig. 2.1(b): `J_c q̇ = GetV0(x_co, d, vmax, dta, dug)`.
///
/// Beyond `dug` the rate is zero: the task then holds the point still, as
/// the listing does (Q-P5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AvoidanceTask<const D: usize> {
    /// The link's clearance (its witness point is the task point).
    pub clearance: Clearance<D>,
    /// Full speed (m/s): `k3` for the nearest link, `k4` for the second.
    pub vmax: f64,
    /// Full-speed distance `dta` (m).
    pub dta: f64,
    /// Influence distance `dug` (m).
    pub dug: f64,
}

impl<const D: usize, A: ArmModel<D>> Task<D, A> for AvoidanceTask<D> {
    fn rows(&self, _arm: &A) -> usize {
        D
    }

    fn write(&self, arm: &A, ws: &A::Workspace, _q: &[f64], out: &mut TaskRows) {
        let c = &self.clearance;
        arm.point_jacobian(ws, c.link, &c.arm_point, out.jacobian_mut());
        let v = avoidance_velocity(
            &c.arm_to_obstacle(),
            c.distance,
            self.vmax,
            self.dta,
            self.dug,
        );
        out.rate.copy_from_slice(v.as_slice());
    }
}
