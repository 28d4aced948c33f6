//! Self-collision distances of an arm: a bounding-volume tree over its
//! shapes picks the pairs that may be within the radius of influence, and
//! parry measures each (signed distance and witness points).

use nalgebra::Isometry3;
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhWorkspace};

use crate::collision_model::isometry;
use crate::{CollisionModel, KinematicsError, SpatialChain, SpatialWorkspace, Vec3};

/// The distance between two shapes of a [`CollisionModel`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairDistance {
    /// The shapes, as indices into [`CollisionModel::shapes`] (`a < b`).
    pub shapes: (usize, usize),
    /// Signed distance (m): negative when they overlap.
    pub distance: f64,
    /// Witness point on shape `a` (world, m).
    pub point_a: Vec3,
    /// Witness point on shape `b` (world, m).
    pub point_b: Vec3,
    /// Unit vector from `a` towards `b` (world); the distance grows when
    /// the points move apart along it.
    pub normal: Vec3,
}

/// The buffers of [`CollisionModel::self_distances`]: world placements of
/// the shapes, the tree over their boxes, the pairs found.
#[derive(Clone)]
pub struct CollisionWorkspace {
    /// Each shape's pose (a capsule's: its body's).
    poses: Vec<crate::Pose3>,
    /// Whether `world[i]` holds shape `i`'s current isometry.
    placed: Vec<bool>,
    world: Vec<Isometry3<f64>>,
    /// Capsule axes' end points (world).
    axes: Vec<(Vec3, Vec3)>,
    /// The same in their bodies' frames.
    body_axes: Vec<(Vec3, Vec3)>,
    bvh: Bvh,
    bvh_workspace: BvhWorkspace,
    /// `allowed[a * m + b]`: the pair is checked.
    allowed: Vec<bool>,
    candidates: Vec<(usize, usize)>,
    distances: Vec<PairDistance>,
}

impl std::fmt::Debug for CollisionWorkspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionWorkspace")
            .field("shapes", &self.world.len())
            .field("distances", &self.distances)
            .finish_non_exhaustive()
    }
}

impl CollisionWorkspace {
    /// The distances of the last query, nearest first.
    pub fn distances(&self) -> &[PairDistance] {
        &self.distances
    }

    /// The nearest pair of the last query, if any was measured.
    pub fn nearest(&self) -> Option<&PairDistance> {
        self.distances.first()
    }
}

impl CollisionModel {
    /// Buffers for this model's queries (the only allocation: queries then
    /// reuse them).
    pub fn new_workspace(&self) -> CollisionWorkspace {
        let m = self.shapes().len();
        let mut allowed = vec![false; m * m];
        for &(a, b) in self.pairs() {
            allowed[a * m + b] = true;
        }
        let unit = Aabb::new(
            nalgebra::Point3::origin(),
            nalgebra::Point3::new(1.0, 1.0, 1.0),
        );
        CollisionWorkspace {
            poses: vec![crate::Pose3::identity(); m],
            placed: vec![false; m],
            world: vec![Isometry3::identity(); m],
            axes: vec![(Vec3::zeros(), Vec3::zeros()); m],
            body_axes: self
                .shapes()
                .iter()
                .map(|s| {
                    s.shape
                        .as_capsule()
                        .map_or((Vec3::zeros(), Vec3::zeros()), |c| {
                            (
                                (s.body_from_shape * c.segment.a).coords,
                                (s.body_from_shape * c.segment.b).coords,
                            )
                        })
                })
                .collect(),
            bvh: Bvh::from_leaves(BvhBuildStrategy::Binned, &vec![unit; m]),
            bvh_workspace: BvhWorkspace::default(),
            allowed,
            candidates: Vec::with_capacity(self.pairs().len()),
            distances: Vec::with_capacity(self.pairs().len()),
        }
    }

    /// World placements of the shapes: a capsule's axis end points (its
    /// isometry only when parry needs it), every other shape's isometry.
    fn place_shapes(
        &self,
        chain: &SpatialChain,
        ws: &SpatialWorkspace,
        out: &mut CollisionWorkspace,
    ) {
        for (i, s) in self.shapes().iter().enumerate() {
            let world_from_body = match s.body {
                Some(b) => &ws.world_from_body()[b],
                None => chain.world_from_base(),
            };
            if s.shape.as_capsule().is_some() {
                let (a, b) = out.body_axes[i];
                out.axes[i] = (
                    world_from_body.rotation * a + world_from_body.translation.vector,
                    world_from_body.rotation * b + world_from_body.translation.vector,
                );
                out.poses[i] = *world_from_body;
                out.placed[i] = false;
            } else {
                let pose = world_from_body * s.body_from_shape;
                out.world[i] = isometry(&pose);
                out.poses[i] = pose;
                out.placed[i] = true;
            }
        }
    }

    /// The parry isometry of shape `i` (capsules get theirs on demand).
    fn isometry_of(&self, i: usize, out: &mut CollisionWorkspace) -> Isometry3<f64> {
        if !out.placed[i] {
            // A capsule: `poses[i]` holds its body's pose.
            out.world[i] = isometry(&(out.poses[i] * self.shapes()[i].body_from_shape));
            out.placed[i] = true;
        }
        out.world[i]
    }

