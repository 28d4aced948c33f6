//! An arm's collision geometry: shapes fixed to its bodies (or its base) and
//! the pairs of them that may collide.

use nalgebra::{Isometry3, Point3, UnitQuaternion};
use parry3d_f64::shape::{Capsule, SharedShape};

use crate::{ArmModel, KinematicsError, Pose3, SpatialChain};

/// One collision shape: a parry shape fixed to body `body` of the chain
/// (`None`: the base, which never moves).
#[derive(Clone)]
pub struct CollisionShape {
    /// The link it belongs to (the URDF link name, or the joint's name for a
    /// link capsule), as SRDF files name it.
    pub link: String,
    /// The body that carries it (`None`: the base).
    pub body: Option<usize>,
    /// Its placement in the body frame (world frame for the base).
    pub body_from_shape: Pose3,
    /// The shape.
    pub shape: SharedShape,
}

impl std::fmt::Debug for CollisionShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionShape")
            .field("link", &self.link)
            .field("body", &self.body)
            .field("body_from_shape", &self.body_from_shape)
            .field("shape", &self.shape.shape_type())
            .finish()
    }
}

/// The collision shapes of an arm and the pairs checked for self-collision:
/// every pair of shapes on bodies that are neither the same nor adjacent
/// (a joint between them, the base adjacent to the first body), less the
/// pairs disabled by name ([`CollisionModel::disable`], or an SRDF file).
#[derive(Debug, Clone)]
pub struct CollisionModel {
    shapes: Vec<CollisionShape>,
    pairs: Vec<(usize, usize)>,
}

/// Capsules nearer than this (m) at the zero configuration touch.
const TOUCHING: f64 = 1e-9;

/// Whether two bodies are the same or joined by one joint.
fn adjacent(a: Option<usize>, b: Option<usize>) -> bool {
    match (a, b) {
        (None, None | Some(0)) | (Some(0), None) => true,
        (Some(x), Some(y)) => x.abs_diff(y) <= 1,
        _ => false,
    }
}

impl CollisionModel {
    /// A model of these shapes, with every pair of shapes on bodies that are
    /// not the same or adjacent.
    pub fn new(shapes: Vec<CollisionShape>) -> CollisionModel {
        let mut pairs = Vec::new();
        for a in 0..shapes.len() {
            for b in a + 1..shapes.len() {
                if !adjacent(shapes[a].body, shapes[b].body) {
                    pairs.push((a, b));
                }
            }
        }
        CollisionModel { shapes, pairs }
    }

    /// The links of `chain` as capsules of `radii` (one per link) around the
    /// segments between consecutive joint origins, as the planners model
    /// them; named after the joints.
    ///
    /// Besides adjacent links, pairs that overlap or touch (within 1e-9 m)
    /// when every joint is at 0 are not checked: such capsules meet through
    /// a joint (across a link of zero length, where two joint origins
    /// coincide) and would collide in every pose.
    ///
    /// # Errors
    /// A wrong number of radii, or a radius that is not finite and ≥ 0.
    pub fn capsules(
        chain: &SpatialChain,
        radii: &[f64],
    ) -> Result<CollisionModel, KinematicsError> {
        let n = chain.dof();
        if radii.len() != n {
            return Err(KinematicsError::WrongLength {
                what: "link radii",
                expected: n,
                got: radii.len(),
            });
        }
        crate::validate::check_finite("link radii", radii)?;
        // The segments at the zero configuration, in their bodies' frames
        // (a segment stays fixed in the body it belongs to).
        let mut ws = chain.new_workspace();
        chain.update(&mut ws, &vec![0.0; n])?;
        let mut shapes = Vec::with_capacity(n);
        for (link, name) in chain.joint_names().enumerate() {
            let (a, b) = chain.link_segment(&ws, link);
            let body_from_world = ws.world_from_body()[link].inverse();
            let (a, b) = (
                body_from_world * Point3::from(a),
                body_from_world * Point3::from(b),
            );
            let radius = radii[link];
            if radius < 0.0 {
                return Err(KinematicsError::InvalidParameter {
                    what: "link radius",
                    index: link,
                    value: radius,
                    reason: "must be ≥ 0",
                });
            }
            shapes.push(CollisionShape {
                link: name.to_owned(),
                body: Some(link),
                body_from_shape: Pose3::identity(),
                shape: SharedShape::new(Capsule::new(a, b, radius)),
            });
        }
        let mut model = CollisionModel::new(shapes);
        model.pairs.retain(|&(a, b)| {
            let ((a0, a1), (b0, b1)) = (chain.link_segment(&ws, a), chain.link_segment(&ws, b));
            let pair = crate::closest_points_of_segments(&a0, &a1, &b0, &b1);
            (pair.second - pair.first).norm() - radii[a] - radii[b] > TOUCHING
        });
        Ok(model)
    }

    /// The shapes of the `<collision>` elements of a URDF chain's links
    /// (spheres, boxes, cylinders and capsules; meshes read relative to the
    /// current directory), on the bodies that carry them. See
    /// [`CollisionModel::from_urdf_with`] to say where meshes are.
    ///
    /// # Errors
    /// As [`CollisionModel::from_urdf_with`].
    #[cfg(feature = "urdf")]
    pub fn from_urdf(urdf: &crate::UrdfChain) -> Result<CollisionModel, KinematicsError> {
        CollisionModel::from_urdf_with(urdf, &crate::MeshOptions::default())
    }

