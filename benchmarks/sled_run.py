"""Benchmark: the step loop of the default sled run against the bare engine steps of the same scene, in one run.

    python benchmarks/sled_run.py [--repeat N] [overrides]

Each repetition builds the scene, then (1) steps the same multibody (built by the tree, with the run's engine
parameters and gravity) the same number of times with `stepSimulation` alone, no controllers, and (2) runs the
whole simulation, whose step loop (models/pump.py: read the joint state, the kernel, write the torques, the
inertial field, step) is timed inside the run. Medians over the repetitions, and the ratio of each pair. Prints a
table and writes outputs/benchmarks/sled_run.json. Not a test: timings depend on the machine and its load.
"""
from __future__ import annotations

import os
import platform
import statistics
import sys
import time
from pathlib import Path

from _common import show, warm_cell, write  # noqa: E402  (benchmarks/, the script's own folder)

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from models.engine import pb  # noqa: E402
from models.scene import Scene  # noqa: E402
from models.schema import validate  # noqa: E402


def bare(scene, steps: int) -> float:
    """Seconds for `steps` stepSimulation calls on the scene's multibody, no controllers."""
    cid = pb.connect(pb.DIRECT)
    try:
        pb.setPhysicsEngineParameter(fixedTimeStep=scene.settle_dt, numSubSteps=0, deterministicOverlappingPairs=1,
                                     physicsClientId=cid)
        scene.tree.build(pb, cid)
        pb.setGravity(0.0, 0.0, -scene.g, physicsClientId=cid)
        step = pb.stepSimulation
        t0 = time.perf_counter()
        for _ in range(steps):
            step(cid)
        return time.perf_counter() - t0
    finally:
        pb.disconnect(cid)


def main(argv):
    repeat, cfg = warm_cell(argv, 7)
    rows = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        validate(cfg)  # build_s as before: the run's one validation and the scene
        scene = Scene(cfg)
        t1 = time.perf_counter()
        scene.run()
        t2 = time.perf_counter()
        tm = scene.timing
        steps = tm["settle_steps"] + tm["pulse_steps"]
        loop = tm["settle_s"] + tm["pulse_s"]
        b = bare(scene, steps)
        rows.append({"build_s": t1 - t0, "run_s": t2 - t1, "loop_s": loop, "bare_steps_s": b,
                     "ratio_loop_to_bare": loop / b, "steps": steps})
    med = {k: statistics.median(r[k] for r in rows) for k in rows[0] if k != "steps"}
    steps = rows[0]["steps"]
    res = {
        "date": time.strftime("%Y-%m-%d %H:%M"),
        "machine": f"{platform.processor() or platform.machine()}, python {platform.python_version()}",
        "load_1min": os.getloadavg()[0],
        "repetitions": repeat,
        "steps": steps,
        "simulated_s": float(cfg.solver.settle_time + cfg.solver.duration),
        **{f"median_{k}": v for k, v in med.items()},
        "min_ratio_loop_to_bare": min(r["ratio_loop_to_bare"] for r in rows),
        "max_ratio_loop_to_bare": max(r["ratio_loop_to_bare"] for r in rows),
        "us_per_step_loop": 1e6 * med["loop_s"] / steps,
        "us_per_step_bare": 1e6 * med["bare_steps_s"] / steps,
        "simulated_s_per_wall_s": float(cfg.solver.settle_time + cfg.solver.duration) / med["run_s"],
    }
    show(res, digits=4)
    write("sled_run", res)


if __name__ == "__main__":
    main(sys.argv[1:])
