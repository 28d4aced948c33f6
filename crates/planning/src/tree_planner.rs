//! The pseudo-inverse planner on a kinematic tree: every tip to its own
//! goal at the first priority, the nearest links kept off the obstacles and
//! off each other below it.

use manip_kinematics::{
    ArmModel, LinkPairDistance, ProximityWorkspace, TreeArm, TreeWorkspace,
    compute_spatial_link_clearances, distance_to_solids, segment_pair_distance,
};

use crate::error::{check_finite, check_non_negative, check_positive};
use crate::planner::check_arm_count;
use crate::profiles::{avoidance_speed, end_effector_avoidance, goal_velocity};
use crate::pseudo_inverse::InverseMethod;

/// How the tree planner inverts its levels when the options ask for the
/// closed form: damping from σ < 0.05 up to λ = 0.05.
pub const TREE_INVERSE: InverseMethod = InverseMethod::Adaptive {
    max_damping: 0.05,
    threshold: 0.05,
};
use crate::spatial_scene::SpatialScene;
use crate::{
    Environment, Planner, PlannerState, PlanningError, PseudoInverseGains, PseudoInverseOptions,
    StepReport, TaskPriority, TaskPrioritySettings, TaskResolver, TaskRows,
};

/// What the [`TreePlanner`] saw and did in its last step.
#[derive(Debug, Clone, PartialEq)]
pub struct TreePlannerReport {
    /// Each tip's distance to its goal (m), in tip order.
    pub goal_distances: Vec<f64>,
    /// Smallest link clearance to the obstacles (m), `+∞` without them.
    pub clearance: f64,
    /// The nearest link to an obstacle, `None` without obstacles.
    pub nearest_link: Option<usize>,
    /// Smallest distance of the tips to the obstacles (m).
    pub tip_clearance: f64,
    /// The nearest pair of the tree's own links, when one is within the
    /// self influence distance.
    pub nearest_pair: Option<LinkPairDistance>,
    /// Priority levels solved: 1 (the tips), and one per avoidance task.
    pub task_count: usize,
    /// `|det(C_i C_iᵀ)|` of each level (0 for a level not solved).
    pub dets: [f64; 3],
    /// The factor (at most 1) the rates were scaled by to keep within the
    /// joints' speed limits.
    pub rate_scale: f64,
}

