//! The IK front end: tasks by priority level, joint limits and obstacles on
//! one [`Robot`], resolved by one of three resolvers, a step at a time.

mod ik_error;
mod ik_limits;
mod ik_report;
mod ik_settings;
mod ik_task;

pub use ik_error::IkError;
pub use ik_limits::IkLimits;
pub use ik_report::IkReport;
pub use ik_settings::{IkResolver, IkSettings};
pub use ik_task::{IkTarget, IkTask};

use manip_kinematics::nalgebra::DMatrix;
use manip_kinematics::{
    ArmModel, CollisionWorkspace, FrameId, FrameReference, Pose3, ProximityWorkspace,
    SpatialObstacle, Vec3, compute_spatial_link_clearances, rotation_vector,
};
use manip_robot::{Robot, RobotWorkspace, nearest_names};

use crate::pseudo_inverse::InverseMethod;
use crate::{LimitRows, QpResolver, QpSettings, SnsPriority, TaskPrioritySettings, TaskRows};
use ik_limits::rate_bounds;

/// A task of an [`Ik`], as [`Ik::add_task`] returned it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TaskId(usize);

#[derive(Debug, Clone)]
struct Slot {
    task: IkTask,
    frame: Option<FrameId>,
    level: usize,
    /// The task's level in the stack (the levels used, in order).
    stack_level: usize,
    /// Its first row in that level.
    offset: usize,
}

/// Where a distance constraint comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Candidate {
    /// The link of this rank by clearance to the obstacles.
    Obstacle(usize),
    /// This entry of the self-distances.
    SelfPair(usize),
}

#[derive(Debug, Clone)]
struct NamedObstacle {
    name: String,
    velocity: Vec3,
}

/// Velocity IK on one robot: frame and posture tasks by priority level,
/// the robot's joint limits, and obstacles kept at a distance. Each
/// [`Ik::step`] finds the joint rates for one step of `dt`;
/// [`Ik::integrate`] applies them within the position limits. Stepping
/// allocates nothing; adding tasks and obstacles sizes the buffers.
///
/// ```
/// use manip_kinematics::Vec3;
/// use manip_planning::{Ik, IkTask};
/// use manip_robot::Robot;
/// let robot = Robot::from_urdf_str("planar", manip_robot::doc_urdf())?;
/// let mut ik = Ik::new(&robot)?;
/// ik.add_task(0, IkTask::position("tip", Vec3::new(0.4, 0.3, 0.0)))?;
/// let (mut ws, mut q) = (robot.new_workspace(), vec![0.3, 0.6, 0.9]);
/// for _ in 0..200 {
///     ik.step(&mut ws, &q, 0.01)?;
///     ik.integrate(&mut q, 0.01)?;
/// }
/// assert!(ik.step(&mut ws, &q, 0.01)?.position_error < 1e-6);
/// # Ok::<(), manip_planning::IkError>(())
/// ```
#[derive(Debug)]
pub struct Ik {
    robot: Robot,
    settings: IkSettings,
    limits: IkLimits,
    speed_limits: Vec<f64>,
    slots: Vec<Slot>,
    obstacles: Vec<SpatialObstacle>,
    named: Vec<NamedObstacle>,
    // Buffers, sized by `rebuild`.
    level_rows: Vec<usize>,
    /// The distance rows (slot 0, swapped in from `distance_rows`) and the
    /// task levels.
    stack: Vec<TaskRows>,
    /// `distance_rows[a]`: `a` rows.
    distance_rows: Vec<TaskRows>,
    /// `sns[a]`: the stack with `a` distance rows on top.
    sns: Vec<SnsPriority>,
    qp: Option<QpResolver>,
    limit_rows: LimitRows,
    proximity: ProximityWorkspace<3>,
    /// Candidate distance constraints `g q̇ ≤ h`, nearest first.
    damper_g: DMatrix<f64>,
    damper_h: Vec<f64>,
    damper_active: Vec<bool>,
    point_jacobian: DMatrix<f64>,
    /// Distances within the influence distance, before the nearest are
    /// taken.
    candidates: Vec<(f64, Candidate)>,
    collision_ws: Option<CollisionWorkspace>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    velocity: Vec<f64>,
    previous: Vec<f64>,
}