    /// The shapes of the `<collision>` elements of a URDF chain's links, on
    /// the bodies that carry them: spheres, boxes, cylinders and capsules
    /// as they are, STL and OBJ meshes as their convex hulls (a file several
    /// links use is read once), found as `options` says.
    ///
    /// # Errors
    /// [`KinematicsError::MeshRead`] naming the link and the path of a mesh
    /// that cannot be found or read (unless `options.fallback` gives the link
    /// its capsule instead); [`KinematicsError::InvalidCollision`] for a
    /// non-positive size, naming the link.
    #[cfg(feature = "urdf")]
    pub fn from_urdf_with(
        urdf: &crate::UrdfChain,
        options: &crate::MeshOptions,
    ) -> Result<CollisionModel, KinematicsError> {
        use crate::{MeshFallback, UrdfGeometry};
        let fallback = match options.fallback {
            MeshFallback::Refuse => None,
            MeshFallback::LinkCapsule { radius } => {
                let n = urdf.chain.dof();
                Some((
                    radius,
                    CollisionModel::capsules(&urdf.chain, &vec![radius; n])?,
                ))
            }
        };
        let mut cache = crate::mesh_shapes::MeshCache::default();
        let mut shapes = Vec::new();
        let bodies = urdf.base_links.iter().map(|l| (None, l)).chain(
            urdf.bodies
                .iter()
                .enumerate()
                .flat_map(|(b, links)| links.iter().map(move |l| (Some(b), l))),
        );
        for (body, link) in bodies {
            for c in &link.collisions {
                let placed = link.body_from_link * c.link_from_collision;
                if let Some((shape, shape_from_parry)) =
                    crate::urdf_shapes::urdf_shape(&link.name, &c.geometry)?
                {
                    shapes.push(CollisionShape {
                        link: link.name.clone(),
                        body,
                        body_from_shape: placed * shape_from_parry,
                        shape,
                    });
                    continue;
                }
                // Only meshes are left.
                let UrdfGeometry::Mesh { filename, scale } = &c.geometry else {
                    continue;
                };
                if let Some(hull) = cache.hull(&link.name, filename, scale, options)? {
                    shapes.push(CollisionShape {
                        link: link.name.clone(),
                        body,
                        body_from_shape: placed,
                        shape: hull,
                    });
                } else if let Some((radius, capsules)) = &fallback {
                    let mut shape = match body {
                        Some(b) => capsules.shapes[b].clone(),
                        None => CollisionShape {
                            link: String::new(),
                            body: None,
                            body_from_shape: link.body_from_link,
                            shape: SharedShape::ball(*radius),
                        },
                    };
                    shape.link.clone_from(&link.name);
                    shapes.push(shape);
                }
            }
        }
        Ok(CollisionModel::new(shapes))
    }

    /// The shapes.
    pub fn shapes(&self) -> &[CollisionShape] {
        &self.shapes
    }

    /// The pairs of shape indices checked for self-collision.
    pub fn pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }

    /// Stops checking the shapes of links `a` and `b` against each other.
    ///
    /// # Errors
    /// [`KinematicsError::UnknownFrame`] for a link that has no shape.
    pub fn disable(&mut self, a: &str, b: &str) -> Result<(), KinematicsError> {
        for name in [a, b] {
            if !self.shapes.iter().any(|s| s.link == name) {
                let mut links: Vec<&str> = self.shapes.iter().map(|s| s.link.as_str()).collect();
                links.dedup();
                return Err(KinematicsError::UnknownFrame {
                    name: name.to_owned(),
                    available: crate::nearest_names(name, links.into_iter(), 5),
                });
            }
        }
        let shapes = &self.shapes;
        self.pairs.retain(|&(i, j)| {
            let (x, y) = (&shapes[i].link, &shapes[j].link);
            !((x == a && y == b) || (x == b && y == a))
        });
        Ok(())
    }

    /// The same model without the pairs an SRDF file disables
    /// (`<disable_collisions link1="…" link2="…"/>`); pairs of links without
    /// shapes are ignored, as MoveIt does.
    ///
    /// # Errors
    /// [`KinematicsError::SrdfParse`] for text that is not XML or an element
    /// without both links.
    #[cfg(feature = "urdf")]
    pub fn with_srdf(mut self, srdf: &str) -> Result<CollisionModel, KinematicsError> {
        for (a, b) in crate::srdf::disabled_pairs(srdf)? {
            let known = |n: &str| self.shapes.iter().any(|s| s.link == n);
            if known(&a) && known(&b) {
                self.disable(&a, &b)?;
            }
        }
        Ok(self)
    }
}

/// `pose` as parry's isometry type.
pub(crate) fn isometry(pose: &Pose3) -> Isometry3<f64> {
    Isometry3::from_parts(
        pose.translation,
        UnitQuaternion::from_rotation_matrix(&pose.rotation),
    )
}
