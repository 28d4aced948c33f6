//! Tree dynamics: the dual Panda's H, C, g, RNEA and ABA equal Pinocchio's
//! at 20 random states (`tools/tree_dynamics_reference.py` made
//! `tests/data/dynamics/dual_panda.json`), a tree that is a chain gives the
//! chain's dynamics, and ABA inverts RNEA.

use manip_dynamics::{SpatialDynamics, TreeDynamics};

fn reference(robot: &str) -> serde_json::Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../tests/data/dynamics/{robot}.json"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// `|a − b| ≤ 1e-9 (1 + |b|)` entry by entry.
fn close(what: &str, ours: &[f64], theirs: &[f64]) {
    assert_eq!(ours.len(), theirs.len(), "{what}");
    for (k, (a, b)) in ours.iter().zip(theirs).enumerate() {
        assert!(
            (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
            "{what}[{k}]: {a} vs Pinocchio {b}"
        );
    }
}

#[test]
fn dual_panda_dynamics_equal_pinocchios() {
    let model = TreeDynamics::from_urdf_str(manip_models::DUAL_PANDA_URDF).unwrap();
    compare("dual_panda", &model);
}

/// The inertial `tools/tree_dynamics_reference.py` gives the dual Panda's
/// root link for the floating-base reference.
const BASE_INERTIAL: &str = r#"<link name="world_base">
    <inertial>
      <origin xyz="0.05 -0.02 0.1" rpy="0.1 0.2 0.3"/>
      <mass value="20.0"/>
      <inertia ixx="0.6" ixy="0.01" ixz="-0.02" iyy="0.5" iyz="0.03" izz="0.4"/>
    </inertial>
  </link>"#;

/// On a floating base (Pinocchio's free-flyer): the base's seven
/// configuration and six velocity coordinates first, its root link's
/// inertia moving with it.
#[test]
fn floating_dual_panda_dynamics_equal_pinocchios() {
    let urdf = manip_models::DUAL_PANDA_URDF.replace(r#"<link name="world_base"/>"#, BASE_INERTIAL);
    let model = TreeDynamics::from_urdf_str(&urdf)
        .unwrap()
        .with_floating_base();
    assert_eq!((model.nq(), model.dof()), (22, 21));
    assert!(model.base_inertia().mass > 0.0);
    compare("dual_panda_floating", &model);
}

fn compare(robot: &str, model: &TreeDynamics) {
    let data = reference(robot);
    let n = model.dof();
    assert_eq!(data["nv"].as_u64().unwrap() as usize, n);
    let (nb, vb) = (
        model.tree().base_coordinates(),
        model.tree().base_velocities(),
    );
    // Pinocchio's joint coordinate k is our velocity coordinate
    // order[vb + k]; a floating base's come first in both.
    let order: Vec<usize> = (0..vb)
        .chain(data["joints"].as_array().unwrap().iter().map(|j| {
            let name = j.as_str().unwrap();
            vb + model
                .tree()
                .coordinate_names()
                .position(|c| c == name)
                .unwrap()
        }))
        .collect();
    let configuration = |v: &[f64]| {
        let mut out = vec![0.0; model.nq()];
        out[..nb].copy_from_slice(&v[..nb]);
        for (k, &i) in order[vb..].iter().enumerate() {
            out[nb + i - vb] = v[nb + k];
        }
        out
    };
    let ours = |v: &[f64]| {
        let mut out = vec![0.0; n];
        for (k, &i) in order.iter().enumerate() {
            out[i] = v[k];
        }
        out
    };
    let theirs = |v: &[f64]| order.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let matrix = |m: &nalgebra::DMatrix<f64>| {
        let mut out = Vec::with_capacity(n * n);
        for &r in &order {
            for &c in &order {
                out.push(m[(r, c)]);
            }
        }
        out
    };
    let mut ws = model.new_workspace();
    for (k, state) in data["states"].as_array().unwrap().iter().enumerate() {
        let q = configuration(&numbers(&state["q"]));
        let dq = ours(&numbers(&state["dq"]));
        let ddq = ours(&numbers(&state["ddq"]));
        let tau = ours(&numbers(&state["tau"]));
        model.crba(&mut ws, &q).unwrap();
        close(
            &format!("state {k} H"),
            &matrix(&ws.mass_matrix),
            &numbers(&state["mass_matrix"]),
        );
        model.coriolis_matrix(&mut ws, &q, &dq).unwrap();
        if model.tree().has_mimics() {
            // Pinocchio 4.1's Coriolis matrix with mimic joints does not
            // give C v = nle − g (by 0.02 on the hand): ours is checked by
            // that identity and the skew symmetry of Ḣ − 2C instead.
            let c = ws.coriolis.clone();
            model.rnea(&mut ws, &q, &dq, &vec![0.0; n]).unwrap();
            let bias = ws.tau.clone();
            model.gravity_torque(&mut ws, &q).unwrap();
            let c_dq: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| c[(i, j)] * dq[j]).sum::<f64>() + ws.gravity[i])
                .collect();
            close(&format!("state {k} C v + g"), &c_dq, &bias);
            let h = 1e-6;
            let moved = |s: f64| {
                q.iter()
                    .zip(&dq)
                    .map(|(a, b)| a + s * b)
                    .collect::<Vec<f64>>()
            };
            model.crba(&mut ws, &moved(h)).unwrap();
            let plus = ws.mass_matrix.clone();
            model.crba(&mut ws, &moved(-h)).unwrap();
            let n_matrix = (plus - &ws.mass_matrix) / (2.0 * h) - 2.0 * &c;
            let skew = (&n_matrix + n_matrix.transpose()).abs().max();
            assert!(skew < 1e-6, "state {k}: Ḣ − 2C is not skew ({skew})");
        } else {
            close(
                &format!("state {k} C"),
                &matrix(&ws.coriolis),
                &numbers(&state["coriolis"]),
            );
        }
        model.gravity_torque(&mut ws, &q).unwrap();
        close(
            &format!("state {k} g"),
            &theirs(&ws.gravity),
            &numbers(&state["gravity"]),
        );
        model.rnea(&mut ws, &q, &dq, &ddq).unwrap();
        close(
            &format!("state {k} RNEA"),
            &theirs(&ws.tau),
            &numbers(&state["rnea"]),
        );
        model.aba(&mut ws, &q, &dq, &tau).unwrap();
        if state["aba"].is_null() {
            // Pinocchio has no forward dynamics with mimic joints: ours
            // inverts its RNEA.
            model.rnea(&mut ws, &q, &dq, &ddq).unwrap();
            let tau = ws.tau.clone();
            model.aba(&mut ws, &q, &dq, &tau).unwrap();
            close(&format!("state {k} ABA"), &ws.ddq, &ddq);
        } else {
            close(
                &format!("state {k} ABA"),
                &theirs(&ws.ddq),
                &numbers(&state["aba"]),
            );
        }
    }
}

