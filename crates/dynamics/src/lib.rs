//! Dynamics of manipulators for manip.
//!
//! This first part implements the thesis' geared planar model exactly as its
//! tracking listing defines it, generalised to `n` links
//! ([`GearedPlanarModel`]: GetParameter, DynamicsParameter, the listing's
//! asymmetric `M`, the true `H_eff`, the `code` and `exact` plants of Q-Y3,
//! `V = sᵀ M s`, the skew-symmetry residual) and the three integrators of
//! Q-R1 ([`Integrator`]); and, for every spatial chain (from code, DH or
//! URDF), the rigid-body algorithms of [`SpatialDynamics`]: the mass matrix
//! (CRBA), inverse dynamics (RNEA), the Christoffel-symbol Coriolis matrix
//! and `Ḣ` by recursions, gravity torques, nonlinear effects, forward
//! dynamics (ABA, and a Cholesky solve to cross-check it), with armature and
//! a configurable gravity vector. See `docs/dynamics.md`.
//!
//! ```
//! use manip_dynamics::{GearedPlanarModel, Integrator, Plant};
//! let model = GearedPlanarModel::new(
//!     &[0.25, 0.25, 0.25, 0.15], &[1.41, 1.41, 1.135, 0.756], &[0.1135, 0.1135, 0.1255, 0.0762],
//!     &[0.0297, 0.0297, 0.0297, 0.0067], &[5.02e-6, 5.02e-6, 5.02e-6, 1.89e-6], &[-146.0, -146.0, -98.5, -46.875],
//! )?;
//! let mut ws = model.new_workspace();
//! let (mut q, mut dq) = ([0.3, 0.9, 1.6, 2.0], [1.0, -0.8, 1.5, -2.0]);
//! model.update(&mut ws, &q, &dq)?;
//! let e0 = model.kinetic_energy(&ws, &dq);
//! for _ in 0..1000 {
//!     model.step(&mut ws, Integrator::Nystrom, Plant::Exact, 1e-3, &mut q, &mut dq, &[0.0; 4], &[0.0; 4])?;
//! }
//! model.update(&mut ws, &q, &dq)?;
//! assert!((model.kinetic_energy(&ws, &dq) - e0).abs() < 1e-12);
//! # Ok::<(), manip_dynamics::DynamicsError>(())
//! ```
#![warn(missing_docs)]

mod aba;
mod arm_dynamics;
mod body_inertia;
mod coriolis;
mod crba;
mod error;
mod geared_planar;
mod integrators;
mod linear_solve;
mod rnea;
mod spatial_algebra;
mod spatial_dynamics;
mod tree_dynamics;
mod tree_mimic;

pub use arm_dynamics::{ArmDynamics, GearedPlanarListing};
pub use body_inertia::BodyInertia;
pub use coriolis::skew_symmetry_residual;
pub use error::DynamicsError;
pub use geared_planar::{GearedPlanarModel, GearedPlanarWorkspace, Plant};
pub use integrators::Integrator;
pub use linear_solve::cholesky_solve_in_place;
pub use spatial_dynamics::{STANDARD_GRAVITY, SpatialDynamics, SpatialDynamicsWorkspace};
pub use tree_dynamics::{TreeDynamics, TreeDynamicsWorkspace};
