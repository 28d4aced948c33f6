//! Pseudo-inverse strategies for task matrices `C` (m × n, m small).
//!
//! All of them work on `Cᵀ` stored column-major (each column a row of `C`) and
//! write `C⁺` (n × m, column-major) into a caller buffer; none allocates.

use crate::dense::{axpy, column, column_mut, dot};
use crate::error::{PlanningError, check_non_negative, check_positive};
use crate::small_dense::{
    SvdScratch, gram_singular_values, invert_symmetric, jacobi_svd, svd_combine,
};

/// How a task matrix is inverted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InverseMethod {
    /// The listing's `Cᵀ (C Cᵀ)⁻¹` (PseudoInv + Inv2), the zero matrix when
    /// `|det(C Cᵀ)| ≤ det_tol` (the task is dropped, Q-P3).
    Closed {
        /// Determinant threshold (m⁴ for position tasks); the thesis' 1e-9.
        det_tol: f64,
    },
    /// Moore–Penrose inverse by SVD, singular values `≤ max(atol, rtol·σ_max)`
    /// set to zero (Q-P3).
    Svd {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (entry units, m).
        atol: f64,
    },
    /// Damped least squares `Cᵀ (C Cᵀ + λ² I)⁻¹`; gains bounded by `1/(2λ)`.
    Damped {
        /// λ.
        damping: f64,
    },
    /// Variable damping from the smallest singular value:
    /// `λ² = (1 − (σ_min/ε)²) λ_max²` below `ε`, else 0.
    Adaptive {
        /// λ_max.
        max_damping: f64,
        /// ε, the singular value below which damping starts.
        threshold: f64,
    },
}

impl InverseMethod {
    /// The thesis' closed form with its 1e-9 threshold.
    pub const THESIS: InverseMethod = InverseMethod::Closed { det_tol: 1e-9 };

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] naming the bad parameter.
    pub fn validate(&self) -> Result<(), PlanningError> {
        match *self {
            InverseMethod::Closed { det_tol } => check_non_negative("det_tol", det_tol),
            InverseMethod::Svd { rtol, atol } => {
                check_non_negative("svd_rtol", rtol)?;
                check_non_negative("svd_atol", atol)
            }
            InverseMethod::Damped { damping } => check_positive("damping", damping),
            InverseMethod::Adaptive {
                max_damping,
                threshold,
            } => {
                check_positive("damping", max_damping)?;
                check_positive("sigma_threshold", threshold)
            }
        }
    }
}

/// What an inversion found out about the matrix.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InverseReport {
    /// `|det(C Cᵀ)|`, unthresholded (Q-P4).
    pub det: f64,
    /// Smallest singular value of `C`.
    pub sigma_min: f64,
    /// Largest singular value of `C`.
    pub sigma_max: f64,
    /// Numerical rank: singular values above `max(atol, rtol·σ_max)` of the
    /// rank tolerances.
    pub rank: usize,
    /// Damping used (0 for closed and svd).
    pub damping: f64,
    /// `false` when the task was dropped (closed form below its threshold, or
    /// every singular value truncated).
    pub active: bool,
}

/// Scratch buffers for inverting matrices of up to `max_rows` rows and `n`
/// columns.
#[derive(Debug, Clone)]
pub struct InverseScratch {
    max_rows: usize,
    svd: SvdScratch,
    g: Vec<f64>,
    g_inverse: Vec<f64>,
    elimination: Vec<f64>,
}

impl InverseScratch {
    /// Buffers for `m ≤ max_rows` rows and `n` columns.
    pub fn new(n: usize, max_rows: usize) -> InverseScratch {
        InverseScratch {
            max_rows,
            svd: SvdScratch::new(n, max_rows),
            g: vec![0.0; max_rows * max_rows],
            g_inverse: vec![0.0; max_rows * max_rows],
            elimination: vec![0.0; max_rows * max_rows],
        }
    }
}

/// Rank tolerances `(rtol, atol)` used for the reported rank.
pub const DEFAULT_RANK_TOLERANCES: (f64, f64) = (1e-12, 1e-6);

