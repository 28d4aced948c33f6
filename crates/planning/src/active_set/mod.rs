//! Strict priorities with equalities and inequalities at every level,
//! solved as a sequence of small dense QPs by a warm-started dual
//! active-set method (no allocation after construction).

mod dual_qp;

use nalgebra::DMatrix;

use crate::error::PlanningError;
pub(crate) use dual_qp::{Constraint, DualQp, QpData, QpFailure};

/// A row counts as relaxed when it needs more than this.
const RELAXED: f64 = 1e-7;
/// The damping of `x` in a relaxation, as a share of the levels' damping:
/// small, so that a row that can hold is not violated to save `‖x‖²`.
const RELAXATION_DAMPING: f64 = 1e-4;
/// A relaxed row's bounds are widened by this much more (relative), so
/// that the levels after it are not held on a knife's edge.
const RELAXATION_MARGIN: f64 = 1e-8;

/// The rows of one priority level.
///
/// Equality rows `A x ≈ b` are met in the least-squares sense. Inequality
/// rows `lo ≤ C x ≤ hi` (an infinite bound is absent) hold whenever they
/// can hold together with the levels above; when they cannot, they are
/// violated as little as possible (least squares) and reported. Within a
/// level the inequalities come first: the equalities are met as well as
/// the level's inequalities allow.
#[derive(Debug, Clone, Copy, Default)]
pub struct HqpLevel<'a> {
    /// `A` (rows × n) and `b`.
    pub equalities: Option<(&'a DMatrix<f64>, &'a [f64])>,
    /// `C` (rows × n), `lo` and `hi`.
    pub inequalities: Option<(&'a DMatrix<f64>, &'a [f64], &'a [f64])>,
}

impl<'a> HqpLevel<'a> {
    /// A level of equality rows `A x ≈ b`.
    pub fn equalities(a: &'a DMatrix<f64>, b: &'a [f64]) -> HqpLevel<'a> {
        HqpLevel {
            equalities: Some((a, b)),
            inequalities: None,
        }
    }

    /// A level of inequality rows `lo ≤ C x ≤ hi`.
    pub fn inequalities(c: &'a DMatrix<f64>, lo: &'a [f64], hi: &'a [f64]) -> HqpLevel<'a> {
        HqpLevel {
            equalities: None,
            inequalities: Some((c, lo, hi)),
        }
    }

    /// The same level with inequality rows `lo ≤ C x ≤ hi` too.
    #[must_use]
    pub fn with_inequalities(
        self,
        c: &'a DMatrix<f64>,
        lo: &'a [f64],
        hi: &'a [f64],
    ) -> HqpLevel<'a> {
        HqpLevel {
            inequalities: Some((c, lo, hi)),
            ..self
        }
    }

    fn shape(&self) -> (usize, usize) {
        (
            self.equalities.map_or(0, |(a, _)| a.nrows()),
            self.inequalities.map_or(0, |(c, _, _)| c.nrows()),
        )
    }
}

/// Settings of [`HierarchicalQp`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HqpSettings {
    /// `λ > 0`: every level minimises `½‖A x − b‖² + ½ λ‖x‖²`, which makes
    /// each QP strictly convex and picks the smallest `x` where a level
    /// leaves freedom.
    pub damping: f64,
    /// After the last level, one more QP for the smallest `‖x‖` that keeps
    /// every level's result.
    pub minimum_norm: bool,
    /// Start each level's QP from the active set of the previous solve
    /// (the same answer; fewer active-set changes in a control loop).
    pub warm_start: bool,
}

impl Default for HqpSettings {
    fn default() -> HqpSettings {
        HqpSettings {
            damping: 1e-6,
            minimum_norm: false,
            warm_start: true,
        }
    }
}

/// How one level ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HqpLevelReport {
    /// `‖A x − b‖` at the level's solution (0 for a level without
    /// equalities).
    pub residual: f64,
    /// The level's optimal value `½‖A x − b‖² + ½ λ‖x‖²` at its own
    /// solution (0 for a level without equalities).
    pub objective: f64,
    /// Active-set changes of its QP (0 when the warm start held).
    pub iterations: usize,
    /// Inequality rows and bounds active at its solution.
    pub active: usize,
    /// Whether the previous active set was optimal as it stood.
    pub warm_start_held: bool,
}

/// An inequality row (or a variable's bounds) that could not hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HqpRelaxation {
    /// The level of the row (`usize::MAX` for a variable's bounds).
    pub level: usize,
    /// The row within its level (or the variable).
    pub row: usize,
    /// How far it is violated.
    pub amount: f64,
}

