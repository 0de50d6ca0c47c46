"""Seconds of one warm sled run by part: the scene build and the run (PyBullet set-up, step loop, record), median
over repetitions, in one process.

    python benchmarks/run_parts.py [--repeat N] [overrides]

Not a test: timings depend on the machine and its load.
"""
from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

from _common import warm_cell  # noqa: E402  (benchmarks/, the script's own folder)

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from models.scene import Scene  # noqa: E402


def main(argv):
    repeat, cfg = warm_cell(argv, 10)
    rows = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        scene = Scene(cfg)
        t1 = time.perf_counter()
        scene.run()
        t2 = time.perf_counter()
        tm = scene.timing
        rows.append({"build_s": t1 - t0, "run_s": t2 - t1, "settle_s": tm["settle_s"], "pulse_s": tm["pulse_s"],
                     "rest_of_run_s": t2 - t1 - tm["settle_s"] - tm["pulse_s"]})
    for k in rows[0]:
        print(f"{k:<14} {statistics.median(r[k] for r in rows):.4f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
