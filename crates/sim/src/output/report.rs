//! Figures (SVG) of a run and the HTML report of `manip demo`.

use std::fmt::Write as _;
use std::path::Path;

use manip_kinematics::{ArmModel, Vec2};

use super::svg_plot::{Chart, Series, line_chart};
use crate::error::ScenarioError;
use crate::scenario::{Scenario, ScenarioArm};
use crate::{RunOutput, Trajectory};

/// One figure: a file name and its SVG text.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name (`*.svg`).
    pub file: String,
    /// What it shows.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

fn columns(trajectory: &Trajectory, prefix: &str, n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|i| {
            trajectory
                .column(&format!("{prefix}{i}"))
                .unwrap_or_default()
        })
        .collect()
}

fn chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    log_y: bool,
    x: &[f64],
    ys: &[(String, Vec<f64>)],
) -> String {
    let series: Vec<Series<'_>> = ys.iter().map(|(name, y)| Series { name, x, y }).collect();
    line_chart(
        &Chart {
            title,
            x_label,
            y_label,
            log_y,
        },
        &series,
    )
}

/// `x,y x,y …` of a polyline.
fn polyline_points(points: impl Iterator<Item = (f64, f64)>) -> String {
    let mut out = String::new();
    for (x, y) in points {
        let _ = write!(out, "{x:.1},{y:.1} ");
    }
    out
}

