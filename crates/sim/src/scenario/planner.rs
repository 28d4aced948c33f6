//! `[planner]`: the planner of a scenario, with its gains and options.

use manip_planning::{
    EndEffectorAvoidLaw, EndEffectorObstacleModel, Fig213Variant, GoalLaw, InverseMethod,
    NullSpaceUpdate, ObstaclePotential, ObstacleTerms, Preset, PseudoInverseGains,
    PseudoInverseOptions, QpBackend, QpLevel, QpOptions, QpSettings, SteepestDescentGains,
    SteepestDescentOptions, TaskResolver,
};

use super::PlannerChoice;
use super::file::{
    EeAvoidLawSpec, EeModelSpec, GoalLawSpec, MethodSpec, NullUpdateSpec, ObstaclePotentialSpec,
    ObstacleTermsSpec, PinvSpec, PlannerSpec, PresetSpec, QpBackendSpec, QpLevelSpec, QpSpec,
};
use crate::error::ScenarioError;

impl From<PresetSpec> for Preset {
    fn from(spec: PresetSpec) -> Preset {
        match spec {
            PresetSpec::Corrected => Preset::Corrected,
            PresetSpec::ThesisCode => Preset::ThesisCode,
        }
    }
}

impl From<ObstacleTermsSpec> for ObstacleTerms {
    fn from(spec: ObstacleTermsSpec) -> ObstacleTerms {
        match spec {
            ObstacleTermsSpec::AllLinks => ObstacleTerms::AllLinks,
            ObstacleTermsSpec::NearestLink => ObstacleTerms::NearestLink,
        }
    }
}

impl From<ObstaclePotentialSpec> for ObstaclePotential {
    fn from(spec: ObstaclePotentialSpec) -> ObstaclePotential {
        match spec {
            ObstaclePotentialSpec::Code => ObstaclePotential::Code,
            ObstaclePotentialSpec::Inverse => ObstaclePotential::Inverse,
        }
    }
}

impl From<QpLevelSpec> for QpLevel {
    fn from(spec: QpLevelSpec) -> QpLevel {
        match spec {
            QpLevelSpec::Goal => QpLevel::Goal,
            QpLevelSpec::Avoidance => QpLevel::Avoidance,
        }
    }
}

impl From<NullUpdateSpec> for NullSpaceUpdate {
    fn from(spec: NullUpdateSpec) -> NullSpaceUpdate {
        match spec {
            NullUpdateSpec::Eq => NullSpaceUpdate::Eq,
            NullUpdateSpec::Code => NullSpaceUpdate::Code,
        }
    }
}

impl From<EeModelSpec> for EndEffectorObstacleModel {
    fn from(spec: EeModelSpec) -> EndEffectorObstacleModel {
        match spec {
            EeModelSpec::Points => EndEffectorObstacleModel::Points,
            EeModelSpec::Polyline => EndEffectorObstacleModel::Polyline,
        }
    }
}

impl From<GoalLawSpec> for GoalLaw {
    fn from(spec: GoalLawSpec) -> GoalLaw {
        match spec {
            GoalLawSpec::Sqrt => GoalLaw::Sqrt,
            GoalLawSpec::Linear => GoalLaw::Linear,
        }
    }
}

impl From<EeAvoidLawSpec> for EndEffectorAvoidLaw {
    fn from(spec: EeAvoidLawSpec) -> EndEffectorAvoidLaw {
        match spec {
            EeAvoidLawSpec::Profile => EndEffectorAvoidLaw::Profile,
            EeAvoidLawSpec::InverseSquare => EndEffectorAvoidLaw::InverseSquare,
        }
    }
}

