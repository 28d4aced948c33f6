//! What the geared model's workspace holds, for readers of it.

use super::GearedPlanarWorkspace;

impl GearedPlanarWorkspace {
    /// The listing's inertia matrix `M = P0 cos + M0` (row-major n × n; not
    /// symmetric, Q-Y2) at the last update.
    pub fn inertia(&self) -> &[f64] {
        &self.m
    }

    /// The Coriolis matrix `Ch_ij = P0_ij sin(λ_i − λ_j) λ̇_j` (row-major,
    /// Q-Y1).
    pub fn coriolis_matrix(&self) -> &[f64] {
        &self.ch
    }

    /// `Ḣ`: `dM_ij = −P0_ij sin(λ_i − λ_j)(λ̇_i − λ̇_j)` (row-major).
    pub fn inertia_rate(&self) -> &[f64] {
        &self.dm
    }

    /// The Coriolis and centrifugal forces `h = Ch λ̇` (A.33).
    pub fn coriolis_forces(&self) -> &[f64] {
        &self.h
    }

    /// The true inertia `H_eff = M + D diag(n) M1` (row-major, symmetric).
    pub fn effective_inertia(&self) -> &[f64] {
        &self.h_eff
    }

    /// The joint torques `g` of the last code-plant evaluation (N·m).
    pub fn joint_torques(&self) -> &[f64] {
        &self.joint_torques
    }

    /// The generalised forces of the last plant evaluation.
    pub fn generalised_forces(&self) -> &[f64] {
        &self.generalised_forces
    }

    /// The accelerations of the last plant evaluation (rad/s²).
    pub fn acceleration(&self) -> &[f64] {
        &self.acceleration
    }
}
