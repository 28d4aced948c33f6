#!/usr/bin/env python3
"""Runs the criterion benches and writes each guide's benchmark table.

    tools/bench_tables.py            # run every bench, then rewrite the tables
    tools/bench_tables.py --no-run   # rewrite the tables from target/criterion
    tools/bench_tables.py --no-run --criterion DIR   # from another target's criterion/

Each guide in docs/ holds its table between the lines
`<!-- bench-table:NAME -->` and `<!-- /bench-table -->`; NAME selects the
bench ids below. The table gives each id's median (criterion's estimate), the
machine's CPU model and the date of the run. Nothing else in the docs quotes
timings.
"""

import datetime
import json
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
CRITERION = ROOT / "target" / "criterion"

# (package, bench target, extra cargo arguments)
SUITES = [
    ("manip-dynamics", "dynamics", []),
    ("manip-control", "control", []),
    ("manip-planning", "task_priority", []),
    ("manip-planning", "steepest_descent", []),
    ("manip-planning", "qp", ["--features", "qp"]),
]

# Table name -> (bench id, what it times).
TABLES = {
    "task-priority": [
        ("planar8/thesis_step_corrected", "a pseudo-inverse planner step, `Corrected` preset"),
        ("planar8/thesis_step_code", "a pseudo-inverse planner step, `ThesisCode` preset"),
        ("planar8/two_tasks_closed", "the resolver alone: two 2-row tasks, closed inverse"),
        ("panda/two_tasks_adaptive", "the Panda: pose task and avoidance, adaptive inverse"),
        ("dual_panda/tree_step", "a tree-planner step: two Pandas crossing their hands, own pairs in reach"),
    ],
    "steepest-descent": [
        ("planar8/thesis_step", "a steepest-descent planner step, variant (6)"),
        ("panda/step", "the same on the Panda with a ball"),
    ],
    "qp": [
        ("planar8/qp_two_levels", "a QP planner step on the 8-link arm with limits, active set"),
        ("planar8/qp_two_levels_clarabel", "the same step, clarabel"),
        ("panda/qp_two_levels", "a QP planner step on the Panda, active set"),
        ("panda/qp_two_levels_clarabel", "the same step, clarabel"),
        ("panda/qp_four_levels", "Panda: pose, avoidance, posture, centring under limits and dampers"),
        ("tree30/qp_three_levels", "the solver alone: 30 coordinates, 120 rows, 3 levels, warm"),
        ("tree30/qp_three_levels_cold", "the same from a cold start"),
    ],
    "dynamics": [
        ("panda/crba", "mass matrix (CRBA)"),
        ("panda/rnea", "inverse dynamics (RNEA)"),
        ("panda/coriolis", "Coriolis matrix"),
        ("panda/gravity", "gravity torques"),
        ("panda/aba", "forward dynamics (ABA)"),
        ("panda/forward_dynamics_cholesky", "forward dynamics (CRBA + Cholesky)"),
        ("planar8/crba", "mass matrix of an 8-link planar chain"),
        ("planar4/thesis_plant_step", "one integrator step of the thesis' geared plant"),
    ],
    "tracking-control": [
        ("planar4/sliding_closed_loop_step", "controller and one plant step, sliding surface"),
        ("planar4/computed_torque_step", "controller and one plant step, computed torque"),
        ("panda/computed_torque_step", "Panda: computed torque and one RK4 step of the ABA plant"),
        ("panda/sliding_step", "Panda: sliding law and one RK4 step of the ABA plant"),
    ],
}


def cpu_model():
    for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "unknown CPU"


def median_ns(bench_id):
    path = CRITERION / bench_id.replace("/", "_") / "new" / "estimates.json"
    if not path.exists():
        return None
    return json.loads(path.read_text())["median"]["point_estimate"]


def pretty(ns):
    if ns is None:
        return "not run"
    if ns >= 1e6:
        return f"{ns / 1e6:.2f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.2f} µs"
    return f"{ns:.0f} ns"


def table(rows, machine, date):
    lines = [
        f"Criterion medians on {machine}, {date} (`tools/bench_tables.py`):",
        "",
        "| bench id | what it times | median |",
        "|---|---|---|",
    ]
    for bench_id, what in rows:
        lines.append(f"| `{bench_id}` | {what} | {pretty(median_ns(bench_id))} |")
    return "\n".join(lines)


def table_2_1(machine, date):
    """The thesis' Table 2.1 with this machine's medians beside it."""
    pi, code, sd = (median_ns(i) for i in (
        "planar8/thesis_step_corrected", "planar8/thesis_step_code", "planar8/thesis_step"))
    ratio = f"{sd / pi:.2f}" if pi and sd else "not run"
    return "\n".join([
        "| | pseudo-inverse | steepest descent | ratio |",
        "|---|---|---|---|",
        "| thesis, 80286 + 80287 | 0.116 s | 0.069 s | 0.59 |",
        f"| manip, {machine}, {date} (criterion medians, `tools/bench_tables.py`) "
        f"| {pretty(pi)} (`corrected`), {pretty(code)} (`code`) | {pretty(sd)} (variant 6) "
        f"| {ratio} |",
    ])


def main():
    global CRITERION
    if "--criterion" in sys.argv:
        CRITERION = pathlib.Path(sys.argv[sys.argv.index("--criterion") + 1])
    if "--no-run" not in sys.argv:
        for package, bench, extra in SUITES:
            subprocess.run(
                ["cargo", "bench", "-p", package, "--bench", bench, *extra, "--",
                 "--warm-up-time", "2", "--measurement-time", "5", "--noplot"],
                cwd=ROOT, check=True)
    machine, date = cpu_model(), datetime.date.today().isoformat()
    pattern = re.compile(r"(<!-- bench-table:([a-z0-9-]+) -->\n).*?(<!-- /bench-table -->)", re.S)
    for guide in sorted((ROOT / "docs").glob("*.md")):
        text = guide.read_text()
        def fill(m):
            name = m.group(2)
            body = table_2_1(machine, date) if name == "thesis-table-2-1" else table(
                TABLES[name], machine, date)
            return m.group(1) + body + "\n" + m.group(3)

        new = pattern.sub(fill, text)
        if new != text:
            guide.write_text(new)
            print(f"updated {guide.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