/// Writes `C⁺` (n × m, column-major) into `out` from `Cᵀ` (`c_t`, n × m,
/// column-major).
///
/// # Panics
/// If the buffers do not match `n × m` or `m` exceeds the scratch's rows.
pub fn pseudo_inverse(
    method: InverseMethod,
    c_t: &[f64],
    m: usize,
    rank_tolerances: (f64, f64),
    scratch: &mut InverseScratch,
    out: &mut [f64],
) -> InverseReport {
    let n = scratch.svd.n;
    assert!(
        m <= scratch.max_rows,
        "{m} rows exceed the scratch's {}",
        scratch.max_rows
    );
    assert_eq!(c_t.len(), n * m, "C must be {m} x {n}");
    assert_eq!(out.len(), n * m, "C+ must be {n} x {m}");
    if m == 0 {
        return InverseReport::default();
    }
    if let (InverseMethod::Closed { det_tol }, 2) = (method, m) {
        return closed_two_rows(c_t, n, det_tol, Some(rank_tolerances), out);
    }
    out.fill(0.0);
    // Gram matrix G = C Cᵀ and its determinant (the listing's Inv2 for m = 2).
    let g = &mut scratch.g[..m * m];
    for i in 0..m {
        for j in 0..=i {
            let value = dot(column(c_t, n, i), column(c_t, n, j));
            g[i * m + j] = value;
            g[j * m + i] = value;
        }
    }
    match method {
        InverseMethod::Closed { det_tol } => {
            let (det, sigma_min, sigma_max) = if m <= 2 {
                let (smin, smax) = gram_singular_values(g, m);
                scratch.svd.sigma[0] = smax;
                if m == 2 {
                    scratch.svd.sigma[1] = smin;
                }
                let det = if m == 1 {
                    g[0]
                } else {
                    g[0] * g[3] - g[1] * g[2]
                };
                (det, smin, smax)
            } else {
                let (smin, smax) = jacobi_svd(c_t, m, &mut scratch.svd);
                let det = invert_symmetric(
                    &scratch.g[..m * m],
                    m,
                    &mut scratch.elimination[..m * m],
                    &mut scratch.g_inverse[..m * m],
                );
                (det, smin, smax)
            };
            let mut report = InverseReport {
                det: det.abs(),
                sigma_min,
                sigma_max,
                rank: count_above(
                    &scratch.svd.sigma[..m],
                    rank_cut(sigma_max, rank_tolerances),
                ),
                damping: 0.0,
                active: false,
            };
            if report.det > det_tol {
                let g_inverse = &mut scratch.g_inverse[..m * m];
                let g = &scratch.g;
                if m == 1 {
                    g_inverse[0] = 1.0 / det;
                } else if m == 2 {
                    // Inv2: the adjugate divided element-wise by the determinant.
                    g_inverse[0] = g[3] / det;
                    g_inverse[1] = -g[1] / det;
                    g_inverse[2] = -g[2] / det;
                    g_inverse[3] = g[0] / det;
                }
                // C⁺ = Cᵀ G⁻¹: column k = Σ_j column_j(Cᵀ) G⁻¹[j, k].
                for k in 0..m {
                    let out_k = column_mut(out, n, k);
                    for j in 0..m {
                        axpy(g_inverse[k * m + j], column(c_t, n, j), out_k);
                    }
                }
                report.active = true;
            }
            report
        }
        InverseMethod::Svd { rtol, atol } => {
            let (sigma_min, sigma_max) = jacobi_svd(c_t, m, &mut scratch.svd);
            let cut = atol.max(rtol * sigma_max);
            let used = svd_combine(
                &scratch.svd,
                m,
                out,
                |s| if s > cut { 1.0 / s } else { 0.0 },
            );
            InverseReport {
                det: gram_det(scratch, m),
                sigma_min,
                sigma_max,
                rank: count_above(
                    &scratch.svd.sigma[..m],
                    rank_cut(sigma_max, rank_tolerances),
                ),
                damping: 0.0,
                active: used > 0,
            }
        }
        InverseMethod::Damped { damping } => {
            jacobi_svd(c_t, m, &mut scratch.svd);
            damped(scratch, m, out, damping, rank_tolerances)
        }
        InverseMethod::Adaptive {
            max_damping,
            threshold,
        } => {
            let (sigma_min, _) = jacobi_svd(c_t, m, &mut scratch.svd);
            let damping = if sigma_min < threshold {
                let r = sigma_min / threshold;
                ((1.0 - r * r) * max_damping * max_damping).sqrt()
            } else {
                0.0
            };
            damped(scratch, m, out, damping, rank_tolerances)
        }
    }
}

/// Inv2 on the Gram matrix `G = C Cᵀ = [[g00, g01], [g01, g11]]` of a 2-row
/// `C`: `det G`, and the entries `(G⁻¹)₀₀, (G⁻¹)₀₁, (G⁻¹)₁₁` (the adjugate
/// divided element-wise by the determinant) when `|det G| > det_tol`, else
/// `None` (the listing drops the task).
#[inline]
pub(crate) fn inverse_gram(g00: f64, g01: f64, g11: f64, det_tol: f64) -> (f64, Option<[f64; 3]>) {
    let det = g00 * g11 - g01 * g01;
    let inverse = (det.abs() > det_tol).then(|| [g11 / det, -g01 / det, g00 / det]);
    (det, inverse)
}

