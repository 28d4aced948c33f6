//! `manip eval`: kinematics and dynamics of a URDF arm at one state, as JSON.

use std::path::Path;

use manip_dynamics::{SpatialDynamics, TreeDynamics, skew_symmetry_residual};
use manip_kinematics::nalgebra::DMatrix;
use manip_kinematics::{FrameReference, Pose3, SpatialTree, UrdfChain, UrdfOptions, Vec3};
use serde_json::{Value, json};

use crate::Failure;

/// What `manip eval` was asked for.
pub struct EvalRequest<'a> {
    pub urdf: &'a Path,
    pub base: Option<String>,
    pub tip: Option<String>,
    pub q: &'a str,
    pub dq: Option<&'a str>,
    pub ddq: Option<&'a str>,
    pub gravity: Option<&'a str>,
    pub frames: Option<&'a str>,
}

fn bad_input(message: String) -> Failure {
    Failure { code: 2, message }
}

/// Parses `a,b,c` into exactly `expected` finite numbers.
fn parse_vector(
    option: &str,
    text: &str,
    expected: usize,
    names: &[String],
) -> Result<Vec<f64>, Failure> {
    let mut values = Vec::new();
    for (k, part) in text.split(',').enumerate() {
        let part = part.trim();
        let value: f64 = part.parse().map_err(|_| {
            bad_input(format!(
                "--{option}: entry {} is `{part}`, not a number",
                k + 1
            ))
        })?;
        if !value.is_finite() {
            return Err(bad_input(format!(
                "--{option}: entry {} is not finite",
                k + 1
            )));
        }
        values.push(value);
    }
    if values.len() != expected {
        let what = if names.is_empty() {
            String::new()
        } else {
            format!(" (joints: {})", names.join(", "))
        };
        return Err(bad_input(format!(
            "--{option}: expected {expected} values, got {}{what}",
            values.len()
        )));
    }
    Ok(values)
}

/// The state `manip eval` evaluates at.
struct State {
    q: Vec<f64>,
    dq: Vec<f64>,
    ddq: Vec<f64>,
    gravity: Vec3,
}

/// `q`, `q̇` and `q̈` (default zeros) for the coordinates `names`, and the
/// gravity vector.
fn parse_state(request: &EvalRequest<'_>, names: &[String]) -> Result<State, Failure> {
    let n = names.len();
    let optional = |option: &str, text: Option<&str>| match text {
        Some(text) => parse_vector(option, text, n, names),
        None => Ok(vec![0.0; n]),
    };
    let gravity = match request.gravity {
        Some(text) => Vec3::from_column_slice(&parse_vector("gravity", text, 3, &[])?),
        None => manip_dynamics::STANDARD_GRAVITY,
    };
    Ok(State {
        q: parse_vector("q", request.q, n, names)?,
        dq: optional("dq", request.dq)?,
        ddq: optional("ddq", request.ddq)?,
        gravity,
    })
}

fn matrix_rows(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| Value::Array((0..m.ncols()).map(|j| json!(m[(i, j)])).collect()))
            .collect(),
    )
}

fn homogeneous(pose: &Pose3) -> Value {
    matrix_rows(&DMatrix::from_fn(4, 4, |i, j| {
        pose.to_homogeneous()[(i, j)]
    }))
}

/// Evaluates everything and returns the JSON object: of the chain from
/// the base to the tip, or without `--base` and `--tip` on a URDF with
/// several leaves, of the whole tree.
pub fn eval(request: &EvalRequest<'_>) -> Result<Value, Failure> {
    if request.base.is_none() && request.tip.is_none() {
        let tree =
            SpatialTree::from_urdf_file(request.urdf).map_err(|e| bad_input(e.to_string()))?;
        if tree.leaves().len() > 1 {
            return eval_tree(request);
        }
    }
    let options = UrdfOptions {
        base_link: request.base.clone(),
        tip_link: request.tip.clone(),
        locked_positions: Vec::new(),
    };
    let urdf =
        UrdfChain::from_urdf_file(request.urdf, &options).map_err(|e| bad_input(e.to_string()))?;
    let model = SpatialDynamics::from_urdf(&urdf).map_err(|e| bad_input(e.to_string()))?;
    let names: Vec<String> = urdf.chain.joint_names().map(str::to_owned).collect();
    let n = names.len();
    let State {
        q,
        dq,
        ddq,
        gravity,
    } = parse_state(request, &names)?;
    let model = model
        .with_gravity(gravity)
        .map_err(|e| bad_input(e.to_string()))?;
    let failed = |e: manip_dynamics::DynamicsError| Failure {
        code: 1,
        message: e.to_string(),
    };
    let mut ws = model.new_workspace();
    model.crba(&mut ws, &q).map_err(failed)?;
    let placements: Vec<Value> = ws
        .kinematics
        .world_from_body()
        .iter()
        .map(homogeneous)
        .collect();
    let tip = *ws.kinematics.world_from_tip();
    let mut jacobian = DMatrix::zeros(6, n);
    urdf.chain.tip_jacobian(
        &ws.kinematics,
        FrameReference::WorldAligned,
        jacobian.as_view_mut(),
    );
    let mass_matrix = ws.mass_matrix.clone();
    model.coriolis_matrix(&mut ws, &q, &dq).map_err(failed)?;
    let coriolis = ws.coriolis.clone();
    let skew = skew_symmetry_residual(&model, &mut ws, &q, &dq).map_err(failed)?;
    model.gravity_torque(&mut ws, &q).map_err(failed)?;
    let gravity_torque = ws.gravity.clone();
    model.nonlinear_effects(&mut ws, &q, &dq).map_err(failed)?;
    let nonlinear = ws.nonlinear.clone();
    model.rnea(&mut ws, &q, &dq, &ddq).map_err(failed)?;
    let tau = ws.tau.clone();
    model.aba(&mut ws, &q, &dq, &tau).map_err(failed)?;
    let forward = ws.ddq.clone();
    let mut frames = serde_json::Map::new();
    for name in request.frames.iter().flat_map(|f| f.split(',')) {
        let name = name.trim();
        if name.is_empty() {
            continue;
        }
        let id = urdf
            .chain
            .frame_id(name)
            .map_err(|e| bad_input(format!("--frames: {e}")))?;
        let mut j = DMatrix::zeros(6, n);
        urdf.chain.frame_id_jacobian(
            &ws.kinematics,
            id,
            FrameReference::WorldAligned,
            j.as_view_mut(),
        );
        frames.insert(
            name.to_owned(),
            json!({
                "placement": homogeneous(&urdf.chain.frame_placement(&ws.kinematics, id)),
                "jacobian": matrix_rows(&j),
            }),
        );
    }
    let locked: Vec<Value> = urdf
        .locked_joints
        .iter()
        .map(|l| json!({"name": l.name, "position": l.position}))
        .collect();
    Ok(json!({
        "base_link": urdf.base_link,
        "tip_link": urdf.tip_link,
        "joint_names": names,
        "locked_joints": locked,
        "q": q,
        "dq": dq,
        "ddq": ddq,
        "gravity": [gravity.x, gravity.y, gravity.z],
        "joint_placements": placements,
        "tip_placement": homogeneous(&tip),
        "tip_jacobian": matrix_rows(&jacobian),
        "mass_matrix": matrix_rows(&mass_matrix),
        "coriolis_matrix": matrix_rows(&coriolis),
        "gravity_torque": gravity_torque,
        "nonlinear_effects": nonlinear,
        "rnea_torque": tau,
        "forward_dynamics": forward,
        "skew_symmetry_residual": skew,
        "frames": frames,
    }))
}

