//! Tight loops over contiguous slices (the small dense kernels of the
//! resolvers). Matrices are column-major slices; a "row" of a task Jacobian
//! is stored as a contiguous column of its transpose.

#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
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
