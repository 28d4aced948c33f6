//! Pose IK on the Panda, UR5 and iiwa 14: 10 000 reachable targets per arm
//! (the tip poses of seeded random configurations within the joint limits),
//! solved from the middle of the joint ranges to 1e-5 m and 1e-4 rad with a
//! 5 ms budget. Prints per arm the success rate, the mean and p99 solve time
//! and the worst joint-limit violation of the solutions.
//!
//! `cargo run --release -p manip --example ik_benchmark [-- COUNT]`

use std::time::{Duration, Instant};

use manip::planning::{PoseIk, PoseIkOptions};
use manip::robot::Robot;

/// SplitMix64: the targets' configurations.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let count: usize = match std::env::args().nth(1) {
        Some(text) => text.parse()?,
        None => 10_000,
    };
    let options = PoseIkOptions {
        position_tolerance: 1e-5,
        orientation_tolerance: 1e-4,
        time_budget: Some(Duration::from_millis(5)),
        ..PoseIkOptions::default()
    };
    println!(
        "{:<8} {:>9} {:>11} {:>10} {:>10} {:>12}",
        "arm", "targets", "success", "mean", "p99", "violation"
    );
    for robot in [
        manip::models::panda(),
        manip::models::ur5(),
        manip::models::iiwa14(),
    ] {
        run(&robot, count, &options)?;
    }
    Ok(())
}

fn run(
    robot: &Robot,
    count: usize,
    options: &PoseIkOptions,
) -> Result<(), Box<dyn std::error::Error>> {
    let tip = robot.frame("tip")?;
    let mut solver = PoseIk::new(robot.chain());
    let mut ws = robot.new_workspace();
    let mut rng = Rng(2026);
    let start = robot.neutral();
    let mut q = vec![0.0; robot.dof()];
    let (mut solved, mut worst) = (0, 0.0f64);
    let mut times = Vec::with_capacity(count);
    for _ in 0..count {
        for (v, l) in q.iter_mut().zip(robot.joint_limits()) {
            *v = l.lower + (l.upper - l.lower) * rng.unit();
        }
        robot.update(&mut ws, &q)?;
        let target = robot.frame_placement(&ws, tip);
        let began = Instant::now();
        let report = solver.solve(robot.chain(), tip, &target, &start, options)?;
        times.push(began.elapsed().as_secs_f64());
        solved += usize::from(report.success);
        for (v, l) in solver.solution().iter().zip(robot.joint_limits()) {
            worst = worst.max(l.lower - v).max(v - l.upper);
        }
    }
    times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / count as f64;
    let p99 = times[(count * 99 / 100).min(count - 1)];
    println!(
        "{:<8} {:>9} {:>10.2}% {:>7.1} µs {:>7.1} µs {:>12.1e}",
        robot.name(),
        count,
        100.0 * solved as f64 / count as f64,
        mean * 1e6,
        p99 * 1e6,
        worst
    );
    Ok(())
}
