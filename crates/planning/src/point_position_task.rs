//! Drive a point of a link to a target position.

use manip_kinematics::{ArmModel, VecD};

use crate::{Task, TaskRows};

/// `J_p q̇ = gain · (target − p)` for the point at fraction `s` along `link`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointPositionTask<const D: usize> {
    /// The link.
    pub link: usize,
    /// Fraction along the link's segment (0: its joint, 1: its end).
    pub fraction: f64,
    /// Target position (m).
    pub target: VecD<D>,
    /// Gain (1/s).
    pub gain: f64,
}

impl<const D: usize, A: ArmModel<D>> Task<D, A> for PointPositionTask<D> {
    fn rows(&self, _arm: &A) -> usize {
        D
    }

    fn write(&self, arm: &A, ws: &A::Workspace, _q: &[f64], out: &mut TaskRows) {
        let p = arm.point_on_link(ws, self.link, self.fraction);
        arm.point_jacobian(ws, self.link, &p, out.jacobian_mut());
        out.rate
            .copy_from_slice(((self.target - p) * self.gain).as_slice());
    }
}
