//! What the report's animation player shows of a run: the arms' link
//! segments, the obstacles and the goal at a few hundred instants, with the
//! goal distance and clearance, as the JSON the page's player reads.

use std::fmt::Write as _;

use manip_kinematics::{AngleConvention, ArmModel, PlanarChain, VecD};

use crate::run::Trajectory;
use crate::scenario::tracking::TrackingArm;
use crate::scenario::{ArmSetup, MovingPoint, ScenarioArm};
use crate::{RunOutput, Scenario};

/// Frames of an animation at most (the planner rows are thinned to these).
pub const ANIMATION_FRAMES: usize = 240;

/// An animation of a run: `dim` coordinates per point, one entry per frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// 2 (planar arms) or 3 (spatial arms).
    pub dim: usize,
    /// Time of each frame (s).
    pub t: Vec<f64>,
    /// Per arm: per frame, the link segments' end points, flattened
    /// (`links × 2 × dim` numbers a frame).
    pub arms: Vec<AnimatedArm>,
    /// Obstacles: radius and per-frame centre.
    pub obstacles: Vec<AnimatedPoint>,
    /// Goals (one per arm): per-frame position.
    pub goals: Vec<AnimatedPoint>,
    /// Goal distance of the first arm at each frame (m).
    pub goal_distance: Vec<f64>,
    /// Smallest link clearance over the arms at each frame (m; NaN without
    /// obstacles).
    pub clearance: Vec<f64>,
    /// What each arm is ("arm 0", "measured", "desired").
    pub labels: Vec<String>,
    /// Tracking runs: the largest `|q − q_d|` at each frame (rad); empty
    /// for planned runs.
    pub tracking_error: Vec<f64>,
}

/// One arm of an [`Animation`].
#[derive(Debug, Clone, PartialEq)]
pub struct AnimatedArm {
    /// Capsule radius of its links (m; 0 for lines).
    pub radius: f64,
    /// Links per frame.
    pub links: usize,
    /// `frames × links × 2 × dim` coordinates (m).
    pub segments: Vec<f64>,
}

/// A point (obstacle or goal) of an [`Animation`].
#[derive(Debug, Clone, PartialEq)]
pub struct AnimatedPoint {
    /// Ball radius (m; 0 for a point).
    pub radius: f64,
    /// `frames × dim` coordinates (m).
    pub positions: Vec<f64>,
    /// A solid's edges at the first frame, `2 × 3` coordinates each (m),
    /// moved with the point; empty for balls and points.
    pub outline: Vec<f64>,
    /// The width the edges are drawn with (m): a capsule's or cylinder's
    /// diameter, 0 for thin lines.
    pub width: f64,
}

/// The edges of `point`'s solid at `t = 0` and their width: a box's twelve,
/// a capsule's or cylinder's axis, a square of a half-space's plane, a
/// hull's edges.
fn outline(point: &MovingPoint) -> (Vec<f64>, f64) {
    use manip_kinematics::SpatialShape;
    let Ok(Some(solid)) = point.solid("obstacle") else {
        return (Vec::new(), 0.0);
    };
    let pose = solid.pose();
    let at = |x: f64, y: f64, z: f64| pose * manip_kinematics::nalgebra::Point3::new(x, y, z);
    let mut edges: Vec<f64> = Vec::new();
    let mut push = |a: manip_kinematics::nalgebra::Point3<f64>,
                    b: manip_kinematics::nalgebra::Point3<f64>| {
        edges.extend_from_slice(&[a.x, a.y, a.z, b.x, b.y, b.z]);
    };
    let mut width = 0.0;
    match solid.shape() {
        SpatialShape::Cuboid(c) => {
            let h = c.half_extents;
            let corner = |i: usize| {
                let sign = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                at(sign(1) * h.x, sign(2) * h.y, sign(4) * h.z)
            };
            for i in 0..8 {
                for bit in [1, 2, 4] {
                    if i & bit == 0 {
                        push(corner(i), corner(i | bit));
                    }
                }
            }
        }
        SpatialShape::Capsule(c) => {
            push(pose * c.segment.a, pose * c.segment.b);
            width = 2.0 * c.radius;
        }
        SpatialShape::Cylinder(c) => {
            push(at(0.0, -c.half_height, 0.0), at(0.0, c.half_height, 0.0));
            width = 2.0 * c.radius;
        }
        SpatialShape::HalfSpace(h) => {
            // A square of the plane, 1.2 m a side, around the point.
            let n = h.normal.into_inner();
            let u = n
                .cross(&if n.x.abs() < 0.9 {
                    manip_kinematics::nalgebra::Vector3::x()
                } else {
                    manip_kinematics::nalgebra::Vector3::y()
                })
                .normalize();
            let v = n.cross(&u);
            let corner = |a: f64, b: f64| at(0.0, 0.0, 0.0) + (u * a + v * b) * 0.6;
            let square = [
                corner(-1.0, -1.0),
                corner(1.0, -1.0),
                corner(1.0, 1.0),
                corner(-1.0, 1.0),
            ];
            for k in 0..4 {
                push(square[k], square[(k + 1) % 4]);
            }
        }
        SpatialShape::ConvexHull(hull) => {
            let points = hull.points();
            for e in hull.edges() {
                let (a, b) = (e.vertices[0] as usize, e.vertices[1] as usize);
                push(pose * points[a], pose * points[b]);
            }
        }
        SpatialShape::Ball(_) => {}
    }
    (edges, width)
}

