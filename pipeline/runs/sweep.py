"""One sweep over any set of cells: a Hydra multirun of pipeline.simulate (the cells sweeper,
hydra_plugins/cells_sweeper: the cells in chunks, several a job, those sharing a settled state together) through the
configured launcher, watched with its progress in cells until it ends (Ctrl-C ends the sweep's processes:
`Interrupted`); reading the cells' directories back (`gather`); and composing a cell once (the composition index,
`compose_cell`) to look it up in the result cache (`from_cache`, pipeline/runs/cache.py).
"""
from __future__ import annotations

import hashlib
import json
import os
import re
import signal
import subprocess
import sys
import time
from functools import lru_cache
from pathlib import Path

import yaml
from hydra import compose

from pipeline.frame.app import fail
from pipeline.runs.cells import Cell

ROOT = Path(__file__).resolve().parents[2]


class Progress:
    """One line on stderr per change of the number of finished cells; the final line once."""

    def __init__(self, total: int, label: str = "matrix"):
        self.total, self.t0, self.shown, self.label = total, time.time(), None, label

    def show(self, done: int) -> None:
        if done == self.shown:
            return
        self.shown = done
        el = time.time() - self.t0
        eta = f", ~{el / done * (self.total - done):.0f} s left" if 0 < done < self.total else ""
        print(f"{self.label}: {done}/{self.total} cells done, {el:.1f} s elapsed{eta}", file=sys.stderr, flush=True)


class Interrupted(Exception):
    """Ctrl-C during the sweep (its processes are ended)."""


def runs_dir(out: Path) -> Path:
    """Where a stage that writes into `out` keeps its sweeps' job directories while it runs."""
    return out.parent / f".{out.name}.runs"


def end_interrupted(label: str, out: Path):
    """A stage's end on Interrupted: its sweeps' job directories removed, one line, exit 130 (its outputs untouched;
    the runs that finished are in the result cache)."""
    import shutil

    shutil.rmtree(runs_dir(out), ignore_errors=True)
    print(f"{label}: interrupted; the finished runs are kept in the result cache, the same command resumes with the "
          "missing ones", file=sys.stderr)
    sys.exit(130)


def _finished(sweep_dir: Path, dirs: list[str]) -> int:
    """The cells of the sweep with a result file (indicators.json, or failed.json for a failed cell)."""
    return sum(1 for d in dirs if (sweep_dir / d / "indicators.json").is_file()
               or (sweep_dir / d / "failed.json").is_file())


def _end(proc) -> None:
    """End the sweep's process group (the launcher and its workers)."""
    if proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


@lru_cache(maxsize=None)
def _package(group: str) -> str:
    """Where a config group's options go (the `# @package` line of an option's header; else the group)."""
    for f in sorted((ROOT / "conf" / group).glob("*.yaml")):
        for line in f.read_text().splitlines():
            if not line.startswith("#"):
                break
            if line.startswith("# @package"):
                return line.split(None, 2)[2].strip()
        break
    return group


def settling_read(overrides) -> list[str]:
    """The overrides of a cell that its settling reads: without those of keys the settled state is shared over
    (pipeline.runs.cache.SETTLE_FREE, and SETTLE_ELASTIC, shared while the recliner stays elastic; a config
    group's choice counts by the keys it sets). Cells with the same list can share a settled state."""
    from pipeline.runs.cache import settle_shared

    shared = settle_shared(elastic=True)
    kept = []
    for o in overrides:
        key = str(o).partition("=")[0].lstrip("+~")
        if "." not in key and (ROOT / "conf" / key).is_dir():
            key = _package(key)
        top, _, rest = key.partition(".")
        if top in shared and (shared[top] is None or rest.split(".")[0] in shared[top]):
            continue
        kept.append(str(o))
    return kept


def run_cells(cells_: list[Cell], fixed, launcher, n_jobs, figures, sweep_dir: Path, progress: Progress,
              base: int = 0, chunk_size: int | None = None, dirs: list[str] | None = None) -> None:
    """One Hydra multirun of pipeline.simulate over these cells (the cells sweeper, hydra_plugins/cells_sweeper:
    any set of cells, not only a product, in chunks of `chunk_size` cells a job, None: from the number of cells
    and workers), through the configured launcher, watched until it ends; each cell's directory is
    sweep_dir/<its index>, or sweep_dir/<its entry of `dirs>`. The sweep runs in its own process group, so Ctrl-C
    reaches this stage only, which then ends the sweep (Interrupted)."""
    sweep_dir.mkdir(parents=True, exist_ok=True)
    cells_file = sweep_dir / ".cells.json"  # beside the cells' directories (gather reads directories only)
    dirs = [str(i) for i in range(len(cells_))] if dirs is None else list(dirs)
    cells_file.write_text(json.dumps({"cells": [c.overrides for c in cells_], "dirs": dirs,
                                      "groups": [settling_read(c.overrides) for c in cells_]}))
    # a job writes what the stage reads back (indicators.json, sim.json) and its config; a cell's channels are
    # in the result cache (the job directories go with the next sweep), unless fixed asks for them
    keep = [f"output.{k}=false" for k in ("channels", "isomme")
            if not any(str(o).lstrip("+").startswith(f"output.{k}=") for o in fixed)]
    cmd = [sys.executable, "-m", "pipeline.simulate", "-m", *keep, *fixed, f"output.figures={str(figures).lower()}",
           "hydra/sweeper=cells", f"hydra.sweeper.cells_file={cells_file}", f"hydra.sweep.dir={sweep_dir}",
           f"hydra/launcher={launcher}", *([f"hydra.sweeper.chunk_size={int(chunk_size)}"] if chunk_size else [])]
    if launcher == "joblib":
        cmd.append(f"hydra.launcher.n_jobs={n_jobs}")
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    log = sweep_dir / ".sweep.log"
    proc = None
    try:  # a Ctrl-C at any point, even while the sweep starts, ends the sweep (its own session does not get it)
        with open(log, "w") as err:
            proc = subprocess.Popen(cmd, cwd=os.getcwd(), env=env, stdout=subprocess.DEVNULL, stderr=err,
                                    start_new_session=True)
            while proc.poll() is None:
                progress.show(base + _finished(sweep_dir, dirs))
                time.sleep(0.5)
    except KeyboardInterrupt:
        raise Interrupted() from None
    finally:
        if proc is not None:
            _end(proc)
    progress.show(base + _finished(sweep_dir, dirs))
    if proc.returncode != 0:
        fail(f"{progress.label} error: the sweep failed (exit {proc.returncode}): {cause(log.read_text())} "
             f"(log: {log})", code=1)


