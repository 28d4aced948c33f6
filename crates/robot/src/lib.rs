//! One value per robot arm: [`Robot`] holds the kinematic chain (named
//! frames, joint limits), the rigid-body model when the inertias are known,
//! a collision capsule radius per link and acceleration limits; every query
//! writes into one [`RobotWorkspace`] (Pinocchio's model/data split).
//!
//! Build one from a bundled name (`manip_models::panda()`), from URDF
//! ([`Robot::from_urdf_str`], [`Robot::from_urdf_file`]) or from the
//! lower-level models ([`Robot::new`], [`Robot::from_dynamics`]); the
//! lower-level models stay available through [`Robot::chain`] and
//! [`Robot::dynamics`].
#![warn(missing_docs)]

mod error;
mod robot;
mod robot_workspace;

pub use error::RobotError;
pub use manip_kinematics::nearest_names;
pub use robot::{DEFAULT_LINK_RADIUS, Robot};
pub use robot_workspace::RobotWorkspace;

/// A three-link planar arm in URDF, for the examples in these docs.
#[doc(hidden)]
pub fn doc_urdf() -> &'static str {
    r#"<robot name="planar">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l3"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="0.2 0 0"/></joint>
</robot>"#
}
