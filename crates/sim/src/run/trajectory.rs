//! The recorded trajectory of an arm: one row per planner step.

use manip_control::SampledTrajectory;

use crate::error::ScenarioError;

/// The recorded trajectory of one arm: one row per planner step, or for a
/// run streamed to its files ([`crate::run_into`]) every `stride`-th step
/// and the last.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Column names (docs/scenario-format.md).
    pub columns: Vec<String>,
    /// Row-major values; `nearest_link` is −1 without obstacles.
    pub values: Vec<f64>,
    /// Number of coordinates.
    pub dof: usize,
    /// Planner steps between consecutive rows (1: every step); the last row
    /// is always the last step.
    pub stride: usize,
}

impl Trajectory {
    pub(super) fn new(dof: usize, dets: bool, self_clearance: bool, rows: usize) -> Trajectory {
        let mut columns = vec!["t".to_owned()];
        for prefix in ["q", "dq", "ddq"] {
            columns.extend((0..dof).map(|i| format!("{prefix}{i}")));
        }
        columns.extend(
            ["goal_distance", "clearance", "ee_clearance", "nearest_link"].map(str::to_owned),
        );
        if dets {
            columns.extend(["det1", "det2", "det3"].map(str::to_owned));
        }
        if self_clearance {
            columns.push("self_clearance".to_owned());
        }
        let width = columns.len();
        Trajectory {
            columns,
            // Room for the first rows; a long run grows as it goes.
            values: Vec::with_capacity(width * rows.min(100_000)),
            dof,
            stride: 1,
        }
    }

    /// The index of the `nearest_link` column (written as an integer).
    pub(crate) fn link_column(&self) -> Option<usize> {
        self.columns.iter().position(|c| c == "nearest_link")
    }

    /// The CSV header line.
    pub(crate) fn header(&self) -> String {
        self.columns.join(",") + "\n"
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.values.len() / self.columns.len()
    }

    /// Row `r`.
    pub fn row(&self, r: usize) -> &[f64] {
        let w = self.columns.len();
        &self.values[r * w..(r + 1) * w]
    }

    /// The values of the column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.columns.iter().position(|x| x == name)?;
        Some((0..self.rows()).map(|r| self.row(r)[c]).collect())
    }

    /// The rows' `q`, `q̇`, `q̈` as a desired trajectory sampled every `dt`
    /// s, for a tracking model of `dof` coordinates.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] (key `tracking.desired`) when the plan is
    /// empty, thinned (`stride` > 1) or its arm has another number of
    /// coordinates.
    pub fn sampled(&self, dt: f64, dof: usize) -> Result<SampledTrajectory, ScenarioError> {
        let invalid = |message: String| ScenarioError::invalid("tracking.desired", message);
        if self.stride != 1 {
            return Err(invalid(format!(
                "the plan keeps every {}th step only; track the full plan",
                self.stride
            )));
        }
        if self.dof != dof {
            return Err(invalid(format!(
                "the plan has {} coordinates, the tracking model {dof}",
                self.dof
            )));
        }
        if self.rows() == 0 {
            return Err(invalid("the plan has no steps".into()));
        }
        let mut plan = SampledTrajectory::new(dof, dt).map_err(|e| invalid(e.to_string()))?;
        for r in 0..self.rows() {
            let row = self.row(r);
            plan.push(
                &row[1..=dof],
                &row[1 + dof..=2 * dof],
                &row[1 + 2 * dof..=3 * dof],
            )
            .map_err(|e| invalid(format!("plan step {r}: {e}")))?;
        }
        Ok(plan)
    }
}
