//! What a spatial planner measures its links against through the
//! [`crate::Planner`] interface: its links' capsule radii, and the
//! environment's balls as solids.

use manip_kinematics::SpatialObstacle;

use crate::{Environment, PlanningError};

/// A spatial planner's geometry buffers: made with the planner, filled each
/// step from the environment.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpatialScene {
    /// The environment's balls at their current centres, one per obstacle.
    pub(crate) solids: Vec<SpatialObstacle>,
    /// The links' capsule radii (m), one per link.
    pub(crate) link_radii: Vec<f64>,
}

impl SpatialScene {
    /// Segments (radius 0) for `links` links, no solids yet.
    pub(crate) fn new(links: usize) -> SpatialScene {
        SpatialScene {
            solids: Vec::new(),
            link_radii: vec![0.0; links],
        }
    }

    /// What the links are measured against: the environment's own solids,
    /// or else the balls [`SpatialScene::update`] wrote.
    pub(crate) fn solids<'s>(&'s self, env: &'s Environment<3>) -> &'s [SpatialObstacle] {
        if env.solids().is_empty() {
            &self.solids
        } else {
            env.solids()
        }
    }

    /// Writes the environment's obstacles, balls at their current centres,
    /// into the solids (nothing for an environment of solids). Allocates
    /// only when the number of obstacles grows.
    ///
    /// # Errors
    /// [`PlanningError::Kinematics`] for a centre that is not finite.
    pub(crate) fn update(&mut self, env: &Environment<3>) -> Result<(), PlanningError> {
        if !env.solids().is_empty() {
            return crate::error::check_finite_points(env.obstacles());
        }
        self.solids.truncate(env.obstacles().len());
        for (k, (center, radius)) in env.obstacles().iter().zip(env.radii()).enumerate() {
            let ball = SpatialObstacle::ball(*center, *radius)?;
            match self.solids.get_mut(k) {
                Some(slot) => *slot = ball,
                None => self.solids.push(ball),
            }
        }
        Ok(())
    }
}
