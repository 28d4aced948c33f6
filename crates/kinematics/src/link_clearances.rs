//! Per-link clearances of an arm and their order (the thesis' NearestPoints).

use crate::planar_obstacle::SegmentWitness;
use crate::{ArmModel, Clearance, PlanarObstacle, Vec2};

/// Buffers for per-link closest-point queries: one [`Clearance`] per link and
/// the links sorted by clearance.
#[derive(Debug, Clone)]
pub struct ProximityWorkspace<const D: usize> {
    /// Slot `j` holds link `j`'s clearance: its `link` field is `j` from
    /// [`ProximityWorkspace::new`] on, and every writer keeps it so.
    clearances: Vec<Clearance<D>>,
    order: Vec<usize>,
}

impl<const D: usize> ProximityWorkspace<D> {
    /// Buffers for an arm of `link_count` links.
    pub fn new(link_count: usize) -> ProximityWorkspace<D> {
        ProximityWorkspace {
            clearances: (0..link_count).map(Clearance::none).collect(),
            order: (0..link_count).collect(),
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

    /// Sorts [`ProximityWorkspace::order`] by the current clearances, ties
    /// by link index: the order a stable sort of `0, 1, …` gives. The
    /// compute functions do it themselves; after
    /// [`fill_link_clearances_to_points`] it is the caller's to do.
    ///
    /// An insertion sort from the previous order, which is nearly right when
    /// the arm moves a little: no allocation, and about one comparison per
    /// link.
    pub fn sort_links(&mut self) {
        let (order, clearances) = (&mut self.order, &self.clearances);
        // (distance, link): ties go to the lower link.
        let entry = |link: usize| (clearances[link].distance, link);
        let before = |(key, link): (f64, usize), (other_key, other_link): (f64, usize)| {
            key < other_key || (key == other_key && link < other_link)
        };
        let Some(&first) = order.first() else {
            return;
        };
        // The largest entry so far, which is the one just before `i`.
        let mut previous = entry(first);
        for i in 1..order.len() {
            let current = entry(order[i]);
            if !before(current, previous) {
                // In place already (the common case): nothing moves.
                previous = current;
                continue;
            }
            let mut j = i;
            while j > 0 && before(current, entry(order[j - 1])) {
                order[j] = order[j - 1];
                j -= 1;
            }
            order[j] = current.1;
            // The entry now at i is the largest of the first i + 1.
            previous = entry(order[i]);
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
/// NearPt's projection `k = ((p − a)·(b − a))/l²` divides by the link's own
/// squared length where the arm gives it
/// ([`ArmModel::link_inverse_squared_length`]; a [`crate::PlanarChain`] does),
/// instead of by the segment's `|b − a|²`. The two differ by the rounding of
/// the joint positions only (a test bounds the difference), and the constant
/// saves the division that the query would otherwise wait for. Results
/// therefore equal those of
/// [`compute_link_clearances`] with point obstacles up to rounding, not bit
/// for bit.
///
/// # Panics
/// If `out` was made for another number of links.
pub fn compute_link_clearances_to_points<A: ArmModel<2>>(
    arm: &A,
    ws: &A::Workspace,
    points: &[Vec2],
    out: &mut ProximityWorkspace<2>,
) {
    fill_link_clearances_to_points(arm, ws, points, out);
    out.sort_links();
}

/// [`compute_link_clearances_to_points`] without the link order: the
/// clearances are filled, and [`ProximityWorkspace::order`] stays as it was
/// until [`ProximityWorkspace::sort_links`] is called. For a caller that
/// needs the order only later in its step: the sort then runs where it does
/// not hold up the work on the clearances (the steepest-descent planner
/// does so).
///
/// # Panics
/// If `out` was made for another number of links.
pub fn fill_link_clearances_to_points<A: ArmModel<2>>(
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
    let links = out.clearances.len();
    // The blocks from the tip down: the gradient's sweep over the links runs
    // from the tip too, so it can begin on the last block's clearances while
    // the first block's are still being computed (every clearance is the
    // same either way).
    for first in (0..links).step_by(BLOCK).rev() {
        let block = LinkBlock::new(arm, ws, first, links);
        block
            .nearest(points)
            .write(first, points, &mut out.clearances[first..]);
    }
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
    out.sort_links();
}

/// Links handled side by side by [`compute_link_clearances_to_points`]: one
/// value per link in each array, so every step below is the same operation
/// on [`BLOCK`] lanes (vector code without a branch per link).
const BLOCK: usize = 4;

/// The segments of up to [`BLOCK`] consecutive links; unused lanes are
/// zero-length links at the origin, computed and thrown away.
struct LinkBlock {
    ax: [f64; BLOCK],
    ay: [f64; BLOCK],
    dx: [f64; BLOCK],
    dy: [f64; BLOCK],
    /// `1/l²` (the arm's, or the segment's `1/|d|²`), 0 for a zero-length
    /// link (NearPt's `k = 0`, Q-D2).
    inverse_length_squared: [f64; BLOCK],
}

/// The nearest obstacle point of each link of a [`LinkBlock`].
struct BlockNearest {
    block: LinkBlock,
    /// Squared distance to the winner, `+∞` without one.
    d2: [f64; BLOCK],
    fraction: [f64; BLOCK],
    /// Index of the winner, `usize::MAX` without one.
    index: [usize; BLOCK],
}

// The block's arrays stay in registers only when its steps are inlined into
// the caller's loop; as calls they are copied through memory.
#[allow(clippy::inline_always)]
impl LinkBlock {
    #[inline(always)]
    fn new<A: ArmModel<2>>(arm: &A, ws: &A::Workspace, first: usize, links: usize) -> LinkBlock {
        let mut b = LinkBlock {
            ax: [0.0; BLOCK],
            ay: [0.0; BLOCK],
            dx: [0.0; BLOCK],
            dy: [0.0; BLOCK],
            inverse_length_squared: [0.0; BLOCK],
        };
        let lane = |b: &mut LinkBlock, k: usize| {
            let (a0, a1) = arm.link_segment(ws, first + k);
            (b.ax[k], b.ay[k]) = (a0.x, a0.y);
            (b.dx[k], b.dy[k]) = (a1.x - a0.x, a1.y - a0.y);
            b.inverse_length_squared[k] = arm
                .link_inverse_squared_length(first + k)
                .unwrap_or_else(|| {
                    crate::math::reciprocal_or_zero(b.dx[k] * b.dx[k] + b.dy[k] * b.dy[k])
                });
        };
        if first + BLOCK <= links {
            // A whole block: the lanes without a test between them.
            for k in 0..BLOCK {
                lane(&mut b, k);
            }
        } else {
            for k in 0..links - first {
                lane(&mut b, k);
            }
        }
        b
    }

    /// Scans the points in order for every lane; the first strictly nearer
    /// one wins (Q-D1). Squared distances are compared: only the winner
    /// pays for a root, later.
    #[inline(always)]
    fn nearest(self, points: &[Vec2]) -> BlockNearest {
        let mut d2 = [f64::INFINITY; BLOCK];
        let mut fraction = [0.0; BLOCK];
        let mut index = [usize::MAX; BLOCK];
        for (i, p) in points.iter().enumerate() {
            for k in 0..BLOCK {
                let (px, py) = (p.x - self.ax[k], p.y - self.ay[k]);
                // NearPt.
                let f = ((px * self.dx[k] + py * self.dy[k]) * self.inverse_length_squared[k])
                    .clamp(0.0, 1.0);
                let (ex, ey) = (self.dx[k] * f - px, self.dy[k] * f - py);
                let e2 = ex * ex + ey * ey;
                let nearer = e2 < d2[k];
                d2[k] = if nearer { e2 } else { d2[k] };
                fraction[k] = if nearer { f } else { fraction[k] };
                index[k] = if nearer { i } else { index[k] };
            }
        }
        BlockNearest {
            block: self,
            d2,
            fraction,
            index,
        }
    }
}

#[allow(clippy::inline_always)] // see `impl LinkBlock`
impl BlockNearest {
    /// Writes the clearances of the block's links, from link `first` on.
    #[inline(always)]
    fn write(&self, first: usize, points: &[Vec2], out: &mut [Clearance<2>]) {
        let b = &self.block;
        let (mut sx, mut sy) = ([0.0; BLOCK], [0.0; BLOCK]);
        let (distance, inverse) = roots_and_reciprocals(self.d2);
        for k in 0..BLOCK {
            sx[k] = b.ax[k] + b.dx[k] * self.fraction[k];
            sy[k] = b.ay[k] + b.dy[k] * self.fraction[k];
        }
        for (k, slot) in out.iter_mut().take(BLOCK).enumerate() {
            let link = first + k;
            match points.get(self.index[k]) {
                None => *slot = Clearance::none(link),
                Some(&obstacle_point) => {
                    // Field by field: `slot.link` is `link` already (see
                    // `ProximityWorkspace::clearances`) and is not written
                    // again.
                    debug_assert_eq!(slot.link, link, "slot of another link");
                    let arm_point = Vec2::new(sx[k], sy[k]);
                    slot.distance = distance[k];
                    slot.fraction = self.fraction[k];
                    slot.arm_point = arm_point;
                    slot.obstacle_point = obstacle_point;
                    slot.direction = (obstacle_point - arm_point) * inverse[k];
                    slot.obstacle = Some(self.index[k]);
                }
            }
        }
    }
}

/// The distances `√d²` of a block's lanes and their reciprocals (0 at
/// distance 0), two lanes per instruction. A call of its own on purpose:
/// inlined into `write`, the compiler takes the lanes one by one (four
/// scalar roots and four scalar divisions queueing for the one divider
/// instead of two packed ones of each).
#[inline(never)]
fn roots_and_reciprocals(d2: [f64; BLOCK]) -> ([f64; BLOCK], [f64; BLOCK]) {
    let distance = d2.map(f64::sqrt);
    let inverse = distance.map(|d| if d > 0.0 { 1.0 / d } else { 0.0 });
    (distance, inverse)
}
