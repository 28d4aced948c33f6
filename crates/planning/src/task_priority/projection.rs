//! Projecting rows out of the row space of an earlier level:
//! `X ← X (I − N⁺ N)`, the step of the recursion that replaces forming `B`.

use crate::dense::{axpy, column, column_mut, dot};

/// `X ← X (I − N⁺ N)` for the `rows` rows of `X` stored as columns of `x_t`
/// (n each), with `N` (`basis_rows` × n) given as `Nᵀ` and `N⁺` (n ×
/// `basis_rows`). `norms` holds `|x_r|²` of every row before, and after.
///
/// A row that the projection shrinks by more than a factor 100 is projected
/// once more ("twice is enough"): the rounding left in it is relative to the
/// row before projection, and a later inverse would amplify it by the
/// inverse of the small result.
pub(super) fn project_rows(
    x_t: &mut [f64],
    rows: usize,
    basis_t: &[f64],
    basis_pinv: &[f64],
    basis_rows: usize,
    n: usize,
    coefficients: &mut [f64],
    norms: &mut [f64],
) {
    for r in 0..rows {
        let x = column_mut(x_t, n, r);
        let before = norms[r];
        let mut after = project_once(x, basis_t, basis_pinv, basis_rows, n, coefficients);
        if after < 1e-4 * before {
            after = project_once(x, basis_t, basis_pinv, basis_rows, n, coefficients);
        }
        norms[r] = after;
    }
}

/// One pass of [`project_rows`] on one row; returns `|x|²` after it.
#[inline]
fn project_once(
    x: &mut [f64],
    basis_t: &[f64],
    basis_pinv: &[f64],
    basis_rows: usize,
    n: usize,
    coefficients: &mut [f64],
) -> f64 {
    for k in 0..basis_rows {
        coefficients[k] = dot(x, column(basis_pinv, n, k));
    }
    for k in 0..basis_rows {
        axpy(-coefficients[k], column(basis_t, n, k), x);
    }
    dot(x, x)
}
