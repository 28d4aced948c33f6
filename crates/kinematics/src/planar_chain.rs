//! Planar serial chains of revolute joints (the thesis arms).

use crate::math::perp;
use crate::validate::{check_finite, check_vector};
use crate::{
    AngleConvention, ArmModel, JointLimits, KinematicsError, MatrixViewMut, PointForce, Vec2,
};

/// `n` revolute links in the plane, each a segment of fixed length, the first
/// attached to a fixed base point.
///
/// Coordinates are absolute link angles λ (the thesis' convention, Q-K2) or
/// relative joint angles θ, chosen at construction. Joint positions follow the
/// thesis' GetArmPos (with its y-offset slip fixed, Q-K1):
/// `x_0 = base`, `x_{i+1} = x_i + l_i (cos λ_i, sin λ_i)`; the tip is `x_n`.
///
/// # Examples
/// ```
/// use manip_kinematics::{ArmModel, AngleConvention, PlanarChain, Vec2};
/// let arm = PlanarChain::new(&[1.0, 0.5], Vec2::zeros(), AngleConvention::Absolute)?;
/// let mut ws = arm.new_workspace();
/// arm.update(&mut ws, &[0.0, std::f64::consts::FRAC_PI_2])?;
/// let tip = arm.tip_position(&ws);
/// assert!((tip - Vec2::new(1.0, 0.5)).norm() < 1e-15);
/// # Ok::<(), manip_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarChain {
    link_lengths: Vec<f64>,
    base: Vec2,
    angles: AngleConvention,
    limits: Vec<JointLimits>,
    /// `1/l²` per link, 0 for a zero-length link.
    inverse_squared_lengths: Vec<f64>,
}

/// The configuration-dependent data of a [`PlanarChain`].
#[derive(Debug, Clone)]
pub struct PlanarWorkspace {
    absolute: Vec<f64>,
    cos: Vec<f64>,
    sin: Vec<f64>,
    joints: Vec<Vec2>,
}

impl PlanarWorkspace {
    /// Joint positions `x_0 … x_n` (m): the base, then the end of every link;
    /// the last one is the tip (the thesis' `xam`).
    pub fn joint_positions(&self) -> &[Vec2] {
        &self.joints
    }

    /// Absolute link angles λ (rad), whatever the chain's convention.
    pub fn absolute_angles(&self) -> &[f64] {
        &self.absolute
    }

    /// `cos λ_i` for every link.
    pub fn cos(&self) -> &[f64] {
        &self.cos
    }

    /// `sin λ_i` for every link.
    pub fn sin(&self) -> &[f64] {
        &self.sin
    }
}

impl PlanarChain {
    /// A chain with the given link lengths (m, each finite and ≥ 0; a zero
    /// length is allowed and acts as a point), base position (m) and angle
    /// convention, without joint limits.
    ///
    /// # Errors
    /// [`KinematicsError::NoJoints`] for an empty list,
    /// [`KinematicsError::NotFinite`] / [`KinematicsError::InvalidParameter`]
    /// for a non-finite or negative length or a non-finite base.
    pub fn new(
        link_lengths: &[f64],
        base: Vec2,
        angles: AngleConvention,
    ) -> Result<PlanarChain, KinematicsError> {
        if link_lengths.is_empty() {
            return Err(KinematicsError::NoJoints);
        }
        check_finite("link_lengths", link_lengths)?;
        check_finite("base", base.as_slice())?;
        if let Some(index) = link_lengths.iter().position(|&l| l < 0.0) {
            return Err(KinematicsError::InvalidParameter {
                what: "link_lengths",
                index,
                value: link_lengths[index],
                reason: "a link length must be >= 0",
            });
        }
        Ok(PlanarChain {
            link_lengths: link_lengths.to_vec(),
            base,
            angles,
            limits: vec![JointLimits::UNBOUNDED; link_lengths.len()],
            inverse_squared_lengths: link_lengths
                .iter()
                .map(|&l| crate::math::reciprocal_or_zero(l * l))
                .collect(),
        })
    }

    /// The same chain with joint limits, one per coordinate (in the chain's
    /// own convention).
    ///
    /// # Errors
    /// [`KinematicsError::WrongLength`] if the count differs from the dof;
    /// [`KinematicsError::InvalidParameter`] if a lower bound exceeds its
    /// upper bound, a bound is NaN, or a velocity/effort limit is not > 0.
    pub fn with_limits(mut self, limits: &[JointLimits]) -> Result<PlanarChain, KinematicsError> {
        check_limits(limits, self.link_lengths.len())?;
        self.limits = limits.to_vec();
        Ok(self)
    }

