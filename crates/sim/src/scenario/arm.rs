//! `[arm]`: the arm model of a scenario, with its limits.

use std::path::Path;

use manip_kinematics::{
    AngleConvention, ArmModel, DhConvention, DhRow, JointLimits, PlanarChain, Pose3, SpatialChain,
    UrdfChain, UrdfOptions, Vec2,
};

use super::file::{AnglesSpec, ArmSpec};
use super::{ScenarioArm, finite, key, vector};
use crate::error::ScenarioError;

impl From<AnglesSpec> for AngleConvention {
    fn from(spec: AnglesSpec) -> AngleConvention {
        match spec {
            AnglesSpec::Absolute => AngleConvention::Absolute,
            AnglesSpec::Relative => AngleConvention::Relative,
        }
    }
}

fn limits_of(
    prefix: &str,
    spec: &ArmSpec,
    n: usize,
    base: &[JointLimits],
) -> Result<Vec<JointLimits>, ScenarioError> {
    let mut limits = base.to_vec();
    if let Some(p) = &spec.position_limits {
        if p.len() != n {
            return Err(ScenarioError::invalid(
                key(prefix, "arm.position_limits"),
                format!("expected {n} [lower, upper] pairs, got {}", p.len()),
            ));
        }
        for (i, [lo, hi]) in p.iter().enumerate() {
            if lo.is_nan() || hi.is_nan() || lo > hi {
                return Err(ScenarioError::invalid(
                    key(prefix, &format!("arm.position_limits[{i}]")),
                    format!("[{lo}, {hi}] is not a range"),
                ));
            }
            limits[i].lower = *lo;
            limits[i].upper = *hi;
        }
    }
    if let Some(v) = &spec.velocity_limits {
        let v = vector(
            &key(prefix, "arm.velocity_limits"),
            v,
            n,
            "one per coordinate",
        )?;
        for (i, value) in v.iter().enumerate() {
            if *value <= 0.0 {
                return Err(ScenarioError::invalid(
                    key(prefix, &format!("arm.velocity_limits[{i}]")),
                    "must be > 0",
                ));
            }
            limits[i].velocity = *value;
        }
    }
    Ok(limits)
}