/// The arm drawn every `every` steps with the obstacles (at the end) and the
/// end-effector path (Fig. 2.14/2.15).
fn arm_snapshots(
    arm: &manip_kinematics::PlanarChain,
    trajectory: &Trajectory,
    other: Option<(&manip_kinematics::PlanarChain, &Trajectory)>,
    obstacles: &[Vec2],
    goal: Vec2,
) -> String {
    let rows = trajectory.rows();
    let every = (rows / 8).max(1);
    // The joints of `arm` along `trajectory` every `every` rows and at the
    // end, and its tip at every row.
    let snapshots = |arm: &manip_kinematics::PlanarChain, trajectory: &Trajectory| {
        let n = arm.dof();
        let mut ws = arm.new_workspace();
        let rows = trajectory.rows();
        let (mut frames, mut tip) = (Vec::new(), Vec::new());
        for r in 0..rows {
            let q = &trajectory.row(r)[1..=n];
            if arm.update(&mut ws, q).is_err() {
                continue;
            }
            tip.push(arm.tip_position(&ws));
            if r % every == 0 || r + 1 == rows {
                frames.push(ws.joint_positions().to_vec());
            }
        }
        (frames, tip)
    };
    let (frames, tip) = snapshots(arm, trajectory);
    let other_frames: Vec<Vec<Vec2>> = other.map(|(a, t)| snapshots(a, t).0).unwrap_or_default();
    let all: Vec<Vec2> = frames
        .iter()
        .chain(&other_frames)
        .flatten()
        .copied()
        .chain(obstacles.iter().copied())
        .chain([goal, Vec2::zeros()])
        .collect();
    let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
    for p in &all {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let span = (hi - lo).max().max(1e-6) * 1.1;
    let center = (lo + hi) / 2.0;
    let size = 420.0;
    let map = |p: &Vec2| {
        (
            (p.x - center.x) / span * size + size / 2.0 + 10.0,
            size / 2.0 - (p.y - center.y) / span * size + 30.0,
        )
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="440" height="470" viewBox="0 0 440 470" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        out,
        r##"<rect width="440" height="470" fill="#ffffff"/><text x="220" y="18" font-size="13" text-anchor="middle">The arm every {} steps; tip path (blue)</text><text x="220" y="34" font-size="11" text-anchor="middle">obstacles red, goal green</text>"##,
        every * trajectory.stride
    );
    // The other arm of a dual-arm run, in pale blue.
    for (k, frame) in other_frames.iter().enumerate() {
        let shade = 230 - 100 * k / other_frames.len().max(1);
        let points = polyline_points(frame.iter().map(&map));
        let _ = writeln!(
            out,
            r#"<polyline fill="none" stroke="rgb({},{},255)" stroke-width="2" points="{}"/>"#,
            shade - 60,
            shade,
            points.trim_end()
        );
    }
    for (k, frame) in frames.iter().enumerate() {
        let shade = 200 - 150 * k / frames.len().max(1);
        let points = polyline_points(frame.iter().map(&map));
        let _ = writeln!(
            out,
            r#"<polyline fill="none" stroke="rgb({shade},{shade},{shade})" stroke-width="2" points="{}"/>"#,
            points.trim_end()
        );
    }
    let path = polyline_points(tip.iter().map(&map));
    let _ = writeln!(
        out,
        r##"<polyline fill="none" stroke="#1f77b4" stroke-width="1.5" points="{}"/>"##,
        path.trim_end()
    );
    for o in obstacles {
        let (x, y) = map(o);
        let _ = writeln!(
            out,
            r##"<circle cx="{x:.1}" cy="{y:.1}" r="5" fill="#d62728"/>"##
        );
    }
    let (gx, gy) = map(&goal);
    let _ = writeln!(
        out,
        r##"<circle cx="{gx:.1}" cy="{gy:.1}" r="5" fill="#2ca02c"/>"##
    );
    // The base, the world axes at the origin, a scale bar and the key.
    let bar = nice_length(span / 5.0);
    let (ox, oy) = map(&Vec2::zeros());
    let axis = bar / span * size;
    let _ = writeln!(
        out,
        r##"<line x1="{ox:.1}" y1="{oy:.1}" x2="{:.1}" y2="{oy:.1}" stroke="#d62728" stroke-width="1.5"/><text x="{:.1}" y="{:.1}" fill="#d62728">x</text>"##,
        ox + axis,
        ox + axis + 3.0,
        oy + 4.0
    );
    let _ = writeln!(
        out,
        r##"<line x1="{ox:.1}" y1="{oy:.1}" x2="{ox:.1}" y2="{:.1}" stroke="#2ca02c" stroke-width="1.5"/><text x="{:.1}" y="{:.1}" fill="#2ca02c">y</text>"##,
        oy - axis,
        ox + 3.0,
        oy - axis - 2.0
    );
    let (bx, by) = map(&arm.base());
    let _ = writeln!(
        out,
        r##"<polygon points="{:.1},{:.1} {:.1},{:.1} {bx:.1},{:.1}" fill="#555"/>"##,
        bx - 7.0,
        by + 8.0,
        bx + 7.0,
        by + 8.0,
        by - 2.0
    );
    let label = if bar >= 1.0 {
        format!("{bar} m")
    } else {
        format!("{} cm", (bar * 1000.0).round() / 10.0)
    };
    let _ = writeln!(
        out,
        r##"<line x1="12" y1="458" x2="{:.1}" y2="458" stroke="#000" stroke-width="2"/><text x="{:.1}" y="462">{label}</text><text x="428" y="462" text-anchor="end">light: start, dark: end</text>"##,
        12.0 + axis,
        18.0 + axis
    );
    out.push_str("</svg>\n");
    out
}

/// 1, 2 or 5 times a power of ten, the largest not above `target`.
fn nice_length(target: f64) -> f64 {
    let power = 10f64.powf(target.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * power)
        .find(|l| *l <= target)
        .unwrap_or(power)
}

/// The figures of a run: joint angles and rates (Fig. 2.2/2.13), goal
/// distance and clearance (Fig. 2.2), the task determinants on a log axis
/// (Fig. 2.3/2.4), the arm at intervals (Fig. 2.14/2.15), and for tracking
/// runs the error per joint and the motor torques (Fig. 3.2/3.3).
pub fn figures(scenario: &Scenario, run: &RunOutput) -> Vec<Figure> {
    let mut out = Vec::new();
    for (a, (arm_run, setup)) in run.arms.iter().zip(&scenario.arms).enumerate() {
        let (tag, whose) = if run.arms.len() > 1 {
            (format!("-arm{a}"), format!(" (arm {a})"))
        } else {
            (String::new(), String::new())
        };
        let t = &arm_run.trajectory;
        let x = t.column("t").unwrap_or_default();
        let n = t.dof;
        let named = |prefix: &str, label: &str| -> Vec<(String, Vec<f64>)> {
            columns(t, prefix, n)
                .into_iter()
                .enumerate()
                .map(|(i, v)| (format!("{label}{i}"), v))
                .collect()
        };
        for (prefix, file, title, unit) in [
            ("q", "angles", "Planned joint angles", "q (rad)"),
            ("dq", "rates", "Planned joint rates", "dq/dt (rad/s)"),
            (
                "ddq",
                "accelerations",
                "Planned joint accelerations",
                "d2q/dt2 (rad/s2)",
            ),
        ] {
            out.push(Figure {
                file: format!("{file}{tag}.svg"),
                caption: format!("{title}{whose}"),
                svg: chart(title, "t (s)", unit, false, &x, &named(prefix, prefix)),
            });
        }
        let mut distances = vec![
            (
                "goal distance".to_owned(),
                t.column("goal_distance").unwrap_or_default(),
            ),
            (
                "link clearance".to_owned(),
                t.column("clearance").unwrap_or_default(),
            ),
            (
                "end-effector clearance".to_owned(),
                t.column("ee_clearance").unwrap_or_default(),
            ),
        ];
        if let Some(d) = t.column("self_clearance") {
            distances.push(("self clearance".to_owned(), d));
        }
        out.push(Figure {
            file: format!("distances{tag}.svg"),
            caption: format!("Goal distance and clearances{whose}"),
            svg: chart(
                "Goal distance and clearances",
                "t (s)",
                "distance (m)",
                false,
                &x,
                &distances,
            ),
        });
        if t.column("det1").is_some() {
            let dets: Vec<(String, Vec<f64>)> = (1..=3)
                .map(|k| {
                    (
                        format!("task {k}"),
                        t.column(&format!("det{k}")).unwrap_or_default(),
                    )
                })
                .collect();
            out.push(Figure {
                file: format!("determinants{tag}.svg"),
                caption: format!(
                    "det(C Cᵀ) per task (≤ 1e-9: the closed form drops the task){whose}"
                ),
                svg: chart(
                    "det(C_i C_iᵀ) per task",
                    "t (s)",
                    "determinant (m⁴)",
                    true,
                    &x,
                    &dets,
                ),
            });
        }
        if let ScenarioArm::Planar(arm) = &setup.arm {
            let end = setup.steps.saturating_sub(1) as f64 * setup.dt;
            let obstacles: Vec<Vec2> = setup.obstacles.iter().map(|o| o.at::<2>(end)).collect();
            // In a dual-arm run, the arm it avoids drawn beside it.
            let other = scenario
                .arms
                .iter()
                .zip(&run.arms)
                .enumerate()
                .find(|(k, _)| *k != a)
                .and_then(|(_, (s, r))| match &s.arm {
                    ScenarioArm::Planar(other) => Some((other, &r.trajectory)),
                    ScenarioArm::Spatial(..) | ScenarioArm::Tree(..) => None,
                });
            let caption = if other.is_some() {
                format!(
                    "The arm at intervals with the end-effector path{whose}; the other arm pale blue"
                )
            } else {
                format!("The arm at intervals with the end-effector path{whose}")
            };
            out.push(Figure {
                file: format!("arm{tag}.svg"),
                caption,
                svg: arm_snapshots(arm, t, other, &obstacles, setup.goal.at::<2>(end)),
            });
        }
    }
    if let Some(tracking) = &run.tracking {
        let r = &tracking.record;
        let n = r.dof;
        let pick =
            |v: &[f64], i: usize| -> Vec<f64> { (0..r.t.len()).map(|k| v[k * n + i]).collect() };
        let errors: Vec<(String, Vec<f64>)> = (0..n)
            .map(|i| {
                (
                    format!("joint {i}"),
                    (0..r.t.len())
                        .map(|k| r.q[k * n + i] - r.q_des[k * n + i])
                        .collect(),
                )
            })
            .collect();
        let spatial = matches!(
            scenario.tracking.as_ref().map(|t| &t.arm),
            Some(crate::scenario::tracking::TrackingArm::Spatial(_))
        );
        out.push(Figure {
            file: "tracking-error.svg".into(),
            caption: if spatial {
                "Tracking error per joint".into()
            } else {
                "Tracking error per joint (Fig. 3.2)".into()
            },
            svg: chart(
                "Tracking error q − q_d",
                "t (s)",
                "error (rad)",
                false,
                &r.t,
                &errors,
            ),
        });
        let torques: Vec<(String, Vec<f64>)> = (0..n)
            .map(|i| (format!("u{i}"), pick(&r.u_applied, i)))
            .collect();
        let window = chattering_window(&torques);
        let (caption, title) = if spatial {
            ("Applied joint torques", "Applied joint torques")
        } else {
            ("Applied motor torques (Fig. 3.3)", "Applied motor torques")
        };
        let (caption, svg) = match window {
            None => (
                caption.to_owned(),
                chart(title, "t (s)", "u (N·m)", false, &r.t, &torques),
            ),
            Some(w) => {
                let span = r.t.get(w).map_or(0.0, |t| t - r.t[0]) * 1e3;
                let means: Vec<(String, Vec<f64>)> = torques
                    .iter()
                    .map(|(name, u)| (format!("{name} mean"), moving_average(u, w)))
                    .collect();
                let bold: Vec<Series<'_>> = means
                    .iter()
                    .map(|(name, y)| Series { name, x: &r.t, y })
                    .collect();
                let faint: Vec<Series<'_>> = torques
                    .iter()
                    .map(|(name, y)| Series { name, x: &r.t, y })
                    .collect();
                let svg = super::svg_plot::line_chart_over(
                    &Chart {
                        title,
                        x_label: "t (s)",
                        y_label: "u (N·m)",
                        log_y: false,
                    },
                    &bold,
                    &faint,
                );
                (
                    format!(
                        "{caption}: the torques chatter; pale every step, bold their {span:.0} ms moving average"
                    ),
                    svg,
                )
            }
        };
        out.push(Figure {
            file: "torques.svg".into(),
            caption,
            svg,
        });
    }
    out
}

/// The moving-average window (samples) for signals that chatter, `None`
/// when none does: a signal chatters when what its moving average smooths
/// away (RMS) exceeds 3 % of the range all the signals span (a band a
/// reader sees on the chart).
fn chattering_window(signals: &[(String, Vec<f64>)]) -> Option<usize> {
    let samples = signals.first().map_or(0, |(_, v)| v.len());
    if samples < 100 {
        return None;
    }
    let window = (samples / 100).max(5);
    let (lo, hi) = signals
        .iter()
        .flat_map(|(_, v)| v.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(*x), hi.max(*x))
        });
    let chatters = signals.iter().any(|(_, v)| {
        let mean = moving_average(v, window);
        let residual = (v
            .iter()
            .zip(&mean)
            .map(|(x, m)| (x - m).powi(2))
            .sum::<f64>()
            / v.len() as f64)
            .sqrt();
        residual > 0.03 * (hi - lo)
    });
    chatters.then_some(window)
}

