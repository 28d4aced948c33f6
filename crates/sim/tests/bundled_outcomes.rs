//! Every bundled scenario runs and ends as docs/thesis-notes.md §12 describes.

use std::fmt::Write;
use std::path::Path;

fn summary(name: &str) -> manip_sim::Summary {
    let text = manip_sim::bundled(name).unwrap().text;
    let scenario = manip_sim::Scenario::from_toml(text, Path::new(".")).unwrap();
    manip_sim::run(&scenario).unwrap().arms.remove(0).summary
}

#[test]
fn every_bundled_scenario_runs_without_collision() {
    for b in manip_sim::BUNDLED {
        let scenario = manip_sim::Scenario::from_toml(b.text, Path::new(".")).unwrap();
        let run = manip_sim::run(&scenario).unwrap();
        for arm in &run.arms {
            assert!(!arm.summary.collided, "{} collided", b.name);
            assert!(arm.summary.max_joint_rate.is_finite());
        }
    }
}

#[test]
fn planners_reach_or_are_held_off_as_the_notes_say() {
    // PI: 1e-5 m with points, 8 mm with the polyline; min clearance 0.185 / 0.163 m.
    let s = summary("thesis-pi-corrected");
    assert!(
        s.final_goal_distance < 1e-4 && (s.min_clearance - 0.185).abs() < 1e-3,
        "{s:?}"
    );
    let s = summary("thesis-pi-code");
    assert!(
        (s.final_goal_distance - 0.0085).abs() < 5e-4 && (s.min_clearance - 0.163).abs() < 1e-3,
        "{s:?}"
    );
    // SD (variant 6): 2.6 mm, min clearance 0.169 m.
    let s = summary("thesis-sd-v6");
    assert!(
        (s.final_goal_distance - 0.0026).abs() < 2e-4 && (s.min_clearance - 0.169).abs() < 1e-3,
        "{s:?}"
    );
    // Moving obstacle: SD still reaches (2.52 mm, min clearance 0.1488 m);
    // PI is held 28.9 mm away (0.1575 m). These runs have no independent
    // reference: their figures are held to 1e-9 relative, what a
    // deterministic, non-chaotic run allows.
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
    let s = summary("moving-obstacle-sd");
    assert!(
        s.reached
            && near(s.final_goal_distance, 0.002_523_557_964_703_177)
            && near(s.min_clearance, 0.148_846_029_361_603_52),
        "{s:?}"
    );
    let s = summary("moving-obstacle-pi");
    assert!(
        !s.reached
            && near(s.final_goal_distance, 0.028_912_041_396_157_606)
            && near(s.min_clearance, 0.157_513_536_965_098_32),
        "{s:?}"
    );
    // Every Fig. 2.13 variant gets within 1 cm.
    for v in 1..=6 {
        assert!(summary(&format!("thesis-sd-v{v}")).reached, "variant {v}");
    }
    // Dual arm: both arms reach (to 9e-6 m) and stay 0.107 m apart.
    let text = manip_sim::bundled("dual-arm").unwrap().text;
    let scenario = manip_sim::Scenario::from_toml(text, Path::new(".")).unwrap();
    for arm in manip_sim::run(&scenario).unwrap().arms {
        let s = arm.summary;
        assert!(
            s.final_goal_distance < 1e-5 && (s.min_clearance - 0.107).abs() < 1e-3,
            "{s:?}"
        );
    }
    let s = summary("panda-sphere-sd");
    assert!(s.reached && s.min_clearance > 0.05, "{s:?}");
    // The pseudo-inverse planner on the same 3D arm: at the goal to 1e-4 m,
    // the avoidance tasks active (clearance below dug = 0.2 m) yet clear.
    let s = summary("panda-sphere-pi");
    assert!(
        s.final_goal_distance < 1e-4 && s.min_clearance > 0.05 && s.min_clearance < 0.2,
        "{s:?}"
    );
}