/// The rows of a trajectory an animation shows: evenly spaced, the first
/// and the last included.
fn frame_rows(rows: usize) -> Vec<usize> {
    if rows <= ANIMATION_FRAMES {
        return (0..rows).collect();
    }
    (0..ANIMATION_FRAMES)
        .map(|k| k * (rows - 1) / (ANIMATION_FRAMES - 1))
        .collect()
}

fn push_point<const D: usize>(out: &mut Vec<f64>, p: &VecD<D>) {
    out.extend(p.iter().copied());
}

/// The link segments of `arm` at the trajectory rows `rows`.
fn arm_segments<const D: usize, A: ArmModel<D>>(
    arm: &A,
    trajectory: &Trajectory,
    rows: &[usize],
) -> (usize, Vec<f64>) {
    let n = arm.dof();
    let links = arm.link_count();
    let mut ws = arm.new_workspace();
    let mut out = Vec::with_capacity(rows.len() * links * 2 * D);
    for &r in rows {
        let q = &trajectory.row(r)[1..=n];
        if arm.update(&mut ws, q).is_err() {
            // A row that cannot be drawn repeats nothing: NaN hides it.
            out.extend(std::iter::repeat_n(f64::NAN, links * 2 * D));
            continue;
        }
        for link in 0..links {
            let (a, b) = arm.link_segment(&ws, link);
            push_point(&mut out, &a);
            push_point(&mut out, &b);
        }
    }
    (links, out)
}

fn point_track<const D: usize>(point: &MovingPoint, times: &[f64]) -> AnimatedPoint {
    let mut positions = Vec::with_capacity(times.len() * D);
    for &t in times {
        push_point(&mut positions, &point.at::<D>(t));
    }
    let (outline, width) = if D == 3 {
        outline(point)
    } else {
        (Vec::new(), 0.0)
    };
    AnimatedPoint {
        radius: point.radius,
        positions,
        outline,
        width,
    }
}

/// The rows of `q` (one per frame, `n` values each) as link segments of
/// `arm`.
fn chain_segments(arm: &PlanarChain, rows: &[Vec<f64>]) -> Vec<f64> {
    let links = arm.link_count();
    let mut ws = arm.new_workspace();
    let mut out = Vec::with_capacity(rows.len() * links * 4);
    for q in rows {
        if arm.update(&mut ws, q).is_err() {
            out.extend(std::iter::repeat_n(f64::NAN, links * 4));
            continue;
        }
        for link in 0..links {
            let (a, b) = arm.link_segment(&ws, link);
            push_point(&mut out, &a);
            push_point(&mut out, &b);
        }
    }
    out
}

