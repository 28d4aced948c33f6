//! One strictly convex QP by the dual active-set method of Goldfarb and
//! Idnani (1983, "A numerically stable dual method for solving strictly
//! convex quadratic programs", Math. Programming 27):
//!
//! `min ½ xᵀ H x + gᵀ x` subject to `E x = f`, `lo ≤ C x ≤ hi` and
//! `x_lo ≤ x ≤ x_hi` (H positive definite; infinite bounds are absent).
//!
//! The method starts at the unconstrained minimum and adds the most violated
//! constraint, one at a time, dropping those whose multipliers would turn
//! negative; every iterate is the minimum over its active set, so the last
//! one is optimal. It keeps `J = L⁻ᵀ Q` and the triangular `R` of the active
//! normals (`Jᵀ N = [R; 0]`) up to date by Givens rotations. A warm start
//! makes the previous active set active first and keeps the result when it
//! satisfies the optimality conditions; otherwise it starts cold.

/// One constraint of a [`QpData`], by where its row lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Constraint {
    /// Equality row `i`.
    Equality(usize),
    /// General row `i` held at its lower bound.
    Lower(usize),
    /// General row `i` held at its upper bound.
    Upper(usize),
    /// Variable `j` held at its lower bound.
    LowerBound(usize),
    /// Variable `j` held at its upper bound.
    UpperBound(usize),
}

impl Constraint {
    fn is_equality(self) -> bool {
        matches!(self, Constraint::Equality(_))
    }
}

/// The data of one QP: `n` variables; `h` column-major `n × n`; `e` and `c`
/// row-major with `n` values a row.
#[derive(Debug, Clone, Copy)]
pub(crate) struct QpData<'a> {
    pub(crate) n: usize,
    pub(crate) h: &'a [f64],
    pub(crate) g: &'a [f64],
    pub(crate) e: &'a [f64],
    pub(crate) f: &'a [f64],
    pub(crate) c: &'a [f64],
    pub(crate) lo: &'a [f64],
    pub(crate) hi: &'a [f64],
    pub(crate) x_lo: &'a [f64],
    pub(crate) x_hi: &'a [f64],
}

impl QpData<'_> {
    fn general_rows(&self) -> usize {
        self.lo.len()
    }

    /// Constraint `k` as `nᵀ x ≥ b` (or `= b`): `b`, and the normal's
    /// dot product with `x`.
    fn evaluate(&self, k: Constraint, x: &[f64]) -> (f64, f64) {
        let n = self.n;
        let dot = |row: &[f64]| dot(row, x);
        match k {
            Constraint::Equality(i) => (self.f[i], dot(&self.e[i * n..(i + 1) * n])),
            Constraint::Lower(i) => (self.lo[i], dot(&self.c[i * n..(i + 1) * n])),
            Constraint::Upper(i) => (-self.hi[i], -dot(&self.c[i * n..(i + 1) * n])),
            Constraint::LowerBound(j) => (self.x_lo[j], x[j]),
            Constraint::UpperBound(j) => (-self.x_hi[j], -x[j]),
        }
    }

    /// How far constraint `k` is from holding (`nᵀ x − b`, negative when
    /// violated).
    fn slack(&self, k: Constraint, x: &[f64]) -> f64 {
        let (b, value) = self.evaluate(k, x);
        value - b
    }

    /// The tolerance of constraint `k` on `nᵀ x − b`.
    fn tolerance(&self, k: Constraint) -> f64 {
        let b = match k {
            Constraint::Equality(i) => self.f[i],
            Constraint::Lower(i) => self.lo[i],
            Constraint::Upper(i) => self.hi[i],
            Constraint::LowerBound(j) => self.x_lo[j],
            Constraint::UpperBound(j) => self.x_hi[j],
        };
        FEASIBILITY * (1.0 + b.abs())
    }
}

/// A constraint counts as violated beyond this (relative to its bound).
const FEASIBILITY: f64 = 1e-10;
/// A new normal is dependent on the active ones when the part of it outside
/// their span is below this fraction of it.
const DEPENDENT: f64 = 1e-9;

