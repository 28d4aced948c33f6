#!/usr/bin/env python3
"""Writes crates/models/urdf/dual_panda.urdf: two bundled Pandas (links,
inertials, collision capsules and limits of crates/models/urdf/panda.urdf)
on a torso that turns about the vertical axis, their bases 0.3 m either side
of it at shoulder height.

    tools/make_dual_panda.py      # rewrite the file
"""
import pathlib
import re

root = pathlib.Path(__file__).resolve().parent.parent
panda = (root / "crates/models/urdf/panda.urdf").read_text()
body = panda[panda.index("<robot"):]
body = body[body.index(">") + 1:body.rindex("</robot>")]


def arm(prefix):
    text = re.sub(r'"panda_', f'"{prefix}_panda_', body)
    return text


torso = """  <link name="world_base"/>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.35" ixy="0" ixz="0" iyy="0.30" iyz="0" izz="0.12"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.2 0.4 0.5"/></geometry>
    </collision>
  </link>
  <joint name="torso_joint" type="revolute">
    <parent link="world_base"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="1.0" effort="200"/>
  </joint>
  <joint name="left_mount" type="fixed">
    <parent link="torso"/>
    <child link="left_panda_link0"/>
    <origin xyz="0 0.3 0.5" rpy="0 0 0"/>
  </joint>
  <joint name="right_mount" type="fixed">
    <parent link="torso"/>
    <child link="right_panda_link0"/>
    <origin xyz="0 -0.3 0.5" rpy="0 0 0"/>
  </joint>
"""

text = (
    '<?xml version="1.0"?>\n'
    "<!-- Two Franka Emika Panda arms (those of panda.urdf, prefixed left_ and\n"
    "     right_) on a torso that turns about the vertical axis; their bases\n"
    "     are 0.3 m either side of it, 0.5 m up. Written by\n"
    "     tools/make_dual_panda.py. -->\n"
    '<robot name="dual_panda">\n'
    + torso
    + arm("left")
    + arm("right")
    + "</robot>\n"
)
(root / "crates/models/urdf/dual_panda.urdf").write_text(text)
