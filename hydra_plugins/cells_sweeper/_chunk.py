"""A chunk job of the cells sweeper: several cells in one process, each as a job of its own would run.

`ChunkTask(task)` is the task function the launcher runs for a chunk (job number N: the chunk N of the sweep's
plan, PLAN in the sweep directory). For each of its cells it makes the cell's configuration (`Composer`: Hydra composes
once per distinct set of config group choices; the cell's value overrides are then applied with Hydra's own
override code, in the order Hydra applies them, so the config equals Hydra's composition of the same overrides),
points Hydra's runtime record at the cell's directory `<sweep dir>/<its dir>` (its output_dir, its task
overrides) and calls the app's task there. A cell that raises (or exits) fails alone: `failed.json` in its
directory says why and by which overrides, and the chunk goes on. The cell's `.hydra/overrides.yaml`, which the
reader of the sweep (pipeline.runs.sweep.gather) keys a result by, goes in last: a chunk whose process dies
leaves its unrun cells (and the one it was running) without one, so they count as missing, not failed.

The module's name starts with "_" so that Hydra's plugin scan leaves it alone: the scan executes every other module
under hydra_plugins again each time it runs (in a joblib worker, at every job), which emptied this module's
compositions at every chunk and made its classes new ones, so that the launcher shipped the chunk's code by value
(cloudpickle) with an empty copy of them. Here a worker keeps its compositions for the whole sweep.
"""
from __future__ import annotations

import json
import pickle
import sys
from functools import lru_cache
from pathlib import Path

from omegaconf import OmegaConf, open_dict, read_write

PLAN = ".chunks.json"  # in the sweep directory: every cell's overrides and the chunks (cell indices)
_BASES: dict = {}  # the compositions of this process (pickled), by config name and overrides (a worker runs many chunks)


# The Hydra override a chunk job has of its own (the sweeper gives each its job directory, cells_sweeper.py): it
# sets where the job writes, in the hydra node, which a composition here drops; so it does not tell compositions
# apart, and a worker that runs many chunks of the sweep composes each set of group choices once, not once a chunk.
PER_JOB = "hydra.sweep.subdir"


def _sweep_wide(hydra_overrides) -> tuple:
    return tuple(o for o in hydra_overrides if str(o).partition("=")[0].lstrip("+~") != PER_JOB)


class Composer:
    """A cell's task config from its overrides: Hydra composes the config groups' choices (and any hydra.*
    override) once per distinct set, with every value override before them (the sweep's arguments); the
    cell's value overrides that follow are applied as Hydra applies them after its composition."""

    def __init__(self, config_name: str, hydra_overrides: list[str], loader=None):
        from hydra.core.global_hydra import GlobalHydra

        self.config_name, self.hydra_overrides = config_name, list(hydra_overrides)
        self.loader = loader or GlobalHydra.instance().config_loader()

    def split(self, overrides: list[str]) -> tuple[list[str], list]:
        """(what Hydra's composition decides: the overrides up to the last group choice or hydra.* override;
        the value overrides after it, parsed), as Hydra's defaults list tells them apart."""
        parsed = [_parsed(str(o)) for o in overrides]

        def composed(o) -> bool:
            return o.is_hydra_override() or (not isinstance(o.value(), dict)
                                             and self.loader.repository.group_exists(o.key_or_group))

        last = max((i for i, o in enumerate(parsed) if composed(o)), default=-1)
        return [o.input_line for o in parsed[:last + 1]], parsed[last + 1:]

    def base(self, overrides: list[str]):
        from hydra.types import RunMode

        key = (self.config_name, _sweep_wide(self.hydra_overrides), tuple(overrides))
        if key not in _BASES:
            cfg = self.loader.load_configuration(config_name=self.config_name,
                                                 overrides=self.hydra_overrides + list(overrides),
                                                 run_mode=RunMode.RUN)
            with read_write(cfg), open_dict(cfg):
                del cfg["hydra"]
            # kept pickled: a cell's copy is its own (no node shared with the kept one or another cell's), and
            # unpickling rebuilds the same nodes (types, flags, metadata) in a quarter of copy.deepcopy's time
            _BASES[key] = pickle.dumps(cfg, protocol=pickle.HIGHEST_PROTOCOL)
        return pickle.loads(_BASES[key])

    def __call__(self, overrides: list[str]):
        from hydra._internal.config_loader_impl import ConfigLoaderImpl

        head, values = self.split(overrides)
        cfg = self.base(head)  # a fresh copy
        ConfigLoaderImpl._apply_overrides_to_config(values, cfg)  # Hydra's own step after its composition
        return cfg


@lru_cache(maxsize=8192)
def _parsed(text: str):
    """One override parsed by Hydra's parser, once a text in this process (cells repeat their sweep's arguments
    and group choices). Shared safely: Hydra's override code reads an Override and never changes it, and its
    value() builds a new value (list, dict) at every call."""
    return _parser().parse_overrides([text])[0]


@lru_cache(maxsize=None)
def _parser():
    from hydra.core.override_parser.overrides_parser import OverridesParser

    return OverridesParser.create()


def _failed(out: Path, overrides: list[str], error: str) -> None:
    if not (out / "failed.json").is_file():  # the app's own record, if it wrote one, says more
        out.mkdir(parents=True, exist_ok=True)
        (out / "failed.json").write_text(json.dumps({"error": error, "overrides": overrides}))
    print(f"{error} [cell: {' '.join(overrides)}]", file=sys.stderr, flush=True)


def _record(out: Path, overrides: list[str]) -> None:
    """The cell's Hydra record (its overrides), last: a cell directory with it is finished."""
    (out / ".hydra").mkdir(parents=True, exist_ok=True)
    tmp = out / ".hydra" / ".overrides.yaml.tmp"
    tmp.write_text(OmegaConf.to_yaml(OmegaConf.create(list(overrides))))
    tmp.replace(out / ".hydra" / "overrides.yaml")


class ChunkTask:
    """The task function of a chunk job: the app's `task` for each of the chunk's cells (see the module
    docstring)."""

    def __init__(self, task):
        self.task = task

    def __call__(self, cfg) -> dict:
        from hydra.core.hydra_config import HydraConfig

        hc = HydraConfig.instance().cfg.hydra  # the chunk job's record (read-only; each cell's set below)
        sweep_dir = Path(hc.sweep.dir)
        plan = json.loads((sweep_dir / PLAN).read_text())
        mine = plan["chunks"][int(hc.job.num)]
        composer = Composer(hc.job.config_name, list(hc.overrides.hydra))
        failed = 0
        for i in mine:
            overrides = plan["cells"][i]
            out = (sweep_dir / plan["dirs"][i]).absolute()
            out.mkdir(parents=True, exist_ok=True)
            with read_write(hc), open_dict(hc):
                hc.runtime.output_dir = str(out)
                hc.overrides.task = list(overrides)
            try:
                ret = self.task(composer(overrides))
                failed += isinstance(ret, dict) and "failed" in ret
            except KeyboardInterrupt:
                raise
            except (Exception, SystemExit) as e:  # noqa: BLE001  (a cell fails alone; the chunk goes on)
                failed += 1
                what = f"exit {e.code}" if isinstance(e, SystemExit) else f"{type(e).__name__}: {e}"
                _failed(out, overrides, f"error: {what}")
            _record(out, overrides)
        return {"cells": len(mine), "failed": failed}
