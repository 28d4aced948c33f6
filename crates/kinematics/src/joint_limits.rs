//! Joint limits of one generalised coordinate.

/// Limits of one coordinate. Unbounded quantities are `±∞`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lowest position (rad or m).
    pub lower: f64,
    /// Highest position (rad or m).
    pub upper: f64,
    /// Largest speed magnitude (rad/s or m/s).
    pub velocity: f64,
    /// Largest effort magnitude (N·m or N).
    pub effort: f64,
}

impl JointLimits {
    /// No limit at all.
    pub const UNBOUNDED: JointLimits = JointLimits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    };

    /// Position limits only.
    pub fn position(lower: f64, upper: f64) -> JointLimits {
        JointLimits {
            lower,
            upper,
            ..JointLimits::UNBOUNDED
        }
    }

    /// How far `q` lies outside `[lower, upper]` (0 inside).
    pub fn position_violation(&self, q: f64) -> f64 {
        if q < self.lower {
            self.lower - q
        } else if q > self.upper {
            q - self.upper
        } else {
            0.0
        }
    }

    /// `true` when the position range is not the whole real line.
    pub fn has_position_bounds(&self) -> bool {
        self.lower.is_finite() || self.upper.is_finite()
    }
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits::UNBOUNDED
    }
}
