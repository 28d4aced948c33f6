//! Two arms sharing a workspace (section 2.5, Q-E2): each sees the other's
//! joints as moving obstacle points.

use manip_kinematics::{ArmModel, PlanarChain, PlanarWorkspace, Vec2};

use crate::error::PlanningError;
use crate::planner::check_arm_count;
use crate::{
    Environment, Planner, PlannerState, PseudoInversePlanner, PseudoInverseReport, StepReport,
};

/// The most points per link [`DualArmPlanner`] takes.
pub const MAX_POINTS_PER_LINK: usize = 1000;

/// Number of obstacle points [`arm_as_obstacle_points`] writes for an arm of
/// `links` links (saturating at `usize::MAX`).
pub fn obstacle_point_count(links: usize, points_per_link: usize) -> usize {
    links.saturating_mul(points_per_link).saturating_add(1)
}

/// Writes the arm as obstacle points into `out`: the base, then for every
/// link `points_per_link` points at fractions `1/k, 2/k, …, 1` (so the end of
/// each link, and `k − 1` interior points). In order, so the polyline
/// end-effector model sees the links themselves.
///
/// # Panics
/// If `points_per_link == 0` or `out` does not have
/// [`obstacle_point_count`] entries.
pub fn arm_as_obstacle_points(
    arm: &PlanarChain,
    ws: &PlanarWorkspace,
    points_per_link: usize,
    out: &mut [Vec2],
) {
    assert!(points_per_link > 0, "at least one point per link");
    let n = arm.link_count();
    assert_eq!(
        out.len(),
        obstacle_point_count(n, points_per_link),
        "output length"
    );
    let joints = ws.joint_positions();
    out[0] = joints[0];
    for link in 0..n {
        for k in 1..=points_per_link {
            let s = k as f64 / points_per_link as f64;
            out[1 + link * points_per_link + k - 1] =
                joints[link] + (joints[link + 1] - joints[link]) * s;
        }
    }
}

/// Two pseudo-inverse planners stepped together. Each step both arms use the
/// other arm's configuration from the start of the step (a Jacobi update),
/// placed in front of their own obstacle points.
///
/// Through the [`Planner`] trait, arm `k` takes its goal and its own
/// obstacles from `environments[k]`.
#[derive(Debug, Clone)]
pub struct DualArmPlanner<'a> {
    planners: [PseudoInversePlanner<'a>; 2],
    points_per_link: usize,
    other_ws: [PlanarWorkspace; 2],
    obstacles: [Vec<Vec2>; 2],
    reports: [StepReport; 2],
}

impl<'a> DualArmPlanner<'a> {
    /// Two planners; `points_per_link` points of each arm are obstacles for
    /// the other.
    ///
    /// # Errors
    /// `points_per_link` outside 1 to [`MAX_POINTS_PER_LINK`].
    pub fn new(
        planners: [PseudoInversePlanner<'a>; 2],
        points_per_link: usize,
    ) -> Result<DualArmPlanner<'a>, PlanningError> {
        if points_per_link == 0 || points_per_link > MAX_POINTS_PER_LINK {
            return Err(PlanningError::InvalidSetting {
                name: "points_per_link",
                value: points_per_link as f64,
                reason: "each arm needs 1 to 1000 points per link",
            });
        }
        let other_ws = [
            planners[1].arm().new_workspace(),
            planners[0].arm().new_workspace(),
        ];
        let obstacles = [
            Vec::with_capacity(obstacle_point_count(
                planners[1].arm().link_count(),
                points_per_link,
            )),
            Vec::with_capacity(obstacle_point_count(
                planners[0].arm().link_count(),
                points_per_link,
            )),
        ];
        Ok(DualArmPlanner {
            planners,
            points_per_link,
            other_ws,
            obstacles,
            reports: [StepReport::NONE; 2],
        })
    }

    /// The two planners.
    pub fn planners(&self) -> &[PseudoInversePlanner<'a>; 2] {
        &self.planners
    }

    /// One step of both arms towards their goals; `extra_obstacles[i]` are
    /// further obstacle points for arm `i`. Allocation-free once the extra
    /// obstacle counts stop growing.
    ///
    /// # Errors
    /// As [`PseudoInversePlanner::step_among_points`].
    pub fn step_among_points(
        &mut self,
        states: &mut [PlannerState; 2],
        goals: [&Vec2; 2],
        extra_obstacles: [&[Vec2]; 2],
    ) -> Result<[PseudoInverseReport; 2], PlanningError> {
        // Jacobi: both arms see the other at the start of the step.
        for i in 0..2 {
            let other = 1 - i;
            let arm = self.planners[other].arm();
            arm.update(&mut self.other_ws[i], &states[other].q)?;
            let count = obstacle_point_count(arm.link_count(), self.points_per_link);
            let points = &mut self.obstacles[i];
            points.clear();
            points.resize(count, Vec2::zeros());
            arm_as_obstacle_points(arm, &self.other_ws[i], self.points_per_link, points);
            points.extend_from_slice(extra_obstacles[i]);
        }
        let [s0, s1] = states;
        let r0 = *self.planners[0].step_among_points(s0, goals[0], &self.obstacles[0])?;
        let r1 = *self.planners[1].step_among_points(s1, goals[1], &self.obstacles[1])?;
        self.reports = [
            self.planners[0].common_report(),
            self.planners[1].common_report(),
        ];
        Ok([r0, r1])
    }
}

impl Planner<2> for DualArmPlanner<'_> {
    fn dof(&self, arm: usize) -> usize {
        self.planners[arm].arm().dof()
    }

    /// The first arm's time step (a scenario gives both arms the same).
    fn dt(&self) -> f64 {
        self.planners[0].dt()
    }

    fn step(
        &mut self,
        environments: &[Environment<2>],
        states: &mut [PlannerState],
    ) -> Result<&[StepReport], PlanningError> {
        check_arm_count(2, environments, states)?;
        let pair: &mut [PlannerState; 2] =
            states.try_into().expect("two states were checked above");
        let goals = [environments[0].goal(), environments[1].goal()];
        self.step_among_points(
            pair,
            [&goals[0], &goals[1]],
            [environments[0].obstacles(), environments[1].obstacles()],
        )?;
        Ok(&self.reports)
    }

    fn reports(&self) -> &[StepReport] {
        &self.reports
    }
}
