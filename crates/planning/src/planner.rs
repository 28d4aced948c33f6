//! The interface every planner offers: one step from the environment at a
//! time to the new desired rates and a report.

use crate::{Environment, PlannerState, PlanningError};

/// What every planner reports of one arm after a step, at the advanced
/// configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Distance from the end effector to the goal (m).
    pub goal_distance: f64,
    /// Smallest link clearance (m), `+∞` without obstacles.
    pub clearance: f64,
    /// The end effector's clearance to the obstacles (m), `+∞` without
    /// obstacles.
    pub end_effector_clearance: f64,
    /// The nearest link, `None` without obstacles.
    pub nearest_link: Option<usize>,
    /// `|det(C_i C_iᵀ)|` of the three tasks of a pseudo-inverse resolution
    /// (0 for a skipped task); `None` for planners without them (steepest
    /// descent, the QP resolution).
    pub determinants: Option<[f64; 3]>,
}

impl StepReport {
    /// The report before any step: nothing measured yet.
    pub const NONE: StepReport = StepReport {
        goal_distance: f64::NAN,
        clearance: f64::INFINITY,
        end_effector_clearance: f64::INFINITY,
        nearest_link: None,
        determinants: None,
    };
}

/// A local planner of arms of dimension `D` (2 for planar arms, 3 for
/// spatial ones): each step advances the desired state of every arm it
/// plans from the environment at the step's time.
///
/// Implemented by [`crate::PseudoInversePlanner`] (with its pseudo-inverse
/// or QP resolution), [`crate::SteepestDescentPlanner`] and
/// [`crate::DualArmPlanner`]. A run is one loop:
///
/// ```
/// use manip_kinematics::Vec2;
/// use manip_planning::{Environment, LinearMotion, Planner, PlannerState, PseudoInverseGains,
///     PseudoInverseOptions, PseudoInversePlanner};
/// let arm = manip_models::thesis_8link();
/// let mut planner = PseudoInversePlanner::new(&arm, PseudoInverseGains::THESIS_REFERENCE,
///     PseudoInverseOptions::default(), 0.01)?;
/// let obstacles = vec![LinearMotion::fixed(Vec2::new(0.865, 0.692)), LinearMotion::fixed(Vec2::new(0.325, 0.797))];
/// let mut env = [Environment::new(LinearMotion::fixed(Vec2::new(0.545, 0.94)), obstacles)];
/// let mut states = [PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0)];
/// for n in 0..600 {
///     env[0].update(n as f64 * planner.dt());
///     planner.step(&env, &mut states)?;
/// }
/// assert!(planner.reports()[0].goal_distance < 1e-4);
/// # Ok::<(), manip_planning::PlanningError>(())
/// ```
pub trait Planner<const D: usize> {
    /// How many arms each step advances (1, or 2 for the dual arm): one
    /// report per arm.
    fn arm_count(&self) -> usize {
        self.reports().len()
    }

    /// The number of coordinates of arm `arm`.
    ///
    /// # Panics
    /// If `arm >= self.arm_count()`.
    fn dof(&self, arm: usize) -> usize;

    /// The time step (s).
    fn dt(&self) -> f64;

    /// One step: `environments[k]` is what arm `k` sees now (its goal and
    /// obstacles at the step's time) and `states[k]` its desired state,
    /// advanced in place. Returns one report per arm.
    ///
    /// # Errors
    /// [`PlanningError::WrongLength`] when the slices do not hold one entry
    /// per arm; otherwise as the planner's own step (states of the wrong
    /// length or with non-finite entries, non-finite goals or obstacles, a
    /// non-finite rate produced by the step).
    fn step(
        &mut self,
        environments: &[Environment<D>],
        states: &mut [PlannerState],
    ) -> Result<&[StepReport], PlanningError>;

    /// The reports of the last step, one per arm ([`StepReport::NONE`]
    /// before the first).
    fn reports(&self) -> &[StepReport];
}

/// Checks that `environments` and `states` hold `arms` entries each.
pub(crate) fn check_arm_count<const D: usize>(
    arms: usize,
    environments: &[Environment<D>],
    states: &[PlannerState],
) -> Result<(), PlanningError> {
    for (what, got) in [
        ("environments", environments.len()),
        ("states", states.len()),
    ] {
        if got != arms {
            return Err(PlanningError::WrongLength {
                what,
                expected: arms,
                got,
            });
        }
    }
    Ok(())
}

/// Checks capsule radii for the links of an arm of `links` links: one each,
/// finite and `>= 0`.
pub(crate) fn check_link_radii(links: usize, radii: &[f64]) -> Result<(), PlanningError> {
    crate::error::check_length("link_radii", radii, links)?;
    for r in radii {
        crate::error::check_non_negative("link radius", *r)?;
    }
    Ok(())
}
