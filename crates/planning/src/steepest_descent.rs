//! The steepest-descent rate of the thesis' index functions (sections
//! 2.2–2.3, eqs. 2.42/2.44/2.45, Appendix A.1, the steepest-descent listing).
//!
//! `u = −sat(d_eg/d2)·k1·∇d_eg + prox(d_eg, d1, d2)·k2·Σ_links ∇ψ(d_i)`
//! with `ψ = ln d` (the listing, Q-S2) or `ψ = −1/d` (the true gradient of
//! `k2/d`), so the rate descends `k1 d_eg + k2 Σ (−ψ(d_i))`. The gradients are
//! `Jᵀ` products (A.8 in absolute angles, A.12 in relative angles and 3D), so
//! any [`ArmModel`] works.

use manip_kinematics::{ArmModel, Clearance, PointForce, ProximityWorkspace, VecD};

use crate::error::{PlanningError, check_non_negative, check_positive};
use crate::profiles::{prox, sat};

/// Which links contribute an obstacle term (Q-S3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ObstacleTerms {
    /// Every link with its own nearest obstacle point (eq. 2.44, the listing).
    #[default]
    AllLinks,
    /// Only the nearest link (eq. 2.42 / A.1).
    NearestLink,
}

/// The obstacle potential whose gradient is followed (Q-S2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ObstaclePotential {
    /// The listing: `∇d/d`, the gradient of the log barrier `k2 ln d` (k2 in rad/s).
    #[default]
    Code,
    /// `∇d/d²`: steepest descent of `k2/d` (eq. A.4; k2 in rad·m/s).
    Inverse,
}

/// Options of the steepest-descent planner (docs/thesis-notes.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SteepestDescentOptions {
    /// Q-S3.
    pub obstacle_terms: ObstacleTerms,
    /// Q-S2.
    pub obstacle_potential: ObstaclePotential,
    /// The gain schedule of eq. 2.45 / Fig. 2.11 (Q-S4); `false` sets both
    /// schedules to 1.
    pub gain_schedule: bool,
    /// The Tustin low-pass filter of Fig. 2.12 (Q-S1).
    pub use_filter: bool,
}

/// The six variants of Fig. 2.13 (Q-S5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fig213Variant {
    /// (1) no filter, nearest link only, no schedule.
    V1,
    /// (2) filter only.
    V2,
    /// (3) filter and schedule.
    V3,
    /// (4) all links, no filter, no schedule.
    V4,
    /// (5) filter and all links.
    V5,
    /// (6) all three: the listing (the default).
    V6,
}

impl SteepestDescentOptions {
    /// The options of a Fig. 2.13 variant.
    pub fn variant(variant: Fig213Variant) -> SteepestDescentOptions {
        let (terms, schedule, filter) = match variant {
            Fig213Variant::V1 => (ObstacleTerms::NearestLink, false, false),
            Fig213Variant::V2 => (ObstacleTerms::NearestLink, false, true),
            Fig213Variant::V3 => (ObstacleTerms::NearestLink, true, true),
            Fig213Variant::V4 => (ObstacleTerms::AllLinks, false, false),
            Fig213Variant::V5 => (ObstacleTerms::AllLinks, false, true),
            Fig213Variant::V6 => (ObstacleTerms::AllLinks, true, true),
        };
        SteepestDescentOptions {
            obstacle_terms: terms,
            obstacle_potential: ObstaclePotential::Code,
            gain_schedule: schedule,
            use_filter: filter,
        }
    }
}

impl Default for SteepestDescentOptions {
    fn default() -> Self {
        SteepestDescentOptions::variant(Fig213Variant::V6)
    }
}

/// Gains and thresholds of the steepest-descent planner (no defaults, Q-G1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteepestDescentGains {
    /// Goal gain (rad/s per unit of `∂d_eg/∂q`).
    pub k1: f64,
    /// Obstacle gain (rad/s for the code potential, rad·m/s for inverse).
    pub k2: f64,
    /// Distance to the goal below which the obstacle term is off (m).
    pub d1: f64,
    /// Distance to the goal where both schedules reach 1 (m), `> d1`.
    pub d2: f64,
    /// Filter bandwidth (rad/s).
    pub a: f64,
}

