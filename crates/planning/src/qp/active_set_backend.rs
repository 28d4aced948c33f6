//! The QP resolver's default backend: the levels and limits as one
//! [`HierarchicalQp`] (joint rows as bounds, collision rows as the first
//! level's inequalities), solved by the warm-started active-set method.

use nalgebra::DMatrix;

use super::{QpLevelReport, QpReport, QpSettings, QpStatus, RELAXED};
use crate::error::PlanningError;
use crate::{HierarchicalQp, HqpLevel, HqpSettings, LimitRows, TaskRows};

/// The hierarchy and the buffers it is filled from, made once.
#[derive(Debug, Clone)]
pub(super) struct ActiveSetBackend {
    hqp: HierarchicalQp,
    /// The limit rows that involve any joint (the collision dampers), by
    /// index into the limit rows: the first level's inequalities.
    general: Vec<usize>,
    g: DMatrix<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// Per joint, its tightest bounds and the limit rows that set them.
    x_lo: Vec<f64>,
    x_hi: Vec<f64>,
    lo_row: Vec<Option<usize>>,
    hi_row: Vec<Option<usize>>,
    /// The weighted form's stacked rows `√w_k J_k` and targets.
    stacked: Option<(DMatrix<f64>, Vec<f64>)>,
}

impl ActiveSetBackend {
    /// For `n` coordinates, levels of `level_rows` rows (one weighted level
    /// when `weights` is given) and limit rows each involving only the
    /// joint `single[r]` (or any, `None`).
    pub(super) fn new(
        n: usize,
        level_rows: &[usize],
        single: &[Option<usize>],
        weighted: bool,
        settings: &QpSettings,
    ) -> Result<ActiveSetBackend, PlanningError> {
        let general: Vec<usize> = (0..single.len()).filter(|r| single[*r].is_none()).collect();
        let mut shapes = Vec::with_capacity(level_rows.len() + 1);
        if !general.is_empty() {
            shapes.push((0, general.len()));
        }
        let total: usize = level_rows.iter().sum();
        if weighted {
            shapes.push((total, 0));
        } else {
            shapes.extend(level_rows.iter().map(|&m| (m, 0)));
        }
        let hqp = HierarchicalQp::new(
            n,
            &shapes,
            HqpSettings {
                damping: settings.damping,
                minimum_norm: settings.minimum_norm && !weighted,
                warm_start: true,
            },
        )?;
        Ok(ActiveSetBackend {
            hqp,
            g: DMatrix::zeros(general.len(), n),
            lo: vec![f64::NEG_INFINITY; general.len()],
            hi: vec![0.0; general.len()],
            general,
            x_lo: vec![f64::NEG_INFINITY; n],
            x_hi: vec![f64::INFINITY; n],
            lo_row: vec![None; n],
            hi_row: vec![None; n],
            stacked: weighted.then(|| (DMatrix::zeros(total, n), vec![0.0; total])),
        })
    }

    /// Resolves `tasks` under `limits` into `x`, writing `report`.
    pub(super) fn solve(
        &mut self,
        tasks: &[TaskRows],
        limits: &LimitRows,
        single: &[Option<usize>],
        weights: Option<&[f64]>,
        x: &mut [f64],
        report: &mut QpReport,
    ) -> Result<(), PlanningError> {
        let n = x.len();
        self.bounds(limits, single, report);
        for (k, &r) in self.general.iter().enumerate() {
            for c in 0..n {
                self.g[(k, c)] = limits.g[(r, c)];
            }
            self.hi[k] = limits.h[r];
        }
        if let (Some((rows, targets)), Some(weights)) = (&mut self.stacked, weights) {
            let mut at = 0;
            for (task, w) in tasks.iter().zip(weights) {
                let scale = w.sqrt();
                for r in 0..task.rows() {
                    for c in 0..n {
                        rows[(at, c)] = scale * task.jacobian[(r, c)];
                    }
                    targets[at] = scale * task.rate[r];
                    at += 1;
                }
            }
        }
        // The collision level (when there are collision rows), then the
        // task levels (the weighted form: one).
        let first_task = usize::from(!self.general.is_empty());
        let (g, lo, hi, stacked) = (&self.g, &self.lo, &self.hi, &self.stacked);
        let level = |k: usize| {
            if k < first_task {
                return HqpLevel::inequalities(g, lo, hi);
            }
            if let Some((rows, targets)) = stacked {
                HqpLevel::equalities(rows, targets)
            } else {
                let task = &tasks[k - first_task];
                HqpLevel::equalities(&task.jacobian, task.rate.as_slice())
            }
        };
        let solution = self.hqp.solve_by(level, Some((&self.x_lo, &self.x_hi)))?;
        x.copy_from_slice(solution);
        let hqp_report = self.hqp.report();
        for level in &hqp_report.levels[first_task..] {
            report.levels.push(QpLevelReport {
                status: QpStatus::Solved,
                iterations: u32::try_from(level.iterations).unwrap_or(u32::MAX),
                residual: level.residual,
            });
        }
        for relaxation in &hqp_report.relaxed {
            if relaxation.level == usize::MAX {
                // Crossed bounds: both rows that set them give way.
                let j = relaxation.row;
                for row in [self.lo_row[j], self.hi_row[j]].into_iter().flatten() {
                    push_relaxed(report, row, relaxation.amount);
                }
            } else if relaxation.level == 0 && !self.general.is_empty() {
                push_relaxed(report, self.general[relaxation.row], relaxation.amount);
            }
        }
        report.relaxed_rows.sort_unstable();
        Ok(())
    }

    /// Each joint's bounds from its rows `g q̇_j ≤ h`: the tightest on each
    /// side, and which row set it. A row without a coefficient cannot be
    /// met by any rate when `h < 0`, and is reported as relaxed.
    fn bounds(&mut self, limits: &LimitRows, single: &[Option<usize>], report: &mut QpReport) {
        self.x_lo.fill(f64::NEG_INFINITY);
        self.x_hi.fill(f64::INFINITY);
        self.lo_row.fill(None);
        self.hi_row.fill(None);
        for (r, joint) in single.iter().enumerate() {
            let Some(j) = *joint else { continue };
            let (g, h) = (limits.g[(r, j)], limits.h[r]);
            if g > 0.0 {
                if h / g < self.x_hi[j] {
                    self.x_hi[j] = h / g;
                    self.hi_row[j] = Some(r);
                }
            } else if g < 0.0 {
                if h / g > self.x_lo[j] {
                    self.x_lo[j] = h / g;
                    self.lo_row[j] = Some(r);
                }
            } else if h < -RELAXED {
                push_relaxed(report, r, -h);
            }
        }
    }
}

fn push_relaxed(report: &mut QpReport, row: usize, amount: f64) {
    if !report.relaxed_rows.contains(&row) {
        report.relaxed_rows.push(row);
    }
    report.max_relaxation = report.max_relaxation.max(amount);
}