/// The arm of `[arm]`; with `whole_tree` (several goals), a URDF arm is
/// its whole tree.
pub(super) fn build_model(
    prefix: &str,
    spec: &ArmSpec,
    base_dir: &Path,
    whole_tree: bool,
) -> Result<ScenarioArm, ScenarioError> {
    let kk = |k: &str| key(prefix, k);
    let planar_only = |name: &str, present: bool| -> Result<(), ScenarioError> {
        if present {
            Err(ScenarioError::invalid(
                kk(&format!("arm.{name}")),
                format!("only for kind = \"planar\", not \"{}\"", spec.kind),
            ))
        } else {
            Ok(())
        }
    };
    let radius = spec.link_radius.unwrap_or(0.0);
    finite(&kk("arm.link_radius"), &[radius])?;
    if !(radius.is_finite() && radius >= 0.0) {
        return Err(ScenarioError::invalid(
            kk("arm.link_radius"),
            "must be finite and >= 0",
        ));
    }
    let kinematics_error = |k: &str, e: manip_kinematics::KinematicsError| {
        ScenarioError::invalid(kk(k), e.to_string())
    };
    let planar_frames = || -> Result<(), ScenarioError> {
        if spec.frames.is_some() {
            return Err(ScenarioError::invalid(
                kk("arm.frames"),
                "only spatial arms have named frames",
            ));
        }
        Ok(())
    };
    match spec.kind.as_str() {
        "planar" => {
            planar_frames()?;
            let lengths = spec.link_lengths.as_ref().ok_or_else(|| {
                ScenarioError::invalid(kk("arm.link_lengths"), "required for a planar arm")
            })?;
            finite(&kk("arm.link_lengths"), lengths)?;
            let base = match &spec.base {
                Some(b) => vector(&kk("arm.base"), b, 2, "x, y")?,
                None => vec![0.0, 0.0],
            };
            let angles = AngleConvention::from(spec.angles.unwrap_or(AnglesSpec::Absolute));
            let arm = PlanarChain::new(lengths, Vec2::new(base[0], base[1]), angles)
                .map_err(|e| kinematics_error("arm.link_lengths", e))?;
            let limits = limits_of(prefix, spec, arm.dof(), arm.joint_limits())?;
            let arm = arm
                .with_limits(&limits)
                .map_err(|e| kinematics_error("arm", e))?;
            Ok(ScenarioArm::Planar(arm))
        }
        "urdf" => {
            planar_only("link_lengths", spec.link_lengths.is_some())?;
            planar_only("angles", spec.angles.is_some())?;
            let file = spec.urdf.as_ref().ok_or_else(|| {
                ScenarioError::invalid(kk("arm.urdf"), "required for kind = \"urdf\"")
            })?;
            if whole_tree && spec.base_link.is_none() && spec.tip_link.is_none() {
                let tree = manip_kinematics::SpatialTree::from_urdf_file(&base_dir.join(file))
                    .map_err(|e| kinematics_error("arm.urdf", e))?;
                return bundled_tree(prefix, spec, tree, radius);
            }
            let options = UrdfOptions {
                base_link: spec.base_link.clone(),
                tip_link: spec.tip_link.clone(),
                locked_positions: Vec::new(),
            };
            let loaded = UrdfChain::from_urdf_file(&base_dir.join(file), &options)
                .map_err(|e| kinematics_error("arm.urdf", e))?;
            spatial_with_limits(prefix, spec, loaded.chain, radius)
        }
        "dh" => {
            planar_only("link_lengths", spec.link_lengths.is_some())?;
            let rows = spec.dh.as_ref().ok_or_else(|| {
                ScenarioError::invalid(
                    kk("arm.dh"),
                    "required for kind = \"dh\": rows [a, alpha, d, theta_offset]",
                )
            })?;
            for (i, row) in rows.iter().enumerate() {
                finite(&kk(&format!("arm.dh[{i}]")), row)?;
            }
            let convention = match spec.dh_convention.as_deref().unwrap_or("standard") {
                "standard" => DhConvention::Standard,
                "modified" => DhConvention::Modified,
                other => {
                    return Err(ScenarioError::invalid(
                        kk("arm.dh_convention"),
                        format!("unknown convention `{other}`; valid: standard, modified"),
                    ));
                }
            };
            let rows: Vec<DhRow> = rows
                .iter()
                .enumerate()
                .map(|(i, [a, alpha, d, theta])| {
                    DhRow::revolute(&format!("joint{i}"), *a, *alpha, *d, *theta)
                })
                .collect();
            let chain =
                SpatialChain::from_dh(convention, &rows, Pose3::identity(), Pose3::identity())
                    .map_err(|e| kinematics_error("arm.dh", e))?;
            spatial_with_limits(prefix, spec, chain, radius)
        }
        name => match manip_models::load(name) {
            Ok(manip_models::BundledArm::Planar(arm)) => {
                planar_frames()?;
                let arm = match &spec.base {
                    Some(b) => {
                        let b = vector(&kk("arm.base"), b, 2, "x, y")?;
                        PlanarChain::new(
                            arm.link_lengths(),
                            Vec2::new(b[0], b[1]),
                            arm.angle_convention(),
                        )
                        .map_err(|e| kinematics_error("arm.base", e))?
                    }
                    None => arm,
                };
                let limits = limits_of(prefix, spec, arm.dof(), arm.joint_limits())?;
                Ok(ScenarioArm::Planar(
                    arm.with_limits(&limits)
                        .map_err(|e| kinematics_error("arm", e))?,
                ))
            }
            Ok(manip_models::BundledArm::Spatial(chain)) => {
                spatial_with_limits(prefix, spec, chain, radius)
            }
            Ok(manip_models::BundledArm::Tree(tree)) => bundled_tree(prefix, spec, tree, radius),
            Err(_) => Err(ScenarioError::invalid(
                kk("arm.kind"),
                format!(
                    "unknown arm kind `{name}`; valid: planar, urdf, dh, or a bundled model ({})",
                    manip_models::MODELS.map(|m| m.name).join(", ")
                ),
            )),
        },
    }
}

fn spatial_with_limits(
    prefix: &str,
    spec: &ArmSpec,
    chain: SpatialChain,
    radius: f64,
) -> Result<ScenarioArm, ScenarioError> {
    let mut chain = chain;
    if spec.position_limits.is_some() || spec.velocity_limits.is_some() {
        let limits = limits_of(prefix, spec, chain.dof(), chain.joint_limits())?;
        chain = chain
            .with_joint_limits(&limits)
            .map_err(|e| ScenarioError::invalid(key(prefix, "arm"), e.to_string()))?;
    }
    for (i, frame) in spec.frames.iter().flatten().enumerate() {
        let at = key(prefix, &format!("arm.frames[{i}]"));
        let placement = frame_placement(&at, frame)?;
        chain = chain
            .with_frame(&frame.name, &frame.parent, placement)
            .map_err(|e| ScenarioError::invalid(at, e.to_string()))?;
    }
    Ok(ScenarioArm::Spatial(chain, radius))
}

/// A tree from `[arm]` (its frames added), driven for now by its leaves'
/// joint frames: the goals name the tips ([`tree_arm`]).
fn bundled_tree(
    prefix: &str,
    spec: &ArmSpec,
    tree: manip_kinematics::SpatialTree,
    radius: f64,
) -> Result<ScenarioArm, ScenarioError> {
    for (name, given) in [
        ("position_limits", spec.position_limits.is_some()),
        ("velocity_limits", spec.velocity_limits.is_some()),
    ] {
        if given {
            return Err(ScenarioError::Unsupported {
                key: key(prefix, &format!("arm.{name}")),
                message: "a tree keeps the limits of its model".into(),
            });
        }
    }
    let mut tree = tree;
    for (i, frame) in spec.frames.iter().flatten().enumerate() {
        let at = key(prefix, &format!("arm.frames[{i}]"));
        tree = tree
            .with_frame(&frame.name, &frame.parent, frame_placement(&at, frame)?)
            .map_err(|e| ScenarioError::invalid(at, e.to_string()))?;
    }
    let leaves: Vec<String> = tree
        .leaves()
        .into_iter()
        .map(|b| tree.joints()[b].name.clone())
        .collect();
    let names: Vec<&str> = leaves.iter().map(String::as_str).collect();
    let arm = manip_kinematics::TreeArm::new(tree, &names)
        .map_err(|e| ScenarioError::invalid(key(prefix, "arm"), e.to_string()))?;
    Ok(ScenarioArm::Tree(arm, radius))
}