/// Why a QP has no solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum QpFailure {
    /// `H` is not positive definite.
    NotConvex,
    /// The constraints cannot all hold.
    Infeasible,
    /// More active-set changes than the budget allows.
    IterationLimit,
}

/// The solver's workspace for up to `capacity` variables.
#[derive(Debug, Clone)]
pub(crate) struct DualQp {
    capacity: usize,
    n: usize,
    /// `L⁻ᵀ` (column-major), kept to restart without refactoring.
    l_inv_t: Vec<f64>,
    /// The unconstrained minimum.
    x0: Vec<f64>,
    j: Vec<f64>,
    r: Vec<f64>,
    x: Vec<f64>,
    /// Multipliers of the active constraints, in `active` order.
    u: Vec<f64>,
    active: Vec<Constraint>,
    d: Vec<f64>,
    z: Vec<f64>,
    step: Vec<f64>,
    /// Active-set changes of the last solve.
    iterations: usize,
    /// Per general row and per variable: which sides are active
    /// ([`ACTIVE_LOWER`], [`ACTIVE_UPPER`]) or left out for the rest of the
    /// solve, violated by rounding only along the active ones
    /// ([`IGNORED_LOWER`], [`IGNORED_UPPER`]).
    row_flags: Vec<u8>,
    bound_flags: Vec<u8>,
    /// The norms of the general rows of the problem being solved.
    row_norms: Vec<f64>,
}

const ACTIVE_LOWER: u8 = 1;
const ACTIVE_UPPER: u8 = 2;
const IGNORED_LOWER: u8 = 4;
const IGNORED_UPPER: u8 = 8;

impl DualQp {
    /// A workspace for up to `capacity` variables and `rows` general rows.
    pub(crate) fn new(capacity: usize, rows: usize) -> DualQp {
        let square = vec![0.0; capacity * capacity];
        DualQp {
            capacity,
            n: 0,
            l_inv_t: square.clone(),
            x0: vec![0.0; capacity],
            j: square.clone(),
            r: square,
            x: vec![0.0; capacity],
            u: Vec::with_capacity(capacity),
            active: Vec::with_capacity(capacity),
            d: vec![0.0; capacity],
            z: vec![0.0; capacity],
            step: vec![0.0; capacity],
            iterations: 0,
            row_flags: vec![0; rows],
            bound_flags: vec![0; capacity],
            row_norms: vec![0.0; rows],
        }
    }

    /// The flag slot and bit of constraint `k` (`None` for an equality).
    fn slot(&mut self, k: Constraint, ignored: bool) -> Option<(&mut u8, u8)> {
        let (flags, index, lower) = match k {
            Constraint::Equality(_) => return None,
            Constraint::Lower(i) => (&mut self.row_flags, i, true),
            Constraint::Upper(i) => (&mut self.row_flags, i, false),
            Constraint::LowerBound(j) => (&mut self.bound_flags, j, true),
            Constraint::UpperBound(j) => (&mut self.bound_flags, j, false),
        };
        let bit = match (lower, ignored) {
            (true, false) => ACTIVE_LOWER,
            (false, false) => ACTIVE_UPPER,
            (true, true) => IGNORED_LOWER,
            (false, true) => IGNORED_UPPER,
        };
        Some((&mut flags[index], bit))
    }

    fn set_flag(&mut self, k: Constraint, ignored: bool, on: bool) {
        if let Some((flag, bit)) = self.slot(k, ignored) {
            if on {
                *flag |= bit;
            } else {
                *flag &= !bit;
            }
        }
    }

    fn is_active(&self, k: Constraint) -> bool {
        match k {
            Constraint::Equality(i) => self.active.contains(&Constraint::Equality(i)),
            Constraint::Lower(i) => self.row_flags[i] & ACTIVE_LOWER != 0,
            Constraint::Upper(i) => self.row_flags[i] & ACTIVE_UPPER != 0,
            Constraint::LowerBound(j) => self.bound_flags[j] & ACTIVE_LOWER != 0,
            Constraint::UpperBound(j) => self.bound_flags[j] & ACTIVE_UPPER != 0,
        }
    }