    /// Link lengths (m).
    pub fn link_lengths(&self) -> &[f64] {
        &self.link_lengths
    }

    /// Base position (m).
    pub fn base(&self) -> Vec2 {
        self.base
    }

    /// The coordinate convention.
    pub fn angle_convention(&self) -> AngleConvention {
        self.angles
    }

    /// Writes the `3 × n` planar frame Jacobian of the world point `point`
    /// attached to link `link`: rows `(ẋ, ẏ, ω)` with ω the link's angular
    /// rate (rad/s).
    ///
    /// # Panics
    /// If `link` is out of range or `out` is not `3 × n`.
    pub fn frame_jacobian(
        &self,
        ws: &PlanarWorkspace,
        link: usize,
        point: &Vec2,
        mut out: MatrixViewMut<'_>,
    ) {
        let n = self.dof();
        assert_eq!(out.shape(), (3, n), "frame Jacobian must be 3 x {n}");
        self.point_jacobian(ws, link, point, out.rows_mut(0, 2));
        for j in 0..n {
            out[(2, j)] = match self.angles {
                AngleConvention::Absolute => f64::from(u8::from(j == link)),
                AngleConvention::Relative => f64::from(u8::from(j <= link)),
            };
        }
    }

    /// [`ArmModel::generalised_forces`] from the load on each link: `load(j)`
    /// is the sum of the forces on link `j` and of their moments `p × f`
    /// about the world origin. It is asked for once per link, from the tip
    /// down, so a caller can make each link's load where it is needed
    /// instead of listing point forces first.
    ///
    /// # Panics
    /// If `out` does not have `dof` entries.
    pub fn generalised_forces_of_loads(
        &self,
        ws: &PlanarWorkspace,
        out: &mut [f64],
        mut load: impl FnMut(usize) -> (Vec2, f64),
    ) {
        let n = self.dof();
        assert_eq!(out.len(), n, "output must have {n} entries");
        let cross = |a: Vec2, b: Vec2| a.x * b.y - a.y * b.x;
        // Sums over the links beyond j (absolute) or from j on (relative).
        let mut force_sum = Vec2::zeros();
        let mut moment_sum = 0.0;
        for j in (0..n).rev() {
            let (force_on, moment_on) = load(j);
            let x = ws.joints[j];
            out[j] = match self.angles {
                // Column j of GetJ: l_j(−sin λ_j, cos λ_j) for points beyond link j,
                // perp(p − x_j) for points on it; perp(a)·f = a × f.
                AngleConvention::Absolute => {
                    let lever = Vec2::new(
                        -self.link_lengths[j] * ws.sin[j],
                        self.link_lengths[j] * ws.cos[j],
                    );
                    let beyond = lever.dot(&force_sum);
                    force_sum += force_on;
                    moment_on - cross(x, force_on) + beyond
                }
                AngleConvention::Relative => {
                    force_sum += force_on;
                    moment_sum += moment_on;
                    moment_sum - cross(x, force_sum)
                }
            };
        }
    }

    /// The lever `∂p/∂q_j` of coordinate `j` for a point `p` on link `link`
    /// (`j ≤ link`).
    #[inline]
    fn lever(&self, ws: &PlanarWorkspace, link: usize, point: &Vec2, j: usize) -> Vec2 {
        match self.angles {
            // Column j < k of GetJ / A.5: l_j (−sin λ_j, cos λ_j); column k: s l_k (…).
            AngleConvention::Absolute if j < link => Vec2::new(
                -self.link_lengths[j] * ws.sin[j],
                self.link_lengths[j] * ws.cos[j],
            ),
            _ => perp(point - ws.joints[j]),
        }
    }
}

pub(crate) fn check_limits(limits: &[JointLimits], dof: usize) -> Result<(), KinematicsError> {
    if limits.len() != dof {
        return Err(KinematicsError::WrongLength {
            what: "joint limits",
            expected: dof,
            got: limits.len(),
        });
    }
    for (index, l) in limits.iter().enumerate() {
        let reject = |value, reason| {
            Err(KinematicsError::InvalidParameter {
                what: "joint limits",
                index,
                value,
                reason,
            })
        };
        if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
            return reject(l.lower, "lower position limit must be <= upper");
        }
        if l.velocity.is_nan() || l.velocity <= 0.0 {
            return reject(l.velocity, "velocity limit must be > 0");
        }
        if l.effort.is_nan() || l.effort <= 0.0 {
            return reject(l.effort, "effort limit must be > 0");
        }
    }
    Ok(())
}

impl ArmModel<2> for PlanarChain {
    type Workspace = PlanarWorkspace;

