//! A planner state saved once and restored before every timed step, so that
//! each step starts from the same mid-run state.
//!
//! The saved vectors are arrays of the arm's size `N`: the restore is then
//! four copies of known size, which the compiler writes inline as 16-byte
//! moves. `copy_from_slice` between two `Vec`s calls `memcpy` instead (four
//! calls; glibc's copies 64 bytes with 32-byte stores), and the step reads
//! the state back at once with 16-byte loads. Timed both ways on the same
//! code, that restore made the steepest-descent step about 6 ns slower and
//! the pseudo-inverse step 5–10 ns: time of the harness, not of the step. In
//! a control loop a step reads what the previous step wrote with 16-byte
//! stores, as here.

use manip_planning::PlannerState;

/// `q`, `dq`, `ddq` and `raw_rate` of a state of `N` coordinates.
pub struct SavedState<const N: usize> {
    q: [f64; N],
    dq: [f64; N],
    ddq: [f64; N],
    raw_rate: [f64; N],
}

impl<const N: usize> SavedState<N> {
    /// A copy of `state`.
    ///
    /// # Panics
    /// If a vector of `state` does not have `N` entries.
    pub fn of(state: &PlannerState) -> SavedState<N> {
        let array = |v: &[f64]| <[f64; N]>::try_from(v).expect("a state of N coordinates");
        SavedState {
            q: array(&state.q),
            dq: array(&state.dq),
            ddq: array(&state.ddq),
            raw_rate: array(&state.raw_rate),
        }
    }

    /// Sets `state` back to the saved values.
    ///
    /// # Panics
    /// If a vector of `state` does not have `N` entries.
    #[inline]
    pub fn restore(&self, state: &mut PlannerState) {
        *as_array_mut(&mut state.q) = self.q;
        *as_array_mut(&mut state.dq) = self.dq;
        *as_array_mut(&mut state.ddq) = self.ddq;
        *as_array_mut(&mut state.raw_rate) = self.raw_rate;
    }
}

/// `v` as an array of `N` entries, to be written whole.
fn as_array_mut<const N: usize>(v: &mut [f64]) -> &mut [f64; N] {
    v.try_into().expect("a state of N coordinates")
}