    /// The solution of the last successful solve.
    pub(crate) fn x(&self) -> &[f64] {
        &self.x[..self.n]
    }

    /// The active constraints at the solution.
    pub(crate) fn active(&self) -> &[Constraint] {
        &self.active
    }

    /// Active-set changes of the last solve (0 for a warm start that held).
    pub(crate) fn iterations(&self) -> usize {
        self.iterations
    }

    /// Solves `data`; with `warm`, first tries that active set (constraints
    /// that no longer exist in `data` are skipped). Returns whether the warm
    /// start held.
    pub(crate) fn solve(
        &mut self,
        data: &QpData<'_>,
        warm: Option<&[Constraint]>,
    ) -> Result<bool, QpFailure> {
        let n = data.n;
        assert!(
            n <= self.capacity,
            "QP of {n} variables in a workspace of {}",
            self.capacity
        );
        self.n = n;
        self.iterations = 0;
        self.factor(data)?;
        if let Some(warm) = warm.filter(|w| !w.is_empty()) {
            self.restart();
            if self.warm_start(data, warm)? {
                return Ok(true);
            }
        }
        self.restart();
        self.add_equalities(data)?;
        self.iterate(data)?;
        Ok(false)
    }

    /// `H = L Lᵀ`, `L⁻ᵀ` and the unconstrained minimum `−H⁻¹ g`.
    fn factor(&mut self, data: &QpData<'_>) -> Result<(), QpFailure> {
        let n = data.n;
        // Cholesky into `j` (lower triangle, column-major).
        let l = &mut self.j;
        for col in 0..n {
            for row in col..n {
                let mut v = data.h[row + col * n];
                for k in 0..col {
                    v -= l[row + k * n] * l[col + k * n];
                }
                if row == col {
                    if !(v > 0.0 && v.is_finite()) {
                        return Err(QpFailure::NotConvex);
                    }
                    l[col + col * n] = v.sqrt();
                } else {
                    l[row + col * n] = v / l[col + col * n];
                }
            }
        }
        // L⁻ᵀ is upper triangular: solve Lᵀ X = I column by column.
        let t = &mut self.l_inv_t;
        t[..n * n].fill(0.0);
        for col in 0..n {
            for row in (0..=col).rev() {
                let mut v = if row == col { 1.0 } else { 0.0 };
                for k in row + 1..=col {
                    v -= l[k + row * n] * t[k + col * n];
                }
                t[row + col * n] = v / l[row + row * n];
            }
        }
        // x0 = −H⁻¹ g = −L⁻ᵀ L⁻¹ g.
        for i in 0..n {
            let mut v = -data.g[i];
            for k in 0..i {
                v -= l[i + k * n] * self.step[k];
            }
            self.step[i] = v / l[i + i * n];
        }
        for i in (0..n).rev() {
            let mut v = self.step[i];
            for k in i + 1..n {
                v -= l[k + i * n] * self.x0[k];
            }
            self.x0[i] = v / l[i + i * n];
        }
        Ok(())
    }

    /// Back to the unconstrained minimum with nothing active.
    fn restart(&mut self) {
        let n = self.n;
        self.j[..n * n].copy_from_slice(&self.l_inv_t[..n * n]);
        self.x[..n].copy_from_slice(&self.x0[..n]);
        self.active.clear();
        self.u.clear();
        self.row_flags.fill(0);
        self.bound_flags.fill(0);
    }

    /// Makes every equality active (each a full step). A dependent equality
    /// that already holds is skipped.
    fn add_equalities(&mut self, data: &QpData<'_>) -> Result<(), QpFailure> {
        for i in 0..data.f.len() {
            let k = Constraint::Equality(i);
            let s = data.slack(k, &self.x);
            let outside = self.directions(data, k);
            if outside <= 0.0 {
                if s.abs() > data.tolerance(k) * 1e3 {
                    return Err(QpFailure::Infeasible);
                }
                continue;
            }
            self.add_with_full_step(k, -s / outside);
        }
        Ok(())
    }