/// The Panda with its hand, the second finger a mimic of the first
/// (Pinocchio's `mimic=True` model): the follower folds into its leader's
/// row and column.
#[test]
fn mimic_hand_dynamics_equal_pinocchios() {
    let model = TreeDynamics::from_urdf_str(manip_models::PANDA_HAND_URDF).unwrap();
    assert_eq!((model.dof(), model.bodies().len()), (8, 9));
    compare("panda_hand", &model);
}

/// A tree without branches is a chain: the same H, C, g, τ and q̈ as the
/// chain model of the same URDF.
#[test]
fn a_tree_that_is_a_chain_has_the_chains_dynamics() {
    let tree = TreeDynamics::from_urdf_str(manip_models::PANDA_URDF).unwrap();
    let chain = SpatialDynamics::from_urdf(
        &manip_kinematics::UrdfChain::from_urdf_str(manip_models::PANDA_URDF, &Default::default())
            .unwrap(),
    )
    .unwrap();
    let (mut tw, mut cw) = (tree.new_workspace(), chain.new_workspace());
    let q = [0.3, -0.7, 0.2, -2.1, 0.5, 1.7, -0.4];
    let dq = [0.4, -0.3, 1.1, 0.2, -0.8, 0.6, 1.5];
    let ddq = [1.0, -2.0, 0.5, 0.3, -1.2, 2.2, -0.7];
    let near = |a: &[f64], b: &[f64], what: &str| {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{what}: {x} {y}");
        }
    };
    tree.crba(&mut tw, &q).unwrap();
    chain.crba(&mut cw, &q).unwrap();
    near(tw.mass_matrix.as_slice(), cw.mass_matrix.as_slice(), "H");
    tree.coriolis_matrix(&mut tw, &q, &dq).unwrap();
    chain.coriolis_matrix(&mut cw, &q, &dq).unwrap();
    near(tw.coriolis.as_slice(), cw.coriolis.as_slice(), "C");
    tree.gravity_torque(&mut tw, &q).unwrap();
    chain.gravity_torque(&mut cw, &q).unwrap();
    near(&tw.gravity, &cw.gravity, "g");
    tree.rnea(&mut tw, &q, &dq, &ddq).unwrap();
    chain.rnea(&mut cw, &q, &dq, &ddq).unwrap();
    near(&tw.tau, &cw.tau, "tau");
    let tau = tw.tau.clone();
    tree.aba(&mut tw, &q, &dq, &tau).unwrap();
    near(&tw.ddq, &ddq, "ABA of RNEA");
}

