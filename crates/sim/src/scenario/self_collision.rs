//! `arm.self_collision`, `arm.collision`, `arm.srdf` and
//! `planner.self_influence`: the arm's own shapes and the distance within
//! which its planner keeps them apart.

use std::path::Path;

use manip_kinematics::{ArmModel, CollisionModel, MeshOptions, UrdfChain, UrdfOptions};

use super::file::{ArmSpec, CollisionSpec, PlannerSpec};
use super::{PlannerChoice, ScenarioArm, finite, key};
use crate::error::ScenarioError;
use manip_planning::TaskResolver;

/// An arm's self-collision: its shapes and the influence distance (m).
#[derive(Debug, Clone)]
pub struct SelfCollisionSetup {
    /// The shapes and the pairs that are checked.
    pub model: CollisionModel,
    /// Pairs nearer than this (m) are acted on.
    pub influence: f64,
}

/// The self-collision of an arm, `None` unless `arm.self_collision = true`.
pub(super) fn build_self_collision(
    prefix: &str,
    spec: &ArmSpec,
    arm: &ScenarioArm,
    planner: &PlannerSpec,
    choice: &PlannerChoice,
    base_dir: &Path,
) -> Result<Option<SelfCollisionSetup>, ScenarioError> {
    let kk = |k: &str| key(prefix, k);
    if spec.self_collision != Some(true) {
        for (name, given) in [
            ("arm.collision", spec.collision.is_some()),
            ("arm.srdf", spec.srdf.is_some()),
            ("planner.self_influence", planner.self_influence.is_some()),
        ] {
            if given {
                return Err(ScenarioError::invalid(
                    kk(name),
                    "only with arm.self_collision = true (it would be unused)",
                ));
            }
        }
        return Ok(None);
    }
    let ScenarioArm::Spatial(chain, radius) = arm else {
        return Err(ScenarioError::Unsupported {
            key: kk("arm.self_collision"),
            message: "planar arms have no collision shapes; self-collision is for spatial arms"
                .into(),
        });
    };
    let model = match spec.collision.unwrap_or(CollisionSpec::Urdf) {
        CollisionSpec::Capsules => {
            CollisionModel::capsules(chain, &vec![*radius; chain.link_count()])
                .map_err(|e| ScenarioError::invalid(kk("arm.link_radius"), e.to_string()))?
        }
        CollisionSpec::Urdf => urdf_shapes(prefix, spec, base_dir)?,
    };
    if model.pairs().is_empty() {
        return Err(ScenarioError::invalid(
            kk("arm.collision"),
            "the collision model checks no pair of shapes",
        ));
    }
    let model = match &spec.srdf {
        None => model,
        Some(file) => {
            let path = base_dir.join(file);
            let text = std::fs::read_to_string(&path).map_err(|e| {
                ScenarioError::invalid(kk("arm.srdf"), format!("{}: {e}", path.display()))
            })?;
            model
                .with_srdf(&text)
                .map_err(|e| ScenarioError::invalid(kk("arm.srdf"), e.to_string()))?
        }
    };
    let influence = match (planner.self_influence, choice) {
        (Some(d), _) => d,
        (None, PlannerChoice::PseudoInverse(gains, options)) => match &options.resolver {
            TaskResolver::PseudoInverse => gains.dug,
            TaskResolver::Qp(qp) => qp.influence_distance,
        },
        (None, PlannerChoice::SteepestDescent(..)) => {
            return Err(ScenarioError::invalid(
                kk("planner.self_influence"),
                "required for steepest descent with self_collision (m): the distance within which pairs push apart",
            ));
        }
    };
    finite(&kk("planner.self_influence"), &[influence])?;
    if influence <= 0.0 {
        return Err(ScenarioError::invalid(
            kk("planner.self_influence"),
            format!("{influence} must be > 0"),
        ));
    }
    Ok(Some(SelfCollisionSetup { model, influence }))
}

/// A tree's self-collision: `None` unless `arm.self_collision = true`, then
/// the distance within which its own link pairs (capsules of
/// `arm.link_radius`) are acted on: `planner.self_influence`, or `dug`.
pub(super) fn tree_self_influence(
    prefix: &str,
    spec: &ArmSpec,
    planner: &PlannerSpec,
    choice: &PlannerChoice,
) -> Result<Option<f64>, ScenarioError> {
    let kk = |k: &str| key(prefix, k);
    if spec.self_collision != Some(true) {
        if planner.self_influence.is_some() {
            return Err(ScenarioError::invalid(
                kk("planner.self_influence"),
                "only with arm.self_collision = true (it would be unused)",
            ));
        }
        return Ok(None);
    }
    if let Some(CollisionSpec::Urdf) = spec.collision {
        return Err(ScenarioError::Unsupported {
            key: kk("arm.collision"),
            message: "a tree keeps its links apart as capsules of arm.link_radius; give collision = \"capsules\" or leave it out".into(),
        });
    }
    if spec.srdf.is_some() {
        return Err(ScenarioError::Unsupported {
            key: kk("arm.srdf"),
            message: "a tree pairs every two links that share no body or joint; an SRDF list does not apply to its capsules".into(),
        });
    }
    let influence = match (planner.self_influence, choice) {
        (Some(d), _) => d,
        (None, PlannerChoice::PseudoInverse(gains, _)) => gains.dug,
        (None, PlannerChoice::SteepestDescent(..)) => 0.0,
    };
    finite(&kk("planner.self_influence"), &[influence])?;
    let dta = match choice {
        PlannerChoice::PseudoInverse(gains, _) => gains.dta,
        PlannerChoice::SteepestDescent(..) => 0.0,
    };
    if influence <= dta {
        return Err(ScenarioError::invalid(
            kk("planner.self_influence"),
            format!("{influence} must exceed dta = {dta} m (the full-speed distance)"),
        ));
    }
    Ok(Some(influence))
}

/// The `<collision>` shapes of the arm's URDF: the bundled Panda's, or a
/// URDF file's (meshes read relative to it).
fn urdf_shapes(
    prefix: &str,
    spec: &ArmSpec,
    base_dir: &Path,
) -> Result<CollisionModel, ScenarioError> {
    let at = key(prefix, "arm.collision");
    match spec.kind.as_str() {
        "panda" => Ok(manip_models::panda_collision()),
        "urdf" => {
            let file = base_dir.join(spec.urdf.as_deref().unwrap_or_default());
            let options = UrdfOptions {
                base_link: spec.base_link.clone(),
                tip_link: spec.tip_link.clone(),
                locked_positions: Vec::new(),
            };
            let urdf = UrdfChain::from_urdf_file(&file, &options)
                .map_err(|e| ScenarioError::invalid(key(prefix, "arm.urdf"), e.to_string()))?;
            let meshes = MeshOptions {
                base_dir: file.parent().map(Path::to_path_buf),
                ..MeshOptions::default()
            };
            let model = CollisionModel::from_urdf_with(&urdf, &meshes)
                .map_err(|e| ScenarioError::invalid(at.clone(), e.to_string()))?;
            if model.shapes().is_empty() {
                return Err(ScenarioError::invalid(
                    at,
                    format!(
                        "{} has no <collision> elements; give collision = \"capsules\"",
                        file.display()
                    ),
                ));
            }
            Ok(model)
        }
        other => Err(ScenarioError::invalid(
            at,
            format!(
                "the `{other}` arm has no collision shapes of its own; give collision = \"capsules\" (link_radius around each link)"
            ),
        )),
    }
}