_RAISED = re.compile(r"^(?:[A-Za-z_][\w.]*\.)?[A-Z]\w*(?:Error|Exception|Exit|Interrupt)\b")  # `ValueError: ...`
_NOISE = re.compile(r"warning|^\[[^]]*\]\[[^]]*\]\[(?:INFO|DEBUG|WARNING)\]", re.IGNORECASE)


def cause(log: str) -> str:
    """The line of a failed sweep's log that says why: the last exception raised (a traceback's last line) or
    the last `... error: ...` line; else the last line that is not a warning or a log record of the launcher."""
    lines = [ln.strip() for ln in log.splitlines() if ln.strip()]
    for ln in reversed(lines):
        if _RAISED.match(ln) or re.match(r"^[\w ]*error: ", ln):
            return ln
    quiet = [ln for ln in lines if not _NOISE.search(ln)]
    return (quiet or lines or ["no message"])[-1]


def gather(sweep_dir: Path, design, index: dict | None = None, fixed=(), partial=False) -> tuple[dict, list]:
    """Results of the job directories, keyed by their `Cell` of the design's factors; and the failures. Each
    job's plain simulation config (sim.json) goes into the composition index, so the next run need not compose
    it. `partial`: an interrupted sweep, whose jobs without a result file are not failures."""
    results, failed = {}, []
    if not sweep_dir.is_dir():
        return results, failed
    for job in sorted(p for p in sweep_dir.iterdir() if p.is_dir() and not p.name.startswith(".")):
        if partial and not (job / "indicators.json").is_file():
            continue
        if not (job / ".hydra" / "overrides.yaml").is_file():
            continue
        ov = yaml.safe_load((job / ".hydra" / "overrides.yaml").read_text())
        cell = Cell.parse(ov, design)
        if (job / "indicators.json").is_file():
            results[cell] = json.loads((job / "indicators.json").read_text())
            if index is not None and (job / "sim.json").is_file():
                rec = json.loads((job / "sim.json").read_text())
                rec["indicators"] = {k: v for k, v in results[cell].items() if k != "cached"}
                index[cell.index_key(fixed)] = rec
        else:
            f = json.loads((job / "failed.json").read_text()) if (job / "failed.json").is_file() else \
                {"error": "job left no result file", "overrides": ov}
            f["cell"] = cell.overrides  # the cell, by its design overrides
            failed.append(f)
    return results, failed


def conf_digest(fixed) -> str:
    """Digest of everything a composition depends on: every file under conf/ and the fixed overrides."""
    h = hashlib.sha256(json.dumps(list(fixed)).encode())
    for f in sorted((ROOT / "conf").rglob("*.yaml")):
        h.update(str(f.relative_to(ROOT)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def compose_cell(cell: Cell, fixed, index: dict) -> tuple[dict, str]:
    """(simulation config as plain containers, cache dir) of a cell. Composition is a deterministic function of
    conf/ and the overrides, so its result is memoised in `index` (persisted beside the matrix outputs)."""
    from pipeline.runs.cache import sim_config

    key = cell.index_key(fixed)
    if key not in index:
        cfg = compose("config", overrides=cell.overrides + list(fixed))
        index[key] = {"sim": sim_config(cfg), "cache_dir": cfg.cache.dir}
    return index[key]["sim"], index[key]["cache_dir"]


def from_cache(all_cells, fixed, index) -> tuple[dict, list]:
    """(indicators of the cells the cache holds, keyed by their `Cell`; the cells it does not hold)."""
    from pipeline.runs.cache import cached_run, entry_unchanged, has_entries, is_cached_sim

    results, missing = {}, []
    if all_cells and not any(k.split(".")[0] == "cache" for k in all_cells[0]):
        _, cache_dir = compose_cell(all_cells[0], fixed, index)  # every cell's (no factor sets cache.*)
        if not has_entries(cache_dir):  # an empty cache holds none of them: no need to compose each
            return results, list(all_cells)
    for c in all_cells:
        sim, cache_dir = compose_cell(c, fixed, index)
        rec = index[c.index_key(fixed)]
        if sim["pulse"]["kind"] == "csv":
            missing.append(c)
        elif "indicators" in rec and entry_unchanged(rec.get("entry")):  # the cached run read before
            results[c] = rec["indicators"]
        elif not is_cached_sim(sim, cache_dir):
            missing.append(c)
        else:
            payload = cached_run(sim, cache_dir)  # the entry exists: a valid config
            results[c] = payload["indicators"]
            rec["indicators"], rec["entry"] = payload["indicators"], payload["entry"]
    return results, missing