    /// Makes the equalities and then the constraints `warm` active, each a
    /// full step, and keeps the result if it is optimal: every inequality
    /// multiplier non-negative and every constraint satisfied.
    fn warm_start(&mut self, data: &QpData<'_>, warm: &[Constraint]) -> Result<bool, QpFailure> {
        self.add_equalities(data)?;
        let (rows, n) = (data.general_rows(), data.n);
        for &k in warm {
            let exists = match k {
                Constraint::Equality(_) => false,
                Constraint::Lower(i) => i < rows && data.lo[i].is_finite(),
                Constraint::Upper(i) => i < rows && data.hi[i].is_finite(),
                Constraint::LowerBound(j) => j < n && data.x_lo[j].is_finite(),
                Constraint::UpperBound(j) => j < n && data.x_hi[j].is_finite(),
            };
            if !exists || self.is_active(k) {
                continue;
            }
            let s = data.slack(k, &self.x);
            let outside = self.directions(data, k);
            if outside <= 0.0 {
                return Ok(false);
            }
            self.add_with_full_step(k, -s / outside);
        }
        let dual_feasible = self
            .active
            .iter()
            .zip(&self.u)
            .all(|(k, u)| k.is_equality() || *u >= -1e-12 * (1.0 + u.abs()));
        Ok(dual_feasible && self.most_violated(data).is_none())
    }

    /// The inactive inequality violated the most (relative to its normal's
    /// size), if any is violated beyond its tolerance.
    fn most_violated(&self, data: &QpData<'_>) -> Option<(Constraint, f64)> {
        let n = data.n;
        let mut worst: Option<(Constraint, f64)> = None;
        let mut worst_scaled = 0.0;
        let mut consider = |k: Constraint, skip: bool, norm: f64| {
            if skip {
                return;
            }
            let s = data.slack(k, &self.x);
            if s < -data.tolerance(k) {
                let scaled = s / norm;
                if scaled < worst_scaled {
                    worst_scaled = scaled;
                    worst = Some((k, s));
                }
            }
        };
        for i in 0..data.general_rows() {
            let (flags, norm) = (self.row_flags[i], self.row_norms[i]);
            if data.lo[i].is_finite() {
                let skip = flags & (ACTIVE_LOWER | IGNORED_LOWER) != 0;
                consider(Constraint::Lower(i), skip, norm);
            }
            if data.hi[i].is_finite() {
                let skip = flags & (ACTIVE_UPPER | IGNORED_UPPER) != 0;
                consider(Constraint::Upper(i), skip, norm);
            }
        }
        for j in 0..n {
            let flags = self.bound_flags[j];
            if data.x_lo[j].is_finite() {
                consider(
                    Constraint::LowerBound(j),
                    flags & (ACTIVE_LOWER | IGNORED_LOWER) != 0,
                    1.0,
                );
            }
            if data.x_hi[j].is_finite() {
                consider(
                    Constraint::UpperBound(j),
                    flags & (ACTIVE_UPPER | IGNORED_UPPER) != 0,
                    1.0,
                );
            }
        }
        worst
    }

