//! The steepest-descent rate of a planar chain in one pass over its links.
//!
//! [`crate::steepest_descent_rate`] works for any [`manip_kinematics::ArmModel`]:
//! it lists the point forces (one per usable clearance, one at the tip) and
//! hands them to `generalised_forces`. For a [`PlanarChain`] one backward
//! sweep over the links sums the obstacle forces with the tip's goal force;
//! no force list is built.
//!
//! - In absolute angles each entry is one lever times the forces beyond and
//!   on its link (`absolute_sweep`): equal to the general path up to
//!   rounding (a test bounds the difference by `16 ε · reach · Σ|f|`).
//! - In relative angles every link's load (force and moment about the
//!   origin) is made first, then summed from the tip down: the general
//!   path's operations in its order, so the rates are equal value for value
//!   (tested).

use manip_kinematics::{
    AngleConvention, ArmModel, Clearance, PlanarChain, PlanarWorkspace, ProximityWorkspace, Vec2,
};

use crate::steepest_descent::{ObstacleTerms, ScheduledGoal, goal_force, obstacle_weight, usable};
use crate::{SteepestDescentGains, SteepestDescentOptions};

/// [`crate::steepest_descent_rate`] for a planar chain: writes the raw rate
/// into `raw` and returns the goal distance `d_eg` with the schedule's gains
/// there. `loads` is scratch of one entry per link (used in relative
/// angles).
///
/// # Panics
/// If `raw` or `loads` does not have `dof` entries or `proximity` was made
/// for another number of links.
pub(crate) fn planar_steepest_descent_rate(
    arm: &PlanarChain,
    ws: &PlanarWorkspace,
    goal: &Vec2,
    proximity: &ProximityWorkspace<2>,
    gains: &SteepestDescentGains,
    options: SteepestDescentOptions,
    raw: &mut [f64],
    loads: &mut [(Vec2, f64)],
) -> ScheduledGoal {
    let n = arm.dof();
    let clearances = proximity.clearances();
    assert_eq!(clearances.len(), n, "proximity workspace size");
    assert_eq!(loads.len(), n, "loads scratch size");
    let tip = arm.tip_position(ws);
    let offset = tip - goal;
    let deg = offset.norm();
    let scheduled = ScheduledGoal::at(deg, gains, options.gain_schedule);
    let (goal_gain, obstacle_gain) = (scheduled.goal_gain, scheduled.obstacle_gain);
    let obstacles_on = obstacle_gain != 0.0 && gains.k2 != 0.0;
    let only = match options.obstacle_terms {
        ObstacleTerms::AllLinks => None,
        ObstacleTerms::NearestLink => Some(proximity.order()[0]),
    };
    let tip_force = goal_force(offset, deg, goal_gain, gains.k1);
    // Link j's obstacle force, zero where its term is off (the direction is
    // a unit vector or zero, so a zero weight gives a zero force).
    let obstacle_force = |j: usize, c: &Clearance<2>| {
        let on = obstacles_on && only.is_none_or(|link| link == j) && usable(c);
        let weight = obstacle_weight(
            c.distance,
            obstacle_gain,
            gains.k2,
            options.obstacle_potential,
        );
        c.direction * (-if on { weight } else { 0.0 })
    };
    match arm.angle_convention() {
        AngleConvention::Absolute => {
            absolute_sweep(arm, ws, clearances, tip_force, obstacle_force, raw);
        }
        AngleConvention::Relative => {
            let cross = |a: Vec2, b: Vec2| a.x * b.y - a.y * b.x;
            for (j, (load, c)) in loads.iter_mut().zip(clearances).enumerate() {
                let f = obstacle_force(j, c);
                *load = (f, cross(c.arm_point, f));
            }
            arm.generalised_forces_of_loads(ws, raw, |j| {
                let (f, moment) = loads[j];
                if j + 1 == n
                    && let Some(t) = tip_force
                {
                    (t + f, cross(tip, t) + moment)
                } else {
                    (f, moment)
                }
            });
        }
    }
    scheduled
}

/// The rate in absolute angles, from the tip down. Column `j` of the point
/// Jacobian (A.5) is the lever `l_j (−sin λ_j, cos λ_j)` for a point beyond
/// link `j`, and `perp(p − x_j) = s_j · lever_j` for the point `p` at
/// fraction `s_j` of link `j` itself (the tip is at fraction 1 of the last
/// link). So `u_j = lever_j · (F_{j+1} + s_j f_j)` with `F_{j+1}` the sum of
/// the forces beyond link `j` (the tip's among them): one dot product per
/// link, no moments.
fn absolute_sweep(
    arm: &PlanarChain,
    ws: &PlanarWorkspace,
    clearances: &[Clearance<2>],
    tip_force: Option<Vec2>,
    obstacle_force: impl Fn(usize, &Clearance<2>) -> Vec2,
    raw: &mut [f64],
) {
    let links = arm.link_lengths().iter().zip(ws.sin()).zip(ws.cos());
    let mut beyond = tip_force.unwrap_or_else(Vec2::zeros);
    for (j, ((out, c), ((l, sin), cos))) in
        raw.iter_mut().zip(clearances).zip(links).enumerate().rev()
    {
        let f = obstacle_force(j, c);
        let lever = Vec2::new(-l * sin, l * cos);
        *out = lever.dot(&(beyond + f * c.fraction));
        beyond += f;
    }
}

