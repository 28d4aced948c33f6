//! Inertial parameters of one rigid body, in its own frame.

use manip_kinematics::{Mat3, Pose3, Vec3};
use nalgebra::SymmetricEigen;

use crate::DynamicsError;

/// Mass, centre of mass and rotational inertia of a body, in the body frame.
///
/// The inertia tensor is taken about the centre of mass, in body axes
/// (kg·m²). [`BodyInertia::new`] accepts physical bodies only (mass > 0,
/// symmetric positive-definite tensor); [`BodyInertia::ZERO`] is a massless
/// body, and [`BodyInertia::combine`] merges bodies rigidly attached
/// together (as URDF fixed links are).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyInertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vec3,
    /// Rotational inertia about the centre of mass, body axes (kg·m²).
    pub inertia: Mat3,
}

impl BodyInertia {
    /// A body without mass or inertia.
    pub const ZERO: BodyInertia = BodyInertia {
        mass: 0.0,
        com: Vec3::new(0.0, 0.0, 0.0),
        inertia: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// A physical body: `mass > 0` and a symmetric positive-definite tensor.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidInertia`] naming what is wrong (`body` is a
    /// name for the message).
    pub fn new(
        body: &str,
        mass: f64,
        com: Vec3,
        inertia: Mat3,
    ) -> Result<BodyInertia, DynamicsError> {
        let inertial = BodyInertia { mass, com, inertia };
        inertial.check(body, true)?;
        Ok(inertial)
    }

    /// Checks finiteness, `mass > 0` (or `≥ 0` when `strict` is false),
    /// symmetry, and a positive-definite (or semi-definite) tensor.
    pub(crate) fn check(&self, body: &str, strict: bool) -> Result<(), DynamicsError> {
        let bad = |reason: String| {
            Err(DynamicsError::InvalidInertia {
                body: body.to_owned(),
                reason,
            })
        };
        let finite = self.mass.is_finite()
            && self.com.iter().all(|v| v.is_finite())
            && self.inertia.iter().all(|v| v.is_finite());
        if !finite {
            return bad("mass, centre of mass and inertia must be finite".to_owned());
        }
        if self.mass < 0.0 || (strict && self.mass == 0.0) {
            return bad(format!(
                "mass {} must be {}",
                self.mass,
                if strict { "> 0" } else { ">= 0" }
            ));
        }
        let scale = self.inertia.amax().max(f64::MIN_POSITIVE);
        if (self.inertia - self.inertia.transpose()).amax() > 1e-12 * scale {
            return bad("inertia tensor must be symmetric".to_owned());
        }
        let smallest = SymmetricEigen::new(self.inertia)
            .eigenvalues
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        if strict && smallest <= 0.0 {
            return bad(format!(
                "inertia tensor must be positive definite (smallest eigenvalue {smallest:e})"
            ));
        }
        if smallest < -1e-12 * scale {
            return bad(format!(
                "inertia tensor must be positive semi-definite (smallest eigenvalue {smallest:e})"
            ));
        }
        Ok(())
    }

    /// The same body seen from frame `a`, given `a_from_body`.
    pub fn transformed(&self, a_from_body: &Pose3) -> BodyInertia {
        let r = a_from_body.rotation.matrix();
        BodyInertia {
            mass: self.mass,
            com: (a_from_body * nalgebra::Point3::from(self.com)).coords,
            inertia: r * self.inertia * r.transpose(),
        }
    }

    /// Two bodies rigidly joined, in the frame both are expressed in.
    pub fn combine(&self, other: &BodyInertia) -> BodyInertia {
        let mass = self.mass + other.mass;
        if mass == 0.0 {
            return BodyInertia {
                mass: 0.0,
                com: Vec3::zeros(),
                inertia: self.inertia + other.inertia,
            };
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |b: &BodyInertia| {
            let d = b.com - com;
            b.mass * (Mat3::identity() * d.norm_squared() - d * d.transpose())
        };
        BodyInertia {
            mass,
            com,
            inertia: self.inertia + shift(self) + other.inertia + shift(other),
        }
    }

    /// Rotational inertia about the frame origin: `I_c + m (|c|² 1 − c cᵀ)`.
    pub fn inertia_about_origin(&self) -> Mat3 {
        let c = self.com;
        self.inertia + self.mass * (Mat3::identity() * c.norm_squared() - c * c.transpose())
    }
}
