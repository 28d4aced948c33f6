//! The desired state a local planner carries from step to step.

use crate::error::{PlanningError, check_finite};

/// The planned trajectory's state: desired angles, rates and accelerations
/// (the listing's `qd, dqd, ddqd`), plus the steepest-descent filter's input
/// state (`dqd1`, the raw rate before the low-pass filter; unused by the
/// pseudo-inverse planner).
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerState {
    /// Desired coordinates (rad).
    pub q: Vec<f64>,
    /// Desired rates (rad/s).
    pub dq: Vec<f64>,
    /// Desired accelerations (rad/s²).
    pub ddq: Vec<f64>,
    /// Raw (unfiltered) rate of the previous step (rad/s), Q-S1.
    pub raw_rate: Vec<f64>,
}

impl PlannerState {
    /// At rest at `q` (Q-G4: `dqd0 = 0`, `ddqd0 = 0`, raw rate 0).
    pub fn at_rest(q: &[f64]) -> PlannerState {
        let n = q.len();
        PlannerState {
            q: q.to_vec(),
            dq: vec![0.0; n],
            ddq: vec![0.0; n],
            raw_rate: vec![0.0; n],
        }
    }

    /// Checks that every vector has `dof` finite entries.
    ///
    /// # Errors
    /// [`PlanningError::WrongLength`] or [`PlanningError::NotFinite`] naming
    /// the vector.
    pub fn validate(&self, dof: usize) -> Result<(), PlanningError> {
        let vectors = [
            ("q", &self.q),
            ("dq", &self.dq),
            ("ddq", &self.ddq),
            ("raw_rate", &self.raw_rate),
        ];
        for (what, values) in vectors {
            if values.len() != dof {
                return Err(PlanningError::WrongLength {
                    what,
                    expected: dof,
                    got: values.len(),
                });
            }
        }
        // One pass over the four vectors, two entries at a time (`v · 0` is 0
        // exactly for a finite `v`, as in `all_finite`); the search that
        // names the bad entry runs only when it fails.
        let zero =
            |q: f64, dq: f64, ddq: f64, raw: f64| (q * 0.0 + dq * 0.0) + (ddq * 0.0 + raw * 0.0);
        let (q2, q1) = self.q.as_chunks::<2>();
        let (dq2, dq1) = self.dq.as_chunks::<2>();
        let (ddq2, ddq1) = self.ddq.as_chunks::<2>();
        let (raw2, raw1) = self.raw_rate.as_chunks::<2>();
        let mut lanes = [0.0f64; 2];
        for (((q, dq), ddq), raw) in q2.iter().zip(dq2).zip(ddq2).zip(raw2) {
            for k in 0..2 {
                lanes[k] += zero(q[k], dq[k], ddq[k], raw[k]);
            }
        }
        let odd = match (q1, dq1, ddq1, raw1) {
            ([q], [dq], [ddq], [raw]) => zero(*q, *dq, *ddq, *raw),
            _ => 0.0,
        };
        let acc = lanes[0] + lanes[1] + odd;
        if acc == 0.0 {
            return Ok(());
        }
        for (what, values) in vectors {
            check_finite(what, values)?;
        }
        Ok(())
    }

    /// The first half of a planner step (Q-P9): `q ← q + dq dt + ½ ddq dt²`
    /// with the previous rate and acceleration.
    pub fn advance(&mut self, dt: f64) {
        advance(&mut self.q, &self.dq, &self.ddq, dt);
    }

    /// The last part of a step: the new rate, and the acceleration by
    /// difference `ddq = (dq_new − dq_old)/dt`.
    pub fn set_rate(&mut self, dq_new: &[f64], dt: f64) {
        set_rate(&mut self.dq, &mut self.ddq, dq_new, dt);
    }
}

// The loops of the state updates take their vectors as separate slices: the
// compiler then knows that they do not overlap and vectorises them without
// run-time overlap checks (it cannot tell that of a struct's vectors).

/// [`PlannerState::advance`] on slices.
fn advance(q: &mut [f64], dq: &[f64], ddq: &[f64], dt: f64) {
    for ((q, dq), ddq) in q.iter_mut().zip(dq).zip(ddq) {
        *q += dq * dt + 0.5 * ddq * dt * dt;
    }
}

/// [`PlannerState::set_rate`] on slices.
fn set_rate(dq: &mut [f64], ddq: &mut [f64], dq_new: &[f64], dt: f64) {
    for ((dq, ddq), new) in dq.iter_mut().zip(ddq.iter_mut()).zip(dq_new) {
        *ddq = (new - *dq) / dt;
        *dq = *new;
    }
}

#[cfg(test)]
mod tests {
    use super::PlannerState;
    use crate::PlanningError;

    #[test]
    fn validate_names_the_vector_and_the_entry() {
        let state = PlannerState::at_rest(&[0.1, 0.2, 0.3]);
        assert_eq!(state.validate(3), Ok(()));
        assert_eq!(
            state.validate(4),
            Err(PlanningError::WrongLength {
                what: "q",
                expected: 4,
                got: 3
            })
        );
        let mut short = state.clone();
        short.ddq.pop();
        assert_eq!(
            short.validate(3),
            Err(PlanningError::WrongLength {
                what: "ddq",
                expected: 3,
                got: 2
            })
        );
        let names = ["q", "dq", "ddq", "raw_rate"];
        for (v, what) in names.iter().enumerate() {
            for index in 0..3 {
                for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut bad = state.clone();
                    let vectors = [&mut bad.q, &mut bad.dq, &mut bad.ddq, &mut bad.raw_rate];
                    vectors[v][index] = value;
                    let err = bad.validate(3).unwrap_err();
                    let PlanningError::NotFinite {
                        what: got,
                        index: at,
                        value: seen,
                    } = err
                    else {
                        panic!("{err:?}");
                    };
                    assert_eq!((got, at), (*what, index));
                    assert!(seen.is_nan() == value.is_nan() && (value.is_nan() || seen == value));
                }
            }
        }
        // Two bad vectors: the first in the order q, dq, ddq, raw_rate is named.
        let mut both = state.clone();
        both.raw_rate[0] = f64::NAN;
        both.dq[2] = f64::INFINITY;
        assert!(matches!(
            both.validate(3),
            Err(PlanningError::NotFinite {
                what: "dq",
                index: 2,
                ..
            })
        ));
        // Large finite values are fine (v · 0 stays 0).
        let mut large = state;
        large.q[1] = f64::MAX;
        large.ddq[0] = -f64::MAX;
        assert_eq!(large.validate(3), Ok(()));
    }
}
