//! Plan the thesis' 8-link arm past two obstacle points to a goal with the
//! pseudo-inverse planner, and print the run every 50 steps.
//!
//! `cargo run -p manip --example plan`

use manip::kinematics::Vec2;
use manip::planning::{
    PlannerState, PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner,
};

fn main() -> Result<(), manip::planning::PlanningError> {
    let gains = PseudoInverseGains::THESIS_REFERENCE;
    let arm = manip::models::thesis_8link();
    let mut planner =
        PseudoInversePlanner::new(&arm, gains, PseudoInverseOptions::default(), 0.01)?;
    let mut state = PlannerState::at_rest(&manip::models::THESIS_8LINK_Q0);
    let goal = Vec2::new(0.545, 0.94);
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    println!(
        "{:>6} {:>12} {:>12} {:>8}",
        "t (s)", "d_eg (m)", "d_co (m)", "link"
    );
    for step in 0..600_u32 {
        let report = planner.step_among_points(&mut state, &goal, &obstacles)?;
        if step % 50 == 0 || step == 599 {
            println!(
                "{:>6.2} {:>12.3e} {:>12.4} {:>8}",
                f64::from(step) * 0.01,
                report.goal_distance,
                report.clearance,
                report
                    .nearest_link
                    .map_or("-".to_owned(), |l| l.to_string())
            );
        }
    }
    println!("final joint angles (rad): {:.4?}", state.q);
    Ok(())
}