/// `C q̇ + g` is RNEA without acceleration, and ABA inverts RNEA, on the
/// dual Panda.
#[test]
fn the_tree_algorithms_agree_with_each_other() {
    let model = TreeDynamics::from_urdf_str(manip_models::DUAL_PANDA_URDF).unwrap();
    let mut ws = model.new_workspace();
    let q: Vec<f64> = (0..15).map(|i| 0.2 * f64::from(i) - 1.3).collect();
    let dq: Vec<f64> = (0..15).map(|i| (0.7 * f64::from(i)).sin()).collect();
    let ddq: Vec<f64> = (0..15).map(|i| (1.3 * f64::from(i)).cos()).collect();
    model.rnea(&mut ws, &q, &dq, &[0.0; 15]).unwrap();
    let bias = ws.tau.clone();
    model.coriolis_matrix(&mut ws, &q, &dq).unwrap();
    model.gravity_torque(&mut ws, &q).unwrap();
    for i in 0..15 {
        let c_dq: f64 = (0..15).map(|j| ws.coriolis[(i, j)] * dq[j]).sum();
        assert!((c_dq + ws.gravity[i] - bias[i]).abs() < 1e-10, "{i}");
    }
    model.rnea(&mut ws, &q, &dq, &ddq).unwrap();
    let tau = ws.tau.clone();
    model.aba(&mut ws, &q, &dq, &tau).unwrap();
    for i in 0..15 {
        assert!((ws.ddq[i] - ddq[i]).abs() < 1e-9, "{i}");
    }
}

/// On a floating base: `C v + g` is RNEA without acceleration, ABA inverts
/// RNEA, `H` is RNEA's linear part, and with no joint torque and no
/// gravity the base wrench of RNEA is the rate of the total momentum (zero
/// when the accelerations are ABA's of zero forces).
#[test]
fn the_floating_base_algorithms_agree_with_each_other() {
    let urdf = manip_models::DUAL_PANDA_URDF.replace(r#"<link name="world_base"/>"#, BASE_INERTIAL);
    let model = TreeDynamics::from_urdf_str(&urdf)
        .unwrap()
        .with_floating_base();
    let n = model.dof();
    let mut ws = model.new_workspace();
    let mut q = model.tree().neutral();
    let (s, c) = (0.3f64.sin(), 0.3f64.cos());
    q[..7].copy_from_slice(&[0.2, -0.1, 0.4, 0.6 * s, 0.0, 0.8 * s, c]);
    for (i, x) in q[7..].iter_mut().enumerate() {
        *x = 0.2 * i as f64 - 1.3;
    }
    let dq: Vec<f64> = (0..n).map(|i| (0.7 * i as f64).sin()).collect();
    let ddq: Vec<f64> = (0..n).map(|i| (1.3 * i as f64).cos()).collect();
    model.rnea(&mut ws, &q, &dq, &vec![0.0; n]).unwrap();
    let bias = ws.tau.clone();
    model.coriolis_matrix(&mut ws, &q, &dq).unwrap();
    model.gravity_torque(&mut ws, &q).unwrap();
    for i in 0..n {
        let c_dq: f64 = (0..n).map(|j| ws.coriolis[(i, j)] * dq[j]).sum();
        assert!((c_dq + ws.gravity[i] - bias[i]).abs() < 1e-9, "{i}");
    }
    model.rnea(&mut ws, &q, &dq, &ddq).unwrap();
    let tau = ws.tau.clone();
    model.crba(&mut ws, &q).unwrap();
    for i in 0..n {
        let h_ddq: f64 = (0..n).map(|j| ws.mass_matrix[(i, j)] * ddq[j]).sum();
        assert!((h_ddq + bias[i] - tau[i]).abs() < 1e-9, "{i}");
    }
    model.aba(&mut ws, &q, &dq, &tau).unwrap();
    for i in 0..n {
        assert!((ws.ddq[i] - ddq[i]).abs() < 1e-9, "{i}");
    }
    // A massless tree cannot be accelerated from its base.
    let bodies = vec![manip_dynamics::BodyInertia::ZERO; model.bodies().len()];
    let empty = TreeDynamics::new(model.tree().clone(), bodies).unwrap();
    let mut ws = empty.new_workspace();
    assert!(empty.aba(&mut ws, &q, &dq, &tau).is_err());
}
