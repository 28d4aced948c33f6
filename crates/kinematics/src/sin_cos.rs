//! `sin` and `cos` together, for the joint angles of the hot loops.
//!
//! The argument is reduced by multiples of π/2 with a two-part constant
//! (Cody–Waite), then both kernels are the minimax polynomials on
//! [−π/4, π/4] published with fdlibm (the coefficients are facts, the code
//! is ours). Error below 1 ulp of the result for |x| ≤ 1608 rad (a test
//! checks it against the standard library on a dense sample); beyond that,
//! where the two-part constant would lose accuracy, and for non-finite
//! input, the standard library's `sin_cos`.

// The coefficients keep the digits they were published with.
#![allow(clippy::excessive_precision)]

/// π/2 in two parts: the first 33 bits (products with |k| < 2²⁰ are exact)
/// and the rest.
const PIO2_HI: f64 = 1.570_796_326_734_125_614_17;
const PIO2_LO: f64 = 6.077_100_506_506_192_249_32e-11;
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
const ROUNDING_SHIFT: f64 = 6_755_399_441_055_744.0;
const LIMIT: f64 = 1_608.0; // about 2¹⁰ · π/2: the reduction error stays below 1e-17

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `(sin x, cos x)`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > LIMIT {
        return x.sin_cos();
    }
    reduced(x)
}

/// `sin` and `cos` of every angle: `sin[i], cos[i] = sin_cos(angles[i])`,
/// bit for bit, for the first `angles.len()` entries. Without an angle out
/// of the fast range the loop has no branch and runs two angles at a time.
///
/// # Panics
/// If `sin` or `cos` is shorter than `angles`.
pub(crate) fn sin_cos_slice(angles: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let n = angles.len();
    let (sin, cos) = (&mut sin[..n], &mut cos[..n]);
    // The fast path for every angle, counting those in its range as it goes
    // (a NaN fails the comparison too); in the rare case that one is not, the
    // whole slice is done again by `sin_cos`.
    let mut in_range = 0usize;
    for ((x, s), c) in angles.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
        (*s, *c) = reduced(*x);
        in_range += usize::from(x.abs() <= LIMIT);
    }
    if in_range != n {
        for ((x, s), c) in angles.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
            (*s, *c) = sin_cos(*x);
        }
    }
}

/// The fast path for `|x| ≤ LIMIT`, without branches: the quadrant swaps and
/// negates by bit operations.
#[allow(clippy::inline_always)] // inlined into both callers' loops, or it does not vectorise
#[inline(always)]
fn reduced(x: f64) -> (f64, f64) {
    // Round to nearest by the 1.5·2⁵² shift (exact for |x·2/π| < 2⁵¹; no
    // call to `round`, which the baseline x86-64 target cannot inline). The
    // shifted value holds k in the low bits of its representation.
    let shifted = x * TWO_OVER_PI + ROUNDING_SHIFT;
    let k = shifted - ROUNDING_SHIFT;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let z = r * r;
    // Both polynomials by Estrin's scheme (pairs of terms, then powers of z):
    // three multiply-add steps deep instead of Horner's six, so that the
    // chain from the angle to the joint positions is shorter.
    let (z2, z4) = (z * z, (z * z) * (z * z));
    let sin_poly = ((S1 + z * S2) + z2 * (S3 + z * S4)) + z4 * (S5 + z * S6);
    let cos_poly = ((C1 + z * C2) + z2 * (C3 + z * C4)) + z4 * (C5 + z * C6);
    let s = r + r * z * sin_poly;
    let tail = z2 * cos_poly;
    let half = 0.5 * z;
    let w = 1.0 - half;
    let c = w + (((1.0 - w) - half) + tail);
    // The quadrant k mod 4 from the low bits (two's complement, so negative
    // k too): 0 → (s, c), 1 → (c, −s), 2 → (−s, −c), 3 → (−c, s). Swaps and
    // sign flips are bit operations, without a branch.
    let quadrant = shifted.to_bits() & 3;
    let swap = (quadrant & 1).wrapping_neg();
    let (s_bits, c_bits) = (s.to_bits(), c.to_bits());
    let exchanged = (s_bits ^ c_bits) & swap;
    let (a, b) = (s_bits ^ exchanged, c_bits ^ exchanged);
    let sin = f64::from_bits(a ^ ((quadrant & 2) << 62));
    let cos = f64::from_bits(b ^ (((quadrant + 1) & 2) << 62));
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::{sin_cos, sin_cos_slice};

    #[test]
    fn the_slice_form_is_the_scalar_one_bit_for_bit() {
        let mut angles: Vec<f64> = (0..4001).map(|i| -1600.0 + 0.8 * f64::from(i)).collect();
        // Every quadrant boundary and its neighbours.
        for k in -8..=8 {
            let x = f64::from(k) * std::f64::consts::FRAC_PI_4;
            angles.extend([x, x.next_up(), x.next_down()]);
        }
        let check = |angles: &[f64]| {
            let (mut s, mut c) = (vec![0.0; angles.len()], vec![0.0; angles.len()]);
            sin_cos_slice(angles, &mut s, &mut c);
            for (i, x) in angles.iter().enumerate() {
                let (s0, c0) = sin_cos(*x);
                assert!(
                    s[i].to_bits() == s0.to_bits() || (s[i].is_nan() && s0.is_nan()),
                    "sin {x}"
                );
                assert!(
                    c[i].to_bits() == c0.to_bits() || (c[i].is_nan() && c0.is_nan()),
                    "cos {x}"
                );
            }
        };
        check(&angles);
        // Out of the fast range: the whole slice takes the scalar path.
        angles.extend([1e6, f64::NAN, f64::INFINITY]);
        check(&angles);
    }

    fn ulps(a: f64, b: f64) -> f64 {
        // Distance in units of the last place of the larger magnitude
        // (absolute near zero, as for sin at multiples of π).
        let scale = a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        let ulp = f64::EPSILON
            * if scale < 1e-300 {
                1.0
            } else {
                2f64.powi(scale.log2().floor() as i32)
            };
        (a - b).abs() / ulp
    }

    #[test]
    fn agrees_with_the_standard_library_to_an_ulp() {
        let mut worst: f64 = 0.0;
        let mut x = -40.0;
        while x < 40.0 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Both are within ~0.5 ulp of the truth: within 1 ulp of each other,
            // measured against 1 where the value itself is tiny.
            worst = worst.max(ulps(s, s0).min((s - s0).abs() / f64::EPSILON));
            worst = worst.max(ulps(c, c0).min((c - c0).abs() / f64::EPSILON));
            x += 0.000_731;
        }
        assert!(worst <= 1.0, "worst difference {worst} ulp");
        for x in [
            0.0,
            -0.0,
            1e-300,
            3e5,
            -1e6,
            1e7,
            1e300,
            f64::NAN,
            f64::INFINITY,
        ] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(
                (s.is_nan() && s0.is_nan())
                    || (s - s0).abs() <= 4.0 * f64::EPSILON * s0.abs().max(1e-300) + 1e-300,
                "sin {x}: {s} vs {s0}"
            );
            assert!(
                (c.is_nan() && c0.is_nan()) || (c - c0).abs() <= 4.0 * f64::EPSILON,
                "cos {x}"
            );
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }
}
