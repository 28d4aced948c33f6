//! Small dense decompositions for the inverses of task levels (a few rows
//! on a few coordinates): the singular values of a 2×2 Gram matrix, a
//! one-sided Jacobi SVD, and the inverse of a small symmetric matrix.

use crate::dense::{axpy, column, column_mut, dot};

/// The buffers of [`jacobi_svd`] for up to `max_rows` rows of `n` values.
#[derive(Debug, Clone)]
pub(crate) struct SvdScratch {
    /// The row length.
    pub(crate) n: usize,
    /// `A V`, n × m: the columns `σ_k u_k`.
    pub(crate) w: Vec<f64>,
    /// `V`, m × m.
    pub(crate) v: Vec<f64>,
    /// The singular values.
    pub(crate) sigma: Vec<f64>,
}

impl SvdScratch {
    pub(crate) fn new(n: usize, max_rows: usize) -> SvdScratch {
        SvdScratch {
            n,
            w: vec![0.0; n * max_rows],
            v: vec![0.0; max_rows * max_rows],
            sigma: vec![0.0; max_rows],
        }
    }
}

/// Singular values `(σ_min, σ_max)` of C from its Gram matrix, m ≤ 2.
pub(crate) fn gram_singular_values(g: &[f64], m: usize) -> (f64, f64) {
    if m == 1 {
        let s = g[0].max(0.0).sqrt();
        return (s, s);
    }
    let mean = 0.5 * (g[0] + g[3]);
    let half_diff = 0.5 * (g[0] - g[3]);
    let radius = (half_diff * half_diff + g[1] * g[1]).sqrt();
    (
        (mean - radius).max(0.0).sqrt(),
        (mean + radius).max(0.0).sqrt(),
    )
}

/// One-sided (Hestenes) Jacobi SVD of `A = Cᵀ` (n × m): on return
/// `scratch.w` holds `A V` (orthogonal columns `σ_k u_k`), `scratch.v` holds
/// `V` (m × m) and `scratch.sigma` the singular values. Returns
/// `(σ_min, σ_max)`.
pub(crate) fn jacobi_svd(c_t: &[f64], m: usize, scratch: &mut SvdScratch) -> (f64, f64) {
    let n = scratch.n;
    let w = &mut scratch.w[..n * m];
    w.copy_from_slice(c_t);
    let v = &mut scratch.v[..m * m];
    v.fill(0.0);
    for k in 0..m {
        v[k * m + k] = 1.0;
    }
    for _sweep in 0..60 {
        let mut rotated = false;
        for p in 0..m {
            for q in p + 1..m {
                let (alpha, beta, gamma) = {
                    let (wp, wq) = (column(w, n, p), column(w, n, q));
                    (dot(wp, wp), dot(wq, wq), dot(wp, wq))
                };
                if gamma == 0.0 || gamma.abs() <= 1e-15 * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                rotate_columns(w, n, p, q, c, s);
                rotate_columns(v, m, p, q, c, s);
            }
        }
        if !rotated {
            break;
        }
    }
    let mut sigma_min = f64::INFINITY;
    let mut sigma_max: f64 = 0.0;
    for k in 0..m {
        let s = dot(column(w, n, k), column(w, n, k)).sqrt();
        scratch.sigma[k] = s;
        sigma_min = sigma_min.min(s);
        sigma_max = sigma_max.max(s);
    }
    (sigma_min, sigma_max)
}

/// Columns `p, q` ← `(c·p − s·q, s·p + c·q)`.
fn rotate_columns(data: &mut [f64], rows: usize, p: usize, q: usize, c: f64, s: f64) {
    for r in 0..rows {
        let (a, b) = (data[p * rows + r], data[q * rows + r]);
        data[p * rows + r] = c * a - s * b;
        data[q * rows + r] = s * a + c * b;
    }
}

/// `out[:, c] = Σ_k gain(σ_k)/σ_k · w_k · V[c, k]` (so `gain = 1/σ` gives the
/// pseudo-inverse). Returns how many singular directions contributed.
pub(crate) fn svd_combine(
    scratch: &SvdScratch,
    m: usize,
    out: &mut [f64],
    gain: impl Fn(f64) -> f64,
) -> usize {
    let n = scratch.n;
    let mut used = 0;
    for k in 0..m {
        let s = scratch.sigma[k];
        if s <= 0.0 {
            continue;
        }
        let g = gain(s);
        if g == 0.0 {
            continue;
        }
        used += 1;
        let scale = g / s;
        let w_k = column(&scratch.w, n, k);
        for c in 0..m {
            axpy(scale * scratch.v[k * m + c], w_k, column_mut(out, n, c));
        }
    }
    used
}

/// Inverts the m × m matrix `g` into `inv` by Gauss–Jordan elimination with
/// partial pivoting (`a` is scratch); returns its determinant (0, and an
/// unspecified `inv`, when singular).
pub(crate) fn invert_symmetric(g: &[f64], m: usize, a: &mut [f64], inv: &mut [f64]) -> f64 {
    a.copy_from_slice(g);
    inv.fill(0.0);
    for i in 0..m {
        inv[i * m + i] = 1.0;
    }
    let mut det = 1.0;
    for col in 0..m {
        let mut pivot = col;
        for r in col + 1..m {
            if a[r * m + col].abs() > a[pivot * m + col].abs() {
                pivot = r;
            }
        }
        if a[pivot * m + col] == 0.0 {
            return 0.0;
        }
        if pivot != col {
            for j in 0..m {
                a.swap(pivot * m + j, col * m + j);
                inv.swap(pivot * m + j, col * m + j);
            }
            det = -det;
        }
        let p = a[col * m + col];
        det *= p;
        for j in 0..m {
            a[col * m + j] /= p;
            inv[col * m + j] /= p;
        }
        for r in 0..m {
            if r != col {
                let f = a[r * m + col];
                if f != 0.0 {
                    for j in 0..m {
                        a[r * m + j] -= f * a[col * m + j];
                        inv[r * m + j] -= f * inv[col * m + j];
                    }
                }
            }
        }
    }
    det
}
