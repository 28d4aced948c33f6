//! Inequality constraints on the joint rates, `G q̇ ≤ h`, for the QP
//! resolver: joint position limits as velocity bounds over the step, joint
//! velocity limits, and velocity dampers at the closest points to obstacles.
//!
//! Every limit writes a fixed number of rows (an inactive row is `0 ≤ 1`),
//! so that the QP keeps one sparsity pattern from step to step.

use manip_kinematics::{ArmModel, Clearance, VecD};
use nalgebra::DMatrix;

/// What a row of [`LimitRows`] constrains, for reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitKind {
    /// Joint `i`'s rate bound from above (`upper`) or below: the tighter of
    /// its position limit (over the step) and its velocity limit.
    Joint {
        /// The joint.
        joint: usize,
        /// Upper bound (else lower).
        upper: bool,
    },
    /// The velocity damper of the `rank`-th nearest link (0: the nearest).
    Collision {
        /// The rank of the link by clearance.
        rank: usize,
    },
    /// The velocity damper of the `rank`-th nearest pair of the arm's own
    /// shapes (0: the nearest).
    SelfCollision {
        /// The rank of the pair by distance.
        rank: usize,
    },
}

/// The stacked rows `G q̇ ≤ h` of every limit, and what each row is.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitRows {
    /// `G`, rows × dof.
    pub g: DMatrix<f64>,
    /// `h`.
    pub h: Vec<f64>,
    /// What each row constrains.
    pub kinds: Vec<LimitKind>,
}

impl LimitRows {
    /// Rows for `n` joints (an upper and a lower rate bound each, `2n`
    /// rows) and dampers for the `dampers` nearest links (0 for none).
    pub fn new(n: usize, dampers: usize) -> LimitRows {
        let mut kinds = Vec::with_capacity(2 * n + dampers);
        for upper in [true, false] {
            kinds.extend((0..n).map(|joint| LimitKind::Joint { joint, upper }));
        }
        kinds.extend((0..dampers).map(|rank| LimitKind::Collision { rank }));
        let rows = kinds.len();
        LimitRows {
            g: DMatrix::zeros(rows, n),
            h: vec![1.0; rows],
            kinds,
        }
    }

    /// [`LimitRows::new`] with `pairs` more rows for self-collision
    /// dampers, after the link dampers (inactive until written).
    pub fn with_self_pairs(n: usize, dampers: usize, pairs: usize) -> LimitRows {
        let mut rows = LimitRows::new(n, dampers);
        rows.kinds
            .extend((0..pairs).map(|rank| LimitKind::SelfCollision { rank }));
        rows.g = DMatrix::zeros(rows.kinds.len(), n);
        rows.h = vec![1.0; rows.kinds.len()];
        rows
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.h.len()
    }

    /// The largest violation `max(G q̇ − h, 0)` of a rate.
    pub fn violation(&self, dq: &[f64]) -> f64 {
        (0..self.rows())
            .map(|r| {
                let lhs: f64 = (0..self.g.ncols()).map(|j| self.g[(r, j)] * dq[j]).sum();
                (lhs - self.h[r]).max(0.0)
            })
            .fold(0.0, f64::max)
    }
}

/// How the next configuration follows from the new rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RateIntegration<'a> {
    /// `q ← q + dt q̇`.
    Euler,
    /// The thesis' planner step (Q-P9): `q ← q + dt q̇ + ½ dt² q̈` with
    /// `q̈ = (q̇ − q̇_previous)/dt`, that is `q ← q + dt (3/2 q̇ − 1/2 q̇_previous)`.
    ThesisAdvance {
        /// The rate of the previous step.
        previous: &'a [f64],
    },
}

/// Joint position and velocity limits as rate bounds.
///
/// Position: the next configuration closes at most the fraction `gain ∈
/// (0, 1]` of the distance to each bound (as differential-IK libraries do):
/// with Euler integration `gain (q_min − q)/dt ≤ q̇ ≤ gain (q_max − q)/dt`;
/// with the thesis' advance the bounds account for its acceleration term.
/// Velocity: `|q̇| ≤ v_max`. Each joint gets one upper and one lower row,
/// the tighter of the two limits; infinite bounds give inactive rows. A
/// joint so far outside its position range that its share of the way back
/// exceeds the speed limit goes back at the speed limit (both rows at
/// `∓v_max`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimitRates<'a> {
    /// The position-limit gain, in (0, 1].
    pub gain: f64,
    /// The planner step (s).
    pub dt: f64,
    /// How the planner integrates the rate.
    pub integration: RateIntegration<'a>,
}

