//! Quiet-machine estimates of the planner step times.
//!
//! The criterion benches (`cargo bench -p manip-planning`) are the reference
//! figures; their medians move with the load of a shared machine. This
//! program reports the fastest mean over 20 batches of 50 000 steps from one
//! state instead, which is what the medians approach when the machine is
//! quiet. Run it a few times and keep the smallest figures.
//!
//! ```text
//! cargo run --release -p manip-planning --example step_timing
//! cargo run --release -p manip-planning --example step_timing -- scaling
//! ```

#[path = "../benches/support/saved_state.rs"]
mod saved_state;

use std::hint::black_box;
use std::time::Instant;

use manip_kinematics::{AngleConvention, PlanarChain, Vec2};
use manip_planning::{
    PlannerState, Preset, PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner,
    SteepestDescentGains, SteepestDescentOptions, SteepestDescentPlanner,
};
use saved_state::SavedState;

const PI_GAINS: PseudoInverseGains = PseudoInverseGains::THESIS_REFERENCE;

const SD_GAINS: SteepestDescentGains = SteepestDescentGains::THESIS_REFERENCE;

const BATCHES: usize = 20;
const STEPS_PER_BATCH: usize = 50_000;
/// Steps run before timing: the benches' mid-run state.
const WARM_UP_STEPS: usize = 150;

/// The fastest mean time (ns) over the batches of `step`, each step from the
/// state `saved` (restored into `state` before every step, as the benches
/// do).
fn fastest_mean<const N: usize>(
    saved: &SavedState<N>,
    state: &mut PlannerState,
    mut step: impl FnMut(&mut PlannerState) -> f64,
) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..BATCHES {
        let start = Instant::now();
        for _ in 0..STEPS_PER_BATCH {
            saved.restore(state);
            black_box(step(state));
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / STEPS_PER_BATCH as f64);
    }
    best
}

/// The mid-run state of `step` from rest at `q` (the benches' start), then
/// [`fastest_mean`] of `step` from it, for an arm of `N` coordinates.
fn time_from_mid_run<const N: usize>(
    q: &[f64; N],
    mut step: impl FnMut(&mut PlannerState) -> f64,
) -> f64 {
    let mut state = PlannerState::at_rest(q);
    for _ in 0..WARM_UP_STEPS {
        step(&mut state);
    }
    let saved = SavedState::<N>::of(&state);
    fastest_mean(&saved, &mut state, step)
}

fn pseudo_inverse<const N: usize>(
    arm: &PlanarChain,
    q: &[f64; N],
    preset: Preset,
    obstacles: &[Vec2],
) -> f64 {
    let goal = Vec2::new(0.545, 0.94);
    let options = PseudoInverseOptions::preset(preset);
    let mut planner =
        PseudoInversePlanner::new(arm, PI_GAINS, options, 0.01).expect("valid planner");
    time_from_mid_run(q, |state| {
        planner
            .step_among_points(state, black_box(&goal), black_box(obstacles))
            .expect("a finite step")
            .goal_distance
    })
}

fn steepest_descent<const N: usize>(arm: &PlanarChain, q: &[f64; N], obstacles: &[Vec2]) -> f64 {
    let goal = Vec2::new(0.545, 0.94);
    let options = SteepestDescentOptions::default();
    let mut planner =
        SteepestDescentPlanner::new(arm, SD_GAINS, options, 0.01).expect("valid planner");
    time_from_mid_run(q, |state| {
        planner
            .step_among_points(state, black_box(&goal), black_box(obstacles))
            .expect("a finite step")
            .goal_distance
    })
}

/// The steepest-descent step for `N` equal links (2 m in all) among 0, 2
/// and 8 obstacle points, as a row of the table.
fn scaling_row<const N: usize>() -> String {
    let lengths = [2.0 / N as f64; N];
    let arm =
        PlanarChain::new(&lengths, Vec2::zeros(), AngleConvention::Absolute).expect("valid arm");
    let q: [f64; N] = std::array::from_fn(|i| 1.8 - 2.7 * i as f64 / N as f64);
    let times: Vec<String> = [0_usize, 2, 8]
        .iter()
        .map(|&p| {
            let obstacles: Vec<Vec2> = (0..p)
                .map(|i| Vec2::new(0.3 + 0.07 * i as f64, 0.8 - 0.03 * i as f64))
                .collect();
            format!("{:>8.1}", steepest_descent(&arm, &q, &obstacles))
        })
        .collect();
    format!("{N:>4} {}", times.join(" "))
}

/// The steepest-descent step for `n` equal links (2 m in all) among `p`
/// obstacle points.
fn scaling() {
    println!("steepest-descent step, n equal links, p obstacle points (ns):");
    println!("{:>4} {:>8} {:>8} {:>8}", "n", "p = 0", "p = 2", "p = 8");
    println!("{}", scaling_row::<4>());
    println!("{}", scaling_row::<8>());
    println!("{}", scaling_row::<16>());
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("scaling") {
        scaling();
        return;
    }
    let arm = manip_models::thesis_8link();
    let q = manip_models::THESIS_8LINK_Q0;
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    println!("thesis 8-link step, fastest mean over {BATCHES} batches of {STEPS_PER_BATCH} steps:");
    for (name, preset) in [
        ("corrected", Preset::Corrected),
        ("thesis-code", Preset::ThesisCode),
    ] {
        let ns = pseudo_inverse(&arm, &q, preset, &obstacles);
        println!("  pseudo-inverse ({name}): {ns:7.1} ns");
    }
    let ns = steepest_descent(&arm, &q, &obstacles);
    println!("  steepest descent (variant 6): {ns:7.1} ns");
}
