//! Which joint limits the IK front end keeps, and the rate bounds they give
//! over one step.

use manip_kinematics::JointLimits;

/// The joint limits an [`crate::Ik`] step keeps; by default all the
/// robot has (positions, speeds and accelerations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkLimits {
    /// Keep the joint positions within their limits.
    pub position: bool,
    /// Stay this far inside each position limit (rad or m, ≥ 0).
    pub position_margin: f64,
    /// Keep the joint speeds within their limits.
    pub velocity: bool,
    /// Keep the change of joint speed per step within the acceleration
    /// limits (joints without one are free).
    pub acceleration: bool,
}

impl Default for IkLimits {
    fn default() -> IkLimits {
        IkLimits {
            position: true,
            position_margin: 0.0,
            velocity: true,
            acceleration: true,
        }
    }
}

/// The rate bounds of joint `i` over a step of `dt` from `q` (rad/s):
/// within the speed limit, reaching the position limit at most at the end
/// of the step, and slow enough to brake before it at the acceleration
/// limit; then within `previous ± acceleration · dt`. When the two ranges
/// do not meet, the speed range wins (positions and speeds are the hard
/// limits) at its end nearest to the acceleration range.
pub(crate) fn rate_bounds(
    limits: &IkLimits,
    joint: &JointLimits,
    acceleration: f64,
    speed_limit: f64,
    q: f64,
    previous: f64,
    dt: f64,
) -> (f64, f64) {
    let speed = if limits.velocity {
        speed_limit
    } else {
        f64::INFINITY
    };
    let (mut lo, mut hi) = (-speed, speed);
    if limits.position {
        let (lower, upper) = (
            joint.lower + limits.position_margin,
            joint.upper - limits.position_margin,
        );
        let (lower, upper) = if lower <= upper {
            (lower, upper)
        } else {
            let mid = 0.5 * (joint.lower + joint.upper);
            (mid, mid)
        };
        if q > upper || q < lower {
            // Outside the range (a start outside it): straight back, at
            // most at full speed.
            let back = ((q.clamp(lower, upper) - q) / dt).clamp(-speed, speed);
            (lo, hi) = (back, back);
        } else {
            hi = hi.min((upper - q) / dt);
            lo = lo.max((lower - q) / dt);
            if limits.acceleration && acceleration.is_finite() {
                // Room to stop before the limit: v² ≤ 2 a (distance left).
                hi = hi.min((2.0 * acceleration * (upper - q)).sqrt());
                lo = lo.max(-(2.0 * acceleration * (q - lower)).sqrt());
            }
        }
    }
    if limits.acceleration && acceleration.is_finite() {
        let (alo, ahi) = (previous - acceleration * dt, previous + acceleration * dt);
        if ahi < lo {
            hi = lo;
        } else if alo > hi {
            lo = hi;
        } else {
            (lo, hi) = (lo.max(alo), hi.min(ahi));
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    const JOINT: JointLimits = JointLimits {
        lower: -1.0,
        upper: 1.0,
        velocity: 2.0,
        effort: 10.0,
    };

    #[test]
    fn bounds_hold_speed_position_and_acceleration() {
        let all = IkLimits::default();
        // Mid-range at rest: the acceleration bound rules.
        let (lo, hi) = rate_bounds(&all, &JOINT, 10.0, 2.0, 0.0, 0.0, 0.01);
        assert!((lo + 0.1).abs() < 1e-15 && (hi - 0.1).abs() < 1e-15);
        // Without acceleration limits the speed limit rules.
        let (lo, hi) = rate_bounds(&all, &JOINT, f64::INFINITY, 2.0, 0.0, 0.0, 0.01);
        assert_eq!((lo, hi), (-2.0, 2.0));
        // Near the upper limit: no further than the limit in one step.
        let (_, hi) = rate_bounds(&all, &JOINT, f64::INFINITY, 2.0, 0.995, 0.0, 0.01);
        assert!((hi - 0.5).abs() < 1e-12);
        // Past it: back towards the range.
        let (lo, hi) = rate_bounds(&all, &JOINT, f64::INFINITY, 2.0, 1.5, 0.0, 0.01);
        assert!(hi < 0.0 && lo <= hi && lo >= -2.0, "{lo} {hi}");
        // Moving fast towards the limit: the braking bound.
        let (_, hi) = rate_bounds(&all, &JOINT, 10.0, 2.0, 0.9, 1.5, 0.01);
        assert!((hi - (2.0f64 * 10.0 * 0.1).sqrt()).abs() < 1e-12);
    }
}