/// `C⁺ = Cᵀ G⁻¹` of the rows `c0, c1` of a 2-row `C`, from the entries of
/// [`inverse_gram`], into `out0, out1`; zero for a dropped task.
#[inline]
pub(crate) fn two_row_pseudo_inverse(
    c0: &[f64],
    c1: &[f64],
    inverse: Option<[f64; 3]>,
    out0: &mut [f64],
    out1: &mut [f64],
) {
    if let Some([i00, i01, i11]) = inverse {
        let rows = out0.iter_mut().zip(out1.iter_mut());
        for ((o0, o1), (a, b)) in rows.zip(c0.iter().zip(c1)) {
            *o0 = a * i00 + b * i01;
            *o1 = a * i01 + b * i11;
        }
    } else {
        out0.fill(0.0);
        out1.fill(0.0);
    }
}

/// The listing's PseudoInv + Inv2 for a 2-row matrix, written out. Without
/// rank tolerances the singular values are not computed (NaN, rank 0): three
/// square roots on the critical path of the thesis planner's step.
#[inline]
pub(crate) fn closed_two_rows(
    c_t: &[f64],
    n: usize,
    det_tol: f64,
    rank_tolerances: Option<(f64, f64)>,
    out: &mut [f64],
) -> InverseReport {
    let (c0, c1) = (column(c_t, n, 0), column(c_t, n, 1));
    let (g00, g01, g11) = (dot(c0, c0), dot(c0, c1), dot(c1, c1));
    let (det, inverse) = inverse_gram(g00, g01, g11, det_tol);
    let (sigma_min, sigma_max, rank) = match rank_tolerances {
        Some(tolerances) => {
            let mean = 0.5 * (g00 + g11);
            let half_diff = 0.5 * (g00 - g11);
            let radius = (half_diff * half_diff + g01 * g01).sqrt();
            let (smin, smax) = (
                (mean - radius).max(0.0).sqrt(),
                (mean + radius).max(0.0).sqrt(),
            );
            let cut = rank_cut(smax, tolerances);
            (
                smin,
                smax,
                usize::from(smax > cut) + usize::from(smin > cut),
            )
        }
        None => (f64::NAN, f64::NAN, 0),
    };
    let (out0, out1) = out.split_at_mut(n);
    two_row_pseudo_inverse(c0, c1, inverse, out0, out1);
    InverseReport {
        det: det.abs(),
        sigma_min,
        sigma_max,
        rank,
        damping: 0.0,
        active: inverse.is_some(),
    }
}

/// The damped inverse from a computed SVD: gains `σ/(σ² + λ²)`.
fn damped(
    scratch: &mut InverseScratch,
    m: usize,
    out: &mut [f64],
    damping: f64,
    rank_tolerances: (f64, f64),
) -> InverseReport {
    let l2 = damping * damping;
    let used = svd_combine(&scratch.svd, m, out, |s| {
        let d = s * s + l2;
        if d > 0.0 { s / d } else { 0.0 }
    });
    let sigma = &scratch.svd.sigma[..m];
    let sigma_max = sigma.iter().copied().fold(0.0, f64::max);
    let sigma_min = sigma.iter().copied().fold(f64::INFINITY, f64::min);
    InverseReport {
        det: gram_det(scratch, m),
        sigma_min,
        sigma_max,
        rank: count_above(sigma, rank_cut(sigma_max, rank_tolerances)),
        damping,
        active: used > 0,
    }
}

fn rank_cut(sigma_max: f64, (rtol, atol): (f64, f64)) -> f64 {
    atol.max(rtol * sigma_max)
}

fn count_above(sigma: &[f64], cut: f64) -> usize {
    sigma.iter().filter(|&&s| s > cut).count()
}

/// `|det(C Cᵀ)|` from the Gram matrix in the scratch (closed forms for m ≤ 2,
/// the product of σ² otherwise).
fn gram_det(scratch: &InverseScratch, m: usize) -> f64 {
    let g = &scratch.g;
    match m {
        1 => g[0].abs(),
        2 => (g[0] * g[3] - g[1] * g[2]).abs(),
        _ => scratch.svd.sigma[..m].iter().map(|s| s * s).product(),
    }
}
