//! Inertias read from URDF: fixed links and rotated inertial frames merged
//! into their moving body, checked against hand-merged models.

use manip_dynamics::{DynamicsError, SpatialDynamics};
use manip_kinematics::{UrdfChain, UrdfOptions};

fn urdf(link2_inertial: &str, extra_links: &str) -> String {
    format!(
        r#"<robot name="two">
  <link name="base"/>
  <link name="link1">
    <inertial><origin xyz="0.25 0 0" rpy="0 0 0"/><mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.05"/></inertial>
  </link>
  <link name="link2">{link2_inertial}</link>
  {extra_links}
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="link1"/><origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="link1"/><child link="link2"/><origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>"#
    )
}

fn model(text: &str) -> Result<SpatialDynamics, DynamicsError> {
    let chain = UrdfChain::from_urdf_str(text, &UrdfOptions::default()).unwrap();
    SpatialDynamics::from_urdf(&chain)
}

fn assert_same(a: &SpatialDynamics, b: &SpatialDynamics) {
    let (mut wa, mut wb) = (a.new_workspace(), b.new_workspace());
    for (q, dq) in [([0.3, -0.7], [1.0, 2.0]), ([-1.2, 2.1], [-0.5, 0.4])] {
        a.crba(&mut wa, &q).unwrap();
        b.crba(&mut wb, &q).unwrap();
        assert!((&wa.mass_matrix - &wb.mass_matrix).amax() < 1e-14);
        a.rnea(&mut wa, &q, &dq, &[0.2, -0.3]).unwrap();
        b.rnea(&mut wb, &q, &dq, &[0.2, -0.3]).unwrap();
        for (x, y) in wa.tau.iter().zip(&wb.tau) {
            assert!((x - y).abs() < 1e-13, "{x} vs {y}");
        }
    }
}

#[test]
fn fixed_links_are_merged_into_their_moving_parent() {
    let with_payload = urdf(
        r#"<inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>"#,
        r#"<link name="payload"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <joint name="mount" type="fixed"><parent link="link2"/><child link="payload"/>
    <origin xyz="1 0 0" rpy="0.3 0.2 0.1"/></joint>"#,
    );
    // By hand: 1 kg at x = 0.5 and 2 kg at x = 1 → 3 kg at x = 5/6;
    // about it, the y and z inertias gain 1·(1/3)² + 2·(1/6)² = 1/6.
    let merged = urdf(
        &format!(
            r#"<inertial><origin xyz="{}" rpy="0 0 0"/><mass value="3"/>
      <inertia ixx="0.011" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial>"#,
            format_args!("{} 0 0", 5.0 / 6.0),
            0.021 + 1.0 / 6.0,
            0.031 + 1.0 / 6.0
        ),
        "",
    );
    assert_same(&model(&with_payload).unwrap(), &model(&merged).unwrap());
}

#[test]
fn inertial_frames_may_be_rotated() {
    let rotated = urdf(
        r#"<inertial><origin xyz="0.5 0 0" rpy="0 0 1.5707963267948966"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>"#,
        "",
    );
    let axes_swapped = urdf(
        r#"<inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.03"/></inertial>"#,
        "",
    );
    assert_same(&model(&rotated).unwrap(), &model(&axes_swapped).unwrap());
}

#[test]
fn a_pendulum_from_urdf_has_its_textbook_dynamics() {
    let text = r#"<robot name="pendulum">
  <link name="base"/>
  <link name="bob"><inertial><origin xyz="0.8 0 0" rpy="0 0 0"/><mass value="1.5"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.004"/></inertial></link>
  <joint name="pivot" type="continuous"><parent link="base"/><child link="bob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/></joint>
</robot>"#;
    let model = model(text).unwrap();
    let mut ws = model.new_workspace();
    let q = 0.4f64;
    model.crba(&mut ws, &[q]).unwrap();
    assert!((ws.mass_matrix[(0, 0)] - (0.003 + 1.5 * 0.64)).abs() < 1e-15);
    model.gravity_torque(&mut ws, &[q]).unwrap();
    // Rotating about −y lifts the bob: holding it takes m g L cos q.
    assert!((ws.gravity[0] - 1.5 * 9.81 * 0.8 * q.cos()).abs() < 1e-13);
}

#[test]
fn unphysical_urdf_inertias_name_the_link() {
    let negative = urdf(
        r#"<inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="-1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>"#,
        "",
    );
    let err = model(&negative).unwrap_err();
    assert!(err.to_string().contains("link2"), "{err}");
    let indefinite = urdf(
        r#"<inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="-0.02" iyz="0" izz="0.03"/></inertial>"#,
        "",
    );
    let err = model(&indefinite).unwrap_err();
    assert!(
        err.to_string().contains("link2") && err.to_string().contains("semi-definite"),
        "{err}"
    );
}
