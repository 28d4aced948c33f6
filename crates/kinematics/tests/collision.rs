//! Collision geometry: primitive distances against closed forms, the
//! tree-based self-distances against an all-pairs scan on the Panda's URDF
//! shapes, SRDF pairs, and refused meshes.
#![cfg(feature = "urdf")]

use manip_kinematics::nalgebra::{Point3, Translation3};
use manip_kinematics::parry3d_f64::shape::{Ball, Capsule, Cuboid, SharedShape};
use manip_kinematics::{
    ArmModel, CollisionModel, CollisionShape, KinematicsError, Pose3, UrdfChain, UrdfOptions, Vec3,
};

const PANDA: &str = include_str!("../../models/urdf/panda.urdf");

fn panda() -> UrdfChain {
    UrdfChain::from_urdf_str(PANDA, &UrdfOptions::default()).unwrap()
}

fn at(x: f64, y: f64, z: f64) -> Pose3 {
    Pose3::from_parts(
        Translation3::new(x, y, z),
        manip_kinematics::nalgebra::Rotation3::identity(),
    )
}

#[test]
fn primitive_pairs_match_closed_forms() {
    // Shapes on the base and on the last body of a 3-joint planar arm at
    // q = 0 (world = body placement plus the arm's reach along x).
    let urdf = UrdfChain::from_urdf_str(
        include_str!("../../models/urdf/planar3.urdf"),
        &UrdfOptions::default(),
    )
    .unwrap();
    let chain = &urdf.chain;
    let mut ws = chain.new_workspace();
    chain.update(&mut ws, &[0.0; 3]).unwrap();
    let last = chain.dof() - 1;
    let body = ws.world_from_body()[last];
    let world_to_body = |p: Pose3| body.inverse() * p;
    let shapes = vec![
        CollisionShape {
            link: "base_ball".into(),
            body: None,
            body_from_shape: at(0.0, 0.0, 0.0),
            shape: SharedShape::new(Ball::new(0.1)),
        },
        CollisionShape {
            link: "base_box".into(),
            body: None,
            body_from_shape: at(0.0, 2.0, 0.0),
            shape: SharedShape::new(Cuboid::new(Vec3::new(0.2, 0.3, 0.4))),
        },
        CollisionShape {
            link: "tip_ball".into(),
            body: Some(last),
            body_from_shape: world_to_body(at(0.5, 1.0, 0.0)),
            shape: SharedShape::new(Ball::new(0.05)),
        },
        CollisionShape {
            link: "tip_capsule".into(),
            body: Some(last),
            body_from_shape: world_to_body(at(0.0, 0.0, 1.0)),
            shape: SharedShape::new(Capsule::new(
                Point3::new(-1.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                0.2,
            )),
        },
    ];
    let model = CollisionModel::new(shapes);
    // Base–base and tip–tip shapes are not pairs; the four cross pairs are.
    assert_eq!(model.pairs(), [(0, 2), (0, 3), (1, 2), (1, 3)]);
    let mut cws = model.new_workspace();
    let found = model
        .self_distances(chain, &ws, 10.0, &mut cws)
        .unwrap()
        .to_vec();
    let d = |a: usize, b: usize| found.iter().find(|p| p.shapes == (a, b)).unwrap();
    let ball_ball = (Vec3::new(0.5, 1.0, 0.0).norm()) - 0.15;
    assert!((d(0, 2).distance - ball_ball).abs() < 1e-12);
    assert!((d(0, 3).distance - (1.0 - 0.3)).abs() < 1e-12);
    // The box spans y ∈ [1.7, 2.3]: the ball at (0.5, 1, 0) is 0.7 − 0.05
    // below it and 0.3 beside it.
    let box_ball = Vec3::new(0.3, 0.7, 0.0).norm() - 0.05;
    assert!(
        (d(1, 2).distance - box_ball).abs() < 1e-6,
        "{}",
        d(1, 2).distance
    );
    // The capsule's axis (y = 0, z = 1) passes 1.7 beside and 0.6 above the
    // box's nearest edge.
    let box_capsule = Vec3::new(0.0, 1.7, 0.6).norm() - 0.2;
    // (Pairs with a box or two capsules go through GJK, to its tolerance.)
    assert!(
        (d(1, 3).distance - box_capsule).abs() < 1e-6,
        "{}",
        d(1, 3).distance
    );
    let n = d(0, 3).normal;
    assert!((n - Vec3::z()).norm() < 1e-12, "{n}");
    // Nearest first; a short radius of influence keeps only the close ones.
    assert!(found.windows(2).all(|w| w[0].distance <= w[1].distance));
    let near = model.self_distances(chain, &ws, 0.705, &mut cws).unwrap();
    assert_eq!(near.len(), 1);
    assert!(
        model
            .self_distances(chain, &ws, f64::NAN, &mut cws)
            .is_err()
    );
}

#[test]
fn the_tree_finds_what_an_all_pairs_scan_finds_on_the_panda() {
    let urdf = panda();
    let chain = &urdf.chain;
    let model = CollisionModel::from_urdf(&urdf).unwrap();
    assert_eq!(model.shapes().len(), PANDA.matches("<collision>").count());
    let mut ws = chain.new_workspace();
    let (mut tree, mut scan) = (model.new_workspace(), model.new_workspace());
    let mut state = 1u64;
    let mut unit = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut measured = 0;
    for k in 0..10_000 {
        let q: Vec<f64> = chain
            .joint_limits()
            .iter()
            .map(|l| l.lower + (l.upper - l.lower) * unit())
            .collect();
        chain.update(&mut ws, &q).unwrap();
        let influence = [0.05, 0.1, 0.3][k % 3];
        let a = model
            .self_distances(chain, &ws, influence, &mut tree)
            .unwrap();
        let b = model
            .self_distances_all_pairs(chain, &ws, influence, &mut scan)
            .unwrap();
        assert_eq!(a, b, "configuration {k}: {q:?}");
        assert!(a.iter().all(|p| p.distance < influence));
        measured += a.len();
    }
    assert!(measured > 10_000, "{measured}");
}

#[test]
fn srdf_pairs_are_disabled_by_link_name() {
    let urdf = panda();
    let model = CollisionModel::from_urdf(&urdf).unwrap();
    let pairs = model.pairs().len();
    let srdf = r#"<robot name="panda">
      <disable_collisions link1="panda_link0" link2="panda_link2" reason="Never"/>
      <disable_collisions link1="panda_link5" link2="panda_link3" reason="Never"/>
      <disable_collisions link1="panda_hand" link2="panda_link3" reason="Never"/>
    </robot>"#;
    let model = model.with_srdf(srdf).unwrap();
    // link0–link2 is one pair; link3 (two shapes)–link5 (two shapes) four.
    assert_eq!(model.pairs().len(), pairs - 5);
    let name = |i: usize| model.shapes()[i].link.as_str();
    assert!(
        model
            .pairs()
            .iter()
            .all(|&(a, b)| !matches!((name(a), name(b)), ("panda_link3", "panda_link5")))
    );
    assert!(
        CollisionModel::from_urdf(&urdf)
            .unwrap()
            .with_srdf("<robot")
            .is_err()
    );
    let mut model = model;
    let e = model.disable("panda_link3", "panda_lnk5").unwrap_err();
    assert!(e.to_string().contains("panda_lnk5"));
}

/// A unit cube (ASCII STL) and a tetrahedron (OBJ) in a fresh directory.
fn mesh_dir() -> std::path::PathBuf {
    use std::fmt::Write;
    let dir = std::env::temp_dir().join(format!("manip-meshes-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let corners = |i: u32| {
        [
            f64::from(i & 1) - 0.5,
            f64::from((i >> 1) & 1) - 0.5,
            f64::from((i >> 2) & 1) - 0.5,
        ]
    };
    let mut stl = String::from("solid cube\n");
    for (a, b, c) in [
        (0, 1, 3),
        (0, 3, 2),
        (4, 6, 7),
        (4, 7, 5),
        (0, 4, 5),
        (0, 5, 1),
        (2, 3, 7),
        (2, 7, 6),
        (0, 2, 6),
        (0, 6, 4),
        (1, 5, 7),
        (1, 7, 3),
    ] {
        stl.push_str("facet normal 0 0 0\nouter loop\n");
        for v in [a, b, c] {
            let [x, y, z] = corners(v);
            writeln!(stl, "vertex {x} {y} {z}").unwrap();
        }
        stl.push_str("endloop\nendfacet\n");
    }
    stl.push_str("endsolid cube\n");
    std::fs::write(dir.join("meshes/cube.stl"), stl).unwrap();
    let obj = "v 0 0 0\nv 0.2 0 0\nv 0 0.2 0\nv 0 0 0.2\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    std::fs::write(dir.join("meshes/tetra.obj"), obj).unwrap();
    dir
}

fn with_meshes(link7: &str, link6: &str) -> String {
    PANDA
        .replace(
            r#"<geometry><capsule radius="0.055" length="0.1"/></geometry>"#,
            &format!("<geometry>{link7}</geometry>"),
        )
        .replace(
            r#"<geometry><capsule radius="0.06" length="0.088"/></geometry>"#,
            &format!("<geometry>{link6}</geometry>"),
        )
}

#[test]
fn meshes_become_hulls_equal_to_parrys() {
    use manip_kinematics::{MeshFallback, MeshOptions};
    let dir = mesh_dir();
    let text = with_meshes(
        r#"<mesh filename="package://arm/meshes/cube.stl" scale="0.1 0.1 0.2"/>"#,
        r#"<mesh filename="meshes/tetra.obj"/>"#,
    );
    assert_ne!(text, PANDA);
    let urdf = UrdfChain::from_urdf_str(&text, &UrdfOptions::default()).unwrap();
    let options = MeshOptions {
        base_dir: Some(dir.clone()),
        packages: vec![("arm".into(), dir.clone())],
        fallback: MeshFallback::Refuse,
    };
    let model = CollisionModel::from_urdf_with(&urdf, &options).unwrap();
    assert_eq!(model.shapes().len(), PANDA.matches("<collision>").count());
    let hulls: Vec<usize> = (0..10)
        .filter(|&i| model.shapes()[i].shape.as_convex_polyhedron().is_some())
        .collect();
    assert_eq!(hulls.len(), 2);
    // Every distance of a hull pair equals parry's own query on the same
    // shapes at the same placements.
    let chain = &urdf.chain;
    let mut ws = chain.new_workspace();
    let mut cws = model.new_workspace();
    chain
        .update(&mut ws, &[0.3, -0.6, 0.2, -2.3, 0.4, 1.4, -0.3])
        .unwrap();
    let distances = model
        .self_distances_all_pairs(chain, &ws, 10.0, &mut cws)
        .unwrap();
    let place = |i: usize| {
        let s = &model.shapes()[i];
        let body = s
            .body
            .map_or(*chain.world_from_base(), |b| ws.world_from_body()[b]);
        let p = body * s.body_from_shape;
        manip_kinematics::nalgebra::Isometry3::from_parts(
            p.translation,
            manip_kinematics::nalgebra::UnitQuaternion::from_rotation_matrix(&p.rotation),
        )
    };
    let mut compared = 0;
    for p in distances
        .iter()
        .filter(|p| hulls.contains(&p.shapes.0) || hulls.contains(&p.shapes.1))
    {
        let (a, b) = p.shapes;
        let expected = manip_kinematics::parry3d_f64::query::distance(
            &place(a),
            model.shapes()[a].shape.as_ref(),
            &place(b),
            model.shapes()[b].shape.as_ref(),
        )
        .unwrap();
        if p.distance > 0.0 {
            // (contact and distance stop their GJK iterations apart.)
            assert!((p.distance - expected).abs() < 1e-8, "{p:?} {expected}");
            compared += 1;
        }
    }
    assert!(compared >= 4, "{compared}");
    // The scaled cube's hull spans 0.1 × 0.1 × 0.2.
    let cube = model.shapes()[hulls[1]].shape.compute_local_aabb();
    assert!(
        (cube.extents() - Vec3::new(0.1, 0.1, 0.2)).norm() < 1e-6,
        "{:?}",
        cube.extents()
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn unreadable_meshes_are_refused_or_fall_back() {
    use manip_kinematics::{MeshFallback, MeshOptions};
    let text = with_meshes(
        r#"<mesh filename="package://franka/meshes/link7.stl"/>"#,
        r#"<mesh filename="/nonexistent/link6.obj"/>"#,
    );
    let urdf = UrdfChain::from_urdf_str(&text, &UrdfOptions::default()).unwrap();
    let e = CollisionModel::from_urdf(&urdf).unwrap_err();
    assert!(
        matches!(&e, KinematicsError::MeshRead { link, path, .. } if link == "panda_link6" && path.contains("link6.obj")),
        "{e}"
    );
    let options = MeshOptions {
        packages: vec![("franka".into(), "/nonexistent".into())],
        ..MeshOptions::default()
    };
    let e = CollisionModel::from_urdf_with(&urdf, &options).unwrap_err();
    assert!(e.to_string().contains("link6.obj"), "{e}");
    // With the fallback, both links get their segment capsules.
    let options = MeshOptions {
        fallback: MeshFallback::LinkCapsule { radius: 0.05 },
        ..MeshOptions::default()
    };
    let model = CollisionModel::from_urdf_with(&urdf, &options).unwrap();
    let capsules = CollisionModel::capsules(&urdf.chain, &[0.05; 7]).unwrap();
    let link7 = model
        .shapes()
        .iter()
        .find(|s| s.link == "panda_link7")
        .unwrap();
    assert_eq!(link7.body, Some(6));
    let expected = capsules.shapes()[6].shape.as_capsule().unwrap();
    assert_eq!(link7.shape.as_capsule().unwrap().segment, expected.segment);
    let bad = PANDA.replace(r#"<capsule radius="0.055""#, r#"<capsule radius="-0.055""#);
    let urdf = UrdfChain::from_urdf_str(&bad, &UrdfOptions::default()).unwrap();
    let e = CollisionModel::from_urdf(&urdf).unwrap_err();
    assert!(e.to_string().contains("panda_link7"), "{e}");
}

#[test]
fn link_capsules_follow_the_planners_segments() {
    let chain = panda().chain;
    let model = CollisionModel::capsules(&chain, &[0.05; 7]).unwrap();
    assert_eq!(model.shapes().len(), 7);
    let mut ws = chain.new_workspace();
    let q = [0.3, -0.5, 0.2, -2.0, 0.4, 1.5, -0.3];
    chain.update(&mut ws, &q).unwrap();
    let mut cws = model.new_workspace();
    let distances = model
        .self_distances_all_pairs(&chain, &ws, 10.0, &mut cws)
        .unwrap();
    // Separated capsules: the axes' distance less both radii (penetration
    // depths of overlapping ones are parry's, not this), to rounding.
    let mut separated = 0;
    for p in distances.iter().filter(|p| p.distance > 0.0) {
        separated += 1;
        let (a0, a1) = chain.link_segment(&ws, p.shapes.0);
        let (b0, b1) = chain.link_segment(&ws, p.shapes.1);
        let s = manip_kinematics::closest_points_of_segments(&a0, &a1, &b0, &b1);
        let axis = (s.first - s.second).norm();
        assert!((p.distance - (axis - 0.1)).abs() < 1e-12, "{p:?} {axis}");
        // The witness points are on the surfaces, along the normal.
        let gap = p.point_b - p.point_a;
        assert!((gap.norm() - p.distance).abs() < 1e-12);
        assert!((gap.normalize() - p.normal).norm() < 1e-9);
    }
    assert!(separated >= 5, "{separated}");
    assert!(CollisionModel::capsules(&chain, &[0.05; 6]).is_err());
    assert!(CollisionModel::capsules(&chain, &[-0.05; 7]).is_err());
}

#[test]
fn the_distance_rate_is_the_normal_times_the_witness_velocities() {
    // ḋ = n·(J_b(p_b) − J_a(p_a)) q̇ for separated pairs: what the IK
    // front end's self-collision rows use, against central differences.
    let urdf = panda();
    let chain = &urdf.chain;
    let model = CollisionModel::from_urdf(&urdf).unwrap();
    let mut ws = chain.new_workspace();
    let mut cws = model.new_workspace();
    let mut jacobian = manip_kinematics::nalgebra::DMatrix::zeros(3, 7);
    let mut state = 3u64;
    let mut unit = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut checked = 0;
    for _ in 0..200 {
        let q: Vec<f64> = chain
            .joint_limits()
            .iter()
            .map(|l| l.lower + (l.upper - l.lower) * unit())
            .collect();
        let qdot: Vec<f64> = (0..7).map(|_| 2.0 * unit() - 1.0).collect();
        chain.update(&mut ws, &q).unwrap();
        let pairs = model
            .self_distances_all_pairs(chain, &ws, 1.0, &mut cws)
            .unwrap()
            .to_vec();
        for p in pairs.iter().filter(|p| p.distance > 0.01) {
            let mut rate = 0.0;
            for (shape, point, sign) in
                [(p.shapes.0, p.point_a, -1.0), (p.shapes.1, p.point_b, 1.0)]
            {
                let Some(body) = model.shapes()[shape].body else {
                    continue;
                };
                chain.point_jacobian(&ws, body, &point, jacobian.as_view_mut());
                let v = &jacobian * manip_kinematics::nalgebra::DVector::from_column_slice(&qdot);
                rate += sign * p.normal.dot(&Vec3::new(v[0], v[1], v[2]));
            }
            let h = 1e-6;
            let mut at = |t: f64| {
                let qt: Vec<f64> = q.iter().zip(&qdot).map(|(a, b)| a + t * b).collect();
                chain.update(&mut ws, &qt).unwrap();
                let d = model
                    .self_distances_all_pairs(chain, &ws, 1.0, &mut cws)
                    .unwrap();
                d.iter().find(|x| x.shapes == p.shapes).unwrap().distance
            };
            let numeric = (at(h) - at(-h)) / (2.0 * h);
            assert!(
                (numeric - rate).abs() < 1e-6 * (1.0 + rate.abs()),
                "{p:?}: {numeric} vs {rate}"
            );
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked}");
}

/// Capsule models leave out exactly the non-adjacent pairs that overlap or
/// touch with every joint at 0 (they meet through a joint), on every bundled
/// spatial arm; the zero configuration is then free of collisions.
#[test]
fn capsule_models_leave_out_pairs_that_touch_through_a_joint() {
    for (chain, radius) in [
        (manip_models::panda_chain(), 0.06),
        (manip_models::ur5_chain(), 0.06),
        (manip_models::iiwa14_chain(), 0.07),
    ] {
        let n = chain.dof();
        let model = CollisionModel::capsules(&chain, &vec![radius; n]).unwrap();
        let everything = CollisionModel::new(model.shapes().to_vec());
        let mut ws = chain.new_workspace();
        chain.update(&mut ws, &vec![0.0; n]).unwrap();
        let mut cws = everything.new_workspace();
        let at_zero = everything
            .self_distances_all_pairs(&chain, &ws, 10.0, &mut cws)
            .unwrap()
            .to_vec();
        for p in &at_zero {
            let kept = model.pairs().contains(&p.shapes);
            assert_eq!(kept, p.distance > 1e-9, "{:?} {}", p.shapes, p.distance);
        }
        assert_eq!(at_zero.len(), everything.pairs().len());
        assert!(!model.pairs().is_empty());
    }
}
