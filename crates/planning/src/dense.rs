//! Tight loops over contiguous slices (the small dense kernels of the
//! resolvers). Matrices are column-major slices; a "row" of a task Jacobian
//! is stored as a contiguous column of its transpose.

/// `a · b` with four independent partial sums, so the loop is not bound by
/// the latency of one chain of additions (and vectorises).
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let mut a4 = a.chunks_exact(4);
    let mut b4 = b.chunks_exact(4);
    for (x, y) in (&mut a4).zip(&mut b4) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = a4
        .remainder()
        .iter()
        .zip(b4.remainder())
        .map(|(x, y)| x * y)
        .sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// `y += alpha x`.
#[inline]
pub(crate) fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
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
