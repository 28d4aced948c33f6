//! A plan read back from its `trajectory.csv` as a tracking run goes on:
//! only the two rows around the current time are held, so a streamed run
//! tracks a plan of any length in flat memory.

use std::cell::RefCell;
use std::io::BufRead as _;
use std::path::{Path, PathBuf};

use manip_control::SampledTrajectory;

/// The plan in `trajectory.csv`, sampled as [`SampledTrajectory::sample`]
/// samples it (the same values to the last bit: the file holds every number
/// at round-trip precision) for non-decreasing times.
pub(super) struct PlanFile {
    state: RefCell<Window>,
}

struct Window {
    path: PathBuf,
    lines: std::io::BufReader<std::fs::File>,
    line: String,
    dof: usize,
    period: f64,
    /// Rows in the file (the plan's steps).
    rows: usize,
    /// Row index of `a`; `b` is the row after it (when there is one).
    at: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    /// The first failure (an unreadable or malformed row); sampling holds
    /// the last good values from then on and the run is stopped by its
    /// recorder.
    error: Option<String>,
}

impl PlanFile {
    /// Opens the plan of `rows` steps of `dof` coordinates, `period` s
    /// apart, and reads its first two rows.
    pub(super) fn open(
        path: &Path,
        dof: usize,
        period: f64,
        rows: usize,
    ) -> Result<PlanFile, String> {
        if rows == 0 {
            return Err("the plan has no steps".into());
        }
        let file = std::fs::File::open(path)
            .map_err(|e| format!("reading the plan back from {}: {e}", path.display()))?;
        let mut window = Window {
            path: path.to_owned(),
            lines: std::io::BufReader::with_capacity(1 << 16, file),
            line: String::with_capacity(1024),
            dof,
            period,
            rows,
            at: 0,
            a: vec![0.0; 3 * dof],
            b: vec![0.0; 3 * dof],
            error: None,
        };
        // The header, then row 0 into `a` and row 1 into `b`.
        window.read_line()?;
        let mut first = std::mem::take(&mut window.a);
        window.read_row(0, &mut first)?;
        window.a = first;
        if rows > 1 {
            let mut second = std::mem::take(&mut window.b);
            window.read_row(1, &mut second)?;
            window.b = second;
        }
        Ok(PlanFile {
            state: RefCell::new(window),
        })
    }

    /// Writes `(q_d, q̇_d, q̈_d)` at `t`: linear between the two samples
    /// around `t`, the last `q` with zero rates from the last sample on.
    pub(super) fn sample(&self, t: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let mut guard = self.state.borrow_mut();
        let w = &mut *guard;
        let x = t / w.period;
        let k = (x.floor().max(0.0) as usize).min(w.rows - 1);
        if k < w.at {
            let read = w.at;
            w.fail(format!(
                "the plan was sampled at t = {t} s after a later time (row {read} read)"
            ));
        }
        while w.error.is_none() && w.at < k {
            w.advance();
        }
        if w.error.is_some() || w.at + 1 >= w.rows {
            // At or past the last sample (or stopped by a failure): held.
            let n = w.dof;
            q.copy_from_slice(&w.a[..n]);
            dq.fill(0.0);
            ddq.fill(0.0);
            return;
        }
        SampledTrajectory::blend(&w.a, &w.b, x - w.at as f64, q, dq, ddq);
    }

    /// The first failure reading the plan, if any.
    pub(super) fn error(&self) -> Option<String> {
        self.state.borrow().error.clone()
    }
}

impl Window {
    fn fail(&mut self, message: String) {
        if self.error.is_none() {
            self.error = Some(message);
        }
    }

    /// Moves the window one row on: `b` becomes `a`, the next row `b`.
    fn advance(&mut self) {
        std::mem::swap(&mut self.a, &mut self.b);
        self.at += 1;
        if self.at + 1 < self.rows {
            let mut next = std::mem::take(&mut self.b);
            if let Err(e) = self.read_row(self.at + 1, &mut next) {
                self.fail(e);
            }
            self.b = next;
        }
    }

    fn read_line(&mut self) -> Result<(), String> {
        self.line.clear();
        match self.lines.read_line(&mut self.line) {
            Ok(0) => Err(format!(
                "reading the plan back from {}: the file ends early",
                self.path.display()
            )),
            Ok(_) => Ok(()),
            Err(e) => Err(format!(
                "reading the plan back from {}: {e}",
                self.path.display()
            )),
        }
    }