/// The placement of `[[arm.frames]]` entry `frame` (`at` its key).
fn frame_placement(at: &str, frame: &super::file::FrameSpec) -> Result<Pose3, ScenarioError> {
    finite(at, &frame.xyz)?;
    let rpy = frame.rpy.unwrap_or([0.0; 3]);
    finite(at, &rpy)?;
    Ok(Pose3::from_parts(
        manip_kinematics::nalgebra::Translation3::new(frame.xyz[0], frame.xyz[1], frame.xyz[2]),
        manip_kinematics::nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    ))
}

/// The tree driven by the goals' frames (`frames`: each goal's key and
/// frame name), in order.
pub(super) fn tree_arm(
    at: &str,
    tree: manip_kinematics::SpatialTree,
    frames: &[(String, &String)],
    radius: f64,
) -> Result<ScenarioArm, ScenarioError> {
    for (k, (key, name)) in frames.iter().enumerate() {
        tree.frame_id(name)
            .map_err(|e| ScenarioError::invalid(key.clone(), e.to_string()))?;
        if frames[..k].iter().any(|(_, other)| other == name) {
            return Err(ScenarioError::invalid(
                key.clone(),
                format!("frame `{name}` has a goal already"),
            ));
        }
    }
    let names: Vec<&str> = frames.iter().map(|(_, n)| n.as_str()).collect();
    let arm = manip_kinematics::TreeArm::new(tree, &names)
        .map_err(|e| ScenarioError::invalid(at, e.to_string()))?;
    Ok(ScenarioArm::Tree(arm, radius))
}

/// The arm with the frame `name` as its tip, for a goal that names a frame:
/// the frame must be on the last body (a tool or hand frame).
pub(super) fn tipped_at(
    prefix: &str,
    arm: ScenarioArm,
    name: &str,
) -> Result<ScenarioArm, ScenarioError> {
    let at = key(prefix, "goal.frame");
    let ScenarioArm::Spatial(chain, radius) = arm else {
        return Err(ScenarioError::invalid(
            at,
            "only spatial arms have named frames; a planar arm's goal is for its tip",
        ));
    };
    let id = chain
        .frame_id(name)
        .map_err(|e| ScenarioError::invalid(at.clone(), e.to_string()))?;
    let frame = &chain.frames()[id.0];
    let last = chain.dof() - 1;
    match frame.parent {
        manip_kinematics::FrameParent::Body(b) if b == last => {
            let placement = frame.placement;
            Ok(ScenarioArm::Spatial(chain.with_tip(placement), radius))
        }
        _ => Err(ScenarioError::invalid(
            at,
            format!(
                "frame `{name}` is not on the last body: a goal drives a frame that moves with the whole arm (the tip's body); give [[arm.frames]] there"
            ),
        )),
    }
}

/// The rigid-body model of a spatial arm for tracking control: the
/// bundled Panda's inertial data, or a URDF's `<inertial>`s (with the same
/// base and tip links as the kinematic chain). `Err` says why there is none.
pub(super) fn arm_dynamics(
    spec: &ArmSpec,
    base_dir: &Path,
) -> Result<manip_dynamics::SpatialDynamics, String> {
    match spec.kind.as_str() {
        "panda" => Ok(manip_models::panda_dynamics()),
        "ur5" => Ok(manip_models::ur5_dynamics()),
        "iiwa14" => Ok(manip_models::iiwa14_dynamics()),
        "planar3-urdf" => manip_dynamics::SpatialDynamics::from_urdf(&manip_models::planar3_urdf())
            .map_err(|e| e.to_string()),
        "urdf" => {
            let file = spec.urdf.as_deref().unwrap_or_default();
            let options = UrdfOptions {
                base_link: spec.base_link.clone(),
                tip_link: spec.tip_link.clone(),
                locked_positions: Vec::new(),
            };
            let loaded = UrdfChain::from_urdf_file(&base_dir.join(file), &options)
                .map_err(|e| e.to_string())?;
            manip_dynamics::SpatialDynamics::from_urdf(&loaded).map_err(|e| e.to_string())
        }
        "planar" | "thesis-8link" | "thesis-4link" => Err(format!(
            "a planar arm (`{}`) has no rigid-body model: track it with a geared planar `model` (thesis-4link or a [tracking.model] table)",
            spec.kind
        )),
        other => Err(format!(
            "a `{other}` arm has no inertial data: give its URDF with <inertial> links (kind = \"urdf\"), or use a bundled arm with dynamics (panda, ur5, iiwa14, planar3-urdf)"
        )),
    }
}
