//! The thesis' planner with its tasks resolved by the QP resolver under
//! joint limits and collision dampers (feature `qp`): the planner method
//! `qp` of the scenario files.

use manip_kinematics::{ArmModel, VecD};
use nalgebra::DMatrix;

use crate::error::{PlanningError, check_positive};
use crate::{
    CollisionDampers, JointLimitRates, LimitRows, QpReport, QpResolver, QpSettings,
    RateIntegration, TaskRows,
};

/// A priority level of the QP planner: a group of the planner's tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpLevel {
    /// The end-effector velocity (GetVe: goal and end-effector avoidance).
    Goal,
    /// The avoidance velocities of the nearest and second-nearest links,
    /// stacked (GetV0 with `k3`, `k4`); zero rows without obstacles.
    Avoidance,
}

/// Options of the QP planner (`[planner.qp]`).
#[derive(Debug, Clone, PartialEq)]
pub struct QpOptions {
    /// The levels, highest priority first (each group at most once).
    pub levels: Vec<QpLevel>,
    /// The QP resolver's settings (the damping `λ` of every level, the
    /// solver's tolerance and iterations).
    pub resolver: QpSettings,
    /// Position limits → rate bounds: the fraction of the distance to a
    /// bound a joint may close in one step, in (0, 1].
    pub limit_gain: f64,
    /// Velocity dampers: influence distance `d_i` (m).
    pub influence_distance: f64,
    /// Velocity dampers: safety distance `d_s` (m), `< d_i`.
    pub safety_distance: f64,
    /// Velocity dampers: gain `ξ` (m/s).
    pub damper_gain: f64,
    /// Velocity dampers on this many nearest links (each a dense QP row;
    /// farther links are farther from every obstacle).
    pub dampers: usize,
}

impl Default for QpOptions {
    fn default() -> QpOptions {
        QpOptions {
            levels: vec![QpLevel::Goal, QpLevel::Avoidance],
            resolver: QpSettings::default(),
            limit_gain: 0.5,
            influence_distance: 0.25,
            safety_distance: 0.05,
            damper_gain: 1.0,
            dampers: 3,
        }
    }
}

impl QpOptions {
    /// Checks the values.
    ///
    /// # Errors
    /// [`PlanningError::InvalidSetting`] naming the bad value.
    pub fn validate(&self) -> Result<(), PlanningError> {
        let repeated = self.levels.is_empty()
            || (self.levels.len() == 2 && self.levels[0] == self.levels[1])
            || self.levels.len() > 2;
        if repeated {
            return Err(PlanningError::InvalidSetting {
                name: "levels",
                value: self.levels.len() as f64,
                reason: "give \"goal\" and/or \"avoidance\", each at most once",
            });
        }
        self.resolver.validate()?;
        if !(self.limit_gain > 0.0 && self.limit_gain <= 1.0) {
            return Err(PlanningError::InvalidSetting {
                name: "limit_gain",
                value: self.limit_gain,
                reason: "must be in (0, 1]",
            });
        }
        check_positive("influence_distance", self.influence_distance)?;
        crate::error::check_non_negative("safety_distance", self.safety_distance)?;
        if self.safety_distance >= self.influence_distance {
            return Err(PlanningError::InvalidSetting {
                name: "safety_distance",
                value: self.safety_distance,
                reason: "must be below influence_distance",
            });
        }
        check_positive("damper_gain", self.damper_gain)
    }
}

/// The QP resolution of the planner's tasks, with its buffers.
#[derive(Debug)]
pub(crate) struct QpBackend {
    options: QpOptions,
    resolver: QpResolver,
    levels: Vec<TaskRows>,
    limits: LimitRows,
    jacobian: DMatrix<f64>,
    obstacle_velocities: Vec<f64>,
    dim: usize,
    links: usize,
    /// Rows for self-collision dampers.
    self_pairs: usize,
}

impl Clone for QpBackend {
    /// A fresh backend for the same options (the solvers keep no state
    /// between steps: every solve overwrites all their data).
    fn clone(&self) -> QpBackend {
        let mut copy = QpBackend::new(
            self.options.clone(),
            self.dim,
            self.limits.g.ncols(),
            self.links,
            self.self_pairs,
        )
        .expect("the options were validated and the structure accepted once");
        copy.obstacle_velocities
            .clone_from(&self.obstacle_velocities);
        copy
    }
}