/// What the last [`HierarchicalQp::solve`] did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HqpReport {
    /// One per level.
    pub levels: Vec<HqpLevelReport>,
    /// The inequality rows (and bounds) relaxed, in priority order.
    pub relaxed: Vec<HqpRelaxation>,
}

/// A strict hierarchy of levels with equalities and inequalities, and
/// simple bounds `x_lo ≤ x ≤ x_hi` above every level.
///
/// Level `k` minimises `½‖A_k x − b_k‖² + ½ λ‖x‖²` subject to its own
/// inequality rows, the bounds, the inequality rows of the levels above (as
/// they were held or relaxed) and `A_j x = A_j x*` for every level `j`
/// above (what they achieved stays achieved). Each is a small dense QP
/// solved by the dual active-set method of Goldfarb and Idnani, started
/// from the previous solve's active set; rows that cannot hold are
/// relaxed by the least-squares violation and reported. Bounds that cross
/// (`x_lo > x_hi`) are met halfway and reported.
///
/// Made once for the levels' shapes; [`HierarchicalQp::solve`] allocates
/// nothing.
///
/// # Examples
/// ```
/// use manip_planning::{HierarchicalQp, HqpLevel, HqpSettings};
/// use nalgebra::DMatrix;
/// // Two coordinates: first keep x0 + x1 ≤ 1, then reach x = (1, 1).
/// let c = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
/// let a = DMatrix::identity(2, 2);
/// let levels = [
///     HqpLevel::inequalities(&c, &[f64::NEG_INFINITY], &[1.0]),
///     HqpLevel::equalities(&a, &[1.0, 1.0]),
/// ];
/// let mut hqp = HierarchicalQp::new(2, &[(0, 1), (2, 0)], HqpSettings::default())?;
/// let x = hqp.solve(&levels, None)?;
/// assert!((x[0] - 0.5).abs() < 1e-6 && (x[1] - 0.5).abs() < 1e-6);
/// # Ok::<(), manip_planning::PlanningError>(())
/// ```
#[derive(Debug, Clone)]
pub struct HierarchicalQp {
    n: usize,
    /// (equality rows, inequality rows) per level.
    shapes: Vec<(usize, usize)>,
    eq_offset: Vec<usize>,
    ineq_offset: Vec<usize>,
    settings: HqpSettings,
    /// Every level's equality rows (row-major) and, once the level is
    /// solved, `A x*` as their targets.
    e: Vec<f64>,
    f: Vec<f64>,
    /// Every level's inequality rows (row-major) and bounds, relaxed where
    /// they could not hold.
    c: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    relaxed_levels: Vec<bool>,
    x_lo: Vec<f64>,
    x_hi: Vec<f64>,
    h: Vec<f64>,
    g: Vec<f64>,
    /// `λ I`, for feasibility checks.
    damping_h: Vec<f64>,
    zeros: Vec<f64>,
    dual: DualQp,
    relaxation: Relaxation,
    /// The active inequalities and bounds of each level's last QP (and of
    /// the minimum-norm QP after them).
    warm: Vec<Vec<Constraint>>,
    /// The stage solved last in the current solve.
    previous_stage: Option<usize>,
    x: Vec<f64>,
    report: HqpReport,
}

/// The least-violation QP of one level's inequality rows, over `[x, w]`.
#[derive(Debug, Clone)]
struct Relaxation {
    dual: DualQp,
    h: Vec<f64>,
    g: Vec<f64>,
    e: Vec<f64>,
    c: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    x_lo: Vec<f64>,
    x_hi: Vec<f64>,
}

fn shape_error(what: &'static str, expected: usize, got: usize) -> PlanningError {
    PlanningError::WrongLength {
        what,
        expected,
        got,
    }
}

fn failure(level: usize, failure: QpFailure) -> PlanningError {
    let message = match failure {
        QpFailure::NotConvex => "the level's QP is not strictly convex",
        QpFailure::Infeasible => "the constraints cannot hold (numerically)",
        QpFailure::IterationLimit => "too many active-set changes",
    };
    PlanningError::Solver {
        level,
        message: message.to_owned(),
    }
}

