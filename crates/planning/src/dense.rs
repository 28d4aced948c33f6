//! Tight loops over contiguous slices (the small dense kernels of the
//! resolvers). Matrices are column-major slices; a "row" of a task Jacobian
//! is stored as a contiguous column of its transpose.
//!
//! The kernels walk their slices in fixed blocks of [`LANES`] values, which
//! the compiler turns into straight-line vector code; the resolver pads its
//! vectors with zeros to a multiple of [`LANES`] so that no remainder is
//! left for the hot loops.

// The kernels must inline for their fixed-length branch to fold away.
#![allow(clippy::inline_always)]

/// The block length of the kernels.
pub(crate) const LANES: usize = 8;

/// `n` rounded up to a whole number of blocks (at least one).
pub(crate) fn padded(n: usize) -> usize {
    n.div_ceil(LANES).max(1) * LANES
}

/// `a · b` with four independent partial sums, so the loop is not bound by
/// the latency of one chain of additions (and vectorises). Partial sum `k`
/// collects the entries `k, k + 4, k + 8, …` in order, whatever the length;
/// one block, the common case of the resolvers, is straight-line code.
#[inline(always)]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    match (<&[f64; LANES]>::try_from(a), <&[f64; LANES]>::try_from(b)) {
        (Ok(x), Ok(y)) => {
            let mut acc = [0.0f64; 4];
            for k in 0..4 {
                acc[k] = x[k] * y[k];
            }
            for k in 0..4 {
                acc[k] += x[k + 4] * y[k + 4];
            }
            (acc[0] + acc[1]) + (acc[2] + acc[3])
        }
        _ => dot_blocks(a, b),
    }
}

fn dot_blocks(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a8, a_rest) = a[..n].as_chunks::<LANES>();
    let (b8, b_rest) = b[..n].as_chunks::<LANES>();
    let mut acc = [0.0f64; 4];
    for (x, y) in a8.iter().zip(b8) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
        for k in 0..4 {
            acc[k] += x[k + 4] * y[k + 4];
        }
    }
    let (a4, a_tail) = a_rest.as_chunks::<4>();
    let (b4, b_tail) = b_rest.as_chunks::<4>();
    for (x, y) in a4.iter().zip(b4) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = a_tail.iter().zip(b_tail).map(|(x, y)| x * y).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// `y += alpha x`.
#[inline(always)]
pub(crate) fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    match (
        <&[f64; LANES]>::try_from(x),
        <&mut [f64; LANES]>::try_from(&mut *y),
    ) {
        (Ok(xb), Ok(yb)) => {
            for k in 0..LANES {
                yb[k] += alpha * xb[k];
            }
        }
        _ => {
            for (yi, xi) in y.iter_mut().zip(x) {
                *yi += alpha * xi;
            }
        }
    }
}

/// Column `k` of a column-major matrix with `rows` rows.
#[inline]
pub(crate) fn column(data: &[f64], rows: usize, k: usize) -> &[f64] {
    &data[k * rows..(k + 1) * rows]
}

/// Column `k` of a column-major matrix with `rows` rows, mutable.
#[inline]
pub(crate) fn column_mut(data: &mut [f64], rows: usize, k: usize) -> &mut [f64] {
    &mut data[k * rows..(k + 1) * rows]
}

#[cfg(test)]
mod tests {
    use super::{axpy, dot, padded};

    #[test]
    fn kernels_agree_with_plain_loops_for_every_length() {
        for n in 0..27 {
            let a: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 1.7).collect();
            let b: Vec<f64> = (0..n).map(|i| 1.1 - 0.21 * (i * i) as f64).collect();
            let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!(
                (dot(&a, &b) - plain).abs() <= 1e-12 * (1.0 + plain.abs()),
                "n = {n}"
            );
            let mut y = b.clone();
            axpy(-0.7, &a, &mut y);
            for i in 0..n {
                assert_eq!(y[i], b[i] + -0.7 * a[i]);
            }
        }
        assert_eq!((padded(0), padded(1), padded(8), padded(9)), (8, 8, 8, 16));
    }
}