#[cfg(test)]
mod tests {
    use super::planar_steepest_descent_rate;
    use crate::steepest_descent::{ObstaclePotential, ObstacleTerms};
    use crate::test_random::uniform;
    use crate::{SteepestDescentGains, SteepestDescentOptions, steepest_descent_rate};
    use manip_kinematics::{
        AngleConvention, ArmModel, PlanarChain, ProximityWorkspace, Vec2,
        compute_link_clearances_to_points,
    };

    #[test]
    fn the_one_sweep_rate_equals_the_general_path_to_rounding() {
        let mut seed = 20_261_213;
        let mut compared = 0;
        let mut worst: f64 = 0.0;
        for trial in 0..400 {
            let n = 1 + trial % 9;
            let lengths: Vec<f64> = (0..n)
                .map(|i| {
                    // Now and then a zero-length link.
                    if (trial + i) % 11 == 0 {
                        0.0
                    } else {
                        0.2 + 0.3 * uniform(&mut seed).abs()
                    }
                })
                .collect();
            let convention = if trial % 2 == 0 {
                AngleConvention::Absolute
            } else {
                AngleConvention::Relative
            };
            let base = Vec2::new(0.1 * uniform(&mut seed), 0.1 * uniform(&mut seed));
            let arm = PlanarChain::new(&lengths, base, convention).unwrap();
            let q: Vec<f64> = (0..n).map(|_| 3.0 * uniform(&mut seed)).collect();
            let mut ws = arm.new_workspace();
            arm.update(&mut ws, &q).unwrap();
            let mut points: Vec<Vec2> = (0..trial % 4)
                .map(|_| Vec2::new(uniform(&mut seed), uniform(&mut seed)))
                .collect();
            if trial % 7 == 3 {
                // A point on a joint: a link in contact (d = 0).
                points.push(ws.joint_positions()[n / 2]);
            }
            let mut proximity = ProximityWorkspace::new(n);
            compute_link_clearances_to_points(&arm, &ws, &points, &mut proximity);
            // Goals far (schedule 1), between d1 and d2, below d1, at the tip.
            let tip = ws.joint_positions()[n];
            let goal = match trial % 5 {
                0 => tip,
                1 => tip + Vec2::new(0.02, 0.01),
                2 => tip + Vec2::new(0.1, -0.1),
                _ => Vec2::new(uniform(&mut seed), uniform(&mut seed)),
            };
            let k2 = if trial % 13 == 0 { 0.0 } else { 0.02 };
            let gains = SteepestDescentGains {
                k2,
                ..SteepestDescentGains::THESIS_REFERENCE
            };
            for terms in [ObstacleTerms::AllLinks, ObstacleTerms::NearestLink] {
                for potential in [ObstaclePotential::Code, ObstaclePotential::Inverse] {
                    for gain_schedule in [false, true] {
                        let options = SteepestDescentOptions {
                            obstacle_terms: terms,
                            obstacle_potential: potential,
                            gain_schedule,
                            use_filter: true,
                        };
                        let (mut general, mut swept) = (vec![0.0; n], vec![f64::NAN; n]);
                        let mut forces = Vec::new();
                        let deg = steepest_descent_rate(
                            &arm,
                            &ws,
                            &goal,
                            &proximity,
                            &gains,
                            &options,
                            &mut general,
                            &mut forces,
                        );
                        let mut loads = vec![(Vec2::zeros(), f64::NAN); n];
                        let swept_goal = planar_steepest_descent_rate(
                            &arm, &ws, &goal, &proximity, &gains, options, &mut swept, &mut loads,
                        );
                        assert_eq!(deg, swept_goal.distance, "trial {trial}");
                        if convention == AngleConvention::Relative {
                            // The same operations in the same order.
                            assert_eq!(general, swept, "trial {trial}, {options:?}");
                        } else {
                            // Levers instead of moments about the origin:
                            // equal up to rounding of terms no larger than
                            // the reach times the forces.
                            let reach = base.norm() + lengths.iter().sum::<f64>();
                            let load: f64 = forces.iter().map(|f| f.force.norm()).sum();
                            let bound = 16.0 * f64::EPSILON * reach * load;
                            for (j, (a, b)) in general.iter().zip(&swept).enumerate() {
                                worst = worst.max((a - b).abs() / bound.max(f64::MIN_POSITIVE));
                                assert!(
                                    (a - b).abs() <= bound,
                                    "trial {trial}, {options:?}, entry {j}: {a} vs {b}"
                                );
                            }
                        }
                        compared += 1;
                    }
                }
            }
        }
        assert_eq!(compared, 3200);
        // The bound is not loose beyond reason.
        assert!(worst > 1e-3, "worst difference {worst} of the bound");
    }
}
