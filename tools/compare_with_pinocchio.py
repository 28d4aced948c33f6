#!/usr/bin/env python3
"""Compare `manip eval` with Pinocchio on a URDF arm, at a random state.

Usage: compare_with_pinocchio.py URDF [TIP_LINK [BASE_LINK]]
       compare_with_pinocchio.py URDF --tree

With --tree the whole URDF tree is compared (`manip eval` without --tip):
every moving joint, mimic joints following their leaders (Pinocchio's
`mimic=True` model; its ABA takes no mimic joints and its Coriolis matrix
with them misses C v = nle - g, so those two are left out there).

Needs `pip install pin` (Pinocchio >= 3) and a release build of manip
(`cargo build --release -p manip-cli`). Joints off the base-to-tip path are
locked at their neutral position in Pinocchio too, as manip locks them at 0.
Prints the worst relative difference of every field of `manip eval`
(difference / max(1, largest entry)), and of every named frame's placement
and Jacobian (`--frames`).
"""
import json
import os
import subprocess
import sys

import numpy as np
import pinocchio as pin

MANIP = os.environ.get(
    "MANIP", os.path.join(os.path.dirname(__file__), "..", "target", "release", "manip")
)


def chain_joints(model, tip):
    joint = model.frames[model.getFrameId(tip)].parentJoint
    path = []
    while joint > 0:
        path.append(joint)
        joint = model.parents[joint]
    return path[::-1]


def worst(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.abs(a - b).max() / max(1.0, np.abs(b).max()))


