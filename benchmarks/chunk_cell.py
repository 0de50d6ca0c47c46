"""A chunk job's per-cell cost outside the simulation (issue 36): for N cells of the matrix's 16 group choices
with a value override each (as the trends and sensitivity sweeps make them), the seconds a cell of each step a
chunk runs before and after the simulation: its config (`Composer`: the overrides' split, the base's composition
(at its first cell) and copy, the value overrides), `validate`, `sim_config`, `write_yaml`, and the cell's Hydra record.

    python -m benchmarks.chunk_cell [--cells 128] [--repeat 3]

Prints the per-cell milliseconds of each step (the best of the repeats) and keeps them in
outputs/benchmarks/chunk_cell.json. No simulation runs.
"""
from __future__ import annotations

import argparse
import copy
import itertools
import tempfile
import time
from pathlib import Path

from benchmarks._common import show, write

ROOT = Path(__file__).resolve().parents[1]
FIXED = ["output.channels=false", "output.isomme=false", "seatback=advanced", "neck=biofidelic",
         "cache.dir=/tmp/chunk_cell_cache", "output.figures=false"]
GROUPS = [[f"k_joint={a}", f"d_x={b}", f"k_lower={c}", f"k_upper={d}"]
          for a, b, c, d in itertools.product(("soft", "stiff"), ("near", "far"), ("soft", "stiff"), ("soft", "stiff"))]


def cells(n: int) -> list[list[str]]:
    """n cells: the 16 group choices in turn, each with its own value overrides after them."""
    return [FIXED + GROUPS[i % 16] + [f"design.d_x.distance={0.2 + 0.01 * (i // 16)}",
                                      f"headrest.contact.mu={0.3 + 0.001 * i}"] for i in range(n)]


def steps(todo: list[list[str]], out: Path) -> dict:
    from hydra._internal.config_loader_impl import ConfigLoaderImpl
    from hydra.core.global_hydra import GlobalHydra

    from hydra_plugins.cells_sweeper import chunk
    from models.schema import validate
    from pipeline.runs.cache import sim_config
    from pipeline.runs.writers import write_yaml

    chunk._BASES.clear()
    getattr(chunk, "_parsed", None) and chunk._parsed.cache_clear()
    composer = chunk.Composer("config", [], GlobalHydra.instance().config_loader())
    t = dict.fromkeys(("split", "compose", "copy", "apply", "validate", "sim_config", "write_yaml", "record"), 0.0)
    pickled = None
    for i, ovs in enumerate(todo):
        t0 = time.perf_counter()
        head, values = composer.split(ovs)
        t1 = time.perf_counter()
        new = len(chunk._BASES)
        base = composer.base(head)  # composed at its group choices' first cell (then: a copy, if kept pickled)
        t2 = time.perf_counter()
        pickled = isinstance(next(iter(chunk._BASES.values())), bytes) if pickled is None else pickled
        cfg = base if pickled else copy.deepcopy(base)  # the copy of the code before the kept pickle
        t3 = time.perf_counter()
        t["split"] += t1 - t0
        if len(chunk._BASES) > new:
            t["compose"] += t2 - t1
            t["copy"] += t3 - t2
        else:
            t["copy"] += t3 - t1
        marks = [time.perf_counter()]
        ConfigLoaderImpl._apply_overrides_to_config(values, cfg)
        marks.append(time.perf_counter())
        validate(cfg)
        marks.append(time.perf_counter())
        sim_config(cfg)
        marks.append(time.perf_counter())
        write_yaml(cfg, out / f"{i}.yaml")
        marks.append(time.perf_counter())
        chunk._record(out / str(i), ovs)
        marks.append(time.perf_counter())
        for k, a, b in zip(list(t)[3:], marks, marks[1:]):
            t[k] += b - a
    return t


def main() -> None:
    from hydra import initialize_config_dir

    import models.schema  # noqa: F401  (registers the structured configs)

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=128)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-keep", action="store_true", help="print only (no outputs/benchmarks/chunk_cell.json)")
    args = ap.parse_args()
    todo = cells(args.cells)
    best: dict = {}
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        for _ in range(args.repeat):
            with tempfile.TemporaryDirectory() as d:
                for k, v in steps(todo, Path(d)).items():
                    best[k] = min(best.get(k, v), v)
    res = {f"{k} ms/cell": 1e3 * v / args.cells for k, v in best.items()}
    res["total ms/cell"] = sum(res.values())
    show(res)
    if not args.no_keep:
        write("chunk_cell", res)


if __name__ == "__main__":
    main()
