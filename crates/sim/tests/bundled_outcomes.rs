//! Every bundled scenario runs and ends as docs/thesis-notes.md §12 describes.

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
