//! The CSV rows of `trajectory.csv` and `tracking.csv`, formatted one at a
//! time: the same text whether a run is written at its end or streamed to
//! its file as it goes.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use manip_control::TrackingRow;

use crate::error::ScenarioError;

/// Appends `x` as text that parses back to the same `f64` (`inf`, `-inf`,
/// `NaN` for the non-finite values).
fn push_number(out: &mut String, x: f64) {
    let _ = write!(out, "{x:?}");
}

/// Appends a trajectory row: every value at round-trip precision, the
/// `nearest_link` column (index `link_column`) as an integer.
pub(crate) fn push_trajectory_row(out: &mut String, row: &[f64], link_column: Option<usize>) {
    for (c, v) in row.iter().enumerate() {
        if c > 0 {
            out.push(',');
        }
        if Some(c) == link_column {
            let _ = write!(out, "{}", *v as i64);
        } else {
            push_number(out, *v);
        }
    }
    out.push('\n');
}

/// The header line of `tracking.csv` for `n` coordinates.
pub(crate) fn tracking_header(n: usize) -> String {
    let mut header = vec!["t".to_owned()];
    for name in ["q_des", "q", "dq", "s", "u", "u_applied", "phi"] {
        header.extend((0..n).map(|i| format!("{name}{i}")));
    }
    header.push("V".to_owned());
    header.join(",") + "\n"
}

/// Appends a tracking row.
pub(crate) fn push_tracking_row(out: &mut String, row: &TrackingRow<'_>) {
    push_number(out, row.t);
    for values in [
        row.q_des,
        row.q,
        row.dq,
        row.s,
        row.u,
        row.u_applied,
        row.phi,
    ] {
        for v in values {
            out.push(',');
            push_number(out, *v);
        }
    }
    out.push(',');
    push_number(out, row.v);
    out.push('\n');
}

/// A CSV file written a line at a time through a buffer; the line text is
/// built in a reused string, so writing a row allocates nothing once the
/// first rows have been written.
pub(crate) struct CsvFile {
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    line: String,
}

impl CsvFile {
    /// Creates (or truncates) `path` and writes `header`.
    pub(crate) fn create(path: &Path, header: &str) -> Result<CsvFile, ScenarioError> {
        let file = std::fs::File::create(path).map_err(|e| io(path, &e))?;
        let mut csv = CsvFile {
            path: path.to_owned(),
            file: std::io::BufWriter::with_capacity(1 << 16, file),
            line: String::with_capacity(1024),
        };
        csv.write_line(|line| line.push_str(header))?;
        Ok(csv)
    }

    /// Writes the line that `fill` appends to an empty string.
    pub(crate) fn write_line(
        &mut self,
        fill: impl FnOnce(&mut String),
    ) -> Result<(), ScenarioError> {
        self.line.clear();
        fill(&mut self.line);
        self.file
            .write_all(self.line.as_bytes())
            .map_err(|e| io(&self.path, &e))
    }

    /// Writes what the buffer still holds: the file is complete.
    pub(crate) fn finish(mut self) -> Result<(), ScenarioError> {
        self.file.flush().map_err(|e| io(&self.path, &e))
    }
}

fn io(path: &Path, e: &std::io::Error) -> ScenarioError {
    ScenarioError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}