/// The centred moving average of `v` over `window` samples (shorter at the
/// ends).
fn moving_average(v: &[f64], window: usize) -> Vec<f64> {
    let half = window / 2;
    let mut prefix = Vec::with_capacity(v.len() + 1);
    prefix.push(0.0);
    for x in v {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + x);
    }
    (0..v.len())
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(half), (i + half + 1).min(v.len()));
            (prefix[hi] - prefix[lo]) / (hi - lo) as f64
        })
        .collect()
}

/// Writes the figures of a run next to its data.
///
/// # Errors
/// [`ScenarioError::Io`] naming the file.
pub fn write_figures(dir: &Path, figures: &[Figure]) -> Result<(), ScenarioError> {
    for f in figures {
        let path = dir.join(&f.file);
        std::fs::write(&path, &f.svg).map_err(|e| ScenarioError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
    }
    Ok(())
}

/// One scenario's section of the report.
#[derive(Debug, Clone)]
pub struct ReportEntry {
    /// Scenario name.
    pub name: String,
    /// What it shows.
    pub description: String,
    /// `summary.json` content.
    pub summary: serde_json::Value,
    /// What the animation player shows (planned runs).
    pub animation: Option<super::Animation>,
    /// Its figures.
    pub figures: Vec<Figure>,
}

/// The player script of the page (once per page).
const PLAYER_JS: &str = include_str!("player.js");

/// One sentence a reader takes in at a glance: whether the run reached its
/// goal, collided, stayed within the limits, and how well it tracked.
fn outcome(summary: &serde_json::Value) -> String {
    let mut parts = Vec::new();
    let number = |key: &str| summary[key].as_f64();
    match summary["reached"].as_bool() {
        Some(true) => parts.push(format!(
            "Reached the goal ({} m from it at the end)",
            number("final_goal_distance").map_or("—".into(), significant)
        )),
        Some(false) => parts.push(format!(
            "Did not reach the goal: {} m from it at the end",
            number("final_goal_distance").map_or("—".into(), significant)
        )),
        None => {}
    }
    let tolerance = crate::scenario::COLLISION_TOLERANCE;
    let self_collided = number("min_self_clearance").is_some_and(|d| d <= tolerance);
    if summary["collided"].as_bool() == Some(true) {
        parts.push(if self_collided {
            "COLLIDED with itself".into()
        } else {
            "COLLIDED with an obstacle".into()
        });
    } else if let Some(c) = number("min_clearance") {
        parts.push(format!("no collision (closest {} m)", significant(c)));
    }
    if let (false, Some(d)) = (self_collided, number("min_self_clearance")) {
        let pair = summary["min_self_clearance_pair"]
            .as_array()
            .map(|p| {
                p.iter()
                    .filter_map(serde_json::Value::as_str)
                    .collect::<Vec<_>>()
                    .join(" and ")
            })
            .unwrap_or_default();
        parts.push(format!(
            "clear of itself (closest {} m, {pair})",
            significant(d)
        ));
    }
    match number("max_limit_violation") {
        Some(v) if v > 1e-6 => {
            parts.push(format!("VIOLATED a joint limit by {} rad", significant(v)));
        }
        Some(_) if summary["reached"].is_boolean() => parts.push("within the joint limits".into()),
        _ => {}
    }
    if let Some(e) = number("max_tracking_error") {
        parts.push(format!(
            "tracking error at most {} rad (rms {} rad)",
            significant(e),
            number("rms_tracking_error").map_or("—".into(), significant)
        ));
    }
    if parts.is_empty() {
        return String::new();
    }
    let text = parts.join("; ");
    let mut chars = text.chars();
    let first = chars
        .next()
        .map(|c| c.to_uppercase().to_string())
        .unwrap_or_default();
    format!("{first}{}.", chars.as_str())
}

/// What a reader must not miss in a run's row: a limit violated (beyond
/// 1e-6 rad), a collision, a goal not reached.
fn flags(summary: &serde_json::Value) -> Vec<&'static str> {
    let mut out = Vec::new();
    if summary["max_limit_violation"]
        .as_f64()
        .is_some_and(|v| v > 1e-6)
    {
        out.push("limit violated");
    }
    if summary["collided"].as_bool() == Some(true) {
        out.push("collided");
    }
    if summary["reached"].as_bool() == Some(false) {
        out.push("goal not reached");
    }
    out
}