    fn measure(
        &self,
        a: usize,
        b: usize,
        influence: f64,
        out: &mut CollisionWorkspace,
    ) -> Result<(), KinematicsError> {
        let (sa, sb) = (&self.shapes()[a].shape, &self.shapes()[b].shape);
        // Two capsules apart: closed form from their axes' closest points.
        if let (Some(ca), Some(cb)) = (sa.as_capsule(), sb.as_capsule()) {
            let ((a0, a1), (b0, b1)) = (out.axes[a], out.axes[b]);
            let pair = crate::closest_points_of_segments(&a0, &a1, &b0, &b1);
            let axis = pair.second - pair.first;
            let gap = axis.norm();
            if gap > 1e-9 {
                let distance = gap - ca.radius - cb.radius;
                if distance <= influence {
                    let normal = axis / gap;
                    out.distances.push(PairDistance {
                        shapes: (a, b),
                        distance,
                        point_a: pair.first + normal * ca.radius,
                        point_b: pair.second - normal * cb.radius,
                        normal,
                    });
                }
                return Ok(());
            }
        }
        let (wa, wb) = (self.isometry_of(a, out), self.isometry_of(b, out));
        let contact = parry3d_f64::query::contact(&wa, sa.as_ref(), &wb, sb.as_ref(), influence)
            .map_err(|_| KinematicsError::UnmeasurablePair {
                first: self.shapes()[a].link.clone(),
                second: self.shapes()[b].link.clone(),
            })?;
        if let Some(c) = contact {
            out.distances.push(PairDistance {
                shapes: (a, b),
                distance: c.dist,
                point_a: c.point1.coords,
                point_b: c.point2.coords,
                normal: c.normal1.into_inner(),
            });
        }
        Ok(())
    }

    /// The distance of every checked pair closer than `influence` (m) at
    /// the configuration `ws` holds, nearest first
    /// ([`CollisionWorkspace::distances`]). A bounding-volume tree over the
    /// shapes' boxes, each grown by `influence / 2`, picks the candidate
    /// pairs: a pair within `influence` always overlaps there.
    ///
    /// # Errors
    /// A non-finite or negative `influence`; a shape pair parry cannot
    /// measure.
    pub fn self_distances<'w>(
        &self,
        chain: &SpatialChain,
        ws: &SpatialWorkspace,
        influence: f64,
        out: &'w mut CollisionWorkspace,
    ) -> Result<&'w [PairDistance], KinematicsError> {
        check_influence(influence)?;
        self.place_shapes(chain, ws, out);
        for (i, s) in self.shapes().iter().enumerate() {
            let grow = influence / 2.0;
            let aabb = if let Some(c) = s.shape.as_capsule() {
                let (a, b) = out.axes[i];
                let r = Vec3::repeat(c.radius + grow);
                Aabb::new((a.inf(&b) - r).into(), (a.sup(&b) + r).into())
            } else {
                s.shape.compute_aabb(&out.world[i]).loosened(grow)
            };
            out.bvh.insert_or_update_partially(aabb, i as u32, 0.0);
        }
        out.bvh.refit(&mut out.bvh_workspace);
        out.candidates.clear();
        let m = self.shapes().len();
        let (allowed, candidates) = (&out.allowed, &mut out.candidates);
        out.bvh
            .traverse_bvtt_single_tree::<false>(&mut out.bvh_workspace, &mut |i, j| {
                let (a, b) = (i.min(j) as usize, i.max(j) as usize);
                if allowed[a * m + b] {
                    candidates.push((a, b));
                }
            });
        self.measure_candidates(influence, out)
    }

    /// Measures `out.candidates`, keeps those within `influence`, nearest
    /// first.
    fn measure_candidates<'w>(
        &self,
        influence: f64,
        out: &'w mut CollisionWorkspace,
    ) -> Result<&'w [PairDistance], KinematicsError> {
        out.distances.clear();
        for k in 0..out.candidates.len() {
            let (a, b) = out.candidates[k];
            self.measure(a, b, influence, out)?;
        }
        sort_nearest_first(&mut out.distances);
        Ok(&out.distances)
    }

    /// The same distances from every checked pair, without the tree (for
    /// checks; slower).
    ///
    /// # Errors
    /// As [`CollisionModel::self_distances`].
    pub fn self_distances_all_pairs<'w>(
        &self,
        chain: &SpatialChain,
        ws: &SpatialWorkspace,
        influence: f64,
        out: &'w mut CollisionWorkspace,
    ) -> Result<&'w [PairDistance], KinematicsError> {
        check_influence(influence)?;
        self.place_shapes(chain, ws, out);
        out.candidates.clear();
        out.candidates.extend_from_slice(self.pairs());
        self.measure_candidates(influence, out)
    }
}

fn check_influence(influence: f64) -> Result<(), KinematicsError> {
    if influence.is_finite() && influence >= 0.0 {
        Ok(())
    } else {
        Err(KinematicsError::InvalidParameter {
            what: "radius of influence",
            index: 0,
            value: influence,
            reason: "must be finite and ≥ 0",
        })
    }
}

/// Nearest first; ties by the pair's indices (the order is the same
/// whichever way the pairs were found).
fn sort_nearest_first(distances: &mut [PairDistance]) {
    distances.sort_unstable_by(|x, y| {
        x.distance
            .total_cmp(&y.distance)
            .then(x.shapes.cmp(&y.shapes))
    });
}
