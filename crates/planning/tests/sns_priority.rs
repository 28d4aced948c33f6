//! SNS on the task-priority resolver: over 10⁴ random steps with random
//! tasks the rates stay within their bounds and the positions within their
//! limits; where no bound is reached the rates equal the plain resolver's
//! bit for bit; a feasible top level is still met exactly.

use manip_kinematics::{ArmModel, FrameReference};
use manip_planning::{InverseMethod, SnsPriority, TaskPriority, TaskPrioritySettings, TaskRows};

struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

const SETTINGS: TaskPrioritySettings = TaskPrioritySettings {
    null_update: manip_planning::NullSpaceUpdate::Eq,
    inverse: InverseMethod::Adaptive {
        max_damping: 0.05,
        threshold: 0.05,
    },
    rank_tolerances: manip_planning::DEFAULT_RANK_TOLERANCES,
    singular_values: false,
};

/// The Panda's tip Jacobian at a random configuration as level 0 (its
/// position rows or all six) and random rows as level 1, with random rates.
fn random_stack(rng: &mut Rng, q: &[f64], top_rows: usize, scale: f64) -> Vec<TaskRows> {
    let chain = manip_models::panda_chain();
    let mut ws = chain.new_workspace();
    chain.update(&mut ws, q).unwrap();
    let mut full = nalgebra::DMatrix::zeros(6, 7);
    chain.tip_jacobian(&ws, FrameReference::WorldAligned, full.as_view_mut());
    let mut top = TaskRows::new(top_rows, 7);
    let mut second = TaskRows::new(2, 7);
    for r in 0..top_rows {
        for j in 0..7 {
            top.jacobian[(r, j)] = full[(r, j)];
        }
        top.rate[r] = scale * rng.between(-1.0, 1.0);
    }
    for r in 0..2 {
        for j in 0..7 {
            second.jacobian[(r, j)] = rng.between(-1.0, 1.0);
        }
        second.rate[r] = scale * rng.between(-1.0, 1.0);
    }
    vec![top, second]
}

#[test]
fn rates_and_positions_stay_within_their_bounds() {
    let chain = manip_models::panda_chain();
    let limits = chain.joint_limits().to_vec();
    let mut rng = Rng(3);
    let dt = 0.01;
    let mut solvers = [3, 6].map(|m| SnsPriority::new(7, &[m, 2], SETTINGS).unwrap());
    let (mut lower, mut upper) = (vec![0.0; 7], vec![0.0; 7]);
    let mut scaled = 0;
    for step in 0..10_000 {
        let q: Vec<f64> = limits
            .iter()
            .map(|l| rng.between(l.lower, l.upper))
            .collect();
        let top_rows = if step % 2 == 0 { 3 } else { 6 };
        let tasks = random_stack(&mut rng, &q, top_rows, 3.0);
        for i in 0..7 {
            upper[i] = limits[i].velocity.min((limits[i].upper - q[i]) / dt);
            lower[i] = (-limits[i].velocity).max((limits[i].lower - q[i]) / dt);
        }
        let solver = &mut solvers[usize::from(top_rows == 6)];
        let report = solver.solve(&tasks, &lower, &upper).unwrap();
        scaled += usize::from(report.scale < 1.0);
        for (i, v) in solver.rates().iter().enumerate() {
            assert!(
                *v >= lower[i] && *v <= upper[i],
                "step {step} joint {i}: {v} outside [{}, {}]",
                lower[i],
                upper[i]
            );
            let next = q[i] + dt * v;
            assert!(
                next >= limits[i].lower - 1e-12 && next <= limits[i].upper + 1e-12,
                "step {step} joint {i}: position {next}"
            );
        }
    }
    // The random rates are large: many steps had to saturate and scale.
    assert!(scaled > 1000, "{scaled}");
}

#[test]
fn without_a_bound_reached_it_is_the_plain_resolver_bit_for_bit() {
    let chain = manip_models::panda_chain();
    let limits = chain.joint_limits().to_vec();
    let mut rng = Rng(5);
    let mut sns = SnsPriority::new(7, &[6, 2], SETTINGS).unwrap();
    let mut plain = TaskPriority::new(7, &[6, 2], SETTINGS).unwrap();
    let wide = [f64::INFINITY; 7];
    let low = [f64::NEG_INFINITY; 7];
    for _ in 0..10_000 {
        let q: Vec<f64> = limits
            .iter()
            .map(|l| rng.between(l.lower, l.upper))
            .collect();
        let tasks = random_stack(&mut rng, &q, 6, 1.0);
        let report = sns.solve(&tasks, &low, &wide).unwrap();
        assert_eq!(report.solves, 1);
        let expected = plain.solve(&tasks);
        let got = sns.rates();
        for (a, b) in got.iter().zip(expected) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        // Bounds just outside the plain rates change nothing either.
        let (lo, hi): (Vec<f64>, Vec<f64>) = expected.iter().map(|v| (v - 1e-3, v + 1e-3)).unzip();
        let expected = expected.to_vec();
        sns.solve(&tasks, &lo, &hi).unwrap();
        for (a, b) in sns.rates().iter().zip(&expected) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
    }
}

#[test]
fn a_feasible_top_level_is_met_while_joints_saturate() {
    let chain = manip_models::panda_chain();
    let limits = chain.joint_limits().to_vec();
    let mut rng = Rng(9);
    // Undamped inverses: a level met is met exactly.
    let exact = TaskPrioritySettings {
        inverse: InverseMethod::Svd {
            rtol: 1e-12,
            atol: 1e-9,
        },
        ..SETTINGS
    };
    let mut sns = SnsPriority::new(7, &[3, 2], exact).unwrap();
    let mut met = 0;
    for _ in 0..2000 {
        let q: Vec<f64> = limits
            .iter()
            .map(|l| rng.between(0.8 * l.lower + 0.2 * l.upper, 0.2 * l.lower + 0.8 * l.upper))
            .collect();
        let tasks = random_stack(&mut rng, &q, 3, 0.2);
        let lower: Vec<f64> = limits.iter().map(|l| -l.velocity).collect();
        let upper: Vec<f64> = limits.iter().map(|l| l.velocity).collect();
        let report = sns.solve(&tasks, &lower, &upper).unwrap();
        if report.levels_met >= 1 {
            met += 1;
            let residual = tasks[0].residual(sns.rates());
            assert!(residual < 1e-9, "{residual}");
        }
    }
    assert!(met > 1900, "{met}");
}

#[test]
fn bad_bounds_are_refused() {
    let mut sns = SnsPriority::new(2, &[1], SETTINGS).unwrap();
    let mut task = TaskRows::new(1, 2);
    task.jacobian[(0, 0)] = 1.0;
    let tasks = [task];
    assert!(sns.solve(&tasks, &[1.0, -1.0], &[0.0, 1.0]).is_err());
    assert!(sns.solve(&tasks, &[f64::NAN, -1.0], &[1.0, 1.0]).is_err());
    assert!(sns.solve(&tasks, &[-1.0], &[1.0]).is_err());
    let wrong = [TaskRows::new(2, 2)];
    assert!(sns.solve(&wrong, &[-1.0, -1.0], &[1.0, 1.0]).is_err());
}
