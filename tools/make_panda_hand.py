#!/usr/bin/env python3
"""Writes crates/models/urdf/panda_hand.urdf: the bundled Panda
(crates/models/urdf/panda.urdf) with Franka's hand on its flange: the hand
link, a TCP frame 0.1034 m out, and the two finger joints (prismatic, 0 to
0.04 m; the second mimics the first), with franka_description's joint frames
and limits and approximate finger inertials.

    tools/make_panda_hand.py      # rewrite the file
"""
import pathlib

root = pathlib.Path(__file__).resolve().parent.parent
panda = (root / "crates/models/urdf/panda.urdf").read_text()
body = panda[panda.index("<robot"):]
body = body[body.index(">") + 1:body.rindex("</robot>")]

hand = """  <link name="panda_hand">
    <inertial>
      <origin xyz="-0.01 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.04" rpy="1.5707963267949 0 0"/>
      <geometry><capsule radius="0.04" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.785398163397448"/>
  </joint>
  <link name="panda_hand_tcp"/>
  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
  <link name="panda_leftfinger">
    <inertial>
      <origin xyz="0 0.01 0.02" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
  </link>
  <link name="panda_rightfinger">
    <inertial>
      <origin xyz="0 -0.01 0.02" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
  </link>
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.04" velocity="0.2" effort="100"/>
  </joint>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.04" velocity="0.2" effort="100"/>
    <mimic joint="panda_finger_joint1" multiplier="1" offset="0"/>
  </joint>
"""

text = (
    '<?xml version="1.0"?>\n'
    "<!-- The Panda of panda.urdf with Franka's hand: the hand, its TCP frame\n"
    "     (panda_hand_tcp) and two fingers, the second mimicking the first.\n"
    "     Written by tools/make_panda_hand.py. -->\n"
    '<robot name="panda_hand">\n' + body + hand + "</robot>\n"
)
(root / "crates/models/urdf/panda_hand.urdf").write_text(text)
