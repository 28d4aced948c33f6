//! The interface every arm model implements.

use crate::{JointLimits, KinematicsError, MatrixViewMut, VecD};

/// A force (N, or any vector to be mapped by `Jᵀ`) applied at a world point
/// rigidly attached to a link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointForce<const D: usize> {
    /// The link carrying the point.
    pub link: usize,
    /// The point, in world coordinates (m).
    pub point: VecD<D>,
    /// The force, in world axes.
    pub force: VecD<D>,
}

/// A serial arm whose links move in a space of dimension `D` (2: the plane,
/// 3: space).
///
/// The model is immutable; everything that depends on the configuration lives
/// in its [`ArmModel::Workspace`], made once with [`ArmModel::new_workspace`]
/// (the only allocation) and filled by [`ArmModel::update`]. All the queries
/// read the workspace, so they refer to the configuration of the last update.
///
/// Links are numbered from the base, `0..link_count()`. Link `k` is modelled,
/// for distance queries, as the segment [`ArmModel::link_segment`] from the
/// origin of joint `k` to the origin of joint `k + 1` (the tip for the last
/// link). A point on the arm is either a world point rigidly attached to a
/// link, or the point at fraction `s ∈ [0, 1]` along a link's segment (the
/// thesis' `(k, s)` in GetJ).
pub trait ArmModel<const D: usize> {
    /// Buffers that depend on the configuration.
    type Workspace;

    /// Number of generalised coordinates.
    fn dof(&self) -> usize;

    /// Number of links (bodies moved by the joints).
    fn link_count(&self) -> usize;

    /// Allocates a workspace for this model.
    fn new_workspace(&self) -> Self::Workspace;

    /// Forward kinematics: fills `ws` for the configuration `q` (rad, or m for
    /// prismatic joints).
    ///
    /// # Errors
    /// [`KinematicsError::WrongLength`] if `q.len() != dof()`,
    /// [`KinematicsError::NotFinite`] if an entry is NaN or infinite.
    fn update(&self, ws: &mut Self::Workspace, q: &[f64]) -> Result<(), KinematicsError>;

    /// The segment `(start, end)` of link `link` in world coordinates (m).
    ///
    /// # Panics
    /// If `link >= link_count()`.
    fn link_segment(&self, ws: &Self::Workspace, link: usize) -> (VecD<D>, VecD<D>);

    /// `1/l²` for a link whose segment has the same length `l` in every
    /// configuration (0 for a zero-length link), `None` if its length
    /// varies. The point clearances project onto a segment with it instead
    /// of the segment's own `1/|b − a|²` (the same up to the rounding of the
    /// joint positions), which saves a division on every query, right where
    /// the query waits on the joint positions.
    ///
    /// # Panics
    /// If `link >= link_count()` (the default, `None`, never panics).
    fn link_inverse_squared_length(&self, link: usize) -> Option<f64> {
        let _ = link;
        None
    }

    /// The point at fraction `s` along link `link` (m).
    ///
    /// # Panics
    /// If `link >= link_count()`.
    fn point_on_link(&self, ws: &Self::Workspace, link: usize, s: f64) -> VecD<D> {
        let (a, b) = self.link_segment(ws, link);
        a + (b - a) * s
    }

    /// The tip (end effector) position in world coordinates (m).
    fn tip_position(&self, ws: &Self::Workspace) -> VecD<D>;

    /// Writes the `D × dof` Jacobian of the world point `point`, rigidly
    /// attached to link `link`, into `out` (m/rad): `ṗ = J q̇`.
    ///
    /// # Panics
    /// If `link >= link_count()` or `out` is not `D × dof()`.
    fn point_jacobian(
        &self,
        ws: &Self::Workspace,
        link: usize,
        point: &VecD<D>,
        out: MatrixViewMut<'_>,
    );

    /// Writes `Jᵀ f` into `out` (length `dof`), with `J` the Jacobian of
    /// `point` on `link`: the generalised force of a force `f` applied at the
    /// point, or the gradient of a function of the point's position whose
    /// spatial gradient is `f`. Cheaper than forming `J`.
    ///
    /// # Panics
    /// If `link >= link_count()` or `out.len() != dof()`.
    fn jacobian_transpose_mul(
        &self,
        ws: &Self::Workspace,
        link: usize,
        point: &VecD<D>,
        f: &VecD<D>,
        out: &mut [f64],
    );

    /// Writes `Σ_k J_kᵀ f_k` into `out` (length `dof`): the generalised force
    /// of several point forces, each applied at a point rigidly attached to a
    /// link. Costs `O(dof · forces)` comparisons and `O(dof + forces)`
    /// arithmetic (suffix sums of forces and moments), instead of one
    /// `O(dof)` product per force.
    ///
    /// # Panics
    /// If a force's link is out of range or `out.len() != dof()`.
    fn generalised_forces(&self, ws: &Self::Workspace, forces: &[PointForce<D>], out: &mut [f64]);

    /// Position limits, velocity and effort limits per coordinate.
    fn joint_limits(&self) -> &[JointLimits];
}
