//! The two-row, closed-form task-priority resolution from the tasks' Gram
//! matrix: the thesis planner's case (up to three levels of 2-row tasks, at
//! most [`LANES`] coordinates, the listing's closed inverse).
//!
//! Every row the recursion makes (`C_i`, `C_i⁺`, the rate) is a combination
//! of the task rows `J_k`. So the whole resolution can run on the 2×2 blocks
//! `G_ij = J_i J_jᵀ` of the Gram matrix, and only two kinds of operations
//! touch n-vectors: the dots that form `G` (before anything else, all
//! independent of each other) and, at the end, `q̇ = Σ_k J_kᵀ z_k`. That is
//! 21 dots and 6 row updates for the thesis' three levels, against about 60
//! n-vector operations when the rows are projected one by one.
//!
//! - `eq` update (eq. 2.30): the rows `C_i` are mutually orthogonal, so the
//!   recursion is the block `LDLᵀ` factorisation of `G` in priority order:
//!   `E_ij = J_i C_jᵀ = G_ij − Σ_{k<j} E_ik L_jkᵀ`, `L_ij = E_ij W_j`,
//!   `D_i = C_i C_iᵀ = G_ii − Σ_{j<i} L_ij E_ijᵀ`, with `W_j = D_j⁻¹`
//!   (zero for a dropped level, which then projects nothing out).
//!   `v_i = ṗ_i − Σ_{j<i} E_ij w_j`, `w_i = W_i v_i`, and
//!   `q̇ = Σ_j C_jᵀ w_j = Σ_k J_kᵀ z_k` with `z = L⁻ᵀ w`.
//! - `code` update (the listing's RemMat): the factors `I − J_j⁺ J_j` do not
//!   commute, so `C_i = J_i Π_{j<i}(I − J_jᵀ V_j J_j)` (`V_j = G_jj⁻¹`) is
//!   followed factor by factor on the coefficients of `C_i` over the `J_k`.
//!
//! The results equal those of the explicit projections up to rounding, not
//! bit for bit. Forming `C_i C_iᵀ` from `G` loses accuracy when the
//! projections cancel most of a row (its error is relative to `|J_i|²`, not
//! to `|C_i|²`), so [`solve`] declines a case where a level that stays
//! active keeps less than [`KEPT`] of a row's squared norm; the caller then
//! projects the rows explicitly (with the second projection of "twice is
//! enough"). A level whose `det` lies six orders below the drop threshold
//! is dropped by both ways alike, and is not declined.

use crate::NullSpaceUpdate;
use crate::dense::{LANES, axpy, dot};

/// The levels of the Gram path: the thesis planner's three tasks. Fewer
/// levels are padded with empty ones (zero rows, dropped, adding nothing),
/// which leaves the results of the others bit for bit as they are.
pub(crate) const LEVELS: usize = 3;

/// The smallest share of a row's squared norm that a projection may leave
/// in a level that stays active (a row shrunk by at most 10×). The error of
/// `C_i C_iᵀ` is then at most about 100 times that of the explicit
/// projections; measured on random tasks, `q̇` agrees with them to `2e-14`
/// times the levels' condition `(σ_max/σ_min)²`.
const KEPT: f64 = 1e-2;

/// A level whose `|det|` is below `det_tol` times this is dropped whichever
/// way it is computed: the `det` from `G` errs by about `1e-16·|J_i|⁴`.
const SURELY_DROPPED: f64 = 1e-6;

/// A 2×2 block.
type Block = [[f64; 2]; 2];

/// Two rows of one kernel block.
pub(crate) type Rows = [[f64; LANES]; 2];

/// What [`solve`] found: `q̇` (zero beyond the coordinates, as the rows)
/// and each level's `det(C_i C_iᵀ)` and whether it stayed active.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Solution {
    pub qdot: [f64; LANES],
    pub det: [f64; LEVELS],
    pub active: [bool; LEVELS],
}

const ZERO: Block = [[0.0; 2]; 2];

/// `a + b`.
#[inline]
fn add(a: &Block, b: &Block) -> Block {
    [
        [a[0][0] + b[0][0], a[0][1] + b[0][1]],
        [a[1][0] + b[1][0], a[1][1] + b[1][1]],
    ]
}

/// `a − b`.
#[inline]
fn sub(a: &Block, b: &Block) -> Block {
    [
        [a[0][0] - b[0][0], a[0][1] - b[0][1]],
        [a[1][0] - b[1][0], a[1][1] - b[1][1]],
    ]
}

/// `a b`.
#[inline]
fn mul(a: &Block, b: &Block) -> Block {
    [
        [
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
        ],
        [
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        ],
    ]
}

/// `a bᵀ` (the same products in the same order as writing it out).
#[inline]
fn mul_t(a: &Block, b: &Block) -> Block {
    mul(a, &transpose(b))
}