/// A tracking-only run of the geared planar arm: the measured arm and the
/// desired one, drawn from the link lengths in absolute angles.
fn tracking_animation(scenario: &Scenario, run: &RunOutput) -> Option<Animation> {
    let tracked = run.tracking.as_ref()?;
    let TrackingArm::Geared(geared) = &scenario.tracking.as_ref()?.arm else {
        return None;
    };
    let arm = PlanarChain::new(
        geared.model.link_lengths(),
        manip_kinematics::Vec2::zeros(),
        AngleConvention::Absolute,
    )
    .ok()?;
    let r = &tracked.record;
    let n = r.dof;
    let rows = frame_rows(r.len());
    let pick = |v: &[f64]| -> Vec<Vec<f64>> {
        rows.iter()
            .map(|&k| v[k * n..(k + 1) * n].to_vec())
            .collect()
    };
    let (measured, desired) = (pick(&r.q), pick(&r.q_des));
    let tracking_error = measured
        .iter()
        .zip(&desired)
        .map(|(q, d)| {
            q.iter()
                .zip(d)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let links = arm.link_count();
    Some(Animation {
        dim: 2,
        t: rows.iter().map(|&k| r.t[k]).collect(),
        arms: vec![
            AnimatedArm {
                radius: 0.0,
                links,
                segments: chain_segments(&arm, &measured),
            },
            AnimatedArm {
                radius: 0.0,
                links,
                segments: chain_segments(&arm, &desired),
            },
        ],
        obstacles: Vec::new(),
        goals: Vec::new(),
        goal_distance: vec![f64::NAN; rows.len()],
        clearance: vec![f64::NAN; rows.len()],
        labels: vec!["measured".into(), "desired".into()],
        tracking_error,
    })
}

/// The animation of a run: the planned arms, or for a tracking-only run of
/// the geared planar arm its measured and desired motion.
pub fn animation(scenario: &Scenario, run: &RunOutput) -> Option<Animation> {
    if run.arms.is_empty() {
        return tracking_animation(scenario, run);
    }
    let first = run.arms.first()?;
    let rows = frame_rows(first.trajectory.rows());
    let t_column = first.trajectory.column("t")?;
    let t: Vec<f64> = rows.iter().map(|&r| t_column[r]).collect();
    let dim = match scenario.arms.first()?.arm {
        ScenarioArm::Planar(_) => 2,
        ScenarioArm::Spatial(..) | ScenarioArm::Tree(..) => 3,
    };
    let mut arms = Vec::new();
    let mut obstacles: Vec<&MovingPoint> = Vec::new();
    let mut clearance = vec![f64::INFINITY; rows.len()];
    for (setup, arm_run) in scenario.arms.iter().zip(&run.arms) {
        let trajectory = &arm_run.trajectory;
        let (links, segments) = match &setup.arm {
            ScenarioArm::Planar(arm) => arm_segments::<2, _>(arm, trajectory, &rows),
            ScenarioArm::Spatial(arm, _) => arm_segments::<3, _>(arm, trajectory, &rows),
            ScenarioArm::Tree(arm, _) => arm_segments::<3, _>(arm, trajectory, &rows),
        };
        let radius = match &setup.arm {
            ScenarioArm::Planar(_) => 0.0,
            ScenarioArm::Spatial(_, r) | ScenarioArm::Tree(_, r) => *r,
        };
        arms.push(AnimatedArm {
            radius,
            links,
            segments,
        });
        for o in &setup.obstacles {
            if !obstacles.contains(&o) {
                obstacles.push(o);
            }
        }
        if let Some(c) = trajectory.column("clearance") {
            for (k, &r) in rows.iter().enumerate() {
                clearance[k] = clearance[k].min(c[r]);
            }
        }
    }
    let clearance = clearance
        .into_iter()
        .map(|c| if c.is_finite() { c } else { f64::NAN })
        .collect();
    let track = |p: &MovingPoint| match dim {
        2 => point_track::<2>(p, &t),
        _ => point_track::<3>(p, &t),
    };
    let goal_distance = first
        .trajectory
        .column("goal_distance")
        .map(|g| rows.iter().map(|&r| g[r]).collect())
        .unwrap_or_default();
    let labels = (0..arms.len()).map(|k| format!("arm {k}")).collect();
    Some(Animation {
        dim,
        labels,
        tracking_error: Vec::new(),
        obstacles: obstacles.into_iter().map(track).collect(),
        goals: scenario
            .arms
            .iter()
            .flat_map(|a: &ArmSetup| std::iter::once(&a.goal).chain(&a.more_goals))
            .map(track)
            .collect(),
        t,
        arms,
        goal_distance,
        clearance,
    })
}

/// A number for the player: 5 significant digits, `null` when not finite.
fn number(out: &mut String, x: f64) {
    if x.is_finite() {
        let _ = write!(out, "{}", (x * 1e5).round() / 1e5);
    } else {
        out.push_str("null");
    }
}

fn array(out: &mut String, values: &[f64]) {
    out.push('[');
    for (i, &v) in values.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        number(out, v);
    }
    out.push(']');
}

impl Animation {
    /// The JSON the page's player reads (positions rounded to 10 µm).
    pub fn to_json(&self) -> String {
        let mut out = String::with_capacity(64 * 1024);
        let _ = write!(out, "{{\"dim\":{},\"t\":", self.dim);
        array(&mut out, &self.t);
        out.push_str(",\"arms\":[");
        for (i, arm) in self.arms.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            out.push_str("{\"radius\":");
            number(&mut out, arm.radius);
            let _ = write!(out, ",\"links\":{},\"segments\":", arm.links);
            array(&mut out, &arm.segments);
            out.push('}');
        }
        out.push(']');
        for (name, points) in [("obstacles", &self.obstacles), ("goals", &self.goals)] {
            let _ = write!(out, ",\"{name}\":[");
            for (i, p) in points.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str("{\"radius\":");
                number(&mut out, p.radius);
                out.push_str(",\"positions\":");
                array(&mut out, &p.positions);
                if !p.outline.is_empty() {
                    out.push_str(",\"outline\":");
                    array(&mut out, &p.outline);
                    out.push_str(",\"width\":");
                    number(&mut out, p.width);
                }
                out.push('}');
            }
            out.push(']');
        }
        out.push_str(",\"goal_distance\":");
        array(&mut out, &self.goal_distance);
        out.push_str(",\"clearance\":");
        array(&mut out, &self.clearance);
        out.push_str(",\"tracking_error\":");
        array(&mut out, &self.tracking_error);
        out.push_str(",\"labels\":[");
        for (i, label) in self.labels.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "\"{}\"", label.replace(['"', '\\', '<'], ""));
        }
        out.push_str("]}");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::{ANIMATION_FRAMES, frame_rows};

    #[test]
    fn frames_keep_the_first_and_the_last_row() {
        assert_eq!(frame_rows(3), [0, 1, 2]);
        let rows = frame_rows(1001);
        assert_eq!(rows.len(), ANIMATION_FRAMES);
        assert_eq!((rows[0], *rows.last().unwrap()), (0, 1000));
        assert!(rows.windows(2).all(|w| w[0] < w[1]));
    }
}