impl Ik {
    /// An IK problem on `robot` with the default settings and limits and no
    /// tasks yet.
    ///
    /// # Errors
    /// [`IkError::Planning`] for a robot without joints.
    pub fn new(robot: &Robot) -> Result<Ik, IkError> {
        let n = robot.dof();
        let mut ik = Ik {
            robot: robot.clone(),
            settings: IkSettings::default(),
            limits: IkLimits::default(),
            speed_limits: robot.joint_limits().iter().map(|l| l.velocity).collect(),
            slots: Vec::new(),
            obstacles: Vec::new(),
            named: Vec::new(),
            level_rows: Vec::new(),
            stack: Vec::new(),
            distance_rows: Vec::new(),
            sns: Vec::new(),
            qp: None,
            limit_rows: LimitRows::new(n, 0),
            proximity: ProximityWorkspace::new(robot.chain().link_count()),
            damper_g: DMatrix::zeros(0, n),
            damper_h: Vec::new(),
            damper_active: Vec::new(),
            point_jacobian: DMatrix::zeros(3, n),
            candidates: Vec::new(),
            collision_ws: None,
            lower: vec![0.0; n],
            upper: vec![0.0; n],
            velocity: vec![0.0; n],
            previous: vec![0.0; n],
        };
        ik.rebuild()?;
        Ok(ik)
    }