impl JointLimitRates<'_> {
    /// Writes the `2 n` joint rows of `out` for the configuration `q`.
    pub fn write<const D: usize, A: ArmModel<D>>(&self, arm: &A, q: &[f64], out: &mut LimitRows) {
        let n = arm.dof();
        let limits = arm.joint_limits();
        // Next q = q + dt (a q̇ − b q̇_previous).
        let (a, previous) = match self.integration {
            RateIntegration::Euler => (1.0, None),
            RateIntegration::ThesisAdvance { previous } => (1.5, Some(previous)),
        };
        for i in 0..n {
            let l = &limits[i];
            let carried = previous.map_or(0.0, |p| 0.5 * p[i]);
            let upper = (self.gain * (l.upper - q[i]) / self.dt + carried) / a;
            let lower = (self.gain * (l.lower - q[i]) / self.dt + carried) / a;
            let (mut upper, mut lower) = (upper.min(l.velocity), lower.max(-l.velocity));
            if upper < lower {
                // Outside the position range by more than the speed limit
                // can return in one step: back at the speed limit.
                let back = if q[i] > l.upper {
                    -l.velocity
                } else {
                    l.velocity
                };
                (upper, lower) = (back, back);
            }
            let rows = [(i, 1.0, upper), (n + i, -1.0, -lower)];
            for (row, sign, bound) in rows {
                for j in 0..n {
                    out.g[(row, j)] = 0.0;
                }
                if bound.is_finite() {
                    out.g[(row, i)] = sign;
                    out.h[row] = bound;
                } else {
                    out.h[row] = 1.0;
                }
            }
        }
    }
}

/// Velocity dampers at the closest points (Faverjon and Tournassoud):
/// while a link's clearance `d` is below the influence distance `d_i`, its
/// distance may shrink no faster than `ξ (d − d_s)/(d_i − d_s)`:
/// `ḋ = −u·(J_p q̇ − v_o) ≥ −ξ (d − d_s)/(d_i − d_s)`, with `u` the unit
/// vector from the arm point to the obstacle point, `J_p` the arm point's
/// Jacobian and `v_o` the obstacle point's velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionDampers {
    /// `d_i` (m).
    pub influence: f64,
    /// `d_s` (m), below `d_i`.
    pub safety: f64,
    /// `ξ` (m/s).
    pub gain: f64,
}

impl CollisionDampers {
    /// Writes one row per clearance given, nearest first (the rows after
    /// the joint rows; rows without a clearance become inactive), and the
    /// velocities of their obstacles
    /// (`obstacle_velocity(k)` for the obstacle index `k`, zero for static
    /// ones). `jacobian` is scratch of `D × n`.
    pub fn write<'c, const D: usize, A: ArmModel<D>>(
        &self,
        arm: &A,
        ws: &A::Workspace,
        clearances: impl Iterator<Item = &'c Clearance<D>>,
        obstacle_velocity: &dyn Fn(usize) -> VecD<D>,
        jacobian: &mut DMatrix<f64>,
        out: &mut LimitRows,
    ) {
        let n = arm.dof();
        let first = 2 * n;
        for row in first..out.rows() {
            for j in 0..n {
                out.g[(row, j)] = 0.0;
            }
            out.h[row] = 1.0;
        }
        for (k, c) in clearances.enumerate() {
            let row = first + k;
            if row >= out.rows() {
                break;
            }
            if c.distance.is_nan() || c.distance >= self.influence || c.direction.norm() == 0.0 {
                continue;
            }
            arm.point_jacobian(ws, c.link, &c.arm_point, jacobian.as_view_mut());
            let u = c.direction;
            for j in 0..n {
                out.g[(row, j)] = (0..D).map(|r| u[r] * jacobian[(r, j)]).sum();
            }
            let v_o = c.obstacle.map_or(VecD::<D>::zeros(), obstacle_velocity);
            out.h[row] = self.gain * (c.distance - self.safety) / (self.influence - self.safety)
                + u.dot(&v_o);
        }
    }
}
