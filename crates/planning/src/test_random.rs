//! Reproducible random inputs for the unit tests, without a dependency.

/// A linear congruential generator: the next value of `state`, mapped to
/// `[−1, 1)`.
pub(crate) fn uniform(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}
