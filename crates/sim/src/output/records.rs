//! Writing a run: `trajectory.csv` (one per arm for dual-arm scenarios) and
//! `summary.json`, numbers at full round-trip precision.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::ScenarioError;
use crate::run::{RunOutput, Trajectory};

/// A number as text that parses back to the same `f64` (`inf`, `-inf`, `NaN`
/// for the non-finite values).
fn number(x: f64) -> String {
    format!("{x:?}")
}

/// The CSV text of a trajectory.
pub fn trajectory_csv(trajectory: &Trajectory) -> String {
    let mut out = String::with_capacity(trajectory.values.len() * 20);
    out.push_str(&trajectory.columns.join(","));
    out.push('\n');
    let link_column = trajectory.columns.iter().position(|c| c == "nearest_link");
    for r in 0..trajectory.rows() {
        for (c, v) in trajectory.row(r).iter().enumerate() {
            if c > 0 {
                out.push(',');
            }
            if Some(c) == link_column {
                let _ = write!(out, "{}", *v as i64);
            } else {
                out.push_str(&number(*v));
            }
        }
        out.push('\n');
    }
    out
}

/// The `summary.json` value of a run: the summary of a single arm, or for two
/// arms the worst case over both with the per-arm summaries under `arms`;
/// tracking runs add `max_tracking_error` and `rms_tracking_error` (and, for
/// tracking-only scenarios, the planner fields are `null`).
pub fn summary_json(run: &RunOutput) -> serde_json::Value {
    let mut value = planner_summary(run);
    if let (Some(t), serde_json::Value::Object(map)) = (&run.tracking, &mut value) {
        map.insert(
            "max_tracking_error".into(),
            serde_json::json!(t.summary.max_tracking_error),
        );
        map.insert(
            "rms_tracking_error".into(),
            serde_json::json!(t.summary.rms_tracking_error),
        );
        map.insert(
            "max_abs_error".into(),
            serde_json::json!(t.summary.max_abs_error),
        );
        map.insert("rms_error".into(), serde_json::json!(t.summary.rms_error));
        if run.arms.is_empty() {
            map.insert("steps".into(), serde_json::json!(t.steps));
            map.insert("wall_seconds".into(), serde_json::json!(t.wall_seconds));
        }
    }
    value
}

fn planner_summary(run: &RunOutput) -> serde_json::Value {
    let to_value = |s| serde_json::to_value(s).unwrap_or(serde_json::Value::Null);
    if run.arms.is_empty() {
        return serde_json::json!({
            "scenario": run.scenario,
            "final_goal_distance": null,
            "min_goal_distance": null,
            "min_clearance": null,
            "max_joint_rate": null,
            "max_limit_violation": 0.0,
            "reached": null,
            "collided": false,
        });
    }
    if run.arms.len() == 1 {
        return to_value(&run.arms[0].summary);
    }
    let all = &run.arms;
    let fold = |f: fn(&crate::Summary) -> f64, max: bool| {
        all.iter().map(|a| f(&a.summary)).fold(
            if max {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            },
            |acc, x| if max { acc.max(x) } else { acc.min(x) },
        )
    };
    serde_json::json!({
        "scenario": run.scenario,
        "steps": all[0].summary.steps,
        "final_goal_distance": fold(|s| s.final_goal_distance, true),
        "min_goal_distance": fold(|s| s.min_goal_distance, true),
        "min_clearance": fold(|s| s.min_clearance, false),
        "max_joint_rate": fold(|s| s.max_joint_rate, true),
        "max_limit_violation": fold(|s| s.max_limit_violation, true),
        "reached": all.iter().all(|a| a.summary.reached),
        "collided": all.iter().any(|a| a.summary.collided),
        "wall_seconds": all[0].summary.wall_seconds,
        "arms": all.iter().map(|a| to_value(&a.summary)).collect::<Vec<_>>(),
    })
}

fn write(path: &Path, text: &str) -> Result<(), ScenarioError> {
    std::fs::write(path, text).map_err(|e| ScenarioError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Writes the run's files into `dir` (created if needed).
///
/// # Errors
/// [`ScenarioError::Io`] naming the file that could not be written.
pub fn write_run(dir: &Path, run: &RunOutput) -> Result<(), ScenarioError> {
    std::fs::create_dir_all(dir).map_err(|e| ScenarioError::Io {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    if run.arms.len() == 1 {
        write(
            &dir.join("trajectory.csv"),
            &trajectory_csv(&run.arms[0].trajectory),
        )?;
    } else {
        for (i, arm) in run.arms.iter().enumerate() {
            write(
                &dir.join(format!("trajectory-arm{i}.csv")),
                &trajectory_csv(&arm.trajectory),
            )?;
        }
    }
    if let Some(t) = &run.tracking {
        write(&dir.join("tracking.csv"), &tracking_csv(&t.record))?;
    }
    let json = serde_json::to_string_pretty(&summary_json(run)).unwrap_or_default();
    write(&dir.join("summary.json"), &(json + "\n"))
}

/// The CSV text of a tracking record (docs/scenario-format.md `tracking.csv`).
pub fn tracking_csv(record: &manip_control::TrackingRecord) -> String {
    let n = record.dof;
    let groups: [(&str, &Vec<f64>); 7] = [
        ("q_des", &record.q_des),
        ("q", &record.q),
        ("dq", &record.dq),
        ("s", &record.s),
        ("u", &record.u),
        ("u_applied", &record.u_applied),
        ("phi", &record.phi),
    ];
    let mut header = vec!["t".to_owned()];
    for (name, _) in &groups {
        header.extend((0..n).map(|i| format!("{name}{i}")));
    }
    header.push("V".to_owned());
    let mut out = header.join(",");
    out.push('\n');
    for k in 0..record.t.len() {
        out.push_str(&number(record.t[k]));
        for (_, values) in &groups {
            for v in &values[k * n..(k + 1) * n] {
                out.push(',');
                out.push_str(&number(*v));
            }
        }
        out.push(',');
        out.push_str(&number(record.v[k]));
        out.push('\n');
    }
    out
}