    fn dof(&self) -> usize {
        self.link_lengths.len()
    }

    fn link_count(&self) -> usize {
        self.link_lengths.len()
    }

    fn new_workspace(&self) -> PlanarWorkspace {
        let n = self.link_lengths.len();
        PlanarWorkspace {
            absolute: vec![0.0; n],
            cos: vec![1.0; n],
            sin: vec![0.0; n],
            joints: vec![self.base; n + 1],
        }
    }

    fn update(&self, ws: &mut PlanarWorkspace, q: &[f64]) -> Result<(), KinematicsError> {
        let n = self.link_lengths.len();
        check_vector("q", q, n)?;
        match self.angles {
            AngleConvention::Absolute => {
                // From q itself; q is copied in the loop of the positions.
                crate::sin_cos::sin_cos_slice(q, &mut ws.sin, &mut ws.cos);
            }
            AngleConvention::Relative => {
                let mut lambda = 0.0;
                for (a, qi) in ws.absolute.iter_mut().zip(q) {
                    lambda += qi;
                    *a = lambda;
                }
                crate::sin_cos::sin_cos_slice(&ws.absolute, &mut ws.sin, &mut ws.cos);
            }
        }
        let mut x = self.base;
        ws.joints[0] = x;
        let links = self.link_lengths.iter().zip(&ws.sin).zip(&ws.cos);
        let copy = self.angles == AngleConvention::Absolute;
        let angles = ws.absolute.iter_mut().zip(q);
        for ((joint, ((l, s), c)), (a, qi)) in ws.joints[1..].iter_mut().zip(links).zip(angles) {
            x += Vec2::new(l * c, l * s);
            *joint = x;
            if copy {
                *a = *qi;
            }
        }
        Ok(())
    }

    fn link_inverse_squared_length(&self, link: usize) -> Option<f64> {
        Some(self.inverse_squared_lengths[link])
    }

    fn link_segment(&self, ws: &PlanarWorkspace, link: usize) -> (Vec2, Vec2) {
        (ws.joints[link], ws.joints[link + 1])
    }

    fn tip_position(&self, ws: &PlanarWorkspace) -> Vec2 {
        ws.joints[self.link_lengths.len()]
    }

    fn point_jacobian(
        &self,
        ws: &PlanarWorkspace,
        link: usize,
        point: &Vec2,
        mut out: MatrixViewMut<'_>,
    ) {
        let n = self.dof();
        assert!(link < n, "link {link} out of range (arm has {n} links)");
        assert_eq!(out.shape(), (2, n), "point Jacobian must be 2 x {n}");
        // The columns of `lever` in three runs (links before `link`, `link`
        // itself, the links beyond), so that no column pays for a branch.
        let mut write = |j: usize, column: Vec2| {
            out[(0, j)] = column.x;
            out[(1, j)] = column.y;
        };
        match self.angles {
            AngleConvention::Absolute => {
                let (lengths, sin, cos) =
                    (&self.link_lengths[..link], &ws.sin[..link], &ws.cos[..link]);
                for (j, ((l, s), c)) in lengths.iter().zip(sin).zip(cos).enumerate() {
                    write(j, Vec2::new(-l * s, l * c));
                }
                write(link, perp(point - ws.joints[link]));
            }
            AngleConvention::Relative => {
                for (j, x) in ws.joints[..=link].iter().enumerate() {
                    write(j, perp(point - x));
                }
            }
        }
        for j in link + 1..n {
            write(j, Vec2::zeros());
        }
    }

    fn jacobian_transpose_mul(
        &self,
        ws: &PlanarWorkspace,
        link: usize,
        point: &Vec2,
        f: &Vec2,
        out: &mut [f64],
    ) {
        let n = self.dof();
        assert!(link < n, "link {link} out of range (arm has {n} links)");
        assert_eq!(out.len(), n, "output must have {n} entries");
        for j in 0..n {
            out[j] = if j <= link {
                self.lever(ws, link, point, j).dot(f)
            } else {
                0.0
            };
        }
    }

    fn generalised_forces(&self, ws: &PlanarWorkspace, forces: &[PointForce<2>], out: &mut [f64]) {
        let cross = |a: Vec2, b: Vec2| a.x * b.y - a.y * b.x;
        let mut on_link = crate::link_forces::LinkForces::new(forces, self.dof());
        self.generalised_forces_of_loads(ws, out, |j| {
            on_link.sum(j, Vec2::zeros(), 0.0, |f| {
                (f.force, cross(f.point, f.force))
            })
        });
    }

    fn joint_limits(&self) -> &[JointLimits] {
        &self.limits
    }
}
