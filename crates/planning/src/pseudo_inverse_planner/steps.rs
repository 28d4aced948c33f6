//! The steps of the pseudo-inverse planner: a planar arm among obstacle
//! points, a spatial arm among solids, and both through the [`Planner`]
//! interface (the goal and obstacles of an [`Environment`]).

use manip_kinematics::{
    ArmModel, PlanarChain, SpatialChain, SpatialObstacle, Vec2, Vec3,
    compute_link_clearances_to_points, compute_spatial_link_clearances, distance_to_points,
    distance_to_polyline, distance_to_solids,
};

use crate::error::{PlanningError, check_finite};
use crate::planner::check_arm_count;
use crate::{
    EndEffectorObstacleModel, Environment, Planner, PlannerState, PseudoInversePlanner,
    PseudoInverseReport, StepReport,
};

impl PseudoInversePlanner<'_, PlanarChain, 2> {
    /// One planner step: advances `state` (Q-P9) towards `goal` among the
    /// obstacle points (positions at this step's time, Q-E1).
    ///
    /// # Errors
    /// A state of the wrong length or with non-finite entries, a non-finite
    /// goal or obstacle, or a non-finite rate produced by the step.
    pub fn step_among_points(
        &mut self,
        state: &mut PlannerState,
        goal: &Vec2,
        obstacles: &[Vec2],
    ) -> Result<&PseudoInverseReport, PlanningError> {
        state.validate(self.arm.dof())?;
        check_finite("goal", goal.as_slice())?;
        for p in obstacles {
            check_finite("obstacle", p.as_slice())?;
        }
        state.advance(self.dt);
        self.arm.update(&mut self.ws, &state.q)?;
        compute_link_clearances_to_points(self.arm, &self.ws, obstacles, &mut self.proximity);
        let tip = self.arm.tip_position(&self.ws);
        self.ee = match self.options.ee_obstacle_model {
            EndEffectorObstacleModel::Points => distance_to_points(&tip, obstacles),
            EndEffectorObstacleModel::Polyline => distance_to_polyline(&tip, obstacles),
        };
        self.resolve(state, goal, !obstacles.is_empty())
    }
}

impl PseudoInversePlanner<'_, SpatialChain, 3> {
    /// One step of a spatial arm towards `goal` among solid obstacles (poses
    /// at this step's time), its links modelled as capsules of `link_radii`
    /// (m). The end effector's clearance is its distance to the nearest solid
    /// (`ee_obstacle_model` does not apply).
    ///
    /// # Errors
    /// As the planar step; a radii list of the wrong length.
    pub fn step_among_solids(
        &mut self,
        state: &mut PlannerState,
        goal: &Vec3,
        obstacles: &[SpatialObstacle],
        link_radii: &[f64],
    ) -> Result<&PseudoInverseReport<3>, PlanningError> {
        state.validate(self.arm.dof())?;
        check_finite("goal", goal.as_slice())?;
        crate::error::check_length("link_radii", link_radii, self.arm.link_count())?;
        state.advance(self.dt);
        self.arm.update(&mut self.ws, &state.q)?;
        compute_spatial_link_clearances(
            self.arm,
            &self.ws,
            link_radii,
            obstacles,
            &mut self.proximity,
        );
        let tip = self.arm.tip_position(&self.ws);
        self.ee = distance_to_solids(&tip, obstacles);
        self.resolve(state, goal, !obstacles.is_empty())
    }
}

impl Planner<2> for PseudoInversePlanner<'_, PlanarChain, 2> {
    fn dof(&self, arm: usize) -> usize {
        assert!(arm == 0, "arm {arm} of a single-arm planner");
        self.arm.dof()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn step(
        &mut self,
        environments: &[Environment<2>],
        states: &mut [PlannerState],
    ) -> Result<&[StepReport], PlanningError> {
        check_arm_count(1, environments, states)?;
        let env = &environments[0];
        self.take_obstacle_velocities(env);
        self.step_among_points(&mut states[0], &env.goal(), env.obstacles())?;
        Ok(self.set_step_report())
    }

    fn reports(&self) -> &[StepReport] {
        &self.step_report
    }
}

impl Planner<3> for PseudoInversePlanner<'_, SpatialChain, 3> {
    fn dof(&self, arm: usize) -> usize {
        assert!(arm == 0, "arm {arm} of a single-arm planner");
        self.arm.dof()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn step(
        &mut self,
        environments: &[Environment<3>],
        states: &mut [PlannerState],
    ) -> Result<&[StepReport], PlanningError> {
        check_arm_count(1, environments, states)?;
        let env = &environments[0];
        self.take_obstacle_velocities(env);
        // The scene is moved out for the step, which borrows the planner.
        let mut scene = std::mem::take(&mut self.scene);
        let result = scene.update(env).and_then(|()| {
            let (solids, radii) = (&scene.solids, &scene.link_radii);
            self.step_among_solids(&mut states[0], &env.goal(), solids, radii)
                .map(|_| ())
        });
        self.scene = scene;
        result?;
        Ok(self.set_step_report())
    }

    fn reports(&self) -> &[StepReport] {
        &self.step_report
    }
}