/// A table cell: integers as they are, other numbers to four significant
/// digits (plain between 0.001 and 10⁴, else scientific), `—` for none.
fn cell(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Number(n) if n.is_u64() || n.is_i64() => n.to_string(),
        serde_json::Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), significant),
        serde_json::Value::Null => "—".into(),
        other => other.to_string(),
    }
}

pub(crate) fn significant(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if (1e-3..1e4).contains(&x.abs()) {
        let decimals = (3 - x.abs().log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

/// A self-contained HTML page (inline SVG, no network) with a summary table
/// and every figure.
pub fn html_report(entries: &[ReportEntry]) -> String {
    let mut out = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>manip demo</title>\n<style>body{font-family:sans-serif;max-width:1400px;margin:auto;padding:1em}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}td:first-child{text-align:left}table.thesis td{text-align:left;vertical-align:top;max-width:520px}figure{display:inline-block;margin:4px}figcaption{font-size:12px;color:#444}.outcome{font-weight:bold;color:#225522}.flagged{color:#b00000}.flag{color:#b00000;font-weight:bold}.player{margin:8px 0;padding:6px;border:1px solid #ddd;background:#fafafa}.player svg{margin-right:6px}.readout{font-family:monospace;font-size:12px}</style></head><body>\n<h1>manip demo: the bundled scenarios</h1>\n",
    );
    // summary.json key, column header with its unit.
    let keys = [
        ("steps", "steps"),
        ("final_goal_distance", "final goal distance (m)"),
        ("min_clearance", "min clearance (m)"),
        ("min_self_clearance", "min self clearance (m)"),
        ("max_joint_rate", "max joint rate (rad/s)"),
        ("max_limit_violation", "max limit violation (rad)"),
        ("reached", "reached"),
        ("collided", "collided"),
        ("max_tracking_error", "max tracking error (rad)"),
        ("rms_tracking_error", "rms tracking error (rad)"),
    ];
    out.push_str("<table id=\"summary\"><tr><th>scenario</th>");
    for (_, header) in keys {
        let _ = write!(out, "<th>{header}</th>");
    }
    out.push_str("<th>flags</th>");
    out.push_str("</tr>\n");
    for e in entries {
        // A multi-arm run: one labelled row per arm, each with its own numbers.
        let rows: Vec<(String, &serde_json::Value)> = match e.summary["arms"].as_array() {
            Some(arms) => arms
                .iter()
                .enumerate()
                .map(|(k, arm)| (format!("{} (arm {k})", e.name), arm))
                .collect(),
            None => vec![(e.name.clone(), &e.summary)],
        };
        for (label, summary) in rows {
            let _ = write!(out, "<tr><td><a href=\"#{}\">{label}</a></td>", e.name);
            for (k, _) in keys {
                let _ = write!(out, "<td>{}</td>", cell(&summary[k]));
            }
            let flagged = flags(summary).join(", ");
            let _ = write!(out, "<td class=\"flag\">{flagged}</td>");
            out.push_str("</tr>\n");
        }
    }
    out.push_str("</table>\n");
    out.push_str(&super::thesis_figures::thesis_section(entries));
    for e in entries {
        let _ = writeln!(
            out,
            "<section class=\"scenario\" id=\"{0}\">\n<h2>{0}</h2>\n<p>{1}</p>",
            e.name,
            e.description.replace('<', "&lt;")
        );
        let lines: Vec<(String, &serde_json::Value)> = match e.summary["arms"].as_array() {
            Some(arms) => arms
                .iter()
                .enumerate()
                .map(|(k, arm)| (format!("Arm {k}: "), arm))
                .collect(),
            None => vec![(String::new(), &e.summary)],
        };
        for (label, summary) in lines {
            let text = outcome(summary);
            if text.is_empty() {
                continue;
            }
            let class = if flags(summary).is_empty() {
                "outcome"
            } else {
                "outcome flagged"
            };
            let _ = writeln!(out, "<p class=\"{class}\">{label}{text}</p>");
        }
        if let Some(animation) = &e.animation {
            let _ = writeln!(
                out,
                "<div class=\"player\" data-name=\"{}\"><script type=\"application/json\">{}</script></div>",
                e.name,
                animation.to_json()
            );
        }
        for f in &e.figures {
            let _ = writeln!(
                out,
                "<figure>{}<figcaption>{}</figcaption></figure>",
                f.svg, f.caption
            );
        }
        out.push_str("</section>\n");
    }
    let _ = writeln!(out, "<script>\n{PLAYER_JS}</script>");
    out.push_str("</body></html>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::{cell, flags};

    #[test]
    fn a_violated_limit_a_collision_and_a_missed_goal_are_flagged() {
        let clean =
            serde_json::json!({"max_limit_violation": 0.0, "collided": false, "reached": true});
        assert!(flags(&clean).is_empty());
        let bad =
            serde_json::json!({"max_limit_violation": 0.343, "collided": true, "reached": false});
        assert_eq!(
            flags(&bad),
            ["limit violated", "collided", "goal not reached"]
        );
        // Tracking-only runs have no goal: nothing to flag.
        let tracking =
            serde_json::json!({"max_limit_violation": 0.0, "collided": false, "reached": null});
        assert!(flags(&tracking).is_empty());
    }

    #[test]
    fn cells_read_as_numbers_a_person_writes() {
        let cases = [
            (serde_json::json!(600), "600"),
            (serde_json::json!(0.0), "0"),
            (serde_json::json!(0.184943553), "0.1849"),
            (serde_json::json!(1.06297), "1.063"),
            (serde_json::json!(-0.5), "-0.5000"),
            (serde_json::json!(8.99998e-6), "9.000e-6"),
            (serde_json::json!(123456.0), "1.235e5"),
            (serde_json::json!(true), "true"),
            (serde_json::Value::Null, "—"),
        ];
        for (value, text) in cases {
            assert_eq!(cell(&value), text, "{value}");
        }
    }
}
