//! A bounded sample of a long run's rows, for its figures: memory stays flat
//! however many steps the run takes, while the files get every row.

use manip_control::TrackingRecord;

/// How many rows a streamed run keeps per arm (and of its tracking run) for
/// its figures.
pub const FIGURE_ROWS: usize = 4096;

/// Which steps are kept: every `stride`-th, the stride doubling (and every
/// other kept row dropped) whenever `cap` rows are held.
#[derive(Debug, Clone, Copy)]
pub(super) struct Thinning {
    cap: usize,
    stride: usize,
}

impl Thinning {
    /// Keeps every step.
    pub(super) fn every_step() -> Thinning {
        Thinning {
            cap: usize::MAX,
            stride: 1,
        }
    }

    /// Keeps at most `cap` rows (an even number, at least 2).
    pub(super) fn at_most(cap: usize) -> Thinning {
        Thinning {
            cap: (cap.max(2) / 2) * 2,
            stride: 1,
        }
    }

    /// Steps between two kept rows.
    pub(super) fn stride(&self) -> usize {
        self.stride
    }

    /// Whether step `step` is kept.
    pub(super) fn keeps(&self, step: usize) -> bool {
        step.is_multiple_of(self.stride)
    }

    /// Called with the number of kept rows after a row was kept: `true`
    /// when they reached the cap, and the caller must drop every other row
    /// (the stride has doubled). The rows left are the steps that are
    /// multiples of the new stride, and the next kept step is one too.
    pub(super) fn full(&mut self, rows: usize) -> bool {
        if rows >= self.cap {
            self.stride = self.stride.saturating_mul(2);
            true
        } else {
            false
        }
    }
}

/// Keeps rows 0, 2, 4, … of the row-major `values` (`width` per row).
pub(super) fn drop_odd_rows(values: &mut Vec<f64>, width: usize) {
    let rows = values.len() / width;
    for r in (0..rows).step_by(2) {
        values.copy_within(r * width..(r + 1) * width, (r / 2) * width);
    }
    values.truncate(rows.div_ceil(2) * width);
}

/// [`drop_odd_rows`] for every quantity of a tracking record.
pub(super) fn drop_odd_tracking_rows(record: &mut TrackingRecord) {
    let n = record.dof;
    for v in record.per_joint_mut() {
        drop_odd_rows(v, n);
    }
    drop_odd_rows(&mut record.t, 1);
    drop_odd_rows(&mut record.v, 1);
}

#[cfg(test)]
mod tests {
    use super::{Thinning, drop_odd_rows};

    /// Feeding steps 0..steps through the thinning keeps at most `cap`
    /// rows, evenly spaced by the final stride from step 0.
    fn kept_steps(cap: usize, steps: usize) -> (Vec<f64>, usize) {
        let mut thinning = Thinning::at_most(cap);
        let mut kept = Vec::new();
        for step in 0..steps {
            if thinning.keeps(step) {
                kept.push(step as f64);
                if thinning.full(kept.len()) {
                    drop_odd_rows(&mut kept, 1);
                }
            }
            assert!(kept.len() < cap.max(2));
        }
        (kept, thinning.stride())
    }

    #[test]
    fn keeps_every_stride_th_step_and_never_more_than_the_cap() {
        for (cap, steps) in [
            (4, 3),
            (4, 4),
            (4, 100),
            (8, 1000),
            (6, 37),
            (4096, 100_000),
        ] {
            let (kept, stride) = kept_steps(cap, steps);
            let expected: Vec<f64> = (0..steps).step_by(stride).map(|s| s as f64).collect();
            assert_eq!(kept, expected, "cap {cap}, {steps} steps");
            // The stride is the smallest that fits: half of it would not.
            assert!(stride == 1 || steps.div_ceil(stride / 2) >= cap - 1);
        }
    }

    #[test]
    fn every_step_keeps_everything() {
        let mut thinning = Thinning::every_step();
        assert!((0..10_000).all(|s| thinning.keeps(s) && !thinning.full(s + 1)));
        assert_eq!(thinning.stride(), 1);
    }

    #[test]
    fn dropping_odd_rows_keeps_whole_rows() {
        let mut v: Vec<f64> = (0..10).map(f64::from).collect();
        drop_odd_rows(&mut v, 2);
        assert_eq!(v, [0.0, 1.0, 4.0, 5.0, 8.0, 9.0]);
    }
}
