//! Named frames of a spatial chain: its bodies, its tip, the links and
//! fixed joints of a URDF, and frames a user places on any of them.

use crate::{
    FrameReference, KinematicsError, MatrixViewMut, Pose3, SpatialChain, SpatialJoint,
    SpatialWorkspace, Vec3,
};

/// The name of the tip frame every chain has.
pub const TIP: &str = "tip";

/// What a frame is fixed to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameParent {
    /// The chain's base (it never moves).
    Base,
    /// Body `i`, moved by joint `i`.
    Body(usize),
}

/// A frame rigidly attached to the base or to a body.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Its name (unique in the chain).
    pub name: String,
    /// What it is fixed to.
    pub parent: FrameParent,
    /// Its placement on the parent: `parent_from_frame`.
    pub placement: Pose3,
}

/// The index of a frame in [`SpatialChain::frames`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameId(pub usize);

/// The frame called `name` in `frames`, or an error naming the nearest.
pub(crate) fn find_frame(frames: &[Frame], name: &str) -> Result<FrameId, KinematicsError> {
    frames
        .iter()
        .position(|f| f.name == name)
        .map(FrameId)
        .ok_or_else(|| KinematicsError::UnknownFrame {
            name: name.to_owned(),
            available: crate::nearest_names(name, frames.iter().map(|f| f.name.as_str()), 5),
        })
}

/// Adds to `frames` a frame `name` at `parent_from_frame` on the frame
/// `parent` (fixed to what `parent` is fixed to).
pub(crate) fn add_frame(
    frames: &mut Vec<Frame>,
    name: &str,
    parent: &str,
    parent_from_frame: Pose3,
) -> Result<(), KinematicsError> {
    crate::validate::check_finite(
        "frame placement",
        parent_from_frame.translation.vector.as_slice(),
    )?;
    crate::validate::check_finite(
        "frame placement",
        parent_from_frame.rotation.matrix().as_slice(),
    )?;
    if frames.iter().any(|f| f.name == name) {
        return Err(KinematicsError::DuplicateFrame {
            name: name.to_owned(),
        });
    }
    let on = &frames[find_frame(frames, parent)?.0];
    let frame = Frame {
        name: name.to_owned(),
        parent: on.parent,
        placement: on.placement * parent_from_frame,
    };
    frames.push(frame);
    Ok(())
}

/// Adds `frame` to `frames` unless one of that name exists (URDF links,
/// then joints).
pub(crate) fn push_frame_if_new(frames: &mut Vec<Frame>, frame: Frame) {
    if !frames.iter().any(|f| f.name == frame.name) {
        frames.push(frame);
    }
}

/// Every chain's frames: one per body, named after its joint (at the joint,
/// after the joint's motion), and the tip.
pub(crate) fn default_frames(joints: &[SpatialJoint], last_from_tip: &Pose3) -> Vec<Frame> {
    let mut frames: Vec<Frame> = joints
        .iter()
        .enumerate()
        .map(|(i, j)| Frame {
            name: j.name.clone(),
            parent: FrameParent::Body(i),
            placement: Pose3::identity(),
        })
        .collect();
    if !frames.iter().any(|f| f.name == TIP) {
        frames.push(Frame {
            name: TIP.to_owned(),
            parent: FrameParent::Body(joints.len() - 1),
            placement: *last_from_tip,
        });
    }
    frames
}

impl SpatialChain {
    /// Every named frame: a frame per body named after its joint, `tip`, and
    /// for a URDF chain every link and fixed joint; then the ones added with
    /// [`SpatialChain::with_frame`].
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The frame called `name`.
    ///
    /// # Errors
    /// [`KinematicsError::UnknownFrame`] naming the nearest frames.
    pub fn frame_id(&self, name: &str) -> Result<FrameId, KinematicsError> {
        find_frame(&self.frames, name)
    }

    /// The same chain with a frame `name` placed at `parent_from_frame` on
    /// the frame `parent` (a tool frame on the flange, a point on a link).
    ///
    /// # Errors
    /// [`KinematicsError::UnknownFrame`] for an unknown parent,
    /// [`KinematicsError::DuplicateFrame`] for a name already taken, a
    /// non-finite placement.
    pub fn with_frame(
        mut self,
        name: &str,
        parent: &str,
        parent_from_frame: Pose3,
    ) -> Result<SpatialChain, KinematicsError> {
        add_frame(&mut self.frames, name, parent, parent_from_frame)?;
        Ok(self)
    }