impl SteepestDescentGains {
    /// The values of the thesis' 8-link reference scenario (docs/thesis-notes.md
    /// §11, the values of the reference cases): `k1 = 1`, `k2 = 0.02`,
    /// `d1 = 0.05 m`, `d2 = 0.3 m`, `a = 10 rad/s`. Not a default: the thesis
    /// gives no gains (Q-G1).
    pub const THESIS_REFERENCE: SteepestDescentGains = SteepestDescentGains {
        k1: 1.0,
        k2: 0.02,
        d1: 0.05,
        d2: 0.3,
        a: 10.0,
    };

    /// Checks the values.
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] naming the bad value.
    pub fn validate(&self) -> Result<(), PlanningError> {
        check_non_negative("k1", self.k1)?;
        check_non_negative("k2", self.k2)?;
        check_non_negative("d1", self.d1)?;
        check_positive("d2", self.d2)?;
        if self.d2 <= self.d1 {
            return Err(PlanningError::InvalidSetting {
                name: "d2",
                value: self.d2,
                reason: "d2 must exceed d1",
            });
        }
        check_positive("a", self.a)
    }
}

/// The goal distance of a step and the schedule's two gains there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ScheduledGoal {
    /// `d_eg`.
    pub distance: f64,
    /// `sat(d_eg/d2)` (1 without schedule).
    pub goal_gain: f64,
    /// `prox(d_eg, d1, d2)` (1 without schedule).
    pub obstacle_gain: f64,
}

impl ScheduledGoal {
    /// The schedule at goal distance `deg`.
    #[inline]
    pub(crate) fn at(deg: f64, gains: &SteepestDescentGains, enabled: bool) -> ScheduledGoal {
        let (goal_gain, obstacle_gain) = schedule(deg, gains, enabled);
        ScheduledGoal {
            distance: deg,
            goal_gain,
            obstacle_gain,
        }
    }
}

/// The two gains of the schedule at goal distance `deg` (Q-S4): `(sat(deg/d2),
/// prox(deg, d1, d2))`, or `(1, 1)` without schedule.
pub(crate) fn schedule(deg: f64, gains: &SteepestDescentGains, enabled: bool) -> (f64, f64) {
    if enabled {
        (sat(deg / gains.d2), prox(deg, gains.d1, gains.d2))
    } else {
        (1.0, 1.0)
    }
}

/// The force `+w·(−u)` of a link's obstacle term at its witness point, with
/// `u` the clearance direction and `w = prox·k2/d` (code potential) or
/// `prox·k2/d²` (inverse); `obstacle_gain` is `prox`. `None` for a link in
/// contact, without obstacle, or at a non-finite distance (Q-S6).
#[inline]
pub(crate) fn obstacle_force<const D: usize>(
    c: &Clearance<D>,
    obstacle_gain: f64,
    k2: f64,
    potential: ObstaclePotential,
) -> Option<VecD<D>> {
    usable(c).then(|| c.direction * (-obstacle_weight(c.distance, obstacle_gain, k2, potential)))
}

/// Whether a clearance gives an obstacle term: a positive, finite distance
/// to an obstacle (Q-S6).
#[inline]
pub(crate) fn usable<const D: usize>(c: &Clearance<D>) -> bool {
    let d = c.distance;
    // `d ≤ f64::MAX` is `d < +∞` (NaN fails both), which compiled to
    // integer bit tests.
    d > 0.0 && d <= f64::MAX && c.obstacle.is_some()
}

/// The weight of a self-collision pair's term at distance `d` within the
/// influence distance `d_i`: the obstacle weight less its value at `d_i`,
/// `prox·k2 (1/d − 1/d_i)` (code potential) or `prox·k2 (1/d² − 1/d_i²)`
/// (inverse), so that a pair's push fades to zero as it leaves `d_i`. Zero
/// outside `(0, d_i)`.
#[inline]
pub(crate) fn self_pair_weight(
    d: f64,
    influence: f64,
    obstacle_gain: f64,
    k2: f64,
    potential: ObstaclePotential,
) -> f64 {
    if d > 0.0 && d < influence {
        obstacle_weight(d, obstacle_gain, k2, potential)
            - obstacle_weight(influence, obstacle_gain, k2, potential)
    } else {
        0.0
    }
}

