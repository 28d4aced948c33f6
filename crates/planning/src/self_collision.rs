//! An arm's own collision shapes as the thesis planners see them: the pairs
//! nearer than an influence distance, measured every step, and the rows and
//! forces that keep them apart.

use manip_kinematics::{
    ArmModel, CollisionModel, CollisionWorkspace, PairDistance, PointForce, SpatialChain,
    SpatialWorkspace,
};
use nalgebra::DMatrix;

use crate::{CollisionDampers, PlanningError};

/// Self-collision for a planner: a [`CollisionModel`] of the arm, its
/// buffers, and the distance within which a pair of its shapes is acted on.
///
/// Give it to a planner with `with_self_collision`
/// ([`crate::PseudoInversePlanner::with_self_collision`],
/// [`crate::SteepestDescentPlanner::with_self_collision`]). Each step the
/// planner measures the pairs nearer than `influence` (parry's
/// bounding-volume tree, see [`CollisionModel::self_distances`]), so the
/// number of pairs it acts on follows the arm's pose:
///
/// - the pseudo-inverse planner's two avoidance tasks go to the two nearest
///   of the link–obstacle and self pairs; a self task asks the witness
///   points to part at the thesis' avoidance speed (`J_a − J_b` rows);
/// - its QP resolution adds a velocity damper per pair,
///   `n·(J_a − J_b) q̇ ≤ ξ (d − d_s)/(d_i − d_s)`;
/// - the steepest-descent planner adds each pair's potential gradient.
///
/// # Examples
/// ```
/// use manip_planning::SelfCollision;
/// let robot = manip_models::panda();
/// let model = robot.collision().expect("the Panda has collision shapes").clone();
/// let self_collision = SelfCollision::new(robot.chain(), model, 0.1)?;
/// assert_eq!(self_collision.influence(), 0.1);
/// # Ok::<(), manip_planning::PlanningError>(())
/// ```
#[derive(Debug, Clone)]
pub struct SelfCollision {
    model: CollisionModel,
    workspace: CollisionWorkspace,
    influence: f64,
    /// Point Jacobian scratch, 3 × dof.
    jacobian: DMatrix<f64>,
    #[cfg_attr(not(feature = "qp"), allow(dead_code))]
    /// Velocity damper rows `g q̇ ≤ h`, one per pair the model checks.
    damper_g: DMatrix<f64>,
    damper_h: Vec<f64>,
    /// How many damper rows the last step wrote.
    dampers: usize,
}