/// `aᵀ`.
#[inline]
fn transpose(a: &Block) -> Block {
    [[a[0][0], a[1][0]], [a[0][1], a[1][1]]]
}

/// `a s` for the symmetric `s = [[s00, s01], [s01, s11]]`; zero for `None`.
#[inline]
fn mul_symmetric(a: &Block, s: Option<[f64; 3]>) -> Block {
    match s {
        Some([s00, s01, s11]) => [
            [a[0][0] * s00 + a[0][1] * s01, a[0][0] * s01 + a[0][1] * s11],
            [a[1][0] * s00 + a[1][1] * s01, a[1][0] * s01 + a[1][1] * s11],
        ],
        None => ZERO,
    }
}

/// `a v`.
#[inline]
fn apply(a: &Block, v: [f64; 2]) -> [f64; 2] {
    [
        a[0][0] * v[0] + a[0][1] * v[1],
        a[1][0] * v[0] + a[1][1] * v[1],
    ]
}

/// `aᵀ v`.
#[inline]
fn apply_t(a: &Block, v: [f64; 2]) -> [f64; 2] {
    [
        a[0][0] * v[0] + a[1][0] * v[1],
        a[0][1] * v[0] + a[1][1] * v[1],
    ]
}

/// `s v` for the symmetric `s`; zero for `None`.
#[inline]
fn apply_symmetric(s: Option<[f64; 3]>, v: [f64; 2]) -> [f64; 2] {
    match s {
        Some([s00, s01, s11]) => [s00 * v[0] + s01 * v[1], s01 * v[0] + s11 * v[1]],
        None => [0.0; 2],
    }
}

/// The listing's Inv2 of the symmetric block `d` (its upper triangle):
/// `(det, (i00, i01, i11))`, the inverse `None` when `|det| ≤ det_tol`.
#[inline]
fn invert(d: &Block, det_tol: f64) -> (f64, Option<[f64; 3]>) {
    crate::pseudo_inverse::inverse_gram(d[0][0], d[0][1], d[1][1], det_tol)
}

/// `G_ij = J_i J_jᵀ` of the rows `a = J_i`, `b = J_j`.
#[inline]
fn gram(a: &Rows, b: &Rows) -> Block {
    [
        [dot(&a[0], &b[0]), dot(&a[0], &b[1])],
        [dot(&a[1], &b[0]), dot(&a[1], &b[1])],
    ]
}

/// `G_ii = J_i J_iᵀ` (symmetric: three dots).
#[inline]
fn gram_own(a: &Rows) -> Block {
    let g01 = dot(&a[0], &a[1]);
    [[dot(&a[0], &a[0]), g01], [g01, dot(&a[1], &a[1])]]
}

/// `v − a w`.
#[inline]
fn minus_apply(v: [f64; 2], a: &Block, w: [f64; 2]) -> [f64; 2] {
    let t = apply(a, w);
    [v[0] - t[0], v[1] - t[1]]
}

/// `v − aᵀ w`.
#[inline]
fn minus_apply_t(v: [f64; 2], a: &Block, w: [f64; 2]) -> [f64; 2] {
    let t = apply_t(a, w);
    [v[0] - t[0], v[1] - t[1]]
}

/// Whether a level's `D_i` is trusted: it keeps at least [`KEPT`] of each
/// row's squared norm, or it is surely dropped.
#[inline]
fn trusted(d: &Block, g_ii: &Block, det: f64, det_tol: f64) -> bool {
    let kept = |r: usize| d[r][r] >= KEPT * g_ii[r][r];
    (kept(0) && kept(1)) || det.abs() <= SURELY_DROPPED * det_tol
}

