//! Forward kinematics, Jacobians, gradients and closest points allocate
//! nothing once the workspaces exist (a counting global allocator proves it).
use manip_testdata::{CountingAllocator, allocations};

use manip_kinematics::{
    AngleConvention, ArmModel, FrameReference, PlanarChain, PlanarObstacle, Pose3,
    ProximityWorkspace, SpatialChain, SpatialJoint, SpatialObstacle, Vec2, Vec3,
    clearance_gradient, compute_link_clearances, compute_link_clearances_to_points,
    compute_spatial_link_clearances, distance_to_polyline, goal_distance_gradient,
};
use nalgebra::{DMatrix, Rotation3, Translation3, Unit};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn control_loop_queries_do_not_allocate() {
    // Planar: the thesis arm, both conventions.
    let lengths = [0.35, 0.32, 0.30, 0.30, 0.28, 0.28, 0.26, 0.25];
    let arms = [
        PlanarChain::new(&lengths, Vec2::zeros(), AngleConvention::Absolute).unwrap(),
        PlanarChain::new(&lengths, Vec2::zeros(), AngleConvention::Relative).unwrap(),
    ];
    let points = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    let obstacles = [
        PlanarObstacle::Point(points[0]),
        PlanarObstacle::Segment(points[0], points[1]),
        PlanarObstacle::Circle {
            center: Vec2::new(0.5, 0.5),
            radius: 0.05,
        },
        PlanarObstacle::Polyline(points.to_vec()),
    ];
    let goal = Vec2::new(0.545, 0.94);

    // Spatial: a 3-joint arm, a ball and a box.
    let z = Unit::new_normalize(Vec3::z());
    let y = Unit::new_normalize(Vec3::y());
    let shift =
        |x: f64, z: f64| Pose3::from_parts(Translation3::new(x, 0.0, z), Rotation3::identity());
    let spatial = SpatialChain::new(
        vec![
            SpatialJoint::revolute("a", shift(0.0, 0.3), z),
            SpatialJoint::revolute("b", shift(0.0, 0.0), y),
            SpatialJoint::prismatic("c", shift(0.5, 0.0), Unit::new_normalize(Vec3::x())),
        ],
        Pose3::identity(),
        shift(0.4, 0.0),
    )
    .unwrap();
    // Separated from the arm throughout: penetration is resolved by parry's
    // EPA, which allocates (documented on `clearance_to_capsule`).
    let solids = [
        SpatialObstacle::ball(Vec3::new(0.3, 0.4, 1.2), 0.1).unwrap(),
        SpatialObstacle::cuboid(&shift(-0.2, 2.0), Vec3::new(0.1, 0.2, 0.1)).unwrap(),
    ];

    let mut planar_ws: Vec<_> = arms.iter().map(ArmModel::new_workspace).collect();
    let mut prox = ProximityWorkspace::new(8);
    let mut jacobian = DMatrix::zeros(2, 8);
    let mut frame = DMatrix::zeros(3, 8);
    let mut gradient = vec![0.0; 8];
    let mut spatial_ws = spatial.new_workspace();
    let mut spatial_prox = ProximityWorkspace::new(3);
    let mut frame6 = DMatrix::zeros(6, 3);
    let mut point3 = DMatrix::zeros(3, 3);
    let mut spatial_gradient = vec![0.0; 3];
    let mut q = [1.82, 1.426, 1.031, 0.637, 0.242, -0.152, -0.547, -0.941];

    let before = allocations();
    let mut checksum = 0.0;
    for step in 0..200 {
        for (arm, ws) in arms.iter().zip(planar_ws.iter_mut()) {
            q[step % 8] += 1e-3;
            arm.update(ws, &q).unwrap();
            compute_link_clearances(arm, ws, &obstacles, &mut prox);
            compute_link_clearances_to_points(arm, ws, &points, &mut prox);
            let c = *prox.nearest(0);
            arm.point_jacobian(ws, c.link, &c.arm_point, jacobian.as_view_mut());
            arm.frame_jacobian(ws, c.link, &c.arm_point, frame.as_view_mut());
            clearance_gradient(arm, ws, &c, &mut gradient);
            checksum += goal_distance_gradient(arm, ws, &goal, &mut gradient);
            checksum += distance_to_polyline(&arm.tip_position(ws), &points).distance;
        }
        let qs = [0.1 * step as f64, 0.5, 0.1];
        spatial.update(&mut spatial_ws, &qs).unwrap();
        spatial.tip_jacobian(&spatial_ws, FrameReference::Local, frame6.as_view_mut());
        compute_spatial_link_clearances(
            &spatial,
            &spatial_ws,
            &[0.02; 3],
            &solids,
            &mut spatial_prox,
        );
        let c = *spatial_prox.nearest(0);
        spatial.point_jacobian(&spatial_ws, c.link, &c.arm_point, point3.as_view_mut());
        clearance_gradient(&spatial, &spatial_ws, &c, &mut spatial_gradient);
        assert!(c.distance > 0.0);
        checksum += c.distance;
    }
    let after = allocations();
    assert!(checksum.is_finite());
    assert_eq!(
        after - before,
        0,
        "the loop allocated {} times",
        after - before
    );
}

