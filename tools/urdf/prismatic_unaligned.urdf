<!-- A 3-joint test arm for tools/compare_with_pinocchio.py: a revolute joint, a
     prismatic joint on an oblique axis, a continuous joint on an unaligned axis,
     rotated inertial frames and a fixed tip link with its own inertia. -->
<robot name="prism">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.1 0.02 0.3" rpy="0.1 0.2 0.3"/><mass value="2.5"/>
    <inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.04" iyz="0.003" izz="0.02"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.0 0.1 0.05" rpy="0 0 0"/><mass value="1.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0.2 0 0" rpy="0 0.4 0"/><mass value="0.8"/>
    <inertia ixx="0.005" ixy="0.0005" ixz="0" iyy="0.006" iyz="0" izz="0.004"/></inertial></link>
  <link name="tool"><inertial><origin xyz="0.01 0 0.02" rpy="0 0 0"/><mass value="0.3"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.2" rpy="0 0 0.5"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/><origin xyz="0.1 0 0.4" rpy="0.3 0 0"/><axis xyz="0.6 0 0.8"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
  <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/><origin xyz="0 0.2 0" rpy="0 0.5 0.2"/><axis xyz="1 1 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="fix" type="fixed"><parent link="l3"/><child link="tool"/><origin xyz="0.3 0 0" rpy="0 0 1.0"/></joint>
</robot>