    /// The main loop: add the most violated constraint until none is.
    fn iterate(&mut self, data: &QpData<'_>) -> Result<(), QpFailure> {
        let budget = 10 * (data.n + 2 * data.general_rows() + 2 * data.n) + 20;
        while let Some((p, mut s)) = self.most_violated(data) {
            let mut u_p = 0.0;
            loop {
                self.iterations += 1;
                if self.iterations > budget {
                    return Err(QpFailure::IterationLimit);
                }
                let outside = self.directions(data, p);
                // The largest dual step keeping the active multipliers ≥ 0.
                let q = self.active.len();
                let mut t1 = f64::INFINITY;
                let mut blocking = None;
                for i in 0..q {
                    let r = self.step[i];
                    if !self.active[i].is_equality() && r > 0.0 && self.u[i] / r < t1 {
                        t1 = self.u[i] / r;
                        blocking = Some(i);
                    }
                }
                let t2 = if outside > 0.0 {
                    -s / outside
                } else {
                    f64::INFINITY
                };
                let t = t1.min(t2);
                if t == f64::INFINITY {
                    // Parallel to the active constraints and no multiplier
                    // to trade: infeasible, unless the violation is rounding.
                    if s >= -1e3 * data.tolerance(p) {
                        self.set_flag(p, true, true);
                        break;
                    }
                    return Err(QpFailure::Infeasible);
                }
                if t2 == f64::INFINITY {
                    // Only the multipliers move; drop the blocking constraint.
                    self.take_step(0.0, t);
                    u_p += t;
                    if let Some(l) = blocking {
                        self.drop_active(l);
                    }
                    continue;
                }
                self.take_step(t, t);
                u_p += t;
                if t2 <= t1 {
                    self.add(p);
                    *self.u.last_mut().expect("just added") = u_p;
                    break;
                }
                if let Some(l) = blocking {
                    self.drop_active(l);
                }
                s = data.slack(p, &self.x);
            }
        }
        Ok(())
    }

    /// For constraint `k` with normal `v`: `d = Jᵀ v`, the primal direction
    /// `z = J₂ d₂` (into `z`) and the dual direction `r = R⁻¹ d₁` (into
    /// `step`). Returns `‖d₂‖² = zᵀ v`, or 0 when `v` is dependent on the
    /// active normals.
    fn directions(&mut self, data: &QpData<'_>, k: Constraint) -> f64 {
        let n = self.n;
        let q = self.active.len();
        let (j, d) = (&self.j, &mut self.d);
        let row_dot = |row: &[f64], sign: f64, d: &mut [f64]| {
            for (i, di) in d.iter_mut().enumerate().take(n) {
                let col = &j[i * n..(i + 1) * n];
                *di = sign * dot(col, row);
            }
        };
        match k {
            Constraint::Equality(i) => row_dot(&data.e[i * n..(i + 1) * n], 1.0, d),
            Constraint::Lower(i) => row_dot(&data.c[i * n..(i + 1) * n], 1.0, d),
            Constraint::Upper(i) => row_dot(&data.c[i * n..(i + 1) * n], -1.0, d),
            Constraint::LowerBound(b) | Constraint::UpperBound(b) => {
                let sign = if matches!(k, Constraint::LowerBound(_)) {
                    1.0
                } else {
                    -1.0
                };
                for (i, di) in d.iter_mut().enumerate().take(n) {
                    *di = sign * j[b + i * n];
                }
            }
        }
        let total: f64 = d[..n].iter().map(|v| v * v).sum();
        let outside: f64 = d[q..n].iter().map(|v| v * v).sum();
        // z = Σ_{i ≥ q} J_i d_i.
        self.z[..n].fill(0.0);
        for i in q..n {
            let di = d[i];
            if di != 0.0 {
                for (zr, jr) in self.z[..n].iter_mut().zip(&j[i * n..(i + 1) * n]) {
                    *zr += jr * di;
                }
            }
        }
        // r = R⁻¹ d₁ (R upper triangular, column-major, q × q).
        for i in (0..q).rev() {
            let mut v = d[i];
            for c in i + 1..q {
                v -= self.r[i + c * n] * self.step[c];
            }
            self.step[i] = v / self.r[i + i * n];
        }
        if outside <= DEPENDENT * DEPENDENT * total {
            0.0
        } else {
            outside
        }
    }

    /// Steps the whole way onto `k` (`t = −s / zᵀv`) and makes it active
    /// with multiplier `t`: the minimum over the enlarged active set.
    fn add_with_full_step(&mut self, k: Constraint, t: f64) {
        self.take_step(t, t);
        self.add(k);
        *self.u.last_mut().expect("just added") = t;
    }