    /// Reads plan row `r` (columns `q`, `q̇`, `q̈` after `t`) into `out`.
    fn read_row(&mut self, r: usize, out: &mut [f64]) -> Result<(), String> {
        self.read_line()?;
        let mut fields = self.line.trim_end().split(',').skip(1);
        for (i, slot) in out.iter_mut().enumerate() {
            let value = fields.next().and_then(|f| f.parse::<f64>().ok());
            match value {
                Some(v) if v.is_finite() => *slot = v,
                _ => {
                    return Err(format!(
                        "plan step {r}: column {} of {} is not a finite number",
                        i + 1,
                        self.path.display()
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::fmt::Write as _;
    use std::path::PathBuf;

    use manip_control::SampledTrajectory;

    use super::PlanFile;

    /// A 2-coordinate plan of `rows` rows as `trajectory.csv` text and as
    /// the in-memory samples.
    fn plan(rows: usize) -> (String, SampledTrajectory) {
        let mut text = "t,q0,q1,dq0,dq1,ddq0,ddq1,goal_distance\n".to_owned();
        let mut samples = SampledTrajectory::new(2, 0.01).unwrap();
        for r in 0..rows {
            let x = r as f64;
            let row = [0.1 * x.sin(), x.cos(), 0.3 * x, -x, x * x, 0.7, 9.0];
            samples.push(&row[0..2], &row[2..4], &row[4..6]).unwrap();
            let values: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            let _ = writeln!(text, "{:?},{}", 0.01 * x, values.join(","));
        }
        (text, samples)
    }

    fn write(name: &str, text: &str) -> PathBuf {
        let path =
            std::env::temp_dir().join(format!("manip-plan-file-{}-{name}", std::process::id()));
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn samples_the_file_as_the_in_memory_plan_samples_it() {
        for rows in [1, 2, 3, 50] {
            let (text, samples) = plan(rows);
            let path = write(&format!("same-{rows}"), &text);
            let file = PlanFile::open(&path, 2, 0.01, rows).unwrap();
            let (mut a, mut b) = ([[0.0; 2]; 3], [[0.0; 2]; 3]);
            // Times on and between the samples, and past the end.
            for k in 0..(rows * 7 + 20) {
                let t = k as f64 * 0.0013;
                let [q, dq, ddq] = &mut a;
                file.sample(t, q, dq, ddq);
                let [q, dq, ddq] = &mut b;
                samples.sample(t, q, dq, ddq);
                assert_eq!(a, b, "{rows} rows, t = {t}");
            }
            assert_eq!(file.error(), None);
            std::fs::remove_file(path).unwrap();
        }
    }

    #[test]
    fn a_short_or_malformed_file_is_reported_and_the_plan_held() {
        let (text, _) = plan(10);
        let cut = text.lines().take(6).collect::<Vec<_>>().join("\n") + "\n";
        let path = write("short", &cut);
        let file = PlanFile::open(&path, 2, 0.01, 10).unwrap();
        let (mut q, mut dq, mut ddq) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        file.sample(0.2, &mut q, &mut dq, &mut ddq);
        let error = file.error().unwrap();
        assert!(error.contains("ends early"), "{error}");
        assert_eq!(dq, [0.0; 2]);
        std::fs::remove_file(path).unwrap();

        let bad = text.replacen("0.3,", "zero,", 1);
        let path = write("malformed", &bad);
        let error = PlanFile::open(&path, 2, 0.01, 10).err().unwrap();
        assert!(error.contains("plan step 1: column 3"), "{error}");
        std::fs::remove_file(path).unwrap();
    }

    #[test]
    fn sampling_back_in_time_is_reported() {
        let (text, _) = plan(10);
        let path = write("back", &text);
        let file = PlanFile::open(&path, 2, 0.01, 10).unwrap();
        let (mut q, mut dq, mut ddq) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        file.sample(0.05, &mut q, &mut dq, &mut ddq);
        file.sample(0.01, &mut q, &mut dq, &mut ddq);
        assert!(file.error().unwrap().contains("later time"));
        std::fs::remove_file(path).unwrap();
    }
}
