"""Benchmark: batch efficiency of the sweep stages, floor / (wall x workers), measured in one run.

    python benchmarks/batch.py [--stages trends,matrix,sensitivity] [--points 32] [--n-jobs 2] [--sobol-n N]
                               [--before DIR] [--no-floor]

wall: the whole stage command (`python -m pipeline.<stage>`, process start included) on an empty result cache and
output folder. floor: the same stage in this process with its sweeps replaced by the same cells composed once each
(Hydra's compose) and run one after another through the result cache from cold (so cells that share a settled state
share it here too); the floor is the time of those runs, not of the stage's own work around them. workers: the
joblib workers of the sweep (n_jobs; -1: every core; trends takes the matrix's, every core). Trends at its default
32 points (512 cells), the matrix with its out-of-reach twin (32 cells), the sensitivity at its default Morris
sample, or at Sobol's base sample N with --sobol-n (method.name=sobol method.n=N). cpu: the CPU seconds of the
wall's command and of the workers it waited for (less disturbed than the wall by other processes on the cores).
--before DIR: the stage's wall with the code of another checkout as well (the same cells, its own empty cache), for
a before/after on one day; --no-floor: the walls only (no efficiency).
Writes outputs/benchmarks/batch.json. Not a test: timings depend on the machine and its load (other processes
sharing the cores slow the wall more than the floor).
"""
from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import show, write  # noqa: E402  (benchmarks/, the script's own folder)

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def stage_args(stage: str, tmp: Path, tag: str, a) -> list[str]:
    cache = tmp / f"cache_{tag}"
    more = {"trends": [f"points={a['points']}", f"model_table={ROOT / 'reference' / 'paper_table1.csv'}"],
            "matrix": [f"n_jobs={a['n_jobs']}"],
            "sensitivity": [f"n_jobs={a['n_jobs']}"] + (
                ["method.name=sobol", f"method.n={a['sobol_n']}"] if a["sobol_n"] else [])}[stage]
    return [f"output_dir={tmp / tag / stage}", f"extra=['cache.dir={cache}']", *more]


def wall(stage: str, args: list[str], tmp: Path, root: Path = ROOT) -> tuple[float, float]:
    """(wall, cpu) seconds of the stage command, with the code of `root` (another checkout: the same stage before a
    change); cpu: user + system of the command and every process it waited for."""
    cmd = [sys.executable, "-m", f"pipeline.{stage}", *args, f"hydra.run.dir={tmp / 'hydra' / stage}"]
    env = dict(os.environ, PYTHONPATH=str(root) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    r0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
    p = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}\n{p.stderr[-3000:]}")
    return dt, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def floor(stage: str, args: list[str]) -> tuple[float, int]:
    """(seconds, cells) of the stage's cells run one after another in this process, composed once each."""
    import importlib

    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from models.schema import validate
    from pipeline.runs import sweep
    from pipeline.runs.cache import simulation

    spent, count = [0.0], [0]

    def run_cells(cells_, fixed, launcher, n_jobs, figures, sweep_dir, progress, base=0, chunk_size=None,
                  dirs=None):
        keep = [f"output.{k}=false" for k in ("channels", "isomme")]
        t0 = time.perf_counter()
        got = []
        for c in cells_:
            cfg = compose("config", overrides=[*keep, *fixed, f"output.figures={str(figures).lower()}", *c.overrides])
            validate(cfg)
            got.append((c, simulation(cfg, cfg.cache.dir, enabled=cfg.cache.enabled)[0]["indicators"]))
        spent[0] += time.perf_counter() - t0
        count[0] += len(cells_)
        for i, (c, ind) in enumerate(got):  # what gather reads (not timed: the floor is the runs)
            out = sweep_dir / (dirs[i] if dirs else str(i))
            (out / ".hydra").mkdir(parents=True, exist_ok=True)
            (out / ".hydra" / "overrides.yaml").write_text(OmegaConf.to_yaml(OmegaConf.create(
                [*keep, *fixed, *c.overrides])))
            (out / "indicators.json").write_text(json.dumps(ind))

    mod = importlib.import_module(f"pipeline.{stage}")
    saved = sweep.run_cells
    sweep.run_cells = run_cells
    if hasattr(mod, "run_cells"):
        mod.run_cells = run_cells
    try:
        with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
            mod.main.task(compose(stage, overrides=args))
    finally:
        sweep.run_cells = saved
        if hasattr(mod, "run_cells"):
            mod.run_cells = saved
    return spent[0], count[0]


def main(argv):
    def opt(name, default):
        return argv[argv.index(name) + 1] if name in argv else default

    a = {"points": int(opt("--points", 32)), "n_jobs": int(opt("--n-jobs", -1)), "sobol_n": int(opt("--sobol-n", 0))}
    stages = opt("--stages", "trends,matrix").split(",")
    before = Path(opt("--before", "")) if "--before" in argv else None
    workers = a["n_jobs"] if a["n_jobs"] > 0 else (os.cpu_count() or 1) + 1 + a["n_jobs"]
    res = {"date": time.strftime("%Y-%m-%d %H:%M"), "workers": workers, "cpus": os.cpu_count(),
           "load_1min_start": os.getloadavg()[0], **a}
    import models.schema  # noqa: F401  (registers the structured configs)

    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        for stage in stages:
            w, cpu = wall(stage, stage_args(stage, tmp, "wall", a), tmp)
            f, n = floor(stage, stage_args(stage, tmp, "floor", a)) if "--no-floor" not in argv else (float("nan"), 0)
            if before is not None:
                wb, cpu_b = wall(stage, stage_args(stage, tmp, "before", a), tmp, before)
                res.update({f"{stage}_wall_before_s": wb, f"{stage}_efficiency_before": f / (wb * workers),
                            f"{stage}_cpu_before_s": cpu_b})
            res[f"{stage}_cpu_s"] = cpu
            res.update({f"{stage}_cells": n, f"{stage}_wall_s": w, f"{stage}_floor_s": f,
                        f"{stage}_floor_s_per_cell": f / max(n, 1), f"{stage}_efficiency": f / (w * workers)})
            print(f"{stage}: {n} cells, wall {w:.1f} s, floor {f:.1f} s, efficiency {f / (w * workers):.2f}",
                  file=sys.stderr, flush=True)
    res["load_1min_end"] = os.getloadavg()[0]
    show(res, digits=3)
    write("batch", res)


if __name__ == "__main__":
    main(sys.argv[1:])
