//! The settings of the pseudo-inverse planner: gains, options, presets and
//! the resolution of its tasks.

use crate::error::{PlanningError, check_non_negative, check_positive};
use crate::profiles::{EndEffectorAvoidLaw, GoalLaw};
use crate::{InverseMethod, NullSpaceUpdate};

/// How the end effector sees the obstacle points (Q-D4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EndEffectorObstacleModel {
    /// The nearest isolated point.
    #[default]
    Points,
    /// The polyline joining the points in order (the listing).
    Polyline,
}

/// The two option presets of docs/thesis-notes.md.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preset {
    /// Reproduces the listing.
    ThesisCode,
    /// Fixes what contradicts the thesis' own equations (recommended).
    #[default]
    Corrected,
}

/// How the planner resolves its prioritised tasks into joint rates.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum TaskResolver {
    /// The recursive null-space projection of eq. 2.30 with the options'
    /// inverse: fast, no joint limits.
    #[default]
    PseudoInverse,
    /// One QP per priority level under the arm's joint position and velocity
    /// limits and velocity dampers at the links' closest points (feature
    /// `qp`; the scenario method `qp`). The determinants of the report are
    /// then 0.
    #[cfg(feature = "qp")]
    Qp(crate::QpOptions),
}

/// Options of the pseudo-inverse planner (docs/thesis-notes.md §4).
#[derive(Debug, Clone, PartialEq)]
pub struct PseudoInverseOptions {
    /// Q-P2.
    pub null_update: NullSpaceUpdate,
    /// Q-D4.
    pub ee_obstacle_model: EndEffectorObstacleModel,
    /// Q-P7.
    pub goal_law: GoalLaw,
    /// Q-P8.
    pub ee_avoid_law: EndEffectorAvoidLaw,
    /// Q-P3.
    pub inverse: InverseMethod,
    /// How the tasks are resolved.
    pub resolver: TaskResolver,
}

impl PseudoInverseOptions {
    /// The options of a preset.
    pub fn preset(preset: Preset) -> PseudoInverseOptions {
        let (null_update, ee_obstacle_model) = match preset {
            Preset::ThesisCode => (NullSpaceUpdate::Code, EndEffectorObstacleModel::Polyline),
            Preset::Corrected => (NullSpaceUpdate::Eq, EndEffectorObstacleModel::Points),
        };
        PseudoInverseOptions {
            null_update,
            ee_obstacle_model,
            goal_law: GoalLaw::Sqrt,
            ee_avoid_law: EndEffectorAvoidLaw::Profile,
            inverse: InverseMethod::THESIS,
            resolver: TaskResolver::PseudoInverse,
        }
    }
}

impl Default for PseudoInverseOptions {
    fn default() -> Self {
        PseudoInverseOptions::preset(Preset::Corrected)
    }
}

/// Gains and thresholds of the pseudo-inverse planner (no defaults, Q-G1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PseudoInverseGains {
    /// Goal gain (m^0.5/s for the sqrt law, 1/s for the linear one).
    pub k1: f64,
    /// End-effector avoidance gain (m/s; m³/s for the inverse-square law).
    pub k2: f64,
    /// Full speed of the nearest link's avoidance (m/s).
    pub k3: f64,
    /// Full speed of the second-nearest link's avoidance (m/s).
    pub k4: f64,
    /// Full-speed distance (m).
    pub dta: f64,
    /// Influence distance (m), `> dta`.
    pub dug: f64,
    /// Sphere of influence (m): accepted and unused, as in the listing (Q-P8).
    pub dsoi: f64,
}

impl PseudoInverseGains {
    /// The values of the thesis' 8-link reference scenario (docs/thesis-notes.md
    /// §11, the values of the reference cases): `k1 = 0.3 m^0.5/s`,
    /// `k2 = k3 = k4 = 0.2 m/s`, `dta = 0.08 m`, `dug = 0.25 m`,
    /// `dsoi = 0.4 m`. Not a default: the thesis gives no gains (Q-G1).
    pub const THESIS_REFERENCE: PseudoInverseGains = PseudoInverseGains {
        k1: 0.3,
        k2: 0.2,
        k3: 0.2,
        k4: 0.2,
        dta: 0.08,
        dug: 0.25,
        dsoi: 0.4,
    };

    /// Checks the values.
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] naming the bad value.
    pub fn validate(&self) -> Result<(), PlanningError> {
        check_non_negative("k1", self.k1)?;
        check_non_negative("k2", self.k2)?;
        check_non_negative("k3", self.k3)?;
        check_non_negative("k4", self.k4)?;
        check_non_negative("dta", self.dta)?;
        check_positive("dug", self.dug)?;
        if self.dug <= self.dta {
            return Err(PlanningError::InvalidSetting {
                name: "dug",
                value: self.dug,
                reason: "the influence distance dug must exceed dta",
            });
        }
        check_non_negative("dsoi", self.dsoi)
    }
}