/// The whole tree: every coordinate (in `joint_names` order), every body's
/// placement, H, C, g, C q̇ + g, RNEA and forward dynamics; the chain-only
/// keys (`tip_link`, `tip_placement`, `tip_jacobian`,
/// `skew_symmetry_residual`) are null, and `leaves` names the joints at the
/// branches' ends.
fn eval_tree(request: &EvalRequest<'_>) -> Result<Value, Failure> {
    let text = std::fs::read_to_string(request.urdf)
        .map_err(|e| bad_input(format!("{}: {e}", request.urdf.display())))?;
    let model = TreeDynamics::from_urdf_str(&text).map_err(|e| bad_input(e.to_string()))?;
    let names: Vec<String> = model.tree().coordinate_names().map(str::to_owned).collect();
    let n = names.len();
    let State {
        q,
        dq,
        ddq,
        gravity,
    } = parse_state(request, &names)?;
    let model = model
        .with_gravity(gravity)
        .map_err(|e| bad_input(e.to_string()))?;
    let failed = |e: manip_dynamics::DynamicsError| Failure {
        code: 1,
        message: e.to_string(),
    };
    let tree = model.tree();
    let mut ws = model.new_workspace();
    model.crba(&mut ws, &q).map_err(failed)?;
    let placements: Vec<Value> = ws
        .kinematics
        .world_from_body()
        .iter()
        .map(homogeneous)
        .collect();
    let mass_matrix = ws.mass_matrix.clone();
    model.coriolis_matrix(&mut ws, &q, &dq).map_err(failed)?;
    let coriolis = ws.coriolis.clone();
    model.gravity_torque(&mut ws, &q).map_err(failed)?;
    let gravity_torque = ws.gravity.clone();
    model
        .rnea(&mut ws, &q, &dq, &vec![0.0; n])
        .map_err(failed)?;
    let nonlinear = ws.tau.clone();
    model.rnea(&mut ws, &q, &dq, &ddq).map_err(failed)?;
    let tau = ws.tau.clone();
    model.aba(&mut ws, &q, &dq, &tau).map_err(failed)?;
    let forward = ws.ddq.clone();
    let mut frames = serde_json::Map::new();
    let mut j = DMatrix::zeros(6, n);
    for name in request.frames.iter().flat_map(|f| f.split(',')) {
        let name = name.trim();
        if name.is_empty() {
            continue;
        }
        let id = tree
            .frame_id(name)
            .map_err(|e| bad_input(format!("--frames: {e}")))?;
        tree.frame_jacobian(
            &ws.kinematics,
            id,
            FrameReference::WorldAligned,
            j.as_view_mut(),
        );
        frames.insert(
            name.to_owned(),
            json!({
                "placement": homogeneous(&tree.frame_placement(&ws.kinematics, id)),
                "jacobian": matrix_rows(&j),
            }),
        );
    }
    let root = tree
        .frames()
        .iter()
        .find(|f| f.parent == manip_kinematics::FrameParent::Base)
        .map(|f| f.name.clone());
    let leaves: Vec<&str> = tree
        .leaves()
        .into_iter()
        .map(|b| tree.joints()[b].name.as_str())
        .collect();
    Ok(json!({
        "base_link": root,
        "tip_link": null,
        "leaves": leaves,
        "joint_names": names,
        "locked_joints": [],
        "q": q,
        "dq": dq,
        "ddq": ddq,
        "gravity": [gravity.x, gravity.y, gravity.z],
        "joint_placements": placements,
        "tip_placement": null,
        "tip_jacobian": null,
        "mass_matrix": matrix_rows(&mass_matrix),
        "coriolis_matrix": matrix_rows(&coriolis),
        "gravity_torque": gravity_torque,
        "nonlinear_effects": nonlinear,
        "rnea_torque": tau,
        "forward_dynamics": forward,
        "skew_symmetry_residual": null,
        "frames": frames,
    }))
}
