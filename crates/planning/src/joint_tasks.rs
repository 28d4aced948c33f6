//! Tasks in joint space: a posture to hold and the centre of the joint ranges.

use manip_kinematics::ArmModel;

use crate::{Task, TaskRows};

/// `q̇ = gain · (reference − q)` on every coordinate (J = I).
#[derive(Debug, Clone, PartialEq)]
pub struct PostureTask {
    /// The posture (rad or m), one value per coordinate.
    pub reference: Vec<f64>,
    /// Gain (1/s).
    pub gain: f64,
}

impl<const D: usize, A: ArmModel<D>> Task<D, A> for PostureTask {
    fn rows(&self, arm: &A) -> usize {
        arm.dof()
    }

    fn write(&self, arm: &A, _ws: &A::Workspace, q: &[f64], out: &mut TaskRows) {
        let n = arm.dof();
        out.jacobian.fill(0.0);
        for i in 0..n {
            out.jacobian[(i, i)] = 1.0;
            out.rate[i] = self.gain * (self.reference[i] - q[i]);
        }
    }
}

/// `q̇_i = gain · (mid_i − q_i)` towards the middle of each bounded joint
/// range; rows of unbounded joints are zero (no demand).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointCenteringTask {
    /// Gain (1/s).
    pub gain: f64,
}

impl<const D: usize, A: ArmModel<D>> Task<D, A> for JointCenteringTask {
    fn rows(&self, arm: &A) -> usize {
        arm.dof()
    }

    fn write(&self, arm: &A, _ws: &A::Workspace, q: &[f64], out: &mut TaskRows) {
        out.jacobian.fill(0.0);
        out.rate.fill(0.0);
        for (i, l) in arm.joint_limits().iter().enumerate() {
            if l.lower.is_finite() && l.upper.is_finite() {
                out.jacobian[(i, i)] = 1.0;
                out.rate[i] = self.gain * (0.5 * (l.lower + l.upper) - q[i]);
            }
        }
    }
}