#[test]
fn progress_counts_every_step_once_and_ends_at_the_total() {
    for name in ["thesis-pi-corrected", "dual-arm", "thesis-track-sliding-0"] {
        let text = manip_sim::bundled(name).unwrap().text;
        let scenario = manip_sim::Scenario::from_toml(text, Path::new(".")).unwrap();
        let total = manip_sim::total_steps(&scenario);
        let seen = std::cell::RefCell::new(Vec::new());
        manip_sim::run_with_progress(&scenario, &|done, all| {
            assert_eq!(all, total);
            seen.borrow_mut().push(done);
        })
        .unwrap();
        let seen = seen.into_inner();
        assert!(seen.windows(2).all(|w| w[0] < w[1]), "{name}: {seen:?}");
        assert_eq!(seen.last(), Some(&total), "{name}");
    }
}

#[test]
fn the_qp_planner_respects_the_limits_the_pseudo_inverse_planner_passes() {
    let pi = summary("limits-pi");
    let qp = summary("limits-qp");
    assert!(pi.max_limit_violation > 0.3, "{pi:?}");
    assert!(qp.max_limit_violation <= 1e-6, "{qp:?}");
    assert!(
        pi.final_goal_distance < 1e-4 && qp.final_goal_distance < 1e-4,
        "{pi:?} {qp:?}"
    );
    assert!(!qp.collided && qp.max_joint_rate <= 1.0 + 1e-6, "{qp:?}");
    // The Panda with Franka's limits: at the goal, every link farther than
    // d_s = 2 cm from the ball, within its position and velocity limits.
    let panda = summary("panda-sphere-qp");
    assert!(panda.final_goal_distance < 1e-4, "{panda:?}");
    assert!(panda.min_clearance >= 0.02, "{panda:?}");
    assert!(
        panda.max_limit_violation <= 1e-6 && panda.max_joint_rate <= 2.175 + 1e-6,
        "{panda:?}"
    );
}

/// The collision-geometry scenarios reach their goals with every pair they
/// act on at or above the safety distance (2 cm) at every step.
#[test]
fn collision_scenarios_keep_the_safety_distance_and_reach() {
    // The QP dampers' bound holds to first order over a step: 0.1 mm.
    let safety = 0.02 - 1e-4;
    let s = summary("panda-table-qp");
    assert!(s.reached && s.final_goal_distance < 1e-3, "{s:?}");
    assert!(s.min_clearance >= safety, "{s:?}");
    assert!(s.min_self_clearance.is_some_and(|d| d >= safety), "{s:?}");
    let s = summary("panda-self-qp");
    assert!(s.reached && s.final_goal_distance < 1e-4, "{s:?}");
    assert!(s.min_self_clearance.is_some_and(|d| d >= safety), "{s:?}");
    assert!(s.min_self_clearance_pair.is_some(), "{s:?}");
    let s = summary("panda-self-pi");
    assert!(s.reached && s.final_goal_distance < 1e-4, "{s:?}");
    assert!(s.min_self_clearance.is_some_and(|d| d >= safety), "{s:?}");
}

/// Without self-collision the same goals fold the Panda through itself:
/// what the scenarios above avoid.
#[test]
fn the_self_collision_goals_collide_without_it() {
    for name in ["panda-self-qp", "panda-self-pi"] {
        let text = manip_sim::bundled(name).unwrap().text;
        let scenario = manip_sim::Scenario::from_toml(text, Path::new(".")).unwrap();
        let kept = &scenario.arms[0];
        let model = kept.self_collision.as_ref().unwrap().model.clone();
        let free_text = text.replace("self_collision = true", "");
        let free = manip_sim::Scenario::from_toml(&free_text, Path::new(".")).unwrap();
        let run = manip_sim::run(&free).unwrap();
        let manip_sim::ScenarioArm::Spatial(chain, _) = &kept.arm else {
            panic!("a spatial arm");
        };
        let trajectory = &run.arms[0].trajectory;
        let mut ws = manip_kinematics::ArmModel::new_workspace(chain);
        let mut pairs = model.new_workspace();
        let mut closest = f64::INFINITY;
        for r in 0..trajectory.rows() {
            let q = &trajectory.row(r)[1..=7];
            manip_kinematics::ArmModel::update(chain, &mut ws, q).unwrap();
            let d = model
                .self_distances_all_pairs(chain, &ws, 10.0, &mut pairs)
                .unwrap();
            closest = closest.min(d[0].distance);
        }
        assert!(closest < 0.0, "{name}: {closest}");
    }
}