    /// `x += t_primal z` and the active multipliers `u −= t_dual r`.
    fn take_step(&mut self, t_primal: f64, t_dual: f64) {
        let n = self.n;
        if t_primal != 0.0 {
            for (x, z) in self.x[..n].iter_mut().zip(&self.z[..n]) {
                *x += t_primal * z;
            }
        }
        for (u, r) in self.u.iter_mut().zip(&self.step) {
            *u -= t_dual * r;
        }
    }

    /// Makes `k` active: rotates `d` (from [`Self::directions`]) to zero
    /// below position `q`, rotating the columns of `J` alike, and appends it
    /// as `R`'s new column. Its multiplier starts at 0.
    fn add(&mut self, k: Constraint) {
        let n = self.n;
        let q = self.active.len();
        for i in (q + 1..n).rev() {
            let (a, b) = (self.d[i - 1], self.d[i]);
            if b == 0.0 {
                continue;
            }
            let h = a.hypot(b);
            let (c, s) = (a / h, b / h);
            self.d[i - 1] = h;
            self.d[i] = 0.0;
            rotate_columns(&mut self.j, n, i - 1, i, c, s);
        }
        for i in 0..=q {
            self.r[i + q * n] = self.d[i];
        }
        self.active.push(k);
        self.u.push(0.0);
        self.set_flag(k, false, true);
    }

    /// Drops the active constraint at position `l`: removes `R`'s column and
    /// restores its triangle by rotations, applied to `J`'s columns too.
    fn drop_active(&mut self, l: usize) {
        let n = self.n;
        let q = self.active.len();
        for c in l..q - 1 {
            for i in 0..=c + 1 {
                self.r[i + c * n] = self.r[i + (c + 1) * n];
            }
        }
        for c in l..q - 1 {
            let (a, b) = (self.r[c + c * n], self.r[c + 1 + c * n]);
            if b == 0.0 {
                continue;
            }
            let h = a.hypot(b);
            let (cos, sin) = (a / h, b / h);
            for col in c..q - 1 {
                let (top, bottom) = (self.r[c + col * n], self.r[c + 1 + col * n]);
                self.r[c + col * n] = cos * top + sin * bottom;
                self.r[c + 1 + col * n] = -sin * top + cos * bottom;
            }
            self.r[c + 1 + c * n] = 0.0;
            rotate_columns(&mut self.j, n, c, c + 1, cos, sin);
        }
        let k = self.active.remove(l);
        self.set_flag(k, false, false);
        self.u.remove(l);
    }
}

/// `aᵀ b` over the shorter of the two: a plain sum for an arm's few
/// coordinates, four running sums (which let the compiler use vector
/// registers) for longer rows.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let len = a.len().min(b.len());
    let (a, b) = (&a[..len], &b[..len]);
    if len < 16 {
        return a.iter().zip(b).map(|(x, y)| x * y).sum();
    }
    let mut sums = [0.0; 4];
    let (chunks_a, chunks_b) = (a.chunks_exact(4), b.chunks_exact(4));
    let (rest_a, rest_b) = (chunks_a.remainder(), chunks_b.remainder());
    for (x, y) in chunks_a.zip(chunks_b) {
        for k in 0..4 {
            sums[k] += x[k] * y[k];
        }
    }
    let mut total = (sums[0] + sums[2]) + (sums[1] + sums[3]);
    for (x, y) in rest_a.iter().zip(rest_b) {
        total += x * y;
    }
    total
}

/// Columns `a`, `b` of the column-major `n × n` matrix `m` become
/// `c·m_a + s·m_b` and `−s·m_a + c·m_b`.
fn rotate_columns(m: &mut [f64], n: usize, a: usize, b: usize, c: f64, s: f64) {
    for row in 0..n {
        let (x, y) = (m[row + a * n], m[row + b * n]);
        m[row + a * n] = c * x + s * y;
        m[row + b * n] = -s * x + c * y;
    }
}
