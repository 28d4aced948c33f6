//! Per-link clearances of an arm and their order (the thesis' NearestPoints).

use crate::planar_obstacle::SegmentWitness;
use crate::{ArmModel, Clearance, PlanarObstacle, Vec2};

/// Buffers for per-link closest-point queries: one [`Clearance`] per link and
/// the links sorted by clearance.
#[derive(Debug, Clone)]
pub struct ProximityWorkspace<const D: usize> {
    clearances: Vec<Clearance<D>>,
    order: Vec<usize>,
    /// The distances in `order`'s order (sort keys next to each other).
    keys: Vec<f64>,
}

impl<const D: usize> ProximityWorkspace<D> {
    /// Buffers for an arm of `link_count` links.
    pub fn new(link_count: usize) -> ProximityWorkspace<D> {
        ProximityWorkspace {
            clearances: (0..link_count).map(Clearance::none).collect(),
            order: (0..link_count).collect(),
            keys: vec![f64::INFINITY; link_count],
        }
    }

    /// The clearance of every link, by link index.
    pub fn clearances(&self) -> &[Clearance<D>] {
        &self.clearances
    }

    /// Link indices sorted by ascending clearance; ties keep the lower link
    /// first (the listing's stable bubble sort, Q-D3). The thesis' `iam`.
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// The clearance of the `rank`-th nearest link (0: the nearest).
    ///
    /// # Panics
    /// If `rank >= link_count`.
    pub fn nearest(&self, rank: usize) -> &Clearance<D> {
        &self.clearances[self.order[rank]]
    }

    /// The smallest clearance over all links (the thesis' `dco`), `+∞`
    /// without obstacles.
    pub fn min_distance(&self) -> f64 {
        self.order
            .first()
            .map_or(f64::INFINITY, |&l| self.clearances[l].distance)
    }

    pub(crate) fn clearances_mut(&mut self) -> &mut [Clearance<D>] {
        &mut self.clearances
    }

    /// Sorts `order` by distance, ties by link index, in place: the order a
    /// stable sort of `0, 1, …` gives. Insertion sort from the previous
    /// step's order, which is nearly right when the arm moves a little: no
    /// allocation, and about one comparison per link.
    pub(crate) fn sort(&mut self) {
        let (order, keys) = (&mut self.order, &mut self.keys);
        for (key, &link) in keys.iter_mut().zip(order.iter()) {
            *key = self.clearances[link].distance;
        }
        for i in 1..order.len() {
            let (link, key) = (order[i], keys[i]);
            let mut j = i;
            while j > 0 && (key < keys[j - 1] || (key == keys[j - 1] && link < order[j - 1])) {
                order[j] = order[j - 1];
                keys[j] = keys[j - 1];
                j -= 1;
            }
            order[j] = link;
            keys[j] = key;
        }
    }
}

/// Fills `out` with the clearance of every link of a planar arm to the
/// obstacles, and sorts the links by it.
///
/// For each link the obstacles are scanned in order and the first strictly
/// nearer one wins (Q-D1). Point obstacles reproduce NearestPoints
/// (`fraction` = `sam`, [`Clearance::arm_to_obstacle`] = `xco`).
///
/// # Panics
/// If `out` was made for another number of links.
pub fn compute_link_clearances<A: ArmModel<2>>(
    arm: &A,
    ws: &A::Workspace,
    obstacles: &[PlanarObstacle],
    out: &mut ProximityWorkspace<2>,
) {
    fill_planar(
        arm,
        ws,
        obstacles.len(),
        |i, a0, a1| obstacles[i].witness(a0, a1),
        out,
    );
}

/// [`compute_link_clearances`] for obstacle points given as a slice (the
/// thesis' model), without building [`PlanarObstacle`] values.
///
/// # Panics
/// If `out` was made for another number of links.
pub fn compute_link_clearances_to_points<A: ArmModel<2>>(
    arm: &A,
    ws: &A::Workspace,
    points: &[Vec2],
    out: &mut ProximityWorkspace<2>,
) {
    assert_eq!(
        out.clearances.len(),
        arm.link_count(),
        "proximity workspace size"
    );
    for (link, slot) in out.clearances_mut().iter_mut().enumerate() {
        let (a0, a1) = arm.link_segment(ws, link);
        let (ax, ay) = (a0.x, a0.y);
        let (dx, dy) = (a1.x - ax, a1.y - ay);
        let length_squared = dx * dx + dy * dy;
        let inverse_length_squared = if length_squared == 0.0 {
            0.0
        } else {
            1.0 / length_squared
        };
        // Compare squared distances; only the winner pays for the root.
        let mut best_index = usize::MAX;
        let mut best_fraction = 0.0;
        let mut best_d2 = f64::INFINITY;
        for (index, p) in points.iter().enumerate() {
            let (px, py) = (p.x - ax, p.y - ay);
            // NearPt, with k = 0 for a zero-length link (Q-D2).
            let fraction = ((px * dx + py * dy) * inverse_length_squared).clamp(0.0, 1.0);
            let (ex, ey) = (dx * fraction - px, dy * fraction - py);
            let d2 = ex * ex + ey * ey;
            if d2 < best_d2 {
                best_index = index;
                best_fraction = fraction;
                best_d2 = d2;
            }
        }
        *slot = if best_index == usize::MAX {
            Clearance::none(link)
        } else {
            let arm_point = Vec2::new(ax + dx * best_fraction, ay + dy * best_fraction);
            let obstacle_point = points[best_index];
            let distance = best_d2.sqrt();
            let inverse = if distance > 0.0 { 1.0 / distance } else { 0.0 };
            Clearance {
                distance,
                link,
                fraction: best_fraction,
                arm_point,
                obstacle_point,
                direction: (obstacle_point - arm_point) * inverse,
                obstacle: Some(best_index),
            }
        };
    }
    out.sort();
}

fn fill_planar<A: ArmModel<2>>(
    arm: &A,
    ws: &A::Workspace,
    obstacle_count: usize,
    witness: impl Fn(usize, &Vec2, &Vec2) -> SegmentWitness,
    out: &mut ProximityWorkspace<2>,
) {
    assert_eq!(
        out.clearances.len(),
        arm.link_count(),
        "proximity workspace size"
    );
    for (link, slot) in out.clearances_mut().iter_mut().enumerate() {
        let (a0, a1) = arm.link_segment(ws, link);
        let mut best = Clearance::none(link);
        for index in 0..obstacle_count {
            let w = witness(index, &a0, &a1);
            if w.distance < best.distance {
                best = Clearance {
                    distance: w.distance,
                    link,
                    fraction: w.fraction,
                    arm_point: w.arm_point,
                    obstacle_point: w.obstacle_point,
                    direction: w.direction,
                    obstacle: Some(index),
                };
            }
        }
        *slot = best;
    }
    out.sort();
}
