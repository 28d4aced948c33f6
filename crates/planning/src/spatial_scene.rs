//! The balls of an [`Environment`] as the solids a spatial planner measures
//! its links against.

use manip_kinematics::SpatialObstacle;

use crate::{Environment, PlanningError};

/// Writes the environment's obstacles, balls at their current centres, into
/// `solids` (one per obstacle, in order). Allocates only when the number of
/// obstacles grows.
///
/// # Errors
/// [`PlanningError::Kinematics`] for a centre that is not finite.
pub(crate) fn balls_of(
    env: &Environment<3>,
    solids: &mut Vec<SpatialObstacle>,
) -> Result<(), PlanningError> {
    let count = env.obstacles().len();
    solids.truncate(count);
    for (k, (center, radius)) in env.obstacles().iter().zip(env.radii()).enumerate() {
        let ball = SpatialObstacle::ball(*center, *radius)?;
        match solids.get_mut(k) {
            Some(slot) => *slot = ball,
            None => solids.push(ball),
        }
    }
    Ok(())
}