    /// Adds a frame unless one of that name exists (URDF links, then joints).
    #[cfg(feature = "urdf")]
    pub(crate) fn push_frame_if_new(&mut self, frame: Frame) {
        push_frame_if_new(&mut self.frames, frame);
    }

    /// The world pose of frame `id` at the configuration `ws` holds.
    ///
    /// # Panics
    /// If `id` is not a frame of this chain.
    pub fn frame_placement(&self, ws: &SpatialWorkspace, id: FrameId) -> Pose3 {
        let frame = &self.frames[id.0];
        match frame.parent {
            FrameParent::Base => self.world_from_base() * frame.placement,
            FrameParent::Body(i) => ws.world_from_body()[i] * frame.placement,
        }
    }

    /// The `6 × dof` Jacobian of frame `id` in `reference` (rows linear
    /// then angular; see [`FrameReference`]); zero for a frame on the base.
    ///
    /// # Panics
    /// If `id` is not a frame of this chain or `out` is not `6 × dof()`.
    pub fn frame_id_jacobian(
        &self,
        ws: &SpatialWorkspace,
        id: FrameId,
        reference: FrameReference,
        mut out: MatrixViewMut<'_>,
    ) {
        let placement = self.frame_placement(ws, id);
        match self.frames[id.0].parent {
            FrameParent::Base => {
                assert_eq!(
                    out.shape(),
                    (6, self.joints().len()),
                    "frame Jacobian shape"
                );
                out.fill(0.0);
            }
            FrameParent::Body(i) => self.frame_jacobian(ws, i, &placement, reference, out),
        }
    }

    /// Column `j` of frame `id`'s Jacobian in `reference`: its linear and
    /// angular parts for a unit rate of joint `j` (zero for a joint beyond
    /// the frame's body, and for a frame on the base). `world_from_frame` is
    /// the frame's pose at `ws` ([`SpatialChain::frame_placement`]), taken
    /// once for all columns.
    ///
    /// # Panics
    /// If `id` is not a frame of this chain or `j >= dof()`.
    pub fn frame_jacobian_column(
        &self,
        ws: &SpatialWorkspace,
        id: FrameId,
        world_from_frame: &Pose3,
        j: usize,
        reference: FrameReference,
    ) -> (Vec3, Vec3) {
        if !matches!(self.frames[id.0].parent, FrameParent::Body(i) if j <= i) {
            return (Vec3::zeros(), Vec3::zeros());
        }
        let p = world_from_frame.translation.vector;
        let (v, w) = self.column(ws, j, &p);
        match reference {
            FrameReference::WorldAligned => (v, w),
            FrameReference::Local => {
                let frame_from_world = world_from_frame.rotation.inverse();
                (frame_from_world * v, frame_from_world * w)
            }
            FrameReference::World => (v - w.cross(&p), w),
        }
    }

    /// The spatial velocity `(v, ω)` of frame `id` at the rates `dq`, in
    /// `reference` (the frame Jacobian times `dq`).
    ///
    /// # Panics
    /// If `id` is not a frame of this chain or `dq` has not `dof()` entries.
    pub fn frame_velocity(
        &self,
        ws: &SpatialWorkspace,
        id: FrameId,
        dq: &[f64],
        reference: FrameReference,
    ) -> (Vec3, Vec3) {
        let n = self.joints().len();
        assert_eq!(dq.len(), n, "one rate per joint");
        let mut j = nalgebra::DMatrix::zeros(6, n);
        self.frame_id_jacobian(ws, id, reference, j.as_view_mut());
        let twist = j * nalgebra::DVector::from_column_slice(dq);
        (
            Vec3::new(twist[0], twist[1], twist[2]),
            Vec3::new(twist[3], twist[4], twist[5]),
        )
    }
}

/// `log(R)` as a rotation vector (axis times angle, rad), through a unit
/// quaternion: finite for every rotation matrix, also the nearly-identity
/// ones whose trace rounds above 3 (where `Rotation3::scaled_axis` gives
/// NaN). The orientation error of a pose task or an IK step.
pub fn rotation_vector(r: &nalgebra::Rotation3<f64>) -> Vec3 {
    nalgebra::UnitQuaternion::from_rotation_matrix(r).scaled_axis()
}