/// The thesis' pseudo-inverse planner on a [`TreeArm`]: several tips, each
/// with its own goal, on one tree (two arms on a torso).
///
/// Each step, at the advanced configuration:
/// 1. **Tips.** One task of `3 × tips` rows: each tip's velocity is the
///    end-effector velocity of the single-arm planner (GetVe: `k1` towards
///    its goal, `k2` away from its nearest obstacle), with the tip's rows of
///    the Jacobian. The joints that carry several tips (the torso) serve
///    them all.
/// 2. **Avoidance.** The two nearest of: the links' clearances to the
///    obstacles within `dug`, and the pairs of the tree's own links within
///    the self influence distance (links that share a body or a joint are
///    not paired, nor links whose capsules touch at the zero
///    configuration). Each is one row: the velocity of the closest point
///    (for a pair, of one closest point relative to the other,
///    `J_a(p_a) − J_b(p_b)`) along the direction that parts them, at
///    GetV0's speed away (`k3` for the nearest, `k4` for the second, `dta`,
///    and `dug` or the self influence distance). Sliding past is left free.
///    A task acts only when the tips' level alone would close its distance
///    faster than that (an inequality), in the null space of the levels
///    above it.
/// 3. **Speed limits.** The rates are scaled down as a whole to the joints'
///    speed limits (the same direction: every task is slowed alike).
///
/// The environment's goals ([`Environment::goals`]) are the tips' goals, in
/// order. Each level is inverted as the options say, except that the
/// closed form (whose determinant test is the thesis' for a task of two or
/// three rows) becomes [`TREE_INVERSE`], damped near singularities: an
/// avoidance row in the null space of the tips' task can be nearly
/// singular, and its undamped inverse would ask for rates the speed
/// limits then scale everything down to. The links are capsules of one radius; the QP resolution is not
/// offered on trees.
///
/// # Examples
/// Both hands of the dual Panda to their goals:
/// ```
/// use manip_kinematics::{TreeArm, Vec3};
/// use manip_planning::{Environment, LinearMotion, Planner, PlannerState, PseudoInverseGains,
///     PseudoInverseOptions, TreePlanner};
/// let arm = TreeArm::new(manip_models::dual_panda_tree(), &["left_panda_link8", "right_panda_link8"])?;
/// let mut planner = TreePlanner::new(&arm, PseudoInverseGains::THESIS_REFERENCE,
///     PseudoInverseOptions::default(), 0.01)?;
/// let left = LinearMotion::fixed(Vec3::new(0.6, 0.35, 0.35));
/// let right = LinearMotion::fixed(Vec3::new(0.5, -0.3, 0.6));
/// let env = [Environment::new(left, vec![]).with_more_goals(vec![right])];
/// // The torso, then each arm's seven joints: elbows bent, hands in front.
/// let arm_q = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];
/// let q0: Vec<f64> = std::iter::once(0.0).chain(arm_q).chain(arm_q).collect();
/// let mut state = [PlannerState::at_rest(&q0)];
/// for _ in 0..1500 {
///     planner.step(&env, &mut state)?;
/// }
/// assert!(planner.report().goal_distances.iter().all(|d| *d < 1e-3));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct TreePlanner<'a> {
    arm: &'a TreeArm,
    gains: PseudoInverseGains,
    options: PseudoInverseOptions,
    dt: f64,
    ws: TreeWorkspace,
    radius: f64,
    self_influence: f64,
    /// The link pairs that are measured.
    pairs: Vec<(usize, usize)>,
    /// The pairs within the self influence distance at the last step.
    near_pairs: Vec<LinkPairDistance>,
    /// Scratch: each link's segment this step.
    segments: Vec<(manip_kinematics::Vec3, manip_kinematics::Vec3)>,
    /// The link that ends at each tip.
    tip_links: Vec<usize>,
    scene: SpatialScene,
    proximity: ProximityWorkspace<3>,
    solver: TaskPriority,
    tasks: [TaskRows; 3],
    /// Scratch: the 3 × dof Jacobian of an avoidance task's point.
    point_jacobian: nalgebra::DMatrix<f64>,
    /// Scratch: the rates of the tips' level alone.
    first: Vec<f64>,
    report: TreePlannerReport,
    step_report: [StepReport; 1],
}