def compare_tree(urdf):
    model = pin.buildModelFromUrdf(urdf, mimic=True)
    mimic = any(j.shortname().startswith("JointModelMimic") for j in model.joints[1:])
    data = model.createData()
    rng = np.random.default_rng(int(os.environ.get("SEED", "3")))
    n = model.nv
    q, dq, ddq = (rng.uniform(-1.5, 1.5, n), rng.uniform(-2, 2, n), rng.uniform(-2, 2, n))
    text = lambda v: ",".join(repr(float(x)) for x in v)
    names = sorted({f.name for f in model.frames if f.name != "universe"})
    args = [MANIP, "eval", "--urdf", urdf, "--q", text(q), "--dq", text(dq), "--ddq", text(ddq),
            "--frames", ",".join(names)]
    run = subprocess.run(args, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"manip eval failed: {run.stderr}")
    out = json.loads(run.stdout)
    joints = [model.names[i] for i in range(1, model.njoints) if model.joints[i].nv > 0]
    if out["joint_names"] != joints:
        sys.exit(f"coordinate order differs: manip {out['joint_names']}, Pinocchio {joints}")
    model.gravity.linear = np.array(out["gravity"])
    pin.forwardKinematics(model, data, q, dq)
    pin.updateFramePlacements(model, data)
    pin.computeJointJacobians(model, data, q)
    mass = pin.crba(model, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    tau = pin.rnea(model, data, q, dq, ddq)
    report = {
        "mass_matrix": worst(out["mass_matrix"], mass),
        "gravity_torque": worst(out["gravity_torque"], pin.computeGeneralizedGravity(model, data, q)),
        "nonlinear_effects": worst(out["nonlinear_effects"], pin.nonLinearEffects(model, data, q, dq)),
        "rnea_torque": worst(out["rnea_torque"], tau),
        "frame_placements": max(
            worst(out["frames"][f]["placement"], data.oMf[model.getFrameId(f)].homogeneous) for f in names
        ),
        "frame_jacobians": max(
            worst(out["frames"][f]["jacobian"],
                  pin.getFrameJacobian(model, data, model.getFrameId(f), pin.LOCAL_WORLD_ALIGNED))
            for f in names
        ),
    }
    if not mimic:
        report["coriolis_matrix"] = worst(out["coriolis_matrix"], pin.computeCoriolisMatrix(model, data, q, dq))
        report["forward_dynamics"] = worst(out["forward_dynamics"], pin.aba(model, data, q, dq, tau))
    print(f"{os.path.basename(urdf)} (tree, {n} coordinates)")
    for key, value in report.items():
        print(f"  {key:18s} {value:.1e}")


def main():
    urdf = sys.argv[1]
    if len(sys.argv) > 2 and sys.argv[2] == "--tree":
        compare_tree(urdf)
        return
    tip = sys.argv[2] if len(sys.argv) > 2 else None
    base = sys.argv[3] if len(sys.argv) > 3 else None
    full = pin.buildModelFromUrdf(urdf)
    if tip is None:
        tip = full.frames[-1].name
    path = chain_joints(full, tip)
    if base is not None:
        below = full.frames[full.getFrameId(base)].parentJoint
        path = [j for j in path if j > below]
    locked = [j for j in range(1, full.njoints) if j not in path]
    model = pin.buildReducedModel(full, locked, pin.neutral(full))
    data = model.createData()
    rng = np.random.default_rng(int(os.environ.get("SEED", "3")))
    n = model.nv
    q, dq, ddq = (rng.uniform(-1.5, 1.5, n), rng.uniform(-2, 2, n), rng.uniform(-2, 2, n))
    # Pinocchio's configuration of a continuous joint is (cos θ, sin θ).
    q_pin = np.zeros(model.nq)
    for joint in model.joints[1:]:
        angle = q[joint.idx_v]
        if joint.nq == 2:
            q_pin[joint.idx_q : joint.idx_q + 2] = (np.cos(angle), np.sin(angle))
        else:
            q_pin[joint.idx_q] = angle
    text = lambda v: ",".join(repr(float(x)) for x in v)
    # Every named frame of the reduced model (links and joints).
    names = sorted({f.name for f in model.frames if f.name != "universe"})
    args = [MANIP, "eval", "--urdf", urdf, "--q", text(q), "--dq", text(dq), "--ddq", text(ddq), "--tip", tip,
            "--frames", ",".join(names)]
    if base is not None:
        args += ["--base", base]
    run = subprocess.run(args, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"manip eval failed: {run.stderr}")
    out = json.loads(run.stdout)
    model.gravity.linear = np.array(out["gravity"])
    q = q_pin
    pin.forwardKinematics(model, data, q, dq)
    pin.updateFramePlacements(model, data)
    pin.computeJointJacobians(model, data, q)
    frame = model.getFrameId(out["tip_link"])
    mass = pin.crba(model, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    tau = pin.rnea(model, data, q, dq, ddq)
    report = {
        "joint_placements": max(worst(out["joint_placements"][i], data.oMi[i + 1].homogeneous) for i in range(n)),
        "tip_placement": worst(out["tip_placement"], data.oMf[frame].homogeneous),
        "tip_jacobian": worst(out["tip_jacobian"], pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)),
        "mass_matrix": worst(out["mass_matrix"], mass),
        "coriolis_matrix": worst(out["coriolis_matrix"], pin.computeCoriolisMatrix(model, data, q, dq)),
        "gravity_torque": worst(out["gravity_torque"], pin.computeGeneralizedGravity(model, data, q)),
        "nonlinear_effects": worst(out["nonlinear_effects"], pin.nonLinearEffects(model, data, q, dq)),
        "rnea_torque": worst(out["rnea_torque"], tau),
        "forward_dynamics": worst(out["forward_dynamics"], pin.aba(model, data, q, dq, tau)),
        "frame_placements": max(
            worst(out["frames"][f]["placement"], data.oMf[model.getFrameId(f)].homogeneous) for f in names
        ),
        "frame_jacobians": max(
            worst(out["frames"][f]["jacobian"],
                  pin.getFrameJacobian(model, data, model.getFrameId(f), pin.LOCAL_WORLD_ALIGNED))
            for f in names
        ),
    }
    print(f"{os.path.basename(urdf)} ({n} dof, tip {tip})")
    for key, value in report.items():
        print(f"  {key:18s} {value:.1e}")


if __name__ == "__main__":
    main()
