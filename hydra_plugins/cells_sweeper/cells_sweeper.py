"""A Hydra sweeper over an explicit list of cells: `hydra/sweeper=cells hydra.sweeper.cells_file=FILE`.

Hydra's basic sweeper runs the Cartesian product of the swept values. A study's matrix often needs a given set
of cells instead: the cells of a matrix the result cache does not hold yet (a resumed matrix), or a half
fraction of a factorial (the identification fits on one half and predicts the other). FILE is a JSON list of
cells, each a list of overrides (["k_joint=soft", "d_x=near", ...]), or {"cells": [...], "groups": [...],
"dirs": [...]} where cells of one group (e.g. those sharing a settled state) go to one chunk where that is free
and `dirs` names each cell's directory in the sweep directory (default: its index); the command line's own
overrides are added to every cell.

The cells go to the configured launcher (joblib, submitit, ...) in chunks, one job a chunk: a job composes the
config once per distinct set of group choices, runs the app's task for each of its cells in its own process
(chunk.ChunkTask) and writes each cell's directory `<sweep dir>/<cell index or dir>` as a job of its own would (its
`.hydra/overrides.yaml` last). The job directories are `<sweep dir>/.chunk<N>`. A chunk's size comes from the
number of cells and the launcher's workers (`chunk_size`: 0), or is given (`hydra.sweeper.chunk_size=8`;
1: one job a cell). A launcher with a job time limit (`timeout_min`: SLURM, submitit) gets `minutes_per_cell`
more for every cell of a chunk.
"""

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

from hydra.core.config_store import ConfigStore
from hydra.core.plugins import Plugins
from hydra.plugins.sweeper import Sweeper
from omegaconf import open_dict

from hydra_plugins.cells_sweeper._chunk import PER_JOB, PLAN, ChunkTask


@dataclass
class CellsSweeperConf:
    _target_: str = "hydra_plugins.cells_sweeper.cells_sweeper.CellsSweeper"
    cells_file: str = ""
    chunk_size: int = 0            # cells a job; 0: from the number of cells and the launcher's workers
    minutes_per_cell: float = 1.0  # added to a launcher's job time limit (timeout_min) for each cell of a chunk


ConfigStore.instance().store(group="hydra/sweeper", name="cells", node=CellsSweeperConf, provider="cells_sweeper")


def workers(launcher) -> int:
    """The jobs a launcher runs at once: joblib's n_jobs (-1: every core, -2: all but one ...), submitit's
    array_parallelism, else 1."""
    n = launcher.get("n_jobs") if "n_jobs" in launcher else None
    if n is not None:
        n = int(n)
        return max(1, n if n > 0 else (os.cpu_count() or 1) + 1 + n)
    return max(1, int(launcher.get("array_parallelism") or 1)) if "array_parallelism" in launcher else 1


def auto_size(n_cells: int, n_workers: int) -> int:
    """Cells a chunk. A job's start (composition, its record, a worker's dispatch) costs about one cell, and the
    sweep's end waits on average for half a chunk: the wall (n + c) / w + n / (2 c) is least at
    c = sqrt(n w / 2) chunks, rounded up to a whole number of rounds of the workers (at most one a cell), and
    every worker given a chunk."""
    if n_cells <= 0:
        return 1
    c = max(n_workers, math.ceil(math.sqrt(n_cells * n_workers / 2)))
    c = min(n_cells, math.ceil(c / n_workers) * n_workers)
    size = math.ceil(n_cells / c)
    return size if math.ceil(n_cells / size) >= min(n_workers, n_cells) else max(1, n_cells // c)


def plan(groups: list, size: int) -> list[list[int]]:
    """Chunks of cell indices of at most `size` cells: the cells of one group together where a chunk has room
    for all of them (a group larger than a chunk is split), the groups in their first cell's order."""
    order: dict = {}
    for i, g in enumerate(groups):
        order.setdefault(g, []).append(i)
    chunks, cur = [], []
    for members in order.values():
        if cur and len(cur) + len(members) > size:
            chunks.append(cur)
            cur = []
        for i in members:
            cur.append(i)
            if len(cur) == size:
                chunks.append(cur)
                cur = []
    return chunks + ([cur] if cur else [])


def read_cells(path: str) -> tuple[list, list, list]:
    if not path:
        raise ValueError("hydra.sweeper.cells_file: empty; give a JSON file with a list of cells (override lists)")
    data = json.loads(Path(path).read_text())
    cells, groups, dirs = (data.get("cells"), data.get("groups"), data.get("dirs")) if isinstance(data, dict) \
        else (data, None, None)
    if not isinstance(cells, list) or not all(isinstance(c, list) for c in cells):
        raise ValueError(f"hydra.sweeper.cells_file = {path}: must hold a JSON list of override lists")
    if groups is None:
        groups = list(range(len(cells)))
    if not isinstance(groups, list) or len(groups) != len(cells):
        raise ValueError(f"hydra.sweeper.cells_file = {path}: 'groups' must give one group a cell")
    dirs = [str(i) for i in range(len(cells))] if dirs is None else [str(d) for d in dirs]
    if len(dirs) != len(cells) or len(set(dirs)) != len(dirs) or any(
            d.startswith((".", "/")) or ".." in Path(d).parts for d in dirs):
        raise ValueError(f"hydra.sweeper.cells_file = {path}: 'dirs' must give each cell a directory of its own "
                         "inside the sweep directory (relative, not starting with a dot)")
    return cells, [json.dumps(g) for g in groups], dirs


class CellsSweeper(Sweeper):
    def __init__(self, cells_file: str = "", chunk_size: int = 0, minutes_per_cell: float = 1.0):
        self.cells_file, self.chunk_size, self.minutes_per_cell = cells_file, int(chunk_size), minutes_per_cell
        self.config = self.launcher = self.hydra_context = self.task_function = None

    def setup(self, *, hydra_context, task_function, config) -> None:
        self.config, self.hydra_context, self.task_function = config, hydra_context, task_function

    def sweep(self, arguments):
        if self.chunk_size < 0:
            raise ValueError(f"hydra.sweeper.chunk_size = {self.chunk_size}: must be 0 (from the number of cells "
                             "and workers) or a whole number of cells a job")
        cells, groups, dirs = read_cells(self.cells_file)
        if not cells:
            return []
        size = self.chunk_size or auto_size(len(cells), workers(self.config.hydra.launcher))
        chunks = plan(groups, size)
        if "timeout_min" in self.config.hydra.launcher:  # a job's limit: its start, and each of its cells
            with open_dict(self.config):
                self.config.hydra.launcher.timeout_min = math.ceil(
                    self.config.hydra.launcher.timeout_min + self.minutes_per_cell * max(map(len, chunks)))
        sweep_dir = Path(self.config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        (sweep_dir / PLAN).write_text(json.dumps({"cells": [list(arguments) + [str(o) for o in c] for c in cells],
                                                  "dirs": dirs, "chunks": chunks}))
        self.launcher = Plugins.instance().instantiate_launcher(
            hydra_context=self.hydra_context, task_function=ChunkTask(self.task_function), config=self.config)
        # a chunk's job directory beside its cells' (a name gather and the progress skip)
        batch = [list(arguments) + [f"{PER_JOB}='.chunk${{hydra.job.num}}'"] for _ in chunks]
        return self.launcher.launch(batch, initial_job_idx=0)
