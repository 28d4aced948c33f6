//! Absolute link angles λ and relative joint angles θ (docs/thesis-notes.md Q-K2,
//! Q-Y6).
//!
//! For a planar chain, `λ_i = Σ_{j≤i} θ_j`: λ is the angle of link `i` from the
//! world +x axis, θ the joint angle between link `i-1` and link `i`. Rates map
//! the same way. Forces map by the transpose (power is the same in both
//! coordinates): the generalised force on λ_i is `Q_i = τ_i − τ_{i+1}` (eq.
//! A.27), and back `τ_i = Σ_{j≥i} Q_j`.

/// How the coordinates of a planar chain are measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AngleConvention {
    /// λ: each link's angle from the world +x axis (the thesis' convention).
    #[default]
    Absolute,
    /// θ: each joint's angle relative to the previous link.
    Relative,
}

/// `λ = Σθ`: absolute angles (or rates) from relative ones.
///
/// # Panics
/// If the slices differ in length.
pub fn absolute_from_relative(relative: &[f64], absolute: &mut [f64]) {
    assert_eq!(relative.len(), absolute.len(), "length mismatch");
    let mut sum = 0.0;
    for (a, r) in absolute.iter_mut().zip(relative) {
        sum += r;
        *a = sum;
    }
}

/// `θ_i = λ_i − λ_{i−1}` (λ_{−1} = 0): relative angles (or rates) from
/// absolute ones.
///
/// # Panics
/// If the slices differ in length.
pub fn relative_from_absolute(absolute: &[f64], relative: &mut [f64]) {
    assert_eq!(relative.len(), absolute.len(), "length mismatch");
    let mut previous = 0.0;
    for (r, a) in relative.iter_mut().zip(absolute) {
        *r = a - previous;
        previous = *a;
    }
}

/// `Q_i = τ_i − τ_{i+1}` (eq. A.27): generalised forces on absolute angles
/// from joint torques (N·m). `τ_j` acts between link `j−1` and link `j`.
///
/// # Panics
/// If the slices differ in length.
pub fn absolute_forces_from_joint_torques(joint_torques: &[f64], absolute_forces: &mut [f64]) {
    let n = joint_torques.len();
    assert_eq!(n, absolute_forces.len(), "length mismatch");
    for i in 0..n {
        let next = if i + 1 < n { joint_torques[i + 1] } else { 0.0 };
        absolute_forces[i] = joint_torques[i] - next;
    }
}

/// `τ_i = Σ_{j≥i} Q_j`: joint torques from generalised forces on absolute
/// angles (the inverse of [`absolute_forces_from_joint_torques`]).
///
/// # Panics
/// If the slices differ in length.
pub fn joint_torques_from_absolute_forces(absolute_forces: &[f64], joint_torques: &mut [f64]) {
    let n = absolute_forces.len();
    assert_eq!(n, joint_torques.len(), "length mismatch");
    let mut sum = 0.0;
    for i in (0..n).rev() {
        sum += absolute_forces[i];
        joint_torques[i] = sum;
    }
}