pub(super) fn build_planner(pk: &str, spec: &PlannerSpec) -> Result<PlannerChoice, ScenarioError> {
    let other_table = |name: &str, present: bool| -> Result<(), ScenarioError> {
        if present {
            Err(ScenarioError::invalid(
                format!("{pk}.{name}"),
                format!(
                    "a table for another method than `{:?}` would be unused; remove it",
                    spec.method
                ),
            ))
        } else {
            Ok(())
        }
    };
    let preset = Preset::from(spec.preset.unwrap_or(PresetSpec::Corrected));
    match spec.method {
        MethodSpec::PseudoInverse => {
            other_table("steepest_descent", spec.steepest_descent.is_some())?;
            other_table("qp", spec.qp.is_some())?;
            let (gains, options) = pseudo_inverse_settings(pk, spec, preset)?;
            Ok(PlannerChoice::PseudoInverse(gains, options))
        }
        MethodSpec::SteepestDescent => {
            other_table("pseudo_inverse", spec.pseudo_inverse.is_some())?;
            other_table("qp", spec.qp.is_some())?;
            let s = spec.steepest_descent.as_ref().ok_or_else(|| {
                ScenarioError::invalid(
                    format!("{pk}.steepest_descent"),
                    "missing table: the gains k1, k2, d1, d2, a are required",
                )
            })?;
            let gains = SteepestDescentGains {
                k1: s.k1,
                k2: s.k2,
                d1: s.d1,
                d2: s.d2,
                a: s.a,
            };
            gains.validate().map_err(|e| {
                ScenarioError::invalid(format!("{pk}.steepest_descent"), e.to_string())
            })?;
            let mut options = match s.variant {
                None => SteepestDescentOptions::default(),
                Some(v) => SteepestDescentOptions::variant(match v {
                    1 => Fig213Variant::V1,
                    2 => Fig213Variant::V2,
                    3 => Fig213Variant::V3,
                    4 => Fig213Variant::V4,
                    5 => Fig213Variant::V5,
                    6 => Fig213Variant::V6,
                    other => {
                        return Err(ScenarioError::invalid(
                            format!("{pk}.steepest_descent.variant"),
                            format!("{other}: the Fig. 2.13 variants are 1 to 6"),
                        ));
                    }
                }),
            };
            if let Some(v) = s.obstacle_terms {
                options.obstacle_terms = v.into();
            }
            if let Some(v) = s.obstacle_potential {
                options.obstacle_potential = v.into();
            }
            if let Some(v) = s.gain_schedule {
                options.gain_schedule = v;
            }
            if let Some(v) = s.use_filter {
                options.use_filter = v;
            }
            Ok(PlannerChoice::SteepestDescent(gains, options))
        }
        MethodSpec::Qp => {
            other_table("steepest_descent", spec.steepest_descent.is_some())?;
            let (gains, mut options) = pseudo_inverse_settings(pk, spec, preset)?;
            // Every key of [planner.qp] has a written default; no table takes them all.
            let empty = QpSpec::default();
            let q = spec.qp.as_ref().unwrap_or(&empty);
            let defaults = QpOptions::default();
            let qp = QpOptions {
                levels: match &q.levels {
                    None => defaults.levels.clone(),
                    Some(levels) => levels.iter().map(|&l| l.into()).collect(),
                },
                resolver: QpSettings {
                    backend: match q.backend {
                        None => defaults.resolver.backend,
                        Some(QpBackendSpec::ActiveSet) => QpBackend::ActiveSet,
                        Some(QpBackendSpec::Clarabel) => QpBackend::Clarabel,
                    },
                    damping: q.damping.unwrap_or(defaults.resolver.damping),
                    ..defaults.resolver
                },
                limit_gain: q.limit_gain.unwrap_or(defaults.limit_gain),
                influence_distance: q.influence_distance.unwrap_or(defaults.influence_distance),
                safety_distance: q.safety_distance.unwrap_or(defaults.safety_distance),
                damper_gain: q.damper_gain.unwrap_or(defaults.damper_gain),
                dampers: q.dampers.unwrap_or(defaults.dampers),
            };
            qp.validate()
                .map_err(|e| ScenarioError::invalid(format!("{pk}.qp"), e.to_string()))?;
            options.resolver = TaskResolver::Qp(qp);
            Ok(PlannerChoice::PseudoInverse(gains, options))
        }
    }
}

/// The task gains and options of `[planner.pseudo_inverse]` (the
/// pseudo-inverse and QP methods share them).
fn pseudo_inverse_settings(
    pk: &str,
    spec: &PlannerSpec,
    preset: Preset,
) -> Result<(PseudoInverseGains, PseudoInverseOptions), ScenarioError> {
    let p = spec.pseudo_inverse.as_ref().ok_or_else(|| {
        ScenarioError::invalid(
            format!("{pk}.pseudo_inverse"),
            "missing table: the gains k1..k4, dta, dug, dsoi are required",
        )
    })?;
    let gains = PseudoInverseGains {
        k1: p.k1,
        k2: p.k2,
        k3: p.k3,
        k4: p.k4,
        dta: p.dta,
        dug: p.dug,
        dsoi: p.dsoi,
    };
    gains
        .validate()
        .map_err(|e| ScenarioError::invalid(format!("{pk}.pseudo_inverse"), e.to_string()))?;
    let mut options = PseudoInverseOptions::preset(preset);
    if let Some(v) = p.null_update {
        options.null_update = v.into();
    }
    if let Some(v) = p.ee_obstacle_model {
        options.ee_obstacle_model = v.into();
    }
    if let Some(v) = p.goal_law {
        options.goal_law = v.into();
    }
    if let Some(v) = p.ee_avoid_law {
        options.ee_avoid_law = v.into();
    }
    let damping = p.damping.unwrap_or(0.05);
    options.inverse = match p.pinv.unwrap_or(PinvSpec::Closed) {
        PinvSpec::Closed => InverseMethod::Closed {
            det_tol: p.det_tol.unwrap_or(1e-9),
        },
        PinvSpec::Svd => InverseMethod::Svd {
            rtol: p.svd_rtol.unwrap_or(1e-12),
            atol: p.svd_atol.unwrap_or(1e-6),
        },
        PinvSpec::Damped => InverseMethod::Damped { damping },
        PinvSpec::Adaptive => InverseMethod::Adaptive {
            max_damping: damping,
            threshold: p.sigma_threshold.unwrap_or(0.05),
        },
    };
    options
        .inverse
        .validate()
        .map_err(|e| ScenarioError::invalid(format!("{pk}.pseudo_inverse"), e.to_string()))?;
    Ok((gains, options))
}
