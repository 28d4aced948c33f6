//! The IK front end: the Panda reaches a pose past a ball within its limits
//! with every resolver, bad input is a typed error, and a step allocates
//! nothing.
#![cfg(feature = "qp")]

use manip_kinematics::nalgebra::{Rotation3, Translation3};
use manip_kinematics::{JointLimits, Pose3, SpatialObstacle, Vec3};
use manip_planning::{Ik, IkError, IkLimits, IkResolver, IkSettings, IkTarget, IkTask};
use manip_testdata::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const START: [f64; 7] = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];
const DT: f64 = 0.01;

fn target() -> Pose3 {
    Pose3::from_parts(
        Translation3::new(0.5, -0.2, 0.3),
        Rotation3::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
    )
}

fn ball() -> SpatialObstacle {
    SpatialObstacle::ball(Vec3::new(0.35, -0.25, 0.45), 0.06).unwrap()
}

fn panda_ik(resolver: IkResolver) -> Ik {
    panda_ik_with_posture(resolver, true)
}

fn panda_ik_with_posture(resolver: IkResolver, posture: bool) -> Ik {
    let robot = manip_models::panda();
    let mut ik = Ik::new(&robot)
        .unwrap()
        .with_settings(IkSettings {
            resolver,
            ..IkSettings::default()
        })
        .unwrap();
    ik.add_task(0, IkTask::pose("tip", target())).unwrap();
    if posture {
        ik.add_task(1, IkTask::posture(&START).gain(0.05)).unwrap();
    }
    ik.add_obstacle("ball", ball()).unwrap();
    ik
}

/// Runs `steps` steps; checks every rate against the speed and acceleration
/// limits and every configuration against the position limits; returns the
/// last report and the smallest clearance.
fn run(ik: &mut Ik, steps: usize) -> (manip_planning::IkReport, f64) {
    let robot = ik.robot().clone();
    let mut ws = robot.new_workspace();
    let mut q = START.to_vec();
    let mut previous = [0.0; 7];
    let mut closest = f64::INFINITY;
    for _ in 0..steps {
        let report = ik.step(&mut ws, &q, DT).unwrap();
        closest = closest.min(report.clearance);
        for (i, (v, l)) in ik.velocity().iter().zip(robot.joint_limits()).enumerate() {
            assert!(v.abs() <= l.velocity + 1e-12, "joint {i}: {v} rad/s");
            let a = (v - previous[i]) / DT;
            assert!(
                a.abs() <= robot.acceleration_limits()[i] * (1.0 + 1e-9),
                "joint {i}: {a} rad/s²"
            );
        }
        previous.copy_from_slice(ik.velocity());
        ik.integrate(&mut q, DT).unwrap();
        assert!(robot.within_limits(&q), "{q:?}");
    }
    let last = ik.step(&mut ws, &q, DT).unwrap();
    (last, closest)
}

#[test]
fn the_panda_reaches_past_a_ball_with_the_qp_resolvers() {
    // The weighted form trades the tasks off: without the posture task it
    // reaches as the strict hierarchy does.
    for (resolver, posture) in [
        (IkResolver::Qp, true),
        (IkResolver::WeightedLeastSquares, false),
    ] {
        let mut ik = panda_ik_with_posture(resolver, posture);
        let (last, closest) = run(&mut ik, 600);
        assert!(last.position_error < 1e-6, "{resolver:?}: {last:?}");
        assert!(last.orientation_error < 1e-5, "{resolver:?}: {last:?}");
        let safety = ik.settings().safety_distance;
        assert!(closest >= safety - 1e-4, "{resolver:?}: {closest} m");
    }
}

#[test]
fn the_task_priority_resolver_reaches_within_the_limits() {
    let robot = manip_models::panda();
    let mut ik = Ik::new(&robot)
        .unwrap()
        .with_settings(IkSettings {
            resolver: IkResolver::TaskPriority,
            ..IkSettings::default()
        })
        .unwrap();
    ik.add_task(0, IkTask::pose("tip", target())).unwrap();
    let (last, _) = run(&mut ik, 600);
    assert!(last.position_error < 1e-6, "{last:?}");
    assert!(last.orientation_error < 1e-5, "{last:?}");
    // With the ball, the links stay clear of it.
    let mut ik = panda_ik(IkResolver::TaskPriority);
    let (_, closest) = run(&mut ik, 600);
    assert!(closest > 0.0, "{closest}");
}

