#!/usr/bin/env python3
"""Reference values for the rigid-body dynamics of manip's kinematic trees,
computed by Pinocchio, written to tests/data/dynamics/ROBOT.json.

Usage: tools/tree_dynamics_reference.py   (needs `pip install pin`, Pinocchio >= 3)

Robots: dual_panda (crates/models/urdf/dual_panda.urdf, a torso and two
arms). For 20 random states (seeded): q, dq, ddq and a torque tau, and
H (crba), C (computeCoriolisMatrix), g (computeGeneralizedGravity), the
RNEA torque of (q, dq, ddq) and the ABA acceleration of (q, dq, tau);
matrices row-major, coordinates in the order of `joints`.
"""
import json
import math
import os

import numpy as np
import pinocchio as pin

ROOT = os.path.join(os.path.dirname(__file__), "..")


def reference(model, seed):
    data = model.createData()
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(20):
        q = rng.uniform(-math.pi, math.pi, model.nq)
        dq = rng.uniform(-2.0, 2.0, model.nv)
        ddq = rng.uniform(-5.0, 5.0, model.nv)
        tau = rng.uniform(-20.0, 20.0, model.nv)
        h = pin.crba(model, data, q)
        h = np.triu(h) + np.triu(h, 1).T
        c = pin.computeCoriolisMatrix(model, data, q, dq).copy()
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        rnea = pin.rnea(model, data, q, dq, ddq).copy()
        aba = pin.aba(model, data, q, dq, tau).copy()
        states.append({
            "q": q.tolist(), "dq": dq.tolist(), "ddq": ddq.tolist(), "tau": tau.tolist(),
            "mass_matrix": h.flatten().tolist(), "coriolis": c.flatten().tolist(),
            "gravity": g.tolist(), "rnea": rnea.tolist(), "aba": aba.tolist(),
        })
    joints = [model.names[i] for i in range(1, model.njoints)]
    return {"nv": model.nv, "joints": joints, "states": states}


def main():
    out = os.path.join(ROOT, "tests", "data", "dynamics")
    os.makedirs(out, exist_ok=True)
    dual = pin.buildModelFromUrdf(os.path.join(ROOT, "crates", "models", "urdf", "dual_panda.urdf"))
    with open(os.path.join(out, "dual_panda.json"), "w") as f:
        json.dump(reference(dual, 1), f, separators=(",", ":"))
    print(f"dual_panda: nv = {dual.nv}")


if __name__ == "__main__":
    main()
