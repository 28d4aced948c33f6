//! Gradients of the goal distance and of link clearances with respect to the
//! coordinates (Appendix A.8 for absolute angles, A.12 for relative/3D).
//!
//! Both are `Jᵀ` times a unit vector, so one formula serves every arm:
//! `∂d_eg/∂q = J_eᵀ (x_e − x_g)/d_eg` and, at the witness point `p` of a
//! clearance (whose position on the link is fixed to first order, the
//! envelope theorem), `∂d/∂q = −J_pᵀ u` with `u` the unit vector from the arm
//! to the obstacle.

use crate::{ArmModel, Clearance, VecD};

/// Writes `∂d_eg/∂q` into `out` and returns `d_eg = |x_e − x_g|` (m). At
/// the goal (`d_eg = 0`) the gradient is zero (Q-S6).
///
/// # Panics
/// If `out.len() != dof()`.
pub fn goal_distance_gradient<const D: usize, A: ArmModel<D>>(
    arm: &A,
    ws: &A::Workspace,
    goal: &VecD<D>,
    out: &mut [f64],
) -> f64 {
    let tip = arm.tip_position(ws);
    let offset = tip - goal;
    let distance = offset.norm();
    if distance == 0.0 {
        out.fill(0.0);
    } else {
        arm.jacobian_transpose_mul(ws, arm.link_count() - 1, &tip, &(offset / distance), out);
    }
    distance
}

/// Writes `∂d/∂q` of a link clearance into `out` (zero when the direction is
/// undefined: no obstacle, or contact).
///
/// # Panics
/// If `out.len() != dof()`.
pub fn clearance_gradient<const D: usize, A: ArmModel<D>>(
    arm: &A,
    ws: &A::Workspace,
    clearance: &Clearance<D>,
    out: &mut [f64],
) {
    arm.jacobian_transpose_mul(
        ws,
        clearance.link,
        &clearance.arm_point,
        &(-clearance.direction),
        out,
    );
}