#[test]
fn a_target_moves_without_allocating() {
    let mut ik = panda_ik(IkResolver::Qp);
    let robot = ik.robot().clone();
    let mut ws = robot.new_workspace();
    let mut q = START.to_vec();
    let tip = ik.add_task(
        2,
        IkTask::position("panda_joint7", Vec3::new(0.4, 0.0, 0.5)),
    );
    let tip = tip.unwrap();
    for _ in 0..50 {
        ik.step(&mut ws, &q, DT).unwrap();
        ik.integrate(&mut q, DT).unwrap();
    }
    let before = allocations();
    for k in 0..100 {
        let p = Vec3::new(0.4, 0.001 * f64::from(k), 0.5);
        ik.set_target(tip, IkTarget::Position(p)).unwrap();
        ik.step(&mut ws, &q, DT).unwrap();
        ik.integrate(&mut q, DT).unwrap();
    }
    assert_eq!(allocations() - before, 0);
    for resolver in [IkResolver::TaskPriority, IkResolver::WeightedLeastSquares] {
        let mut ik = panda_ik(resolver);
        let mut q = START.to_vec();
        ik.step(&mut ws, &q, DT).unwrap();
        let before = allocations();
        for _ in 0..100 {
            ik.step(&mut ws, &q, DT).unwrap();
            ik.integrate(&mut q, DT).unwrap();
        }
        assert_eq!(allocations() - before, 0, "{resolver:?}");
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let robot = manip_models::panda();
    let mut ik = Ik::new(&robot).unwrap();
    // A frame that does not exist names the nearest ones.
    let e = ik
        .add_task(0, IkTask::pose("panda_jiont7", target()))
        .unwrap_err();
    assert!(e.to_string().contains("panda_joint7"), "{e}");
    // NaN in a target.
    let nan = IkTask::position("tip", Vec3::new(f64::NAN, 0.0, 0.0));
    assert!(matches!(
        ik.add_task(0, nan),
        Err(IkError::NotFinite { .. })
    ));
    let id = ik
        .add_task(0, IkTask::position("tip", Vec3::new(0.4, 0.0, 0.4)))
        .unwrap();
    assert!(matches!(
        ik.set_target(id, IkTarget::Position(Vec3::new(0.0, f64::INFINITY, 0.0))),
        Err(IkError::NotFinite { .. })
    ));
    assert!(matches!(
        ik.set_target(id, IkTarget::Pose(target())),
        Err(IkError::TargetKind { .. })
    ));
    // A posture of the wrong length, a weight or gain out of range.
    assert!(matches!(
        ik.add_task(1, IkTask::posture(&[0.0; 6])),
        Err(IkError::WrongLength { .. })
    ));
    assert!(ik.add_task(1, IkTask::posture(&START).weight(0.0)).is_err());
    assert!(ik.add_task(1, IkTask::posture(&START).gain(1.5)).is_err());
    // Limits with lower > upper.
    let mut limits = robot.joint_limits().to_vec();
    limits[2] = JointLimits {
        lower: 1.0,
        upper: -1.0,
        ..limits[2]
    };
    let e = robot.clone().with_joint_limits(&limits).unwrap_err();
    assert!(e.to_string().contains("panda_joint3"), "{e}");
    // Unknown names, a duplicate obstacle, bad settings and steps.
    ik.add_obstacle("ball", ball()).unwrap();
    assert!(matches!(
        ik.add_obstacle("ball", ball()),
        Err(IkError::DuplicateObstacle { .. })
    ));
    let e = ik.set_obstacle_velocity("bal", Vec3::zeros()).unwrap_err();
    assert!(e.to_string().contains("ball"), "{e}");
    let e = ik.set_speed_limit("panda_joint", 1.0).unwrap_err();
    assert!(e.to_string().contains("panda_joint1"), "{e}");
    assert!(ik.set_speed_limit("panda_joint1", -1.0).is_err());
    let bad = IkSettings {
        safety_distance: 0.5,
        ..IkSettings::default()
    };
    assert!(Ik::new(&robot).unwrap().with_settings(bad).is_err());
    let margin = IkLimits {
        position_margin: -0.1,
        ..IkLimits::default()
    };
    assert!(Ik::new(&robot).unwrap().with_limits(margin).is_err());
    let mut ws = robot.new_workspace();
    assert!(ik.step(&mut ws, &START, 0.0).is_err());
    assert!(ik.step(&mut ws, &START[..6], DT).is_err());
    let mut q = START;
    q[1] = f64::NAN;
    assert!(ik.step(&mut ws, &q, DT).is_err());
}

#[test]
fn a_start_outside_the_limits_goes_back_in() {
    let robot = manip_models::panda();
    let mut ik = Ik::new(&robot)
        .unwrap()
        .with_limits(IkLimits {
            acceleration: false,
            ..IkLimits::default()
        })
        .unwrap();
    ik.add_task(0, IkTask::position("tip", Vec3::new(0.4, 0.0, 0.4)))
        .unwrap();
    let mut ws = robot.new_workspace();
    let mut q = START.to_vec();
    q[3] = 0.2; // joint 4's upper limit is −0.0698
    for _ in 0..20 {
        ik.step(&mut ws, &q, DT).unwrap();
        assert!(ik.velocity()[3] < 0.0);
        ik.integrate(&mut q, DT).unwrap();
        if robot.within_limits(&q) {
            return;
        }
    }
    panic!("still outside: {q:?}");
}

/// Runs the tip towards a point by the shoulder; returns the smallest self
/// distance and the last position error.
fn fold(self_collision: bool) -> (f64, f64) {
    let robot = manip_models::panda();
    let mut ik = Ik::new(&robot)
        .unwrap()
        .with_settings(IkSettings {
            self_collision,
            ..IkSettings::default()
        })
        .unwrap();
    ik.add_task(0, IkTask::position("tip", Vec3::new(0.15, 0.0, 0.2)))
        .unwrap();
    let model = robot.collision().unwrap();
    let mut cws = model.new_workspace();
    let mut ws = robot.new_workspace();
    let mut q = START.to_vec();
    let mut closest = f64::INFINITY;
    let mut last = 0.0;
    for _ in 0..800 {
        last = ik.step(&mut ws, &q, DT).unwrap().position_error;
        ik.integrate(&mut q, DT).unwrap();
        assert!(robot.within_limits(&q));
        robot.update(&mut ws, &q).unwrap();
        let d = model
            .self_distances_all_pairs(robot.chain(), ws.kinematics(), 1.0, &mut cws)
            .unwrap();
        closest = closest.min(d.first().map_or(f64::INFINITY, |p| p.distance));
    }
    (closest, last)
}

#[test]
fn the_panda_keeps_its_links_apart() {
    let (free, _) = fold(false);
    let (kept, error) = fold(true);
    assert!(free < 0.0, "the target folds the arm into itself: {free}");
    let safety = IkSettings::default().safety_distance;
    assert!(kept >= safety - 1e-3, "{kept}");
    // It still gets there, folded another way.
    assert!(error < 1e-6, "{error}");
}
