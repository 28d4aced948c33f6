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
use crate::profiles::avoidance_velocity;
use crate::pseudo_inverse_planner::AvoidanceSlot;
use crate::{
    EndEffectorObstacleModel, Environment, Planner, PlannerState, PseudoInversePlanner,
    PseudoInverseReport, SelfCollision, StepReport,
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
        let slots = self.link_slots(!obstacles.is_empty());
        self.resolve(state, goal, !obstacles.is_empty(), slots)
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
        let have_obstacles = !obstacles.is_empty();
        let slots = self.self_collision_slots(have_obstacles)?;
        self.resolve(state, goal, have_obstacles, slots)
    }

    /// With self-collision: each step measures the pairs of `self_collision`'s
    /// shapes nearer than its influence distance. The two avoidance tasks
    /// go to the two nearest of the links (to the obstacles) and the pairs;
    /// a pair's task asks its witness point on `a` to move away from the
    /// one on `b` at the avoidance speed `GetV0(n, d, vmax, dta, dug)`, in
    /// rows `J_a(p_a) − J_b(p_b)`. With the QP resolution each pair within
    /// the dampers' influence distance also gets a velocity damper.
    ///
    /// # Errors
    /// [`PlanningError::Solver`] when the QP cannot be built with the
    /// extra damper rows.
    pub fn with_self_collision(
        mut self,
        self_collision: SelfCollision,
    ) -> Result<Self, PlanningError> {
        #[cfg(feature = "qp")]
        if let Some(backend) = self.qp.as_mut() {
            **backend = backend.with_self_pairs(self_collision.capacity())?;
        }
        self.self_collision = Some(self_collision);
        Ok(self)
    }

    /// The self-collision model and the pairs it measured at the last step.
    pub fn self_collision(&self) -> Option<&SelfCollision> {
        self.self_collision.as_ref()
    }

    /// Measures the self pairs, picks the avoidance tasks among them and
    /// the nearest links, and writes the pairs' task rows (and dampers).
    fn self_collision_slots(
        &mut self,
        have_obstacles: bool,
    ) -> Result<([AvoidanceSlot; 2], usize), PlanningError> {
        let links = self.link_slots(have_obstacles);
        let Some(sc) = self.self_collision.as_mut() else {
            return Ok(links);
        };
        sc.measure(self.arm, &self.ws)?;
        #[cfg(feature = "qp")]
        if let Some(backend) = self.qp.as_ref() {
            sc.write_dampers(self.arm, &self.ws, &backend.dampers());
        }
        // The nearest two of the links' and the pairs' distances (a link
        // first on a tie).
        let mut candidates = [(f64::INFINITY, AvoidanceSlot::Written, 0); 4];
        let mut count = 0;
        for rank in 0..links.1 {
            candidates[count] = (
                self.proximity.nearest(rank).distance,
                AvoidanceSlot::Link(rank),
                0,
            );
            count += 1;
        }
        for (k, pair) in sc.pairs().iter().take(2).enumerate() {
            candidates[count] = (pair.distance, AvoidanceSlot::Written, k);
            count += 1;
        }
        candidates[..count].sort_by(|a, b| a.0.total_cmp(&b.0));
        let chosen = count.min(2);
        let mut slots = [AvoidanceSlot::Link(0), AvoidanceSlot::Link(1)];
        let g = self.gains;
        for (i, &(_, slot, pair)) in candidates[..chosen].iter().enumerate() {
            slots[i] = slot;
            if slot == AvoidanceSlot::Written {
                let task = &mut self.tasks[1 + i];
                sc.relative_jacobian(self.arm, &self.ws, pair, &mut task.jacobian);
                let p = sc.pairs()[pair];
                let vmax = if i == 0 { g.k3 } else { g.k4 };
                let v = avoidance_velocity(&p.normal, p.distance, vmax, g.dta, g.dug);
                task.rate.copy_from_slice(v.as_slice());
            }
        }
        Ok((slots, chosen))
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
            let (solids, radii) = (scene.solids(env), &scene.link_radii);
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
