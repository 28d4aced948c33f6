#!/usr/bin/env python3
"""Reference values for the frame placements and Jacobians of manip's chains,
computed by Pinocchio, written to tests/data/frames/ROBOT.json.

Usage: tools/frames_reference.py   (needs `pip install pin`, Pinocchio >= 3)

Robots:
- panda: crates/models/urdf/panda.urdf, every link frame and every joint;
- ur5, iiwa14: the bundled standard-DH tables (crates/models/src/), built
  here joint by joint as Pinocchio models (joint frame i = the previous row's
  Tx(a) Rx(alpha), then Rz(theta0) Tz(d)), with a frame per joint and `tip`;
- dual_panda: crates/models/urdf/dual_panda.urdf, a tree (a torso and two
  arms), every link and joint frame;
- panda_hand: crates/models/urdf/panda_hand.urdf, the Panda with its hand
  and two fingers (the second a mimic of the first), every link and joint
  frame.
- dual_panda_floating: the dual Panda on a floating base (Pinocchio's
  JointModelFreeFlyer at the root), the frames of its links; q starts with
  the base's position and unit quaternion (x, y, z, qx, qy, qz, qw), the
  Jacobians with its six velocity columns (local linear, local angular).
`joints` lists the coordinates in Pinocchio's order (mimic joints have none;
the floating base, `root_joint`, is left out).

For 20 random states (seeded), each frame's placement (4x4, row-major) and
its 6 x n Jacobian (rows linear then angular, row-major) in Pinocchio's three
conventions: LOCAL, LOCAL_WORLD_ALIGNED and WORLD.
"""
import json
import math
import os

import numpy as np
import pinocchio as pin

ROOT = os.path.join(os.path.dirname(__file__), "..")
HALF_PI = math.pi / 2

# name, a, alpha, d (theta offsets are 0), as in crates/models/src/{ur5,iiwa14}.rs
UR5 = [
    ("shoulder_pan", 0.0, HALF_PI, 0.089159),
    ("shoulder_lift", -0.425, 0.0, 0.0),
    ("elbow", -0.39225, 0.0, 0.0),
    ("wrist_1", 0.0, HALF_PI, 0.10915),
    ("wrist_2", 0.0, -HALF_PI, 0.09465),
    ("wrist_3", 0.0, 0.0, 0.0823),
]
IIWA14 = [
    ("iiwa_joint_1", 0.0, -HALF_PI, 0.36),
    ("iiwa_joint_2", 0.0, HALF_PI, 0.0),
    ("iiwa_joint_3", 0.0, HALF_PI, 0.42),
    ("iiwa_joint_4", 0.0, -HALF_PI, 0.0),
    ("iiwa_joint_5", 0.0, -HALF_PI, 0.40),
    ("iiwa_joint_6", 0.0, HALF_PI, 0.0),
    ("iiwa_joint_7", 0.0, 0.0, 0.126),
]


def standard_dh(rows):
    model = pin.Model()
    parent = 0
    pending = pin.SE3.Identity()
    for name, a, alpha, d in rows:
        placement = pending * pin.SE3(np.eye(3), np.array([0.0, 0.0, d]))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, name)
        model.addJointFrame(parent)
        rx = pin.utils.rpyToMatrix(alpha, 0.0, 0.0)
        pending = pin.SE3(rx, np.array([a, 0.0, 0.0]))
    # The tip frame: the last row's fixed part after the last joint.
    model.addFrame(pin.Frame("tip", parent, model.nframes - 1, pending, pin.FrameType.OP_FRAME))
    return model


def frames_of(model, wanted=None):
    names = []
    for frame in model.frames:
        if frame.name == "universe" or frame.name in names:
            continue
        if wanted is None or wanted(frame):
            names.append(frame.name)
    return names


def random_configuration(model, rng):
    """Joints uniform in [-pi, pi]; a free-flyer's position in [-1, 1]^3 and
    its quaternion uniform on the sphere."""
    q = rng.uniform(-math.pi, math.pi, model.nq)
    if model.joints[1].shortname() == "JointModelFreeFlyer":
        q[:3] = rng.uniform(-1.0, 1.0, 3)
        quaternion = rng.normal(size=4)
        q[3:7] = quaternion / np.linalg.norm(quaternion)
    return q


def reference(model, names, seed):
    data = model.createData()
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(20):
        q = random_configuration(model, rng)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        frames = {}
        for name in names:
            fid = model.getFrameId(name)
            entry = {"placement": data.oMf[fid].homogeneous.flatten().tolist()}
            for key, convention in [
                ("local", pin.LOCAL),
                ("local_world_aligned", pin.LOCAL_WORLD_ALIGNED),
                ("world", pin.WORLD),
            ]:
                jac = pin.getFrameJacobian(model, data, fid, convention)
                entry[key] = jac.flatten().tolist()
            frames[name] = entry
        states.append({"q": q.tolist(), "frames": frames})
    joints = [
        model.names[i]
        for i in range(1, model.njoints)
        if model.joints[i].nq > 0 and model.names[i] != "root_joint"
    ]
    return {"nv": model.nv, "joints": joints, "frames": names, "states": states}


def main():
    out = os.path.join(ROOT, "tests", "data", "frames")
    os.makedirs(out, exist_ok=True)
    panda = pin.buildModelFromUrdf(os.path.join(ROOT, "crates", "models", "urdf", "panda.urdf"))
    robots = {
        "panda": (panda, frames_of(panda)),
        "ur5": (standard_dh(UR5), None),
        "iiwa14": (standard_dh(IIWA14), None),
    }
    dual = pin.buildModelFromUrdf(
        os.path.join(ROOT, "crates", "models", "urdf", "dual_panda.urdf")
    )
    robots["dual_panda"] = (dual, frames_of(dual))
    hand = pin.buildModelFromUrdf(
        os.path.join(ROOT, "crates", "models", "urdf", "panda_hand.urdf"), mimic=True
    )
    robots["panda_hand"] = (hand, frames_of(hand))
    floating = pin.buildModelFromUrdf(
        os.path.join(ROOT, "crates", "models", "urdf", "dual_panda.urdf"), pin.JointModelFreeFlyer()
    )
    robots["dual_panda_floating"] = (
        floating,
        frames_of(floating, lambda f: f.type == pin.FrameType.BODY),
    )
    for seed, (name, (model, names)) in enumerate(robots.items()):
        if names is None:
            names = frames_of(model)
        with open(os.path.join(out, f"{name}.json"), "w") as f:
            json.dump(reference(model, names, seed + 1), f, separators=(",", ":"))
        print(f"{name}: {len(names)} frames, nv = {model.nv}")


if __name__ == "__main__":
    main()