impl SelfCollision {
    /// Self-collision of `chain` with the shapes of `model`, acting on pairs
    /// nearer than `influence` (m).
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] for an influence that is not finite
    /// and `> 0`, or a shape on a body the chain does not have.
    pub fn new(
        chain: &SpatialChain,
        model: CollisionModel,
        influence: f64,
    ) -> Result<SelfCollision, PlanningError> {
        if !(influence.is_finite() && influence > 0.0) {
            return Err(PlanningError::InvalidSetting {
                name: "self-collision influence distance",
                value: influence,
                reason: "must be finite and > 0",
            });
        }
        let links = chain.link_count();
        if let Some(body) = model
            .shapes()
            .iter()
            .filter_map(|s| s.body)
            .find(|&b| b >= links)
        {
            return Err(PlanningError::InvalidSetting {
                name: "collision shape body",
                value: body as f64,
                reason: "must be a body of the chain (the model was made for another arm)",
            });
        }
        Ok(SelfCollision {
            workspace: model.new_workspace(),
            influence,
            jacobian: DMatrix::zeros(3, chain.dof()),
            damper_g: DMatrix::zeros(model.pairs().len(), chain.dof()),
            damper_h: vec![0.0; model.pairs().len()],
            dampers: 0,
            model,
        })
    }

    /// The collision model.
    pub fn model(&self) -> &CollisionModel {
        &self.model
    }

    /// The distance (m) within which pairs are acted on.
    pub fn influence(&self) -> f64 {
        self.influence
    }

    /// The pairs nearer than the influence distance at the last step,
    /// nearest first.
    pub fn pairs(&self) -> &[PairDistance] {
        self.workspace.distances()
    }

    /// The nearest pair of the last step within the influence distance.
    pub fn nearest(&self) -> Option<&PairDistance> {
        self.workspace.nearest()
    }

    /// The links of the shapes of `pair`, as the model names them.
    pub fn link_names(&self, pair: &PairDistance) -> (&str, &str) {
        let shapes = self.model.shapes();
        (&shapes[pair.shapes.0].link, &shapes[pair.shapes.1].link)
    }

    /// Measures the pairs at the configuration `ws` holds.
    pub(crate) fn measure(
        &mut self,
        chain: &SpatialChain,
        ws: &SpatialWorkspace,
    ) -> Result<(), PlanningError> {
        self.model
            .self_distances(chain, ws, self.influence, &mut self.workspace)?;
        Ok(())
    }

    /// Writes `J_a(p_a) − J_b(p_b)` of pair `k` into `out` (3 × dof): the
    /// velocity of the witness point on `a` relative to the one on `b`.
    /// A shape on the base contributes nothing.
    pub(crate) fn relative_jacobian(
        &mut self,
        chain: &SpatialChain,
        ws: &SpatialWorkspace,
        k: usize,
        out: &mut DMatrix<f64>,
    ) {
        out.fill(0.0);
        let pair = self.workspace.distances()[k];
        let shapes = self.model.shapes();
        for (shape, point, sign) in [
            (pair.shapes.0, pair.point_a, 1.0),
            (pair.shapes.1, pair.point_b, -1.0),
        ] {
            let Some(body) = shapes[shape].body else {
                continue;
            };
            chain.point_jacobian(ws, body, &point, self.jacobian.as_view_mut());
            for c in 0..out.ncols() {
                for r in 0..3 {
                    out[(r, c)] += sign * self.jacobian[(r, c)];
                }
            }
        }
    }

    /// For every measured pair, pushes the forces `−w n` at its point on `a`
    /// and `+w n` at its point on `b`, `w = weight(d)`: their generalised
    /// force is `w ∂d/∂q`, the gradient of a potential that grows with
    /// the distance.
    pub(crate) fn push_forces(&self, weight: impl Fn(f64) -> f64, forces: &mut Vec<PointForce<3>>) {
        let shapes = self.model.shapes();
        for pair in self.workspace.distances() {
            let w = weight(pair.distance);
            if w == 0.0 {
                continue;
            }
            for (shape, point, force) in [
                (pair.shapes.0, pair.point_a, -pair.normal * w),
                (pair.shapes.1, pair.point_b, pair.normal * w),
            ] {
                if let Some(link) = shapes[shape].body {
                    forces.push(PointForce { link, point, force });
                }
            }
        }
    }

    /// The largest number of pairs a step can act on.
    pub(crate) fn capacity(&self) -> usize {
        self.model.pairs().len()
    }

    #[cfg_attr(not(feature = "qp"), allow(dead_code))]
    /// Writes the velocity damper of every measured pair nearer than the
    /// dampers' influence distance, nearest first
    /// ([`SelfCollision::damper_rows`]).
    pub(crate) fn write_dampers(
        &mut self,
        chain: &SpatialChain,
        ws: &SpatialWorkspace,
        dampers: &CollisionDampers,
    ) {
        let mut count = 0;
        for pair in self.workspace.distances() {
            if count >= self.damper_h.len() || pair.distance >= dampers.influence {
                break;
            }
            let g = &mut self.damper_g;
            write_pair_gradient(chain, ws, &self.model, pair, &mut self.jacobian, g, count);
            // The gradient row is ∂d/∂q = n·(J_b − J_a): the damper bounds
            // the approach, −ḋ.
            for j in 0..g.ncols() {
                g[(count, j)] = -g[(count, j)];
            }
            self.damper_h[count] = dampers.gain * (pair.distance - dampers.safety)
                / (dampers.influence - dampers.safety);
            count += 1;
        }
        self.dampers = count;
    }

    #[cfg_attr(not(feature = "qp"), allow(dead_code))]
    /// The damper rows of the last step: `g` (a row per pair the model
    /// checks) and `h`, one bound per written row.
    pub(crate) fn damper_rows(&self) -> (&DMatrix<f64>, &[f64]) {
        (&self.damper_g, &self.damper_h[..self.dampers])
    }
}

#[cfg_attr(not(feature = "qp"), allow(dead_code))]
/// Writes `∂d/∂q = n·(J_b(p_b) − J_a(p_a))` of `pair` into row `row` of
/// `out`: how fast the pair's distance grows per unit rate of each joint.
/// `scratch` is 3 × dof; a shape on the base contributes nothing.
pub(crate) fn write_pair_gradient(
    chain: &SpatialChain,
    ws: &SpatialWorkspace,
    model: &CollisionModel,
    pair: &PairDistance,
    scratch: &mut DMatrix<f64>,
    out: &mut DMatrix<f64>,
    row: usize,
) {
    for j in 0..out.ncols() {
        out[(row, j)] = 0.0;
    }
    let shapes = model.shapes();
    for (shape, point, sign) in [
        (pair.shapes.0, pair.point_a, -1.0),
        (pair.shapes.1, pair.point_b, 1.0),
    ] {
        let Some(body) = shapes[shape].body else {
            continue;
        };
        chain.point_jacobian(ws, body, &point, scratch.as_view_mut());
        for j in 0..out.ncols() {
            out[(row, j)] += sign
                * (0..3)
                    .map(|r| pair.normal[r] * scratch[(r, j)])
                    .sum::<f64>();
        }
    }
}