/// Resolves the three 2-row levels `rows` (level `i`'s rows `J_i`, its
/// rates `rates[i]`) with the closed inverse (`|det| ≤ det_tol` drops a
/// level). `None` when the Gram form would be inaccurate: the caller
/// projects the rows explicitly instead.
#[allow(clippy::inline_always)] // the blocks stay in registers only when inlined
#[inline(always)]
pub(crate) fn solve(
    rows: &[Rows; LEVELS],
    rates: &[[f64; 2]; LEVELS],
    update: NullSpaceUpdate,
    det_tol: f64,
) -> Option<Solution> {
    let [j0, j1, j2] = rows;
    let [p0, p1, p2] = *rates;
    let (g00, g11, g22) = (gram_own(j0), gram_own(j1), gram_own(j2));
    let (g10, g20, g21) = (gram(j1, j0), gram(j2, j0), gram(j2, j1));
    let (g01, g02, g12) = (transpose(&g10), transpose(&g20), transpose(&g21));
    // q̇ = Σ_k J_kᵀ y_k, and each level's (det, inverse).
    let (y, levels) = match update {
        NullSpaceUpdate::Eq => {
            // Level 0: C_0 = J_0.
            let (det0, w0_inv) = invert(&g00, det_tol);
            let w0 = apply_symmetric(w0_inv, p0);
            // Level 1: E_10 = J_1 C_0ᵀ = G_10, L_10 = E_10 W_0.
            let l10 = mul_symmetric(&g10, w0_inv);
            let d1 = sub(&g11, &mul_t(&l10, &g10));
            let (det1, w1_inv) = invert(&d1, det_tol);
            if !trusted(&d1, &g11, det1, det_tol) {
                return None;
            }
            let w1 = apply_symmetric(w1_inv, minus_apply(p1, &g10, w0));
            // Level 2: E_20 = G_20, E_21 = G_21 − E_20 L_10ᵀ.
            let l20 = mul_symmetric(&g20, w0_inv);
            let e21 = sub(&g21, &mul_t(&g20, &l10));
            let l21 = mul_symmetric(&e21, w1_inv);
            let d2 = sub(&sub(&g22, &mul_t(&l20, &g20)), &mul_t(&l21, &e21));
            let (det2, w2_inv) = invert(&d2, det_tol);
            if !trusted(&d2, &g22, det2, det_tol) {
                return None;
            }
            let v2 = minus_apply(minus_apply(p2, &g20, w0), &e21, w1);
            let w2 = apply_symmetric(w2_inv, v2);
            // z = L⁻ᵀ w.
            let z2 = w2;
            let z1 = minus_apply_t(w1, &l21, z2);
            let z0 = minus_apply_t(minus_apply_t(w0, &l10, z1), &l20, z2);
            (
                [z0, z1, z2],
                [(det0, w0_inv), (det1, w1_inv), (det2, w2_inv)],
            )
        }
        NullSpaceUpdate::Code => {
            // Level 0: C_0 = J_0, so its inverse is also V_0 = (J_0 J_0ᵀ)⁻¹,
            // the basis inverse of the later levels.
            let (det0, w0_inv) = invert(&g00, det_tol);
            let (v0_inv, v1_inv) = (w0_inv, invert(&g11, det_tol).1);
            let y0 = apply_symmetric(w0_inv, p0);
            // Level 1: C_1 = J_1 + a_10 J_0.
            let a10 = neg(&mul_symmetric(&g10, v0_inv));
            let cross = mul(&a10, &g01);
            let d1 = add(
                &add(&add(&g11, &cross), &transpose(&cross)),
                &mul_t(&mul(&a10, &g00), &a10),
            );
            let (det1, w1_inv) = invert(&d1, det_tol);
            if !trusted(&d1, &g11, det1, det_tol) {
                return None;
            }
            let w1 = apply_symmetric(w1_inv, minus_apply(p1, &g10, y0));
            let y0 = plus(y0, apply_t(&a10, w1));
            let y1 = w1;
            // Level 2: C_2 = J_2 + a_20 J_0 + a_21 J_1, factor by factor.
            let a20 = neg(&mul_symmetric(&g20, v0_inv));
            let s21 = add(&g21, &mul(&a20, &g01));
            let a21 = neg(&mul_symmetric(&s21, v1_inv));
            let (c0, c1) = (mul(&a20, &g02), mul(&a21, &g12));
            let quadratic = add(
                &add(
                    &mul_t(&mul(&a20, &g00), &a20),
                    &mul_t(&mul(&a20, &g01), &a21),
                ),
                &add(
                    &mul_t(&mul(&a21, &g10), &a20),
                    &mul_t(&mul(&a21, &g11), &a21),
                ),
            );
            let d2 = add(
                &add(
                    &add(&add(&g22, &c0), &transpose(&c0)),
                    &add(&c1, &transpose(&c1)),
                ),
                &quadratic,
            );
            let (det2, w2_inv) = invert(&d2, det_tol);
            if !trusted(&d2, &g22, det2, det_tol) {
                return None;
            }
            let v2 = minus_apply(minus_apply(p2, &g20, y0), &g21, y1);
            let w2 = apply_symmetric(w2_inv, v2);
            (
                [plus(y0, apply_t(&a20, w2)), plus(y1, apply_t(&a21, w2)), w2],
                [(det0, w0_inv), (det1, w1_inv), (det2, w2_inv)],
            )
        }
    };
    let mut qdot = [0.0; LANES];
    for (rows_k, y_k) in rows.iter().zip(&y) {
        axpy(y_k[0], &rows_k[0], &mut qdot);
        axpy(y_k[1], &rows_k[1], &mut qdot);
    }
    Some(Solution {
        qdot,
        det: levels.map(|(det, _)| det),
        active: levels.map(|(_, inverse)| inverse.is_some()),
    })
}

/// `−a`.
#[inline]
fn neg(a: &Block) -> Block {
    [[-a[0][0], -a[0][1]], [-a[1][0], -a[1][1]]]
}

/// `v + w`.
#[inline]
fn plus(v: [f64; 2], w: [f64; 2]) -> [f64; 2] {
    [v[0] + w[0], v[1] + w[1]]
}
