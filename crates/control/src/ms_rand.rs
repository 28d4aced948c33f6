//! The Microsoft C run-time `rand()` the thesis ran on (docs/thesis-notes.md Q-C4).

/// `state ← state·214013 + 2531011 (mod 2³²)`, `rand = (state >> 16) & 0x7FFF`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MsRand {
    state: u32,
}

impl MsRand {
    /// The largest value `rand()` returns.
    pub const MAX: u32 = 32767;

    /// `srand(seed)`; the listing never calls it, so the default seed is 1.
    pub fn new(seed: u32) -> MsRand {
        MsRand { state: seed }
    }

    /// The next `rand()` value in `0..=32767`.
    pub fn next_value(&mut self) -> u32 {
        self.state = self.state.wrapping_mul(214_013).wrapping_add(2_531_011);
        (self.state >> 16) & 0x7FFF
    }
}

impl Default for MsRand {
    fn default() -> Self {
        MsRand::new(1)
    }
}
