//! Recording a tracking run: every row to `tracking.csv` when the run is
//! streamed, and the rows [`Thinning`] keeps in memory.

use std::path::Path;

use manip_control::{TrackingRecord, TrackingRow, TrackingSink};

use super::plan_file::PlanFile;
use super::thinning::{FIGURE_ROWS, Thinning, drop_odd_tracking_rows};
use crate::error::ScenarioError;
use crate::output::{CsvFile, push_tracking_row, tracking_header};

/// The [`TrackingSink`] of a scenario's tracking run.
pub(super) struct TrackingRecorder<'p> {
    kept: TrackingRecord,
    thinning: Thinning,
    csv: Option<CsvFile>,
    /// The last step's row (one row, rewritten every step).
    last: TrackingRecord,
    last_kept: bool,
    /// The first write failure, with its file.
    failure: Option<ScenarioError>,
    /// The plan being read back from its file, whose failures stop the run.
    plan: Option<&'p PlanFile>,
}

impl<'p> TrackingRecorder<'p> {
    /// Keeps every row of an `n`-coordinate run of `steps` control steps in
    /// memory, or with `file` writes every row there and keeps at most
    /// [`FIGURE_ROWS`].
    pub(super) fn new(
        n: usize,
        steps: usize,
        file: Option<&Path>,
        plan: Option<&'p PlanFile>,
    ) -> Result<TrackingRecorder<'p>, ScenarioError> {
        let empty = TrackingRecord {
            dof: n,
            ..TrackingRecord::default()
        };
        let (mut kept, mut last) = (empty.clone(), empty);
        last.reserve(1);
        let (thinning, csv) = match file {
            None => {
                kept.reserve(steps.min(100_000));
                (Thinning::every_step(), None)
            }
            Some(path) => {
                kept.reserve(FIGURE_ROWS);
                let csv = CsvFile::create(path, &tracking_header(n))?;
                (Thinning::at_most(FIGURE_ROWS), Some(csv))
            }
        };
        Ok(TrackingRecorder {
            kept,
            thinning,
            csv,
            last,
            last_kept: false,
            failure: None,
            plan,
        })
    }

    /// The kept rows and the thinning stride, with the files complete; a
    /// write failure during the run is returned here.
    pub(super) fn finish(mut self) -> Result<(TrackingRecord, usize), ScenarioError> {
        if let Some(failure) = self.failure {
            return Err(failure);
        }
        if !self.last_kept && !self.last.is_empty() {
            self.kept.push(&self.last.row(0));
        }
        if let Some(csv) = self.csv {
            csv.finish()?;
        }
        Ok((self.kept, self.thinning.stride()))
    }

    /// A write failure that stopped the run, if any.
    pub(super) fn take_failure(&mut self) -> Option<ScenarioError> {
        self.failure.take()
    }
}

impl TrackingSink for TrackingRecorder<'_> {
    fn record(&mut self, step: usize, row: &TrackingRow<'_>) -> Result<(), String> {
        if let Some(message) = self.plan.and_then(PlanFile::error) {
            return Err(message);
        }
        if let Some(csv) = &mut self.csv
            && let Err(e) = csv.write_line(|line| push_tracking_row(line, row))
        {
            let message = e.to_string();
            self.failure = Some(e);
            return Err(message);
        }
        self.last.clear();
        self.last.push(row);
        self.last_kept = self.thinning.keeps(step);
        if self.last_kept {
            self.kept.push(row);
            if self.thinning.full(self.kept.len()) {
                drop_odd_tracking_rows(&mut self.kept);
                self.last_kept = false;
            }
        }
        Ok(())
    }
}