impl<'a> TreePlanner<'a> {
    /// A planner for `arm` with time step `dt` (s); its links are segments
    /// (capsules of radius 0), free to pass through each other, until
    /// [`TreePlanner::with_link_radius`] and
    /// [`TreePlanner::with_self_influence`] say otherwise.
    ///
    /// # Errors
    /// Invalid gains, options or time step; the QP resolver.
    pub fn new(
        arm: &'a TreeArm,
        gains: PseudoInverseGains,
        options: PseudoInverseOptions,
        dt: f64,
    ) -> Result<TreePlanner<'a>, PlanningError> {
        gains.validate()?;
        check_positive("dt", dt)?;
        if !matches!(options.resolver, TaskResolver::PseudoInverse) {
            return Err(PlanningError::InvalidSetting {
                name: "resolver",
                value: 0.0,
                reason: "the tree planner resolves its tasks by pseudo-inverse only",
            });
        }
        let n = arm.dof();
        let tips = arm.tips().len();
        // The closed form's determinant test is the thesis' for a task of
        // 2 or 3 rows; the tips' task has 3 per tip, and an avoidance row
        // in the tips' null space can be nearly singular: damped instead.
        let inverse = match options.inverse {
            InverseMethod::Closed { .. } => TREE_INVERSE,
            other => other,
        };
        let settings = TaskPrioritySettings {
            null_update: options.null_update,
            inverse,
            singular_values: false,
            ..TaskPrioritySettings::default()
        };
        let solver = TaskPriority::new(n, &[3 * tips, 1, 1], settings)?;
        let links = arm.link_count();
        let mut planner = TreePlanner {
            arm,
            gains,
            options,
            dt,
            ws: arm.new_workspace(),
            radius: 0.0,
            self_influence: 0.0,
            pairs: Vec::new(),
            near_pairs: Vec::new(),
            segments: vec![Default::default(); links],
            tip_links: (0..tips)
                .map(|k| {
                    arm.links()
                        .iter()
                        .position(|l| l.end == manip_kinematics::LinkEnd::Frame(arm.tips()[k]))
                        .unwrap_or(0)
                })
                .collect(),
            scene: SpatialScene::new(links),
            proximity: ProximityWorkspace::new(links),
            solver,
            tasks: [
                TaskRows::new(3 * tips, n),
                TaskRows::new(1, n),
                TaskRows::new(1, n),
            ],
            point_jacobian: nalgebra::DMatrix::zeros(3, n),
            first: vec![0.0; n],
            report: TreePlannerReport {
                goal_distances: vec![f64::NAN; tips],
                clearance: f64::INFINITY,
                nearest_link: None,
                tip_clearance: f64::INFINITY,
                nearest_pair: None,
                task_count: 0,
                dets: [0.0; 3],
                rate_scale: 1.0,
            },
            step_report: [StepReport::NONE],
        };
        planner.choose_pairs();
        Ok(planner)
    }

    /// The same planner with every link a capsule of `radius` (m).
    ///
    /// # Errors
    /// A negative or non-finite radius.
    pub fn with_link_radius(mut self, radius: f64) -> Result<TreePlanner<'a>, PlanningError> {
        check_non_negative("link radius", radius)?;
        self.radius = radius;
        self.scene.link_radii.fill(radius);
        self.choose_pairs();
        Ok(self)
    }

    /// The same planner with the tree's own link pairs acted on within
    /// `distance` (m), which takes the place of `dug` in their avoidance
    /// speeds (they fade to zero there); 0 leaves the tree free to pass
    /// through itself.
    ///
    /// # Errors
    /// A negative or non-finite distance, or one not beyond `dta`.
    pub fn with_self_influence(mut self, distance: f64) -> Result<TreePlanner<'a>, PlanningError> {
        check_non_negative("self influence", distance)?;
        if distance > 0.0 && distance <= self.gains.dta {
            return Err(PlanningError::InvalidSetting {
                name: "self influence",
                value: distance,
                reason: "must exceed dta (the full-speed distance), or be 0",
            });
        }
        self.self_influence = distance;
        Ok(self)
    }

    /// The link pairs measured ([`TreeArm::link_pairs`]).
    fn choose_pairs(&mut self) {
        self.pairs = self.arm.link_pairs(self.radius);
        self.near_pairs = Vec::with_capacity(self.pairs.len());
    }

    /// The link pairs the planner measures, in order.
    pub fn pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }

    /// The arm.
    pub fn arm(&self) -> &'a TreeArm {
        self.arm
    }

    /// The last step's report.
    pub fn report(&self) -> &TreePlannerReport {
        &self.report
    }

    /// The kinematics of the last step's advanced configuration.
    pub fn workspace(&self) -> &TreeWorkspace {
        &self.ws
    }

    /// One step towards `goals` (one per tip) among the obstacles of `env`.
    fn step_tree(
        &mut self,
        state: &mut PlannerState,
        env: &Environment<3>,
    ) -> Result<(), PlanningError> {
        let arm = self.arm;
        let tips = arm.tips().len();
        let goals = env.goals();
        if goals.len() != tips {
            return Err(PlanningError::WrongLength {
                what: "goals (one per tip)",
                expected: tips,
                got: goals.len(),
            });
        }
        state.validate(arm.dof())?;
        for goal in goals {
            check_finite("goal", goal.as_slice())?;
        }
        self.scene.update(env)?;
        state.advance(self.dt);
        arm.update(&mut self.ws, &state.q)?;
        let solids = self.scene.solids(env);
        let have_obstacles = !solids.is_empty();
        compute_spatial_link_clearances(
            arm,
            &self.ws,
            &self.scene.link_radii,
            solids,
            &mut self.proximity,
        );
        // The own pairs within reach, each link placed once.
        self.near_pairs.clear();
        if self.self_influence > 0.0 {
            arm.link_segments(&self.ws, &mut self.segments);
            for &(a, b) in &self.pairs {
                let pair = segment_pair_distance(&self.segments, a, b, self.radius);
                if pair.distance <= self.self_influence {
                    self.near_pairs.push(pair);
                }
            }
        }
        // The tips' task.
        let g = self.gains;
        let tip_task = &mut self.tasks[0];
        let mut tip_clearance = f64::INFINITY;
        for (k, goal) in goals.iter().enumerate() {
            let tip = arm.tip(&self.ws, k);
            let ee = distance_to_solids(&tip, solids);
            tip_clearance = tip_clearance.min(ee.distance);
            // The tip keeps off the nearest obstacle, or off the nearest of
            // the tree's own links where one of those is nearer.
            let (mut to_obstacle, mut distance, mut reach) = (ee.to_obstacle, ee.distance, g.dug);
            let link = self.tip_links[k];
            for pair in &self.near_pairs {
                let away = match pair.links {
                    (a, _) if a == link => pair.points.1 - pair.points.0,
                    (_, b) if b == link => pair.points.0 - pair.points.1,
                    _ => continue,
                };
                if pair.distance < distance {
                    (to_obstacle, distance, reach) = (away, pair.distance, self.self_influence);
                }
            }
            let mut v = goal_velocity(&tip, goal, g.k1, self.options.goal_law);
            if distance.is_finite() {
                v += end_effector_avoidance(
                    &to_obstacle,
                    distance,
                    g.k2,
                    g.dta,
                    reach,
                    self.options.ee_avoid_law,
                );
            }
            arm.body_point_jacobian(
                &self.ws,
                arm.tip_body(k),
                &tip,
                tip_task
                    .jacobian
                    .view_with_steps_mut((3 * k, 0), (3, arm.dof()), (0, 0)),
            );
            tip_task.rate.rows_mut(3 * k, 3).copy_from(&v);
            self.report.goal_distances[k] = (goal - tip).norm();
        }
        // The two nearest of the obstacle clearances and the own pairs.
        let mut nearest: [Option<LinkPairDistance>; 2] = [None, None];
        for &pair in &self.near_pairs {
            if nearest[0].is_none_or(|n| pair.distance < n.distance) {
                nearest = [Some(pair), nearest[0]];
            } else if nearest[1].is_none_or(|n| pair.distance < n.distance) {
                nearest[1] = Some(pair);
            }
        }
        // The links within dug of an obstacle.
        let links = (0..arm.link_count().min(2))
            .take_while(|&r| self.proximity.nearest(r).distance < g.dug)
            .count();
        let (mut used_link, mut used_pair, mut count) = (0, 0, 1);
        for vmax in [g.k3, g.k4] {
            let link = (used_link < links).then(|| *self.proximity.nearest(used_link));
            let pair = nearest[used_pair];
            match (link, pair) {
                (Some(c), p) if p.is_none_or(|p| c.distance <= p.distance) => {
                    let body = arm.links()[c.link].body;
                    let jacobian = self.point_jacobian.as_view_mut();
                    arm.body_point_jacobian(&self.ws, body, &c.arm_point, jacobian);
                    let speed = avoidance_speed(c.distance, vmax, g.dta, g.dug);
                    self.write_normal_task(count, &c.arm_to_obstacle(), speed);
                    used_link += 1;
                }
                (_, Some(p)) => {
                    self.write_pair_task(&p, vmax, count);
                    used_pair += 1;
                }
                _ => break,
            }
            count += 1;
        }
        // An avoidance task acts only where the levels above it would close
        // its distance faster than its speed allows (an inequality): those
        // that act move up, in order, and the step is solved again.
        let mut active = 1;
        if count > 1 {
            let first = self.solver.solve(&self.tasks[..1]);
            self.first.copy_from_slice(first);
            for level in 1..count {
                let task = &self.tasks[level];
                let closing: f64 = (0..self.first.len())
                    .map(|c| task.jacobian[(0, c)] * self.first[c])
                    .sum();
                if closing > task.rate[0] {
                    self.tasks.swap(active, level);
                    active += 1;
                }
            }
        }
        let count = active;
        let qdot = self.solver.solve(&self.tasks[..count]);
        check_finite("dq", qdot)?;
        // Scaled down as a whole to the joints' speed limits: the same
        // direction, every task slowed alike.
        let limits = arm.joint_limits();
        let scale = qdot
            .iter()
            .zip(limits)
            .map(|(v, l)| {
                if v.abs() > l.velocity {
                    l.velocity / v.abs()
                } else {
                    1.0
                }
            })
            .fold(1.0, f64::min);
        self.first.copy_from_slice(qdot);
        for v in &mut self.first {
            *v *= scale;
        }
        state.set_rate(&self.first, self.dt);
        self.report.rate_scale = scale;
        let mut dets = [0.0; 3];
        for (i, r) in self.solver.reports().enumerate() {
            dets[i] = r.inverse.det;
        }
        let report = &mut self.report;
        report.clearance = self.proximity.min_distance();
        report.nearest_link = have_obstacles.then(|| self.proximity.order()[0]);
        report.tip_clearance = tip_clearance;
        report.nearest_pair = nearest[0];
        report.task_count = count;
        report.dets = dets;
        Ok(())
    }

    /// Level `level`: the pair's closest points apart at GetV0's speed.
    fn write_pair_task(&mut self, pair: &LinkPairDistance, vmax: f64, level: usize) {
        let arm = self.arm;
        let (a, b) = pair.links;
        let (pa, pb) = pair.points;
        // J_a(p_a) − J_b(p_b): the first point's velocity relative to the
        // second's.
        let jacobian = &mut self.point_jacobian;
        arm.body_point_jacobian(&self.ws, arm.links()[a].body, &pa, jacobian.as_view_mut());
        arm.add_body_point_jacobian(
            &self.ws,
            arm.links()[b].body,
            &pb,
            -1.0,
            jacobian.as_view_mut(),
        );
        let speed = avoidance_speed(pair.distance, vmax, self.gains.dta, self.self_influence);
        self.write_normal_task(level, &(pb - pa), speed);
    }

    /// Level `level`: one row, the velocity of the point of
    /// `point_jacobian` along `towards` (unit) at `−speed`: away from what
    /// it faces, free to slide past it.
    fn write_normal_task(&mut self, level: usize, towards: &manip_kinematics::Vec3, speed: f64) {
        let task = &mut self.tasks[level];
        let norm = towards.norm();
        let n = if norm > 0.0 {
            towards / norm
        } else {
            manip_kinematics::Vec3::zeros()
        };
        for c in 0..self.point_jacobian.ncols() {
            let column = self.point_jacobian.column(c);
            task.jacobian[(0, c)] = n.x * column[0] + n.y * column[1] + n.z * column[2];
        }
        task.rate[0] = -speed;
    }
}

impl Planner<3> for TreePlanner<'_> {
    fn dof(&self, arm: usize) -> usize {
        assert!(arm == 0, "arm {arm} of a single-tree planner");
        self.arm.dof()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    /// One step of the tree: `environments[0]` holds one goal per tip
    /// ([`Environment::with_more_goals`]).
    fn step(
        &mut self,
        environments: &[Environment<3>],
        states: &mut [PlannerState],
    ) -> Result<&[StepReport], PlanningError> {
        check_arm_count(1, environments, states)?;
        self.step_tree(&mut states[0], &environments[0])?;
        let r = &self.report;
        self.step_report = [StepReport {
            goal_distance: r.goal_distances.iter().copied().fold(0.0, f64::max),
            clearance: r.clearance,
            end_effector_clearance: r.tip_clearance,
            nearest_link: r.nearest_link,
            determinants: Some(r.dets),
        }];
        Ok(&self.step_report)
    }

    fn reports(&self) -> &[StepReport] {
        &self.step_report
    }
}
