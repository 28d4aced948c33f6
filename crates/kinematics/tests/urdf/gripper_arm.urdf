<?xml version="1.0"?>
<!-- Two revolute joints (z then y), a fixed flange on the path, a fixed camera
     off the path, and a two-finger gripper whose fingers are prismatic joints
     off the path (the second one a mimic). -->
<robot name="gripper_arm">
  <link name="world"/>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="2.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="upper"/>
  <link name="fore">
    <inertial><origin xyz="0.2 0 0"/><mass value="1.0"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="flange"/>
  <link name="camera"/>
  <link name="finger_left"/>
  <link name="finger_right"/>
  <joint name="world_fixed" type="fixed">
    <parent link="world"/><child link="base_link"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/><child link="upper"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="50" velocity="1.5"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="flange_fixed" type="fixed">
    <parent link="fore"/><child link="flange"/>
    <origin xyz="0.4 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="upper"/><child link="camera"/>
    <origin xyz="0.1 0 0.05" rpy="0 0 0"/>
  </joint>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="flange"/><child link="finger_left"/>
    <origin xyz="0 0.02 0.05"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="flange"/><child link="finger_right"/>
    <origin xyz="0 -0.02 0.05"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="finger_left_joint"/>
  </joint>
</robot>
