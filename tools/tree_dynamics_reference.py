#!/usr/bin/env python3
"""Reference values for the rigid-body dynamics of manip's kinematic trees,
computed by Pinocchio, written to tests/data/dynamics/ROBOT.json.

Usage: tools/tree_dynamics_reference.py   (needs `pip install pin`, Pinocchio >= 3)

Robots: dual_panda (crates/models/urdf/dual_panda.urdf, a torso and two
arms). For 20 random states (seeded): q, dq, ddq and a torque tau, and
H (crba), C (computeCoriolisMatrix), g (computeGeneralizedGravity), the
RNEA torque of (q, dq, ddq) and the ABA acceleration of (q, dq, tau);
matrices row-major, coordinates in the order of `joints`.
dual_panda_floating: the same robot on a floating base (Pinocchio's
JointModelFreeFlyer at the root; its root link's inertia moves with it): q
starts with the base's position and unit quaternion (x, y, z, qx, qy, qz,
qw), the velocities with its local linear and angular velocity; `joints`
leaves the base out. Its root link, massless in the URDF, is given the
inertial of BASE_INERTIAL (the test does the same), so that the base body's
own inertia counts.
panda_hand: crates/models/urdf/panda_hand.urdf, the Panda with its hand and
two fingers, the second a mimic of the first (Pinocchio's `mimic=True`
model): H, C, g and RNEA; Pinocchio's ABA does not take mimic joints, so
`aba` is null there.
"""
import json
import math
import os

import numpy as np
import pinocchio as pin

ROOT = os.path.join(os.path.dirname(__file__), "..")


BASE_INERTIAL = """<link name="world_base">
    <inertial>
      <origin xyz="0.05 -0.02 0.1" rpy="0.1 0.2 0.3"/>
      <mass value="20.0"/>
      <inertia ixx="0.6" ixy="0.01" ixz="-0.02" iyy="0.5" iyz="0.03" izz="0.4"/>
    </inertial>
  </link>"""


def reference(model, seed):
    data = model.createData()
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(20):
        q = rng.uniform(-math.pi, math.pi, model.nq)
        if model.joints[1].shortname() == "JointModelFreeFlyer":
            q[:3] = rng.uniform(-1.0, 1.0, 3)
            quaternion = rng.normal(size=4)
            q[3:7] = quaternion / np.linalg.norm(quaternion)
        dq = rng.uniform(-2.0, 2.0, model.nv)
        ddq = rng.uniform(-5.0, 5.0, model.nv)
        tau = rng.uniform(-20.0, 20.0, model.nv)
        h = pin.crba(model, data, q)
        h = np.triu(h) + np.triu(h, 1).T
        c = pin.computeCoriolisMatrix(model, data, q, dq).copy()
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        rnea = pin.rnea(model, data, q, dq, ddq).copy()
        try:
            aba = pin.aba(model, data, q, dq, tau).copy().tolist()
        except RuntimeError:
            aba = None
        states.append({
            "q": q.tolist(), "dq": dq.tolist(), "ddq": ddq.tolist(), "tau": tau.tolist(),
            "mass_matrix": h.flatten().tolist(), "coriolis": c.flatten().tolist(),
            "gravity": g.tolist(), "rnea": rnea.tolist(), "aba": aba,
        })
    joints = [
        model.names[i]
        for i in range(1, model.njoints)
        if model.names[i] != "root_joint" and model.joints[i].nv > 0
    ]
    return {"nv": model.nv, "joints": joints, "states": states}


def main():
    out = os.path.join(ROOT, "tests", "data", "dynamics")
    os.makedirs(out, exist_ok=True)
    dual = pin.buildModelFromUrdf(os.path.join(ROOT, "crates", "models", "urdf", "dual_panda.urdf"))
    with open(os.path.join(out, "dual_panda.json"), "w") as f:
        json.dump(reference(dual, 1), f, separators=(",", ":"))
    print(f"dual_panda: nv = {dual.nv}")
    with open(os.path.join(ROOT, "crates", "models", "urdf", "dual_panda.urdf")) as f:
        text = f.read().replace('<link name="world_base"/>', BASE_INERTIAL)
    floating = pin.buildModelFromXML(text, pin.JointModelFreeFlyer())
    with open(os.path.join(out, "dual_panda_floating.json"), "w") as f:
        json.dump(reference(floating, 2), f, separators=(",", ":"))
    print(f"dual_panda_floating: nv = {floating.nv}")
    hand = pin.buildModelFromUrdf(
        os.path.join(ROOT, "crates", "models", "urdf", "panda_hand.urdf"), mimic=True
    )
    with open(os.path.join(out, "panda_hand.json"), "w") as f:
        json.dump(reference(hand, 3), f, separators=(",", ":"))
    print(f"panda_hand: nv = {hand.nv}")


if __name__ == "__main__":
    main()