impl HierarchicalQp {
    /// A solver for `n` variables and levels of `(equality rows, inequality
    /// rows)`, highest priority first.
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] for no variables, no levels, or a
    /// damping that is not finite and positive.
    pub fn new(
        n: usize,
        shapes: &[(usize, usize)],
        settings: HqpSettings,
    ) -> Result<HierarchicalQp, PlanningError> {
        crate::error::check_positive("damping", settings.damping)?;
        if n == 0 || shapes.is_empty() {
            return Err(PlanningError::InvalidSetting {
                name: "levels",
                value: shapes.len() as f64,
                reason: "need at least one variable and one level",
            });
        }
        let mut eq_offset = vec![0];
        let mut ineq_offset = vec![0];
        for &(me, mi) in shapes {
            eq_offset.push(eq_offset.last().copied().unwrap_or(0) + me);
            ineq_offset.push(ineq_offset.last().copied().unwrap_or(0) + mi);
        }
        let (total_eq, total_ineq) = (eq_offset[shapes.len()], ineq_offset[shapes.len()]);
        let widest = shapes.iter().map(|s| s.1).max().unwrap_or(0);
        let wide = n + widest;
        let mut damping_h = vec![0.0; n * n];
        for i in 0..n {
            damping_h[i + i * n] = settings.damping;
        }
        Ok(HierarchicalQp {
            n,
            shapes: shapes.to_vec(),
            eq_offset,
            ineq_offset,
            settings,
            e: vec![0.0; total_eq * n],
            f: vec![0.0; total_eq],
            c: vec![0.0; total_ineq * n],
            lo: vec![0.0; total_ineq],
            hi: vec![0.0; total_ineq],
            relaxed_levels: vec![false; shapes.len()],
            x_lo: vec![f64::NEG_INFINITY; n],
            x_hi: vec![f64::INFINITY; n],
            h: vec![0.0; n * n],
            g: vec![0.0; n],
            damping_h,
            zeros: vec![0.0; n],
            dual: DualQp::new(n, total_ineq),
            relaxation: Relaxation {
                dual: DualQp::new(wide, total_ineq + widest),
                h: vec![0.0; wide * wide],
                g: vec![0.0; wide],
                e: vec![0.0; total_eq * wide],
                c: vec![0.0; (total_ineq + widest) * wide],
                lo: vec![0.0; total_ineq + widest],
                hi: vec![0.0; total_ineq + widest],
                x_lo: vec![0.0; wide],
                x_hi: vec![0.0; wide],
            },
            warm: (0..=shapes.len())
                .map(|_| Vec::with_capacity(2 * n))
                .collect(),
            previous_stage: None,
            x: vec![0.0; n],
            report: HqpReport {
                levels: Vec::with_capacity(shapes.len()),
                relaxed: Vec::with_capacity(total_ineq + n),
            },
        })
    }

    /// The report of the last solve.
    pub fn report(&self) -> &HqpReport {
        &self.report
    }

    /// The settings.
    pub fn settings(&self) -> &HqpSettings {
        &self.settings
    }

    /// Forgets the active sets of the previous solve: the next solve starts
    /// cold.
    pub fn reset_warm_start(&mut self) {
        for w in &mut self.warm {
            w.clear();
        }
    }

    /// Solves the hierarchy under the bounds `(x_lo, x_hi)` (infinite
    /// entries are absent; `None`: no bounds); returns `x`.
    ///
    /// # Errors
    /// [`PlanningError::WrongLength`] for levels or bounds of another shape
    /// than at construction, [`PlanningError::NotFinite`] for a non-finite
    /// row or target (or a NaN bound), [`PlanningError::Solver`] when a
    /// level's QP fails numerically.
    pub fn solve(
        &mut self,
        levels: &[HqpLevel<'_>],
        bounds: Option<(&[f64], &[f64])>,
    ) -> Result<&[f64], PlanningError> {
        if levels.len() != self.shapes.len() {
            return Err(shape_error("HQP levels", self.shapes.len(), levels.len()));
        }
        self.solve_by(|k| levels[k], bounds)
    }

    /// [`HierarchicalQp::solve`] with level `k` given by `level(k)`, for a
    /// caller that builds the levels from its own buffers without a slice.
    pub(crate) fn solve_by<'a>(
        &mut self,
        level: impl Fn(usize) -> HqpLevel<'a>,
        bounds: Option<(&[f64], &[f64])>,
    ) -> Result<&[f64], PlanningError> {
        self.load(&level, bounds)?;
        let count = self.shapes.len();
        let mut unchecked = 0;
        for k in 0..count {
            let (me, _) = self.shapes[k];
            if me == 0 && k + 1 < count {
                // Held (or relaxed) by the next level's QP.
                continue;
            }
            self.objective(level(k).equalities);
            let (iterations, held) = self.stage(k, unchecked)?;
            self.x.copy_from_slice(self.dual.x());
            for skipped in unchecked..k {
                self.push_level_report(skipped, 0.0, 0, false);
            }
            let residual = self.fix_level(k, level(k).equalities);
            self.push_level_report(k, residual, iterations, held);
            unchecked = k + 1;
        }
        if self.settings.minimum_norm {
            self.h.fill(0.0);
            for i in 0..self.n {
                self.h[i + i * self.n] = 1.0;
            }
            self.g.fill(0.0);
            self.stage(count, count)?;
            self.x.copy_from_slice(self.dual.x());
        }
        Ok(&self.x)
    }

    fn push_level_report(&mut self, k: usize, residual: f64, iterations: usize, held: bool) {
        let active = self.warm[k].len();
        let norm: f64 = self.x.iter().map(|v| v * v).sum();
        let objective = if self.shapes[k].0 == 0 {
            0.0
        } else {
            0.5 * residual * residual + 0.5 * self.settings.damping * norm
        };
        self.report.levels.push(HqpLevelReport {
            residual,
            objective,
            iterations,
            active,
            warm_start_held: held,
        });
    }

    /// Checks the shapes and copies the rows and bounds in.
    fn load<'a>(
        &mut self,
        levels: &impl Fn(usize) -> HqpLevel<'a>,
        bounds: Option<(&[f64], &[f64])>,
    ) -> Result<(), PlanningError> {
        let n = self.n;
        for k in 0..self.shapes.len() {
            let level = levels(k);
            let (me, mi) = self.shapes[k];
            if level.shape() != (me, mi) {
                return Err(shape_error("HQP level rows", me + mi, {
                    let (a, b) = level.shape();
                    a + b
                }));
            }
            if let Some((a, b)) = level.equalities {
                if a.ncols() != n || b.len() != me {
                    return Err(shape_error(
                        "HQP equality columns and targets",
                        n,
                        a.ncols(),
                    ));
                }
                crate::error::check_finite("HQP equality rows", a.as_slice())?;
                crate::error::check_finite("HQP equality targets", b)?;
                let offset = self.eq_offset[k];
                for r in 0..me {
                    for col in 0..n {
                        self.e[(offset + r) * n + col] = a[(r, col)];
                    }
                }
            }
            if let Some((c, lo, hi)) = level.inequalities {
                if c.ncols() != n || lo.len() != mi || hi.len() != mi {
                    return Err(shape_error(
                        "HQP inequality columns and bounds",
                        n,
                        c.ncols(),
                    ));
                }
                crate::error::check_finite("HQP inequality rows", c.as_slice())?;
                let offset = self.ineq_offset[k];
                for r in 0..mi {
                    if lo[r].is_nan() || hi[r].is_nan() {
                        return Err(PlanningError::NotFinite {
                            what: "HQP inequality bounds",
                            index: r,
                            value: f64::NAN,
                        });
                    }
                    for col in 0..n {
                        self.c[(offset + r) * n + col] = c[(r, col)];
                    }
                    self.lo[offset + r] = lo[r];
                    self.hi[offset + r] = hi[r];
                }
            }
        }
        self.report.levels.clear();
        self.report.relaxed.clear();
        self.relaxed_levels.fill(false);
        self.previous_stage = None;
        match bounds {
            None => {
                self.x_lo.fill(f64::NEG_INFINITY);
                self.x_hi.fill(f64::INFINITY);
            }
            Some((lo, hi)) => {
                if lo.len() != n || hi.len() != n {
                    return Err(shape_error("HQP bounds", n, lo.len().min(hi.len())));
                }
                for j in 0..n {
                    if lo[j].is_nan() || hi[j].is_nan() {
                        return Err(PlanningError::NotFinite {
                            what: "HQP bounds",
                            index: j,
                            value: f64::NAN,
                        });
                    }
                    if lo[j] > hi[j] {
                        // Crossed bounds: met halfway, each violated by half.
                        let middle = 0.5 * (lo[j] + hi[j]);
                        self.x_lo[j] = middle;
                        self.x_hi[j] = middle;
                        self.report.relaxed.push(HqpRelaxation {
                            level: usize::MAX,
                            row: j,
                            amount: 0.5 * (lo[j] - hi[j]),
                        });
                    } else {
                        self.x_lo[j] = lo[j];
                        self.x_hi[j] = hi[j];
                    }
                }
            }
        }
        Ok(())
    }

    /// `H = AᵀA + λI`, `g = −Aᵀb` for a level's equality rows.
    fn objective(&mut self, equalities: Option<(&DMatrix<f64>, &[f64])>) {
        let n = self.n;
        self.h.copy_from_slice(&self.damping_h);
        self.g.fill(0.0);
        if let Some((a, b)) = equalities {
            for col in 0..n {
                for row in 0..=col {
                    let v: f64 = (0..a.nrows()).map(|r| a[(r, row)] * a[(r, col)]).sum();
                    self.h[row + col * n] += v;
                    if row != col {
                        self.h[col + row * n] += v;
                    }
                }
                self.g[col] = -(0..a.nrows()).map(|r| a[(r, col)] * b[r]).sum::<f64>();
            }
        }
    }

    /// After level `k`: its equality rows keep `A x*` from now on; returns
    /// `‖A x* − b‖`.
    fn fix_level(&mut self, k: usize, equalities: Option<(&DMatrix<f64>, &[f64])>) -> f64 {
        let n = self.n;
        let Some((_, b)) = equalities else {
            return 0.0;
        };
        let offset = self.eq_offset[k];
        let mut squared = 0.0;
        for (r, target) in b.iter().enumerate() {
            let row = &self.e[(offset + r) * n..(offset + r + 1) * n];
            let value: f64 = row.iter().zip(&self.x).map(|(a, x)| a * x).sum();
            self.f[offset + r] = value;
            squared += (value - target).powi(2);
        }
        squared.sqrt()
    }

    /// The QP of stage `k` (level `k`, or the minimum-norm QP at
    /// `k = levels`): the objective in `h`, `g`; the equalities of the
    /// levels above; the inequalities of the levels up to `k`. Levels
    /// `unchecked..=k` have not been solved yet: if the QP is infeasible,
    /// the first of them whose inequalities cannot hold is relaxed, and the
    /// QP solved again. Returns the active-set changes and whether the warm
    /// start held.
    fn stage(&mut self, k: usize, unchecked: usize) -> Result<(usize, bool), PlanningError> {
        let count = self.shapes.len();
        let eq_end = self.eq_offset[k.min(count)];
        let ineq_end = self.ineq_offset[(k + 1).min(count)];
        let mut tries = 0;
        loop {
            let n = self.n;
            let data = QpData {
                n,
                h: &self.h,
                g: &self.g,
                e: &self.e[..eq_end * n],
                f: &self.f[..eq_end],
                c: &self.c[..ineq_end * n],
                lo: &self.lo[..ineq_end],
                hi: &self.hi[..ineq_end],
                x_lo: &self.x_lo,
                x_hi: &self.x_hi,
            };
            // This level's active set of the last solve; before there is
            // one, the level above's of this solve (its constraints are a
            // subset of this level's, under the same indices).
            let guess = match (self.warm[k].is_empty(), self.previous_stage) {
                (true, Some(above)) => &self.warm[above],
                _ => &self.warm[k],
            };
            let warm = self.settings.warm_start.then_some(guess.as_slice());
            match self.dual.solve(&data, warm) {
                Ok(held) => {
                    self.previous_stage = Some(k);
                    let warm = &mut self.warm[k];
                    warm.clear();
                    warm.extend(
                        self.dual
                            .active()
                            .iter()
                            .filter(|c| !matches!(c, Constraint::Equality(_))),
                    );
                    return Ok((self.dual.iterations(), held));
                }
                Err(QpFailure::Infeasible) if tries < count => {
                    tries += 1;
                    let level = self.level_to_relax(unchecked, k.min(count - 1), eq_end)?;
                    self.relax(level, eq_end)?;
                }
                Err(other) => return Err(failure(k, other)),
            }
        }
    }

    /// The first of the levels `first..=last` whose inequalities cannot
    /// hold with the levels above.
    fn level_to_relax(
        &mut self,
        first: usize,
        last: usize,
        eq_end: usize,
    ) -> Result<usize, PlanningError> {
        let open = |s: &Self, j: usize| s.shapes[j].1 > 0 && !s.relaxed_levels[j];
        let mut only = None;
        let mut count = 0;
        for j in first..=last {
            if open(self, j) {
                count += 1;
                only = only.or(Some(j));
            }
        }
        match (count, only) {
            (0, _) | (_, None) => Err(failure(last, QpFailure::Infeasible)),
            (1, Some(j)) => Ok(j),
            _ => {
                let n = self.n;
                for j in first..=last {
                    if !open(self, j) {
                        continue;
                    }
                    let ineq_end = self.ineq_offset[j + 1];
                    let data = QpData {
                        n,
                        h: &self.damping_h,
                        g: &self.zeros,
                        e: &self.e[..eq_end * n],
                        f: &self.f[..eq_end],
                        c: &self.c[..ineq_end * n],
                        lo: &self.lo[..ineq_end],
                        hi: &self.hi[..ineq_end],
                        x_lo: &self.x_lo,
                        x_hi: &self.x_hi,
                    };
                    match self.dual.solve(&data, None) {
                        Ok(_) => {}
                        Err(QpFailure::Infeasible) => return Ok(j),
                        Err(other) => return Err(failure(j, other)),
                    }
                }
                Err(failure(last, QpFailure::Infeasible))
            }
        }
    }

    /// Relaxes level `level`'s inequality rows by the least-squares
    /// violation `w`, with the levels above it (their equalities up to row
    /// `eq_end`) held: `min ½‖w‖² + ½ 10⁻⁴ λ‖x‖²` over
    /// `lo − w ≤ C x ≤ hi + w`, `w ≥ 0`.
    fn relax(&mut self, level: usize, eq_end: usize) -> Result<(), PlanningError> {
        let n = self.n;
        let m = self.shapes[level].1;
        let wide = n + m;
        let above = self.ineq_offset[level];
        let r = &mut self.relaxation;
        r.h[..wide * wide].fill(0.0);
        for i in 0..wide {
            r.h[i + i * wide] = if i < n {
                RELAXATION_DAMPING * self.settings.damping
            } else {
                1.0
            };
        }
        r.g[..wide].fill(0.0);
        let pad = |source: &[f64], rows: usize, target: &mut [f64]| {
            for row in 0..rows {
                let out = &mut target[row * wide..(row + 1) * wide];
                out[..n].copy_from_slice(&source[row * n..(row + 1) * n]);
                out[n..].fill(0.0);
            }
        };
        pad(&self.e, eq_end, &mut r.e);
        pad(&self.c, above, &mut r.c);
        r.lo[..above].copy_from_slice(&self.lo[..above]);
        r.hi[..above].copy_from_slice(&self.hi[..above]);
        // Row i of the level: C_i x + w_i ≥ lo_i and C_i x − w_i ≤ hi_i.
        for i in 0..m {
            let source = &self.c[(above + i) * n..(above + i + 1) * n];
            for (side, (lo, hi, sign)) in [
                (self.lo[above + i], f64::INFINITY, 1.0),
                (f64::NEG_INFINITY, self.hi[above + i], -1.0),
            ]
            .into_iter()
            .enumerate()
            {
                let row = above + 2 * i + side;
                let out = &mut r.c[row * wide..(row + 1) * wide];
                out[..n].copy_from_slice(source);
                out[n..].fill(0.0);
                out[n + i] = sign;
                r.lo[row] = lo;
                r.hi[row] = hi;
            }
        }
        r.x_lo[..n].copy_from_slice(&self.x_lo);
        r.x_hi[..n].copy_from_slice(&self.x_hi);
        r.x_lo[n..wide].fill(0.0);
        r.x_hi[n..wide].fill(f64::INFINITY);
        let rows = above + 2 * m;
        let data = QpData {
            n: wide,
            h: &r.h[..wide * wide],
            g: &r.g[..wide],
            e: &r.e[..eq_end * wide],
            f: &self.f[..eq_end],
            c: &r.c[..rows * wide],
            lo: &r.lo[..rows],
            hi: &r.hi[..rows],
            x_lo: &r.x_lo[..wide],
            x_hi: &r.x_hi[..wide],
        };
        r.dual.solve(&data, None).map_err(|f| failure(level, f))?;
        let w = &r.dual.x()[n..wide];
        for (i, &amount) in w.iter().enumerate() {
            if amount > RELAXED {
                let row = above + i;
                let margin = RELAXATION_MARGIN * (1.0 + amount);
                self.lo[row] -= amount + margin;
                self.hi[row] += amount + margin;
                self.report.relaxed.push(HqpRelaxation {
                    level,
                    row: i,
                    amount,
                });
            }
        }
        self.relaxed_levels[level] = true;
        Ok(())
    }
}
