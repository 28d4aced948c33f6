//! Closest-point queries against brute-force sampling and closed forms.

mod common;

use common::strategies::planar_chain_and_q;
use manip_kinematics::{
    ArmModel, PlanarObstacle, Pose3, ProximityWorkspace, SpatialObstacle, Vec2, Vec3,
    closest_points_of_segments, compute_link_clearances, compute_spatial_link_clearances,
    project_on_segment,
};
use nalgebra::{Rotation3, Translation3};
use proptest::prelude::*;

fn sample_segment<const D: usize>(
    a: &manip_kinematics::VecD<D>,
    b: &manip_kinematics::VecD<D>,
    k: usize,
) -> impl Iterator<Item = manip_kinematics::VecD<D>> {
    let (a, b) = (*a, *b);
    (0..=k).map(move |i| a + (b - a) * (i as f64 / k as f64))
}

fn point() -> impl Strategy<Value = Vec2> {
    (-2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y)| Vec2::new(x, y))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn planar_clearances_match_brute_force(
        (arm, q) in planar_chain_and_q(), p in point(), s0 in point(), s1 in point(), c in point(), r in 0.0..0.3f64,
    ) {
        let obstacles = [
            PlanarObstacle::Point(p),
            PlanarObstacle::Segment(s0, s1),
            PlanarObstacle::Circle { center: c, radius: r },
            PlanarObstacle::Polyline(vec![s1, p, c]),
        ];
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let n = arm.link_count();
        let mut prox = ProximityWorkspace::new(n);
        compute_link_clearances(&arm, &ws, &obstacles, &mut prox);
        for link in 0..n {
            let (a, b) = arm.link_segment(&ws, link);
            let found = prox.clearances()[link];
            // Brute force: sample the link and take exact point distances.
            let brute = sample_segment(&a, &b, 400).map(|x| {
                let to_seg = |u: &Vec2, v: &Vec2| project_on_segment(&x, u, v).distance;
                [
                    (x - p).norm(),
                    to_seg(&s0, &s1),
                    (x - c).norm() - r,
                    to_seg(&s1, &p).min(to_seg(&p, &c)),
                ]
                .into_iter()
                .fold(f64::INFINITY, f64::min)
            }).fold(f64::INFINITY, f64::min);
            let step = (b - a).norm() / 400.0;
            prop_assert!(found.distance <= brute + 1e-12, "link {link}: {} > brute {}", found.distance, brute);
            prop_assert!(found.distance >= brute - step - 1e-12, "link {link}: {} << brute {}", found.distance, brute);
            // Witnesses are consistent with the distance.
            let gap = (found.obstacle_point - found.arm_point).norm();
            let expected_gap = if found.obstacle == Some(2) { found.distance + r } else { found.distance };
            if found.obstacle == Some(2) {
                prop_assert!(((found.arm_point - c).norm() - expected_gap).abs() < 1e-9);
            } else {
                prop_assert!((gap - expected_gap).abs() < 1e-9);
            }
            prop_assert!((arm.point_on_link(&ws, link, found.fraction) - found.arm_point).norm() < 1e-9);
        }
        // The order is sorted, stable.
        let order = prox.order();
        for w in order.windows(2) {
            let (d0, d1) = (prox.clearances()[w[0]].distance, prox.clearances()[w[1]].distance);
            prop_assert!(d0 < d1 || (d0 == d1 && w[0] < w[1]));
        }
    }
}

#[test]
fn no_obstacles_give_infinite_clearance() {
    let arm =
        manip_kinematics::PlanarChain::new(&[0.3, 0.2], Vec2::zeros(), Default::default()).unwrap();
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, &[0.1, 0.2]).unwrap();
    let mut prox = ProximityWorkspace::new(2);
    compute_link_clearances(&arm, &ws, &[], &mut prox);
    assert_eq!(prox.min_distance(), f64::INFINITY);
    let c = prox.nearest(0);
    assert_eq!(
        (c.fraction, c.obstacle, c.arm_point, c.direction),
        (0.0, None, Vec2::zeros(), Vec2::zeros())
    );
    assert_eq!(prox.order(), [0, 1]);
}