    /// The same problem with other settings.
    ///
    /// # Errors
    /// [`IkError::InvalidSetting`] naming the bad setting.
    pub fn with_settings(mut self, settings: IkSettings) -> Result<Ik, IkError> {
        let positive = [
            ("singularity_damping", settings.singularity_damping),
            ("influence_distance", settings.influence_distance),
            ("approach_speed", settings.approach_speed),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(IkError::InvalidSetting {
                    name,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        if !(settings.safety_distance.is_finite()
            && settings.safety_distance < settings.influence_distance)
        {
            return Err(IkError::InvalidSetting {
                name: "safety_distance",
                value: settings.safety_distance,
                reason: "must be finite and below influence_distance",
            });
        }
        self.settings = settings;
        self.rebuild()?;
        Ok(self)
    }

    /// The same problem keeping other limits.
    ///
    /// # Errors
    /// [`IkError::InvalidSetting`] for a negative or non-finite margin.
    pub fn with_limits(mut self, limits: IkLimits) -> Result<Ik, IkError> {
        if !(limits.position_margin.is_finite() && limits.position_margin >= 0.0) {
            return Err(IkError::InvalidSetting {
                name: "position_margin",
                value: limits.position_margin,
                reason: "must be finite and ≥ 0",
            });
        }
        self.limits = limits;
        Ok(self)
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The settings.
    pub fn settings(&self) -> &IkSettings {
        &self.settings
    }

    /// Adds `task` at priority `level` (0 the highest; tasks of one level
    /// trade off by their weights).
    ///
    /// # Errors
    /// An unknown frame ([`IkError::Robot`] naming the nearest frames), a
    /// non-finite target, a posture of the wrong length, a weight that is
    /// not > 0 or a gain outside (0, 1].
    pub fn add_task(&mut self, level: usize, task: IkTask) -> Result<TaskId, IkError> {
        let frame = match task.target {
            IkTarget::Posture(_) => None,
            _ => Some(self.robot.frame(&task.frame)?),
        };
        self.check_target(&task.target)?;
        if !(task.weight.is_finite() && task.weight > 0.0) {
            return Err(IkError::InvalidSetting {
                name: "weight",
                value: task.weight,
                reason: "must be finite and > 0",
            });
        }
        if !(task.gain > 0.0 && task.gain <= 1.0) {
            return Err(IkError::InvalidSetting {
                name: "gain",
                value: task.gain,
                reason: "must be in (0, 1]",
            });
        }
        self.slots.push(Slot {
            task,
            frame,
            level,
            stack_level: 0,
            offset: 0,
        });
        self.rebuild()?;
        Ok(TaskId(self.slots.len() - 1))
    }

    /// Gives task `id` a new target of its kind (allocates nothing).
    ///
    /// # Errors
    /// An unknown task, a target of another kind, non-finite values or a
    /// posture of the wrong length.
    pub fn set_target(&mut self, id: TaskId, target: IkTarget) -> Result<(), IkError> {
        self.check_target(&target)?;
        let count = self.slots.len();
        let slot = self.slots.get_mut(id.0).ok_or_else(|| IkError::Unknown {
            what: "task",
            name: id.0.to_string(),
            nearest: (0..count).map(|i| i.to_string()).collect(),
        })?;
        if std::mem::discriminant(&slot.task.target) != std::mem::discriminant(&target) {
            return Err(IkError::TargetKind {
                task: id.0,
                expected: slot.task.target.kind(),
                given: target.kind(),
            });
        }
        match (&mut slot.task.target, target) {
            (IkTarget::Posture(old), IkTarget::Posture(new)) => old.copy_from_slice(&new),
            (old, new) => *old = new,
        }
        Ok(())
    }

    fn check_target(&self, target: &IkTarget) -> Result<(), IkError> {
        match target {
            IkTarget::Pose(p) => {
                not_finite("target position", p.translation.vector.as_slice())?;
                not_finite("target rotation", p.rotation.matrix().as_slice())
            }
            IkTarget::Position(p) => not_finite("target position", p.as_slice()),
            IkTarget::Orientation(r) => not_finite("target rotation", r.matrix().as_slice()),
            IkTarget::Posture(q) => {
                if q.len() != self.robot.dof() {
                    return Err(IkError::WrongLength {
                        what: "posture",
                        expected: self.robot.dof(),
                        got: q.len(),
                    });
                }
                not_finite("posture", q)
            }
        }
    }

    /// Keeps every link at least the safety distance from `obstacle`,
    /// called `name` for later changes.
    ///
    /// # Errors
    /// [`IkError::DuplicateObstacle`] for a name taken already.
    pub fn add_obstacle(&mut self, name: &str, obstacle: SpatialObstacle) -> Result<(), IkError> {
        if self.named.iter().any(|o| o.name == name) {
            return Err(IkError::DuplicateObstacle {
                name: name.to_owned(),
            });
        }
        self.obstacles.push(obstacle);
        self.named.push(NamedObstacle {
            name: name.to_owned(),
            velocity: Vec3::zeros(),
        });
        self.rebuild()
    }

    fn obstacle_index(&self, name: &str) -> Result<usize, IkError> {
        self.named
            .iter()
            .position(|o| o.name == name)
            .ok_or_else(|| IkError::Unknown {
                what: "obstacle",
                name: name.to_owned(),
                nearest: nearest_names(name, self.named.iter().map(|o| o.name.as_str()), 4),
            })
    }

    /// Moves obstacle `name` to `world_from_shape`.
    ///
    /// # Errors
    /// An unknown name (with the nearest ones), a non-finite pose.
    pub fn set_obstacle_pose(
        &mut self,
        name: &str,
        world_from_shape: &Pose3,
    ) -> Result<(), IkError> {
        let i = self.obstacle_index(name)?;
        self.obstacles[i]
            .set_pose(world_from_shape)
            .map_err(|e| IkError::Robot(e.into()))
    }

    /// The velocity of obstacle `name` (m/s; zero until set): a link it
    /// moves towards gets out of its way.
    ///
    /// # Errors
    /// An unknown name, a non-finite velocity.
    pub fn set_obstacle_velocity(&mut self, name: &str, velocity: Vec3) -> Result<(), IkError> {
        let i = self.obstacle_index(name)?;
        not_finite("obstacle velocity", velocity.as_slice())?;
        self.named[i].velocity = velocity;
        Ok(())
    }

    /// Limits joint `joint` to `speed` (rad/s or m/s, > 0) instead of the
    /// robot's speed limit.
    ///
    /// # Errors
    /// An unknown joint (with the nearest names), a speed that is not > 0.
    pub fn set_speed_limit(&mut self, joint: &str, speed: f64) -> Result<(), IkError> {
        let i = self
            .robot
            .joint_names()
            .position(|j| j == joint)
            .ok_or_else(|| IkError::Unknown {
                what: "joint",
                name: joint.to_owned(),
                nearest: nearest_names(joint, self.robot.joint_names(), 4),
            })?;
        if speed.is_nan() || speed <= 0.0 {
            return Err(IkError::InvalidSetting {
                name: "speed limit",
                value: speed,
                reason: "must be > 0",
            });
        }
        self.speed_limits[i] = speed;
        Ok(())
    }

    /// Sizes the buffers for the tasks, obstacles and settings there are.
    fn rebuild(&mut self) -> Result<(), IkError> {
        let n = self.robot.dof();
        let mut levels: Vec<usize> = self.slots.iter().map(|s| s.level).collect();
        levels.sort_unstable();
        levels.dedup();
        self.level_rows = vec![0; levels.len()];
        for slot in &mut self.slots {
            slot.stack_level = levels.binary_search(&slot.level).unwrap_or(0);
            slot.offset = self.level_rows[slot.stack_level];
            self.level_rows[slot.stack_level] += slot.task.rows(n);
        }
        let self_pairs = if self.settings.self_collision {
            self.robot.collision().map_or(0, |m| m.pairs().len())
        } else {
            0
        };
        let dampers = if self.obstacles.is_empty() && self_pairs == 0 {
            0
        } else {
            self.settings.max_distance_constraints
        };
        self.candidates = Vec::with_capacity(self.robot.chain().link_count() + self_pairs);
        self.collision_ws = self
            .robot
            .collision()
            .filter(|_| self.settings.self_collision)
            .map(manip_kinematics::CollisionModel::new_workspace);
        self.stack = std::iter::once(TaskRows::new(0, n))
            .chain(self.level_rows.iter().map(|&m| TaskRows::new(m, n)))
            .collect();
        self.distance_rows = (0..=dampers).map(|a| TaskRows::new(a, n)).collect();
        let tp = TaskPrioritySettings {
            inverse: InverseMethod::Adaptive {
                max_damping: self.settings.singularity_damping,
                threshold: self.settings.singularity_damping,
            },
            singular_values: false,
            ..TaskPrioritySettings::default()
        };
        self.sns = (0..=dampers)
            .map(|a| {
                let rows: Vec<usize> = std::iter::once(a)
                    .filter(|&a| a > 0)
                    .chain(self.level_rows.iter().copied())
                    .collect();
                SnsPriority::new(n, &rows, tp)
            })
            .collect::<Result<_, _>>()?;
        self.limit_rows = LimitRows::new(n, dampers);
        self.qp = match self.settings.resolver {
            _ if self.level_rows.is_empty() => None,
            IkResolver::TaskPriority => None,
            IkResolver::Qp => Some(QpResolver::new(
                n,
                &self.level_rows,
                &self.limit_rows.kinds,
                QpSettings::default(),
            )?),
            IkResolver::WeightedLeastSquares => Some(QpResolver::weighted(
                n,
                &self.level_rows,
                &vec![1.0; self.level_rows.len()],
                &self.limit_rows.kinds,
                QpSettings::default(),
            )?),
        };
        self.damper_g = DMatrix::zeros(dampers, n);
        self.damper_h = vec![0.0; dampers];
        self.damper_active = vec![false; dampers];
        Ok(())
    }

    /// The joint rates of the last step.
    pub fn velocity(&self) -> &[f64] {
        &self.velocity
    }

    /// Forgets the rate of the last step (the acceleration limits then
    /// start from rest).
    pub fn reset(&mut self) {
        self.previous.fill(0.0);
        self.velocity.fill(0.0);
    }

    /// `q ← q + dt q̇` with the rates of the last step, within the position
    /// limits.
    ///
    /// # Errors
    /// Wrong length or non-finite `q`, a non-finite `dt`.
    pub fn integrate(&self, q: &mut [f64], dt: f64) -> Result<(), IkError> {
        Ok(self.robot.integrate(q, &self.velocity, dt)?)
    }

    /// The joint rates for one step of `dt` (s) from `q`: the tasks by
    /// priority within the limits, away from the obstacles. Read them with
    /// [`Ik::velocity`]; apply them with [`Ik::integrate`]. Allocates
    /// nothing.
    ///
    /// # Errors
    /// Wrong length or non-finite `q`, a `dt` that is not finite and > 0, a
    /// resolver failure.
    pub fn step(
        &mut self,
        ws: &mut RobotWorkspace,
        q: &[f64],
        dt: f64,
    ) -> Result<IkReport, IkError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(IkError::InvalidSetting {
                name: "dt",
                value: dt,
                reason: "must be finite and > 0",
            });
        }
        self.robot.update(ws, q)?;
        let mut report = IkReport {
            clearance: f64::INFINITY,
            self_clearance: f64::INFINITY,
            scale: 1.0,
            levels_met: self.level_rows.len(),
            ..IkReport::default()
        };
        self.write_tasks(ws, q, dt, &mut report);
        self.write_bounds(q, dt);
        let candidates = self.write_distance_constraints(ws, &mut report)?;
        if self.level_rows.is_empty() && candidates == 0 {
            for i in 0..q.len() {
                self.velocity[i] = 0.0f64.clamp(self.lower[i], self.upper[i]);
            }
        } else if let Some(qp) = self.qp.as_mut() {
            write_limit_rows(
                &mut self.limit_rows,
                &self.lower,
                &self.upper,
                &self.damper_g,
                &self.damper_h[..candidates],
            );
            let rates = qp.solve(&self.stack[1..], &self.limit_rows)?;
            self.velocity.copy_from_slice(rates);
            for i in 0..q.len() {
                self.velocity[i] = self.velocity[i].clamp(self.lower[i], self.upper[i]);
            }
            report.active_distance_constraints = (0..candidates)
                .filter(|&k| self.distance_rate(k) >= self.damper_h[k] - 1e-9)
                .count();
        } else {
            self.solve_task_priority(candidates, &mut report)?;
        }
        self.previous.copy_from_slice(&self.velocity);
        Ok(report)
    }

    fn write_tasks(&mut self, ws: &RobotWorkspace, q: &[f64], dt: f64, report: &mut IkReport) {
        let chain = self.robot.chain();
        let n = chain.dof();
        for slot in &self.slots {
            let rows = &mut self.stack[1 + slot.stack_level];
            let (w, k) = (slot.task.weight, slot.task.gain / dt);
            let o = slot.offset;
            if let IkTarget::Posture(target) = &slot.task.target {
                for i in 0..n {
                    for j in 0..n {
                        rows.jacobian[(o + i, j)] = if i == j { w } else { 0.0 };
                    }
                    rows.rate[o + i] = w * k * (target[i] - q[i]);
                }
                continue;
            }
            let Some(id) = slot.frame else { continue };
            let pose = chain.frame_placement(ws.kinematics(), id);
            let (dp, dr) = match &slot.task.target {
                IkTarget::Pose(t) => (
                    t.translation.vector - pose.translation.vector,
                    rotation_vector(&(t.rotation * pose.rotation.inverse())),
                ),
                IkTarget::Position(p) => (p - pose.translation.vector, Vec3::zeros()),
                IkTarget::Orientation(r) => (
                    Vec3::zeros(),
                    rotation_vector(&(r * pose.rotation.inverse())),
                ),
                IkTarget::Posture(_) => unreachable!("handled above"),
            };
            let (linear, angular) = match slot.task.target {
                IkTarget::Pose(_) => (Some(0), Some(3)),
                IkTarget::Position(_) => (Some(0), None),
                _ => (None, Some(0)),
            };
            if let Some(r0) = linear {
                report.position_error = report.position_error.max(dp.norm());
                for r in 0..3 {
                    rows.rate[o + r0 + r] = w * k * dp[r];
                }
            }
            if let Some(r0) = angular {
                report.orientation_error = report.orientation_error.max(dr.norm());
                for r in 0..3 {
                    rows.rate[o + r0 + r] = w * k * dr[r];
                }
            }
            for j in 0..n {
                let (v, a) = chain.frame_jacobian_column(
                    ws.kinematics(),
                    id,
                    &pose,
                    j,
                    FrameReference::WorldAligned,
                );
                for r in 0..3 {
                    if let Some(r0) = linear {
                        rows.jacobian[(o + r0 + r, j)] = w * v[r];
                    }
                    if let Some(r0) = angular {
                        rows.jacobian[(o + r0 + r, j)] = w * a[r];
                    }
                }
            }
        }
    }

    fn write_bounds(&mut self, q: &[f64], dt: f64) {
        let accelerations = self.robot.acceleration_limits();
        for (i, joint) in self.robot.joint_limits().iter().enumerate() {
            (self.lower[i], self.upper[i]) = rate_bounds(
                &self.limits,
                joint,
                accelerations[i],
                self.speed_limits[i],
                q[i],
                self.previous[i],
                dt,
            );
        }
    }

    /// The distance constraints of the nearest links within the influence
    /// distance, nearest first; returns how many.
    /// The distance constraints of the nearest link–obstacle and self pairs
    /// within the influence distance, nearest first, at most
    /// `max_distance_constraints`; returns how many.
    fn write_distance_constraints(
        &mut self,
        ws: &RobotWorkspace,
        report: &mut IkReport,
    ) -> Result<usize, IkError> {
        self.candidates.clear();
        let s = self.settings;
        let chain = self.robot.chain();
        if !self.obstacles.is_empty() {
            compute_spatial_link_clearances(
                chain,
                ws.kinematics(),
                self.robot.link_radii(),
                &self.obstacles,
                &mut self.proximity,
            );
            report.clearance = self.proximity.min_distance();
            for rank in 0..self.proximity.order().len() {
                let c = self.proximity.nearest(rank);
                if c.distance.is_nan()
                    || c.distance >= s.influence_distance
                    || c.direction.norm() == 0.0
                {
                    break;
                }
                self.candidates
                    .push((c.distance, Candidate::Obstacle(rank)));
            }
        }
        if let (Some(model), Some(cws), true) = (
            self.robot.collision(),
            self.collision_ws.as_mut(),
            s.self_collision,
        ) {
            let pairs = model
                .self_distances(chain, ws.kinematics(), s.influence_distance, cws)
                .map_err(|e| IkError::Robot(e.into()))?;
            report.self_clearance = pairs.first().map_or(f64::INFINITY, |p| p.distance);
            for (k, p) in pairs.iter().enumerate() {
                self.candidates.push((p.distance, Candidate::SelfPair(k)));
            }
        }
        self.candidates
            .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let count = self.candidates.len().min(self.damper_h.len());
        let n = chain.dof();
        let bound = |d: f64| {
            s.approach_speed * (d - s.safety_distance) / (s.influence_distance - s.safety_distance)
        };
        for k in 0..count {
            match self.candidates[k].1 {
                Candidate::Obstacle(rank) => {
                    let c = self.proximity.nearest(rank);
                    chain.point_jacobian(
                        ws.kinematics(),
                        c.link,
                        &c.arm_point,
                        self.point_jacobian.as_view_mut(),
                    );
                    let u = c.direction;
                    for j in 0..n {
                        self.damper_g[(k, j)] =
                            (0..3).map(|r| u[r] * self.point_jacobian[(r, j)]).sum();
                    }
                    let v = c.obstacle.map_or(Vec3::zeros(), |o| self.named[o].velocity);
                    self.damper_h[k] = bound(c.distance) + u.dot(&v);
                }
                Candidate::SelfPair(index) => {
                    let (Some(model), Some(cws)) =
                        (self.robot.collision(), self.collision_ws.as_ref())
                    else {
                        continue;
                    };
                    let p = &cws.distances()[index];
                    // ḋ = n·(J_b − J_a) q̇: the damper bounds −ḋ.
                    crate::self_collision::write_pair_gradient(
                        chain,
                        ws.kinematics(),
                        model,
                        p,
                        &mut self.point_jacobian,
                        &mut self.damper_g,
                        k,
                    );
                    for j in 0..n {
                        self.damper_g[(k, j)] = -self.damper_g[(k, j)];
                    }
                    self.damper_h[k] = bound(p.distance);
                }
            }
        }
        Ok(count)
    }

    fn distance_rate(&self, k: usize) -> f64 {
        (0..self.velocity.len())
            .map(|j| self.damper_g[(k, j)] * self.velocity[j])
            .sum()
    }

    /// Strict priorities by SNS; a distance constraint that the rates would
    /// break joins the top level at its bound, and the stack is solved
    /// again.
    fn solve_task_priority(
        &mut self,
        candidates: usize,
        report: &mut IkReport,
    ) -> Result<(), IkError> {
        let n = self.robot.dof();
        self.damper_active.fill(false);
        let mut active = 0;
        loop {
            let rows = &mut self.distance_rows[active];
            let mut r = 0;
            for k in 0..candidates {
                if self.damper_active[k] {
                    for j in 0..n {
                        rows.jacobian[(r, j)] = self.damper_g[(k, j)];
                    }
                    rows.rate[r] = self.damper_h[k];
                    r += 1;
                }
            }
            std::mem::swap(&mut self.stack[0], &mut self.distance_rows[active]);
            let tasks = if active == 0 {
                &self.stack[1..]
            } else {
                &self.stack[..]
            };
            let solved = self.sns[active].solve(tasks, &self.lower, &self.upper);
            std::mem::swap(&mut self.stack[0], &mut self.distance_rows[active]);
            let sns = solved?;
            self.velocity.copy_from_slice(self.sns[active].rates());
            report.saturated_joints = sns.saturated;
            report.scale = sns.scale;
            report.levels_met = sns.levels_met.saturating_sub(usize::from(active > 0));
            // The most violated constraint joins, one at a time (rows of
            // neighbouring links are nearly parallel: adding them together
            // would make the top level near singular).
            let worst = (0..candidates)
                .filter(|&k| !self.damper_active[k])
                .map(|k| (k, self.distance_rate(k) - self.damper_h[k]))
                .filter(|(_, excess)| *excess > 1e-9)
                .max_by(|a, b| a.1.total_cmp(&b.1));
            let Some((k, _)) = worst else { break };
            self.damper_active[k] = true;
            active += 1;
        }
        report.active_distance_constraints = active;
        Ok(())
    }
}

fn not_finite(what: &'static str, values: &[f64]) -> Result<(), IkError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(IkError::NotFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// The joint rows `lower ≤ q̇ ≤ upper` and the distance rows `g q̇ ≤ h` of
/// the candidates (`damper_h` holds theirs; the remaining rows inactive).
fn write_limit_rows(
    rows: &mut LimitRows,
    lower: &[f64],
    upper: &[f64],
    damper_g: &DMatrix<f64>,
    damper_h: &[f64],
) {
    let n = lower.len();
    for i in 0..n {
        for (row, sign, bound) in [(i, 1.0, upper[i]), (n + i, -1.0, -lower[i])] {
            if bound.is_finite() {
                rows.g[(row, i)] = sign;
                rows.h[row] = bound;
            } else {
                rows.g[(row, i)] = 0.0;
                rows.h[row] = 1.0;
            }
        }
    }
    for k in 0..damper_g.nrows() {
        let row = 2 * n + k;
        let active = k < damper_h.len();
        for j in 0..n {
            rows.g[(row, j)] = if active { damper_g[(k, j)] } else { 0.0 };
        }
        rows.h[row] = if active { damper_h[k] } else { 1.0 };
    }
}
