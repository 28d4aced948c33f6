//! `sin` and `cos` of one angle at once, branch-light, for the kinematics'
//! inner loops.
//!
//! Cody–Waite reduction by π/2 (three-part constant, exact products for
//! `|k| < 2²⁰`) and Taylor polynomials on `[−π/4, π/4]` (to `r¹⁷` and `r¹⁶`;
//! the first neglected terms are below 1e-18). Within about 1 ulp of the
//! correctly rounded values for `|x| ≤ 1e5`; larger or non-finite arguments
//! fall back to `f64::sin_cos`.

use std::f64::consts::FRAC_2_PI;

/// π/2 in three parts: the first two have trailing zero bits so that `k·part`
/// is exact.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_5e-21;

/// `(sin x, cos x)`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > 1e5 || x.is_nan() {
        return x.sin_cos();
    }
    let k = (x * FRAC_2_PI).round();
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let r2 = r * r;
    // sin r = r − r³/3! + … + r¹⁷/17!
    let s = r + r
        * r2
        * (-1.0 / 6.0
            + r2 * (1.0 / 120.0
                + r2 * (-1.0 / 5040.0
                    + r2 * (1.0 / 362_880.0
                        + r2 * (-1.0 / 39_916_800.0
                            + r2 * (1.0 / 6_227_020_800.0
                                + r2 * (-1.0 / 1_307_674_368_000.0
                                    + r2 * (1.0 / 355_687_428_096_000.0))))))));
    // cos r = 1 − r²/2! + … + r¹⁶/16!
    let c = 1.0 - 0.5 * r2
        + r2 * r2
            * (1.0 / 24.0
                + r2 * (-1.0 / 720.0
                    + r2 * (1.0 / 40_320.0
                        + r2 * (-1.0 / 3_628_800.0
                            + r2 * (1.0 / 479_001_600.0
                                + r2 * (-1.0 / 87_178_291_200.0
                                    + r2 * (1.0 / 20_922_789_888_000.0)))))));
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    fn ulps(a: f64, b: f64) -> f64 {
        // Distance in units of the spacing of doubles near 1 (absolute, for values ≤ 1).
        (a - b).abs() / f64::EPSILON
    }

    #[test]
    fn agrees_with_std_to_about_one_ulp() {
        let mut worst: f64 = 0.0;
        let mut x = -40.0;
        while x < 40.0 {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            worst = worst.max(ulps(s, es)).max(ulps(c, ec));
            x += 0.000_731;
        }
        assert!(worst <= 1.0, "worst difference {worst} ulp of 1");
        for x in [
            0.0,
            -0.0,
            1e-300,
            std::f64::consts::FRAC_PI_4,
            1e5,
            -1e5,
            3e5,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ] {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            assert!((s.is_nan() && es.is_nan()) || ulps(s, es) <= 1.0, "sin {x}");
            assert!((c.is_nan() && ec.is_nan()) || ulps(c, ec) <= 1.0, "cos {x}");
        }
    }
}
