//! Solving `A x = b` in place by Gaussian elimination with partial pivoting
//! (small dense systems, no allocation).

use crate::DynamicsError;

/// Overwrites `b` with `A⁻¹ b`; `a` (row-major `n × n`) is destroyed.
///
/// # Errors
/// [`DynamicsError::SingularInertia`] when a pivot vanishes.
pub(crate) fn solve_in_place(a: &mut [f64], n: usize, b: &mut [f64]) -> Result<(), DynamicsError> {
    for col in 0..n {
        let mut pivot = col;
        for r in col + 1..n {
            if a[r * n + col].abs() > a[pivot * n + col].abs() {
                pivot = r;
            }
        }
        let p = a[pivot * n + col];
        if p == 0.0 || !p.is_finite() {
            return Err(DynamicsError::SingularInertia);
        }
        if pivot != col {
            for j in 0..n {
                a.swap(pivot * n + j, col * n + j);
            }
            b.swap(pivot, col);
        }
        for r in col + 1..n {
            let f = a[r * n + col] / p;
            if f != 0.0 {
                for j in col..n {
                    a[r * n + j] -= f * a[col * n + j];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for col in (0..n).rev() {
        let mut x = b[col];
        for j in col + 1..n {
            x -= a[col * n + j] * b[j];
        }
        b[col] = x / a[col * n + col];
    }
    Ok(())
}