#[test]
fn crossing_segment_has_zero_distance() {
    let arm =
        manip_kinematics::PlanarChain::new(&[1.0], Vec2::zeros(), Default::default()).unwrap();
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, &[0.0]).unwrap();
    let mut prox = ProximityWorkspace::new(1);
    compute_link_clearances(
        &arm,
        &ws,
        &[PlanarObstacle::Segment(
            Vec2::new(0.25, -1.0),
            Vec2::new(0.25, 1.0),
        )],
        &mut prox,
    );
    let c = prox.nearest(0);
    assert_eq!(c.distance, 0.0);
    assert!((c.fraction - 0.25).abs() < 1e-15);
}

fn spatial_arm() -> manip_kinematics::SpatialChain {
    use manip_kinematics::{SpatialChain, SpatialJoint};
    use nalgebra::Unit;
    let z = Unit::new_normalize(Vec3::z());
    let y = Unit::new_normalize(Vec3::y());
    let shift =
        |x: f64, z: f64| Pose3::from_parts(Translation3::new(x, 0.0, z), Rotation3::identity());
    SpatialChain::new(
        vec![
            SpatialJoint::revolute("a", shift(0.0, 0.3), z),
            SpatialJoint::revolute("b", shift(0.0, 0.0), y),
            SpatialJoint::revolute("c", shift(0.5, 0.0), y),
        ],
        Pose3::identity(),
        shift(0.4, 0.0),
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn spatial_clearances_match_closed_forms_and_sampling(
        q in prop::collection::vec(-2.0..2.0f64, 3),
        center in (-0.8..0.8f64, -0.8..0.8f64, 0.0..1.0f64),
        radius in 0.01..0.1f64,
        link_radius in 0.0..0.05f64,
    ) {
        let arm = spatial_arm();
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let center = Vec3::new(center.0, center.1, center.2);
        let half = Vec3::new(0.1, 0.05, 0.08);
        let box_pose = Pose3::from_parts(Translation3::from(center), Rotation3::from_euler_angles(0.3, -0.2, 0.9));
        let obstacles = [SpatialObstacle::ball(center, radius).unwrap()];
        let boxes = [SpatialObstacle::cuboid(&box_pose, half).unwrap()];
        let radii = [link_radius; 3];
        let mut prox = ProximityWorkspace::new(3);
        let mut box_prox = ProximityWorkspace::new(3);
        compute_spatial_link_clearances(&arm, &ws, &radii, &obstacles, &mut prox);
        compute_spatial_link_clearances(&arm, &ws, &radii, &boxes, &mut box_prox);
        for link in 0..3 {
            let (a, b) = arm.link_segment(&ws, link);
            let exact = project_on_segment(&center, &a, &b).distance - radius - link_radius;
            let c = prox.clearances()[link];
            prop_assert!((c.distance - exact).abs() < 1e-9, "ball link {link}: {} vs {exact}", c.distance);
            if exact > 1e-6 {
                prop_assert!(((c.obstacle_point - c.arm_point).norm() - exact).abs() < 1e-9);
                prop_assert!((c.direction.norm() - 1.0).abs() < 1e-12);
            }
            // Box: sample the link axis against the exact point-box distance.
            let world_to_box = box_pose.inverse();
            let point_box = |x: Vec3| {
                let l = world_to_box * nalgebra::Point3::from(x);
                let outside = Vec3::new((l.x.abs() - half.x).max(0.0), (l.y.abs() - half.y).max(0.0), (l.z.abs() - half.z).max(0.0));
                outside.norm()
            };
            let brute = sample_segment(&a, &b, 2000).map(point_box).fold(f64::INFINITY, f64::min) - link_radius;
            let bc = box_prox.clearances()[link];
            if brute > 1e-3 {
                // parry's GJK for capsule–box can stop up to a few 1e-5 m
                // above the true distance (1.4e-5 in a saved regression case);
                // the closed forms above are exact.
                let step = (b - a).norm() / 2000.0;
                prop_assert!(bc.distance <= brute + 5e-5 && bc.distance >= brute - step - 5e-5,
                    "box link {link}: {} vs sampled {brute}", bc.distance);
            }
        }
    }
}

#[test]
fn penetrating_ball_reports_negative_distance() {
    let arm = spatial_arm();
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, &[0.0, 0.0, 0.0]).unwrap();
    // Link 1 runs from (0,0,0.3) to (0.5,0,0.3); a ball of radius 0.1 centred 0.05 below its middle.
    let ball = [SpatialObstacle::ball(Vec3::new(0.25, 0.0, 0.25), 0.1).unwrap()];
    let mut prox = ProximityWorkspace::new(3);
    compute_spatial_link_clearances(&arm, &ws, &[0.0; 3], &ball, &mut prox);
    let c = prox.clearances()[1];
    assert!((c.distance + 0.05).abs() < 1e-6, "{}", c.distance);
    assert!((c.fraction - 0.5).abs() < 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The order is sorted again from the previous step's: whatever that
    /// was, it must be the stable sort of the links by distance (ties by the
    /// lower link, Q-D3).
    #[test]
    fn the_order_does_not_depend_on_the_previous_one(
        (arm, q) in planar_chain_and_q(),
        p in point(),
        o in point(),
        shift in -3.0..3.0f64,
    ) {
        let mut ws = arm.new_workspace();
        let obstacles = [PlanarObstacle::Point(p), PlanarObstacle::Point(o)];
        // The buffers first sorted at another configuration (every angle
        // reflected about shift/2), then at q.
        let other: Vec<f64> = q.iter().map(|x| shift - x).collect();
        arm.update(&mut ws, &other).unwrap();
        let mut reused = ProximityWorkspace::new(arm.link_count());
        compute_link_clearances(&arm, &ws, &obstacles, &mut reused);
        arm.update(&mut ws, &q).unwrap();
        let mut fresh = ProximityWorkspace::new(arm.link_count());
        compute_link_clearances(&arm, &ws, &obstacles, &mut fresh);
        compute_link_clearances(&arm, &ws, &obstacles, &mut reused);
        let mut expected: Vec<usize> = (0..arm.link_count()).collect();
        let d = |l: usize| fresh.clearances()[l].distance;
        expected.sort_by(|&a, &b| d(a).total_cmp(&d(b)));
        prop_assert_eq!(fresh.order(), &expected[..]);
        prop_assert_eq!(reused.order(), &expected[..]);
    }
}

/// `1/x`, 0 for `x = 0`.
fn inverse_or_zero(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { 1.0 / x }
}

/// The plain per-link scan that `compute_link_clearances_to_points` computes
/// several links at a time: NearPt for every point, the first strictly
/// nearer one wins, the root and the direction for the winner only.
/// NearPt divides by the link's squared length `l²` (`fixed_lengths`) or, for
/// an arm without fixed lengths, by the segment's own `|b − a|²`.
fn clearances_one_link_at_a_time(
    arm: &manip_kinematics::PlanarChain,
    ws: &<manip_kinematics::PlanarChain as ArmModel<2>>::Workspace,
    points: &[Vec2],
    fixed_lengths: bool,
) -> Vec<manip_kinematics::Clearance<2>> {
    (0..arm.link_count())
        .map(|link| {
            let (a0, a1) = arm.link_segment(ws, link);
            let d = a1 - a0;
            let inverse = if fixed_lengths {
                let l = arm.link_lengths()[link];
                inverse_or_zero(l * l)
            } else {
                inverse_or_zero(d.x * d.x + d.y * d.y)
            };
            let mut best: Option<(usize, f64, f64)> = None;
            for (i, p) in points.iter().enumerate() {
                let (px, py) = (p.x - a0.x, p.y - a0.y);
                let f = ((px * d.x + py * d.y) * inverse).clamp(0.0, 1.0);
                let (ex, ey) = (d.x * f - px, d.y * f - py);
                let e2 = ex * ex + ey * ey;
                if best.is_none_or(|(_, _, b)| e2 < b) {
                    best = Some((i, f, e2));
                }
            }
            match best {
                None => manip_kinematics::Clearance::none(link),
                Some((i, f, e2)) => {
                    let arm_point = Vec2::new(a0.x + d.x * f, a0.y + d.y * f);
                    let distance = e2.sqrt();
                    let inverse = if distance > 0.0 { 1.0 / distance } else { 0.0 };
                    manip_kinematics::Clearance {
                        distance,
                        link,
                        fraction: f,
                        arm_point,
                        obstacle_point: points[i],
                        direction: (points[i] - arm_point) * inverse,
                        obstacle: Some(i),
                    }
                }
            }
        })
        .collect()
}

/// A planar chain that keeps its link lengths to itself: the default
/// `link_inverse_squared_length`, everything else the chain's.
struct WithoutLinkLengths(manip_kinematics::PlanarChain);

impl ArmModel<2> for WithoutLinkLengths {
    type Workspace = <manip_kinematics::PlanarChain as ArmModel<2>>::Workspace;

    fn dof(&self) -> usize {
        self.0.dof()
    }

    fn link_count(&self) -> usize {
        self.0.link_count()
    }

    fn new_workspace(&self) -> Self::Workspace {
        self.0.new_workspace()
    }

    fn update(
        &self,
        ws: &mut Self::Workspace,
        q: &[f64],
    ) -> Result<(), manip_kinematics::KinematicsError> {
        self.0.update(ws, q)
    }

    fn link_segment(&self, ws: &Self::Workspace, link: usize) -> (Vec2, Vec2) {
        self.0.link_segment(ws, link)
    }

    fn tip_position(&self, ws: &Self::Workspace) -> Vec2 {
        self.0.tip_position(ws)
    }

    fn point_jacobian(
        &self,
        ws: &Self::Workspace,
        link: usize,
        point: &Vec2,
        out: manip_kinematics::MatrixViewMut<'_>,
    ) {
        self.0.point_jacobian(ws, link, point, out);
    }

    fn jacobian_transpose_mul(
        &self,
        ws: &Self::Workspace,
        link: usize,
        point: &Vec2,
        f: &Vec2,
        out: &mut [f64],
    ) {
        self.0.jacobian_transpose_mul(ws, link, point, f, out);
    }

    fn generalised_forces(
        &self,
        ws: &Self::Workspace,
        forces: &[manip_kinematics::PointForce<2>],
        out: &mut [f64],
    ) {
        self.0.generalised_forces(ws, forces, out);
    }

    fn joint_limits(&self) -> &[manip_kinematics::JointLimits] {
        self.0.joint_limits()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Links computed side by side give what one link at a time gives, value
    /// for value, whatever the number of links (whole blocks or not) and
    /// points (none, repeated, on a joint).
    #[test]
    fn point_clearances_side_by_side_equal_one_link_at_a_time(
        (arm, q) in planar_chain_and_q(),
        points in prop::collection::vec(point(), 0..5),
        repeat in prop::bool::ANY,
        on_joint in 0usize..10,
    ) {
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let mut points = points;
        if repeat && !points.is_empty() {
            points.push(points[0]);
        }
        let joints = ws.joint_positions();
        points.push(joints[on_joint % joints.len()]);
        let mut prox = ProximityWorkspace::new(arm.link_count());
        manip_kinematics::compute_link_clearances_to_points(&arm, &ws, &points, &mut prox);
        let plain = clearances_one_link_at_a_time(&arm, &ws, &points, true);
        prop_assert_eq!(prox.clearances(), &plain[..]);
        prop_assert_eq!(prox.clearances().len(), arm.link_count());
        // An arm that does not give its links' lengths: the segments' own.
        let unsized_arm = WithoutLinkLengths(arm.clone());
        let mut by_segments = ProximityWorkspace::new(arm.link_count());
        manip_kinematics::compute_link_clearances_to_points(&unsized_arm, &ws, &points, &mut by_segments);
        let segments = clearances_one_link_at_a_time(&arm, &ws, &points, false);
        prop_assert_eq!(by_segments.clearances(), &segments[..]);
        // The two differ by the rounding of the joint positions only: the
        // projections `t/l²` and `t/|b − a|²` of the winner differ by
        // `|t|·|1/l² − 1/|b − a|²|` and their own rounding (the clamp does
        // not widen it), and the distances by the segment's length times
        // that, and the rounding of a few products of the coordinates.
        for (link, (a, b)) in plain.iter().zip(&segments).enumerate() {
            prop_assert_eq!(a.obstacle, b.obstacle);
            let Some(i) = a.obstacle else {
                prop_assert_eq!(a, b);
                continue;
            };
            let (a0, a1) = arm.link_segment(&ws, link);
            let (d, p) = (a1 - a0, points[i] - a0);
            let t = p.dot(&d);
            let l = arm.link_lengths()[link];
            let (by_length, by_segment) = (inverse_or_zero(l * l), inverse_or_zero(d.norm_squared()));
            let eps = f64::EPSILON;
            let fraction_bound = t.abs() * (by_length - by_segment).abs()
                + 2.0 * eps * t.abs() * by_length.max(by_segment);
            prop_assert!(
                (a.fraction - b.fraction).abs() <= fraction_bound,
                "link {link}: {} vs {} (bound {fraction_bound:e})", a.fraction, b.fraction
            );
            let distance_bound = d.norm() * fraction_bound + 8.0 * eps * (d.norm() + p.norm());
            prop_assert!(
                (a.distance - b.distance).abs() <= distance_bound,
                "link {link}: {} vs {} (bound {distance_bound:e})", a.distance, b.distance
            );
        }
    }
}

#[test]
fn point_clearances_without_points_see_nothing() {
    let arm = manip_kinematics::PlanarChain::new(
        &[0.3, 0.0, 0.2, 0.1, 0.4],
        Vec2::zeros(),
        manip_kinematics::AngleConvention::Absolute,
    )
    .unwrap();
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, &[0.1, 0.2, 0.3, 0.4, 0.5]).unwrap();
    let mut prox = ProximityWorkspace::new(5);
    manip_kinematics::compute_link_clearances_to_points(&arm, &ws, &[], &mut prox);
    for (link, c) in prox.clearances().iter().enumerate() {
        assert_eq!(*c, manip_kinematics::Clearance::none(link));
    }
    assert_eq!(prox.min_distance(), f64::INFINITY);
    assert_eq!(prox.order(), &[0, 1, 2, 3, 4]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// `fill_link_clearances_to_points` leaves the order as it was, and
    /// `sort_links` after it gives what `compute_link_clearances_to_points`
    /// gives.
    #[test]
    fn filling_then_sorting_is_computing(
        (arm, q) in planar_chain_and_q(),
        p in point(),
        o in point(),
        shift in -3.0..3.0f64,
    ) {
        let points = [p, o];
        let mut ws = arm.new_workspace();
        let other: Vec<f64> = q.iter().map(|x| shift - x).collect();
        arm.update(&mut ws, &other).unwrap();
        let mut split = ProximityWorkspace::new(arm.link_count());
        manip_kinematics::compute_link_clearances_to_points(&arm, &ws, &points, &mut split);
        let order_before = split.order().to_vec();
        arm.update(&mut ws, &q).unwrap();
        manip_kinematics::fill_link_clearances_to_points(&arm, &ws, &points, &mut split);
        prop_assert_eq!(split.order(), &order_before[..]);
        split.sort_links();
        let mut whole = ProximityWorkspace::new(arm.link_count());
        manip_kinematics::compute_link_clearances_to_points(&arm, &ws, &points, &mut whole);
        prop_assert_eq!(split.clearances(), whole.clearances());
        prop_assert_eq!(split.order(), whole.order());
    }
}

fn vec3() -> impl Strategy<Value = Vec3> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// A capsule obstacle in closed form: apart, parry's distance and
    /// witness points on both surfaces; overlapping, the segments' distance less both radii
    /// and a unit direction.
    #[test]
    fn capsule_obstacles_match_parry_apart_and_stay_signed_when_overlapping(
        (a, b, c, d) in (vec3(), vec3(), vec3(), vec3()),
        (r, big_r) in (0.0..0.2f64, 0.0..0.3f64),
    ) {
        use parry3d_f64::query::{ClosestPoints, closest_points};
        use parry3d_f64::shape::Capsule;
        let obstacle = SpatialObstacle::capsule(c, d, big_r).unwrap();
        let got = obstacle.clearance_to_capsule(2, &a, &b, r);
        let pair = closest_points_of_segments(&a, &b, &c, &d);
        let expected = (pair.second - pair.first).norm() - r - big_r;
        prop_assert!((got.distance - expected).abs() < 1e-12);
        // The segments' distance: convex along the first segment, so a
        // ternary search of the point-to-segment distance finds it.
        let along = |x: f64| project_on_segment(&(a + (b - a) * x), &c, &d).distance;
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..200 {
            let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if along(m1) <= along(m2) { hi = m2 } else { lo = m1 }
        }
        prop_assert!((along(lo) - (pair.second - pair.first).norm()).abs() < 1e-9);
        prop_assert!((got.direction.norm() - 1.0).abs() < 1e-12);
        prop_assert_eq!(got.link, 2);
        if expected > 1e-6 {
            let identity = nalgebra::Isometry3::identity();
            let (arm, other) = (Capsule::new(a.into(), b.into(), r), Capsule::new(c.into(), d.into(), big_r));
            let Ok(ClosestPoints::WithinMargin(p1, p2)) = closest_points(&identity, &arm, &identity, &other, f64::MAX) else {
                return Err(TestCaseError::fail("parry: not apart"));
            };
            // parry's GJK stops within about 1e-6 m of the true distance
            // (observed 1.02e-6).
            prop_assert!(((p2 - p1).norm() - got.distance).abs() < 1e-5);
            prop_assert!(((got.obstacle_point - got.arm_point).norm() - got.distance).abs() < 1e-12);
            prop_assert!(((got.arm_point - pair.first).norm() - r).abs() < 1e-12);
        }
    }
}

#[test]
fn capsules_whose_segments_cross_or_overlap_are_as_deep_as_both_radii() {
    let (a, b) = (Vec3::new(0.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
    let crossing =
        SpatialObstacle::capsule(Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), 0.05)
            .unwrap();
    let along = SpatialObstacle::capsule(Vec3::new(0.0, -0.5, 0.0), Vec3::new(0.0, 0.5, 0.0), 0.05)
        .unwrap();
    for (obstacle, normal) in [(&crossing, Vec3::z()), (&along, Vec3::zeros())] {
        let c = obstacle.clearance_to_capsule(0, &a, &b, 0.02);
        assert!((c.distance + 0.07).abs() < 1e-15, "{}", c.distance);
        assert!((c.direction.norm() - 1.0).abs() < 1e-15 && c.direction.y.abs() < 1e-15);
        if normal != Vec3::zeros() {
            assert!(
                (c.direction.cross(&normal)).norm() < 1e-15,
                "{:?}",
                c.direction
            );
        }
        // Moving the arm by the depth along the direction's opposite separates them.
        let shift = -c.direction * (0.07 + 1e-9);
        let apart = obstacle.clearance_to_capsule(0, &(a + shift), &(b + shift), 0.02);
        assert!(
            apart.distance > 0.0 && apart.distance < 1e-8,
            "{}",
            apart.distance
        );
    }
}

/// The exact distance from `p` to a cylinder of `radius` around `a → b`
/// (0 inside).
fn point_to_cylinder(p: &Vec3, a: &Vec3, b: &Vec3, radius: f64) -> f64 {
    let axis = b - a;
    let length = axis.norm();
    let u = axis / length;
    let along = (p - a).dot(&u);
    let radial = ((p - a) - u * along).norm();
    let outside_axially = (-along).max(along - length).max(0.0);
    let outside_radially = (radial - radius).max(0.0);
    outside_axially.hypot(outside_radially)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// A half-space in closed form: the lower end's height less the radius,
    /// along the inward normal, and the witness points on both surfaces.
    #[test]
    fn half_spaces_are_as_far_as_the_lower_end(
        (a, b, point, normal) in (vec3(), vec3(), vec3(), vec3()),
        r in 0.0..0.2f64,
    ) {
        prop_assume!(normal.norm() > 0.1);
        let plane = SpatialObstacle::half_space(point, normal).unwrap();
        let c = plane.clearance_to_capsule(1, &a, &b, r);
        let u = normal.normalize();
        let expected = u.dot(&(a - point)).min(u.dot(&(b - point))) - r;
        prop_assert!((c.distance - expected).abs() < 1e-12);
        prop_assert!((c.direction + u).norm() < 1e-12);
        prop_assert!(u.dot(&(c.obstacle_point - point)).abs() < 1e-12, "on the plane");
        prop_assert!(((c.obstacle_point - c.arm_point).dot(&u) + c.distance).abs() < 1e-12);
        // The point query agrees at the witness on the axis.
        let axis_point = a + (b - a) * c.fraction;
        let (d, _) = plane.clearance_to_point(&axis_point);
        prop_assert!((d - (c.distance + r)).abs() < 1e-12);
    }

    /// A cylinder through parry: apart, the distance of the link's axis to
    /// the cylinder sampled finely, less the link's radius (GJK to 1e-5).
    #[test]
    fn cylinders_match_a_sampled_distance(
        (a, b, c, d) in (vec3(), vec3(), vec3(), vec3()),
        (r, big_r) in (0.0..0.1f64, 0.01..0.3f64),
    ) {
        prop_assume!((d - c).norm() > 0.1);
        let cylinder = SpatialObstacle::cylinder(c, d, big_r).unwrap();
        let got = cylinder.clearance_to_capsule(0, &a, &b, r);
        let sampled = sample_segment(&a, &b, 4000)
            .map(|p| point_to_cylinder(&p, &c, &d, big_r))
            .fold(f64::INFINITY, f64::min)
            - r;
        if sampled > 1e-3 {
            let step = (b - a).norm() / 4000.0;
            prop_assert!(got.distance <= sampled + 1e-5 && got.distance >= sampled - step - 1e-5,
                "{} vs sampled {sampled}", got.distance);
            prop_assert!((got.direction.norm() - 1.0).abs() < 1e-9);
        }
        // Point queries: outside, the exact distance; on the axis, inside.
        let (outside, _) = cylinder.clearance_to_point(&a);
        prop_assert!((outside.max(0.0) - point_to_cylinder(&a, &c, &d, big_r)).abs() < 1e-9);
        let (inside, _) = cylinder.clearance_to_point(&((c + d) / 2.0));
        prop_assert!(inside < 0.0);
    }
}

#[test]
fn cylinders_and_half_spaces_refuse_degenerate_input() {
    let p = Vec3::new(0.1, 0.2, 0.3);
    assert!(SpatialObstacle::cylinder(p, p, 0.1).is_err());
    assert!(SpatialObstacle::cylinder(p, Vec3::zeros(), -0.1).is_err());
    assert!(SpatialObstacle::cylinder(p, Vec3::new(f64::NAN, 0.0, 0.0), 0.1).is_err());
    assert!(SpatialObstacle::half_space(p, Vec3::zeros()).is_err());
    assert!(SpatialObstacle::half_space(p, Vec3::new(0.0, f64::INFINITY, 0.0)).is_err());
    // A cylinder along −y (the rotation of y onto its opposite).
    let down = SpatialObstacle::cylinder(Vec3::new(0.0, 1.0, 0.0), Vec3::zeros(), 0.1).unwrap();
    let (d, _) = down.clearance_to_point(&Vec3::new(0.0, 1.5, 0.0));
    assert!((d - 0.5).abs() < 1e-12, "{d}");
}

#[test]
fn a_link_resting_on_a_table_touches_it_along_its_length() {
    let table = SpatialObstacle::half_space(Vec3::zeros(), Vec3::z()).unwrap();
    let (a, b) = (Vec3::new(0.0, 0.0, 0.05), Vec3::new(0.4, 0.0, 0.05));
    let c = table.clearance_to_capsule(0, &a, &b, 0.05);
    assert_eq!((c.distance, c.fraction), (0.0, 0.5));
    assert_eq!(c.direction, -Vec3::z());
    let sunk = table.clearance_to_capsule(0, &(a - Vec3::z() * 0.2), &b, 0.05);
    assert!((sunk.distance + 0.2).abs() < 1e-15 && sunk.fraction == 0.0);
}

#[test]
fn a_link_through_a_cylinders_axis_is_as_deep_as_the_way_out() {
    // The link crosses the axis: parry's EPA stops at once there; the depth
    // is the overlap along its normal.
    let cylinder =
        SpatialObstacle::cylinder(Vec3::new(0.0, 0.0, -0.2), Vec3::new(0.0, 0.0, 0.2), 0.1)
            .unwrap();
    let (a, b) = (Vec3::new(-0.5, 0.0, 0.0), Vec3::new(0.5, 0.0, 0.0));
    let c = cylinder.clearance_to_capsule(0, &a, &b, 0.02);
    assert!((c.distance + 0.12).abs() < 1e-9, "{}", c.distance);
    assert!((c.direction.norm() - 1.0).abs() < 1e-12 && c.direction.x.abs() < 1e-9);
    // Moving the link by the depth against the direction frees it.
    let shift = -c.direction * (0.12 + 1e-6);
    let free = cylinder.clearance_to_capsule(0, &(a + shift), &(b + shift), 0.02);
    assert!(
        free.distance > 0.0 && free.distance < 1e-5,
        "{}",
        free.distance
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The boxes that skip obstacles which cannot be nearer change nothing:
    /// every link's clearance equals the one measured against each obstacle
    /// in turn, to the bit, with the same obstacle.
    #[test]
    fn pruned_link_clearances_equal_measuring_every_obstacle(
        q in prop::collection::vec(-2.5..2.5f64, 7),
        centres in prop::collection::vec((-0.8..0.8f64, -0.8..0.8f64, -0.1..1.0f64), 1..12),
        sizes in prop::collection::vec(0.01..0.15f64, 12),
        link_radius in 0.0..0.08f64,
    ) {
        let arm = manip_models::panda_chain();
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let v = |c: &(f64, f64, f64)| Vec3::new(c.0, c.1, c.2);
        let obstacles: Vec<SpatialObstacle> = centres
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let (p, s) = (v(c), sizes[k]);
                match k % 5 {
                    0 => SpatialObstacle::ball(p, s),
                    1 => SpatialObstacle::cuboid(
                        &Pose3::from_parts(Translation3::from(p), Rotation3::from_euler_angles(0.4, s, -0.3)),
                        Vec3::new(s, 0.5 * s, 0.8 * s),
                    ),
                    2 => SpatialObstacle::capsule(p, p + Vec3::new(0.2, -0.1, s), s / 2.0),
                    3 => SpatialObstacle::cylinder(p, p + Vec3::new(-0.1, 0.2, 0.3), s),
                    _ => SpatialObstacle::half_space(p - Vec3::new(0.0, 0.0, 0.6), Vec3::new(s, 0.1, 1.0)),
                }
                .unwrap()
            })
            .collect();
        let radii = [link_radius; 7];
        let mut prox = ProximityWorkspace::new(7);
        compute_spatial_link_clearances(&arm, &ws, &radii, &obstacles, &mut prox);
        for link in 0..7 {
            let (a, b) = arm.link_segment(&ws, link);
            let mut best: Option<(usize, f64)> = None;
            for (k, o) in obstacles.iter().enumerate() {
                let d = o.clearance_to_capsule(link, &a, &b, link_radius).distance;
                if best.is_none_or(|(_, e)| d < e) {
                    best = Some((k, d));
                }
            }
            let c = prox.clearances()[link];
            let (k, d) = best.unwrap();
            prop_assert_eq!(c.obstacle, Some(k));
            prop_assert_eq!(c.distance.to_bits(), d.to_bits());
        }
    }
}