/// The weight `w = prox·k2/d` (code potential) or `prox·k2/d²` (inverse)
/// of an obstacle term at distance `d`; the force is `+w·∂d/∂q` with
/// `∂d/∂q = −J_pᵀ u`, `u` the clearance direction.
#[inline]
pub(crate) fn obstacle_weight(
    d: f64,
    obstacle_gain: f64,
    k2: f64,
    potential: ObstaclePotential,
) -> f64 {
    obstacle_gain
        * k2
        * match potential {
            ObstaclePotential::Code => 1.0 / d,
            ObstaclePotential::Inverse => 1.0 / (d * d),
        }
}

/// The goal term's force `−sat·k1·(x_e − x_g)/d_eg` at the tip (A.8, A.12;
/// `offset = x_e − x_g`, `deg = |offset|`), `None` at the goal (Q-S6).
#[inline]
pub(crate) fn goal_force<const D: usize>(
    offset: VecD<D>,
    deg: f64,
    goal_gain: f64,
    k1: f64,
) -> Option<VecD<D>> {
    (deg > 0.0).then(|| offset * (-goal_gain * k1 / deg))
}

/// Writes the raw (unfiltered) steepest-descent rate into `raw` and returns
/// the goal distance `d_eg`. `proximity` holds the link clearances at the
/// same configuration; `forces` is scratch (cleared; give it a capacity of
/// `link_count + 1` to stay allocation-free).
///
/// Every term is a `Jᵀ` product of a vector at a point (the goal direction at
/// the tip, each clearance direction at its witness point), so the whole rate
/// is one [`ArmModel::generalised_forces`] call: `O(n)`, not one `O(n)`
/// product per link.
///
/// Zero divisions (Q-S6): at the goal the goal term is 0; a link in contact
/// (`d = 0`) or without obstacle contributes nothing.
///
/// # Panics
/// If `raw` does not have `dof` entries.
pub fn steepest_descent_rate<const D: usize, A: ArmModel<D>>(
    arm: &A,
    ws: &A::Workspace,
    goal: &VecD<D>,
    proximity: &ProximityWorkspace<D>,
    gains: &SteepestDescentGains,
    options: &SteepestDescentOptions,
    raw: &mut [f64],
    forces: &mut Vec<PointForce<D>>,
) -> f64 {
    scheduled_rate(
        arm,
        ws,
        goal,
        proximity,
        gains,
        *options,
        raw,
        forces,
        &mut |_, _| {},
    )
    .distance
}

/// [`steepest_descent_rate`], returning the goal distance with the
/// schedule's gains there (for the planner's report).
pub(crate) fn scheduled_rate<const D: usize, A: ArmModel<D>>(
    arm: &A,
    ws: &A::Workspace,
    goal: &VecD<D>,
    proximity: &ProximityWorkspace<D>,
    gains: &SteepestDescentGains,
    options: SteepestDescentOptions,
    raw: &mut [f64],
    forces: &mut Vec<PointForce<D>>,
    more_forces: &mut dyn FnMut(f64, &mut Vec<PointForce<D>>),
) -> ScheduledGoal {
    forces.clear();
    let tip = arm.tip_position(ws);
    let offset = tip - goal;
    let deg = offset.norm();
    let scheduled = ScheduledGoal::at(deg, gains, options.gain_schedule);
    let (goal_gain, obstacle_gain) = (scheduled.goal_gain, scheduled.obstacle_gain);
    if obstacle_gain != 0.0 && gains.k2 != 0.0 {
        let links = match options.obstacle_terms {
            ObstacleTerms::AllLinks => proximity.clearances().len(),
            ObstacleTerms::NearestLink => 1,
        };
        for rank in 0..links {
            let c = match options.obstacle_terms {
                ObstacleTerms::AllLinks => &proximity.clearances()[rank],
                ObstacleTerms::NearestLink => proximity.nearest(rank),
            };
            if let Some(force) =
                obstacle_force(c, obstacle_gain, gains.k2, options.obstacle_potential)
            {
                forces.push(PointForce {
                    link: c.link,
                    point: c.arm_point,
                    force,
                });
            }
        }
    }
    if obstacle_gain != 0.0 && gains.k2 != 0.0 {
        more_forces(obstacle_gain, forces);
    }
    // Pushed last: the forces stay ordered by link (the tip is on the last
    // one), which lets `generalised_forces` merge instead of scanning.
    if let Some(force) = goal_force(offset, deg, goal_gain, gains.k1) {
        forces.push(PointForce {
            link: arm.link_count() - 1,
            point: tip,
            force,
        });
    }
    arm.generalised_forces(ws, forces, raw);
    scheduled
}