/// The one query that allocates: a link penetrating a box or hull
/// or a cylinder (parry's EPA finds the penetration depth). A ball, a
/// capsule, a half-space and every separated shape allocate nothing; the
/// count per penetrating query is pinned here.
#[test]
fn only_penetration_of_a_box_hull_or_cylinder_allocates() {
    let (a, b) = (Vec3::new(-0.5, 0.0, 0.0), Vec3::new(0.5, 0.0, 0.0));
    let pose = Pose3::identity();
    let inside = [
        SpatialObstacle::cuboid(&pose, Vec3::new(0.1, 0.1, 0.1)).unwrap(),
        SpatialObstacle::convex_hull(&[
            Vec3::new(-0.1, -0.1, -0.1),
            Vec3::new(0.1, -0.1, -0.1),
            Vec3::new(0.0, 0.1, -0.1),
            Vec3::new(0.0, 0.0, 0.1),
        ])
        .unwrap(),
        SpatialObstacle::cylinder(Vec3::new(0.0, 0.0, -0.2), Vec3::new(0.0, 0.0, 0.2), 0.1)
            .unwrap(),
    ];
    let ball = SpatialObstacle::ball(Vec3::zeros(), 0.1).unwrap();
    let apart = SpatialObstacle::cuboid(
        &Pose3::from_parts(Translation3::new(0.0, 1.0, 0.0), Rotation3::identity()),
        Vec3::new(0.1, 0.1, 0.1),
    )
    .unwrap();
    let count = |obstacle: &SpatialObstacle| {
        let before = allocations();
        let c = obstacle.clearance_to_capsule(0, &a, &b, 0.02);
        (allocations() - before, c.distance)
    };
    let (made, distance) = count(&ball);
    assert!(distance < 0.0 && made == 0, "ball: {made} allocations");
    // A capsule is in closed form, also when the segments cross.
    let crossing =
        SpatialObstacle::capsule(Vec3::new(0.0, -0.5, 0.0), Vec3::new(0.0, 0.5, 0.0), 0.05)
            .unwrap();
    let (made, distance) = count(&crossing);
    assert!(distance < 0.0 && made == 0, "capsule: {made} allocations");
    // So is a half-space.
    let floor = SpatialObstacle::half_space(Vec3::new(0.0, 0.0, 0.01), Vec3::z()).unwrap();
    let (made, distance) = count(&floor);
    assert!(
        distance < 0.0 && made == 0,
        "half-space: {made} allocations"
    );
    let (made, distance) = count(&apart);
    assert!(
        distance > 0.0 && made == 0,
        "separated box: {made} allocations"
    );
    let made: Vec<usize> = inside
        .iter()
        .map(|o| {
            let (made, distance) = count(o);
            assert!(distance < 0.0, "{distance}");
            made
        })
        .collect();
    eprintln!("{made:?}");
    // Measured with parry3d 0.25; the same query again allocates as much
    // (EPA keeps no state between queries).
    assert_eq!(
        made,
        [17, 14, 15],
        "allocations of a penetrating box, hull and cylinder"
    );
    assert_eq!(count(&inside[0]).0, 17);
}

#[test]
fn self_distances_do_not_allocate() {
    let chain = manip_models::panda_chain();
    let model = manip_models::panda_collision();
    let mut ws = chain.new_workspace();
    let mut cws = model.new_workspace();
    let mut q = [0.3, -0.6, 0.2, -2.3, 0.4, 1.4, -0.3];
    chain.update(&mut ws, &q).unwrap();
    model.self_distances(&chain, &ws, 0.2, &mut cws).unwrap();
    let before = allocations();
    let mut found = 0;
    for k in 0..200 {
        q[1] = -0.6 + 0.005 * f64::from(k);
        q[3] = -2.3 + 0.01 * f64::from(k);
        chain.update(&mut ws, &q).unwrap();
        found += model
            .self_distances(&chain, &ws, 0.2, &mut cws)
            .unwrap()
            .len();
        found += model
            .self_distances_all_pairs(&chain, &ws, 0.2, &mut cws)
            .unwrap()
            .len();
    }
    assert_eq!(allocations() - before, 0);
    assert!(found > 0);
}

/// A tree's placements and frame Jacobians allocate nothing, on a fixed
/// and on a floating base (with its integration).
#[test]
fn tree_queries_do_not_allocate() {
    tree_queries_allocate_nothing(&manip_models::dual_panda_tree());
    tree_queries_allocate_nothing(&manip_models::dual_panda_tree().with_floating_base());
}

fn tree_queries_allocate_nothing(tree: &manip_kinematics::SpatialTree) {
    let mut ws = tree.new_workspace();
    let mut j = DMatrix::zeros(6, tree.dof());
    let hands = [
        tree.frame_id("left_panda_link8").unwrap(),
        tree.frame_id("right_panda_link8").unwrap(),
    ];
    let mut q = tree.neutral();
    let mut next = q.clone();
    let v = vec![0.1; tree.dof()];
    let before = allocations();
    for _ in 0..100 {
        tree.integrate(&q, &v, 0.01, &mut next).unwrap();
        q.copy_from_slice(&next);
        tree.update(&mut ws, &q).unwrap();
        for &hand in &hands {
            std::hint::black_box(tree.frame_placement(&ws, hand));
            tree.frame_jacobian(&ws, hand, FrameReference::Local, j.as_view_mut());
        }
    }
    assert_eq!(allocations() - before, 0);
}