impl QpBackend {
    pub(crate) fn new(
        options: QpOptions,
        dim: usize,
        n: usize,
        links: usize,
        self_pairs: usize,
    ) -> Result<QpBackend, PlanningError> {
        options.validate()?;
        let rows: Vec<usize> = options
            .levels
            .iter()
            .map(|l| match l {
                QpLevel::Goal => dim,
                QpLevel::Avoidance => 2 * dim,
            })
            .collect();
        let limits = LimitRows::with_self_pairs(n, options.dampers.min(links), self_pairs);
        let settings = options.resolver;
        Ok(QpBackend {
            resolver: QpResolver::new(n, &rows, &limits.kinds, settings)?,
            levels: rows.iter().map(|&m| TaskRows::new(m, n)).collect(),
            limits,
            jacobian: DMatrix::zeros(dim, n),
            obstacle_velocities: Vec::new(),
            options,
            dim,
            links,
            self_pairs,
        })
    }

    /// The same backend with rows for `pairs` self-collision dampers.
    pub(crate) fn with_self_pairs(&self, pairs: usize) -> Result<QpBackend, PlanningError> {
        let mut backend = QpBackend::new(
            self.options.clone(),
            self.dim,
            self.limits.g.ncols(),
            self.links,
            pairs,
        )?;
        backend
            .obstacle_velocities
            .clone_from(&self.obstacle_velocities);
        Ok(backend)
    }

    /// The velocity dampers' settings.
    pub(crate) fn dampers(&self) -> CollisionDampers {
        CollisionDampers {
            influence: self.options.influence_distance,
            safety: self.options.safety_distance,
            gain: self.options.damper_gain,
        }
    }

    pub(crate) fn report(&self) -> &QpReport {
        self.resolver.report()
    }

    pub(crate) fn limits(&self) -> &LimitRows {
        &self.limits
    }

    /// Obstacle velocities (m/s) by obstacle index, `dim` values each.
    pub(crate) fn set_obstacle_velocities(&mut self, velocities: &[f64]) {
        self.obstacle_velocities.clear();
        self.obstacle_velocities.extend_from_slice(velocities);
    }

    /// Obstacle velocities from the obstacles' motions, in order.
    pub(crate) fn set_obstacle_motions<const D: usize>(
        &mut self,
        motions: &[crate::LinearMotion<D>],
    ) {
        self.obstacle_velocities.clear();
        for m in motions {
            self.obstacle_velocities
                .extend_from_slice(m.velocity.as_slice());
        }
    }

    /// Resolves `tasks` (the planner's end-effector task and `count − 1`
    /// avoidance tasks) under the limits at `q`; `self_rows` are the
    /// self-collision dampers `g q̇ ≤ h` (one row of `g` per entry of `h`).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn solve<const D: usize, A: ArmModel<D>>(
        &mut self,
        arm: &A,
        ws: &A::Workspace,
        q: &[f64],
        dq: &[f64],
        dt: f64,
        proximity: &manip_kinematics::ProximityWorkspace<D>,
        have_obstacles: bool,
        tasks: &[TaskRows],
        self_rows: (&DMatrix<f64>, &[f64]),
    ) -> Result<&[f64], PlanningError> {
        let d = self.dim;
        for (level, group) in self.levels.iter_mut().zip(&self.options.levels) {
            level.jacobian.fill(0.0);
            level.rate.fill(0.0);
            let sources: &[TaskRows] = match group {
                QpLevel::Goal => &tasks[..1],
                QpLevel::Avoidance => &tasks[1..],
            };
            for (k, task) in sources.iter().enumerate().take(2) {
                for r in 0..d {
                    level.rate[k * d + r] = task.rate[r];
                    for c in 0..task.jacobian.ncols() {
                        level.jacobian[(k * d + r, c)] = task.jacobian[(r, c)];
                    }
                }
            }
        }
        JointLimitRates {
            gain: self.options.limit_gain,
            dt,
            integration: RateIntegration::ThesisAdvance { previous: dq },
        }
        .write(arm, q, &mut self.limits);
        let dampers = self.dampers();
        let velocities = &self.obstacle_velocities;
        let velocity = |k: usize| -> VecD<D> {
            VecD::<D>::from_fn(|r, _| velocities.get(k * D + r).copied().unwrap_or(0.0))
        };
        // The dampers of the nearest links, as many rows as there are.
        let link_rows = self.limits.rows() - 2 * arm.dof() - self.self_pairs;
        let count = if have_obstacles { self.links } else { 0 };
        let nearest = (0..count.min(link_rows)).map(|rank| proximity.nearest(rank));
        dampers.write(
            arm,
            ws,
            nearest,
            &velocity,
            &mut self.jacobian,
            &mut self.limits,
        );
        let (g, h) = self_rows;
        let first = 2 * arm.dof() + link_rows;
        for (k, bound) in h.iter().enumerate().take(self.self_pairs) {
            for j in 0..arm.dof() {
                self.limits.g[(first + k, j)] = g[(k, j)];
            }
            self.limits.h[first + k] = *bound;
        }
        self.resolver.solve(&self.levels, &self.limits)
    }
}