/// A mesh obstacle is its file's convex hull: a cube read from an ASCII STL
/// keeps the arm as far off as the same box given by its half extents.
#[test]
fn a_mesh_obstacle_plans_as_its_hull() {
    let dir = std::env::temp_dir().join(format!("manip-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut stl = String::from("solid cube\n");
    let c = |i: usize| [-0.05, 0.05][i];
    // Two triangles per face of the cube of half extent 5 cm.
    for axis in 0..3 {
        for side in 0..2 {
            let corner = |u: usize, v: usize| {
                let mut p = [0.0; 3];
                p[axis] = c(side);
                p[(axis + 1) % 3] = c(u);
                p[(axis + 2) % 3] = c(v);
                p
            };
            for tri in [[(0, 0), (1, 0), (1, 1)], [(0, 0), (1, 1), (0, 1)]] {
                stl += "facet normal 0 0 0\nouter loop\n";
                for (u, v) in tri {
                    let p = corner(u, v);
                    writeln!(stl, "vertex {} {} {}", p[0], p[1], p[2]).unwrap();
                }
                stl += "endloop\nendfacet\n";
            }
        }
    }
    stl += "endsolid cube\n";
    std::fs::write(dir.join("cube.stl"), stl).unwrap();
    let table = manip_sim::bundled("panda-table-qp").unwrap().text;
    let as_box = table.replace(
        "half_extents = [0.04, 0.15, 0.12]",
        "half_extents = [0.05, 0.05, 0.05]",
    );
    let as_mesh = table.replace(
        "shape = \"box\"\nposition = [0.5, 0.0, 0.12]\nhalf_extents = [0.04, 0.15, 0.12]",
        "shape = \"mesh\"\nmesh = \"cube.stl\"\nposition = [0.5, 0.0, 0.12]",
    );
    assert_ne!(as_mesh, table);
    let run = |text: &str| {
        let scenario = manip_sim::Scenario::from_toml(text, &dir).unwrap();
        manip_sim::run(&scenario).unwrap().arms.remove(0).summary
    };
    // The same solid: equal distances from points all around it.
    let solid = |text: &str| {
        let scenario = manip_sim::Scenario::from_toml(text, &dir).unwrap();
        let o = &scenario.arms[0].obstacles[1];
        o.solid("obstacles[1]").unwrap().unwrap()
    };
    let (cube, hull) = (solid(&as_box), solid(&as_mesh));
    for i in 0..200 {
        let t = f64::from(i);
        let p = manip_kinematics::Vec3::new(
            0.5 + 0.2 * (0.7 * t).sin(),
            0.2 * (1.3 * t).cos(),
            0.12 + 0.2 * (0.4 * t).sin(),
        );
        let (a, b) = (cube.clearance_to_point(&p).0, hull.clearance_to_point(&p).0);
        assert!((a - b).abs() < 1e-6, "{p:?}: {a} {b}");
    }
    let (b, m) = (run(&as_box), run(&as_mesh));
    assert!(
        (b.min_clearance - m.min_clearance).abs() < 1e-6,
        "{b:?} {m:?}"
    );
    assert!((b.final_goal_distance - m.final_goal_distance).abs() < 1e-6);
    std::fs::remove_dir_all(&dir).unwrap();
}
