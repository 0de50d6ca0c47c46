"""The cells sweeper's chunks: a cell's config made in a chunk equals Hydra's composition of its overrides; a
chunk of cells runs them in one process with each cell's directory as a job of its own writes it; a failing cell
fails alone, a chunk whose process dies leaves its unrun cells missing (not failed), and the same chunks run
through joblib and submitit. The sweeps here run a small Hydra app of the test's own (no physics)."""
import json
import os
import subprocess
import sys
import textwrap
import types

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from conftest import CONF, ROOT
from hydra_plugins.cells_sweeper import cells_sweeper as cs
from hydra_plugins.cells_sweeper._chunk import Composer
from pipeline.runs.sweep import gather, settling_read

FIXED = ["seatback=advanced", "neck=biofidelic", "solver.duration=0.02"]
OVERRIDES = [
    ["k_joint=stiff", "d_x=near", "k_lower=soft", "k_upper=stiff", "occupant.joints.lumbar.stiffness=1500"],
    ["headrest.contact.mu=0.2", "k_upper=soft", "pulse.duration=0.11"],  # a value before a group choice
    ["k_lower=stiff", "+occupant.mass.probe=2.5"],  # + adds a key to a Dict field of the schema
    ["d_x=far", "+occupant.circles.probe=[0.1,0.0,0.05]", "++solver.dt=4e-5"],
    ["neck.label='soft, quoted'", "seatback.label=\"[1,2]\"", "k_upper=stiff"],  # quoted strings, one a list's text
    ["design.k_lower.curve.deflection_m=[0.0,0.01,0.03,0.09]", "design.k_lower.curve.load_N=['0',\"1e3\",5e3,12000]"],
    ["design.d_x.distance=0.08", "d_x=near"],  # a value before its own group choice
    [],
]


def _plain(cfg):
    return OmegaConf.to_container(cfg, resolve=True, enum_to_str=True), OmegaConf.to_yaml(cfg)


@pytest.mark.parametrize("cell", OVERRIDES, ids=range(len(OVERRIDES)))
def test_a_cells_config_made_in_a_chunk_equals_hydras_composition(cell):
    from hydra.core.global_hydra import GlobalHydra

    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        composer = Composer("config", [], GlobalHydra.instance().config_loader())
        ovs = FIXED + cell
        merged = composer(ovs)
        again = composer(ovs)  # from the kept composition: a copy, not the kept one
        assert _plain(merged) == _plain(compose("config", overrides=ovs)) == _plain(again)
        assert OmegaConf.is_struct(merged) == OmegaConf.is_struct(compose("config", overrides=ovs))
        merged.solver.dt = 1.0
        assert composer(ovs).solver.dt != 1.0


def _nodes(node, at=""):
    """Every node of a config with what OmegaConf keeps of it (its type, metadata, flags, value, parent); not the
    root's resolver cache (`${now:}`'s time, of the composition the cell's copy is of)."""
    from omegaconf import Container

    meta = {k: v for k, v in vars(node._metadata).items() if k not in ("flags", "resolver_cache")}
    yield at, type(node), meta, node._metadata.flags, None if isinstance(node, Container) else node._value()
    if isinstance(node, Container) and not node._is_none() and not node._is_missing():
        for k in node.keys() if hasattr(node, "keys") else range(len(node)):
            child = node._get_node(k)
            assert child._get_parent() is node, f"{at}.{k}: parent"
            yield from _nodes(child, f"{at}.{k}")


@pytest.mark.parametrize("cell", OVERRIDES[:4], ids=range(4))
def test_a_cells_config_has_the_nodes_of_hydras_composition(cell):
    from hydra.core.global_hydra import GlobalHydra

    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        composer = Composer("config", [], GlobalHydra.instance().config_loader())
        composer(FIXED + cell)  # the second comes from the kept composition
        assert list(_nodes(composer(FIXED + cell))) == list(_nodes(compose("config", overrides=FIXED + cell)))


def test_cells_of_one_group_choice_are_composed_once(monkeypatch):
    from hydra.core.global_hydra import GlobalHydra

    from hydra_plugins.cells_sweeper import _chunk as chunk

    monkeypatch.setattr(chunk, "_BASES", {})
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        composer = Composer("config", [], GlobalHydra.instance().config_loader())
        for mu in (0.1, 0.2, 0.3):
            for d in ("near", "far"):
                composer(FIXED + [f"d_x={d}", f"headrest.contact.mu={mu}"])
    assert len(chunk._BASES) == 2
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):  # another chunk of the sweep, same worker
        for n in (1, 2):
            other = Composer("config", [f"hydra.sweep.subdir='.chunk{n}'"], GlobalHydra.instance().config_loader())
            assert _plain(other(FIXED + ["d_x=far"])) == _plain(compose("config", overrides=FIXED + ["d_x=far"]))
        assert len(chunk._BASES) == 2  # its own directory is the hydra node's, not the cell's config
        Composer("config", ["hydra.job.chdir=true"], GlobalHydra.instance().config_loader())(FIXED + ["d_x=far"])
        assert len(chunk._BASES) == 3  # a sweep-wide hydra override does tell compositions apart


def test_a_worker_keeps_its_compositions_across_hydra_plugin_scans(monkeypatch):
    """Hydra's plugin scan executes the modules under hydra_plugins again (a joblib worker scans at every job); the
    chunk module is not among them, so a worker keeps its compositions and the chunk's classes for the sweep, and
    the launcher ships a chunk's task by reference (a copy by value would carry an empty copy of them)."""
    import cloudpickle
    from hydra.core.plugins import Plugins

    import hydra_plugins
    from hydra_plugins.cells_sweeper import _chunk as chunk

    monkeypatch.setitem(chunk._BASES, "probe", b"")
    cls = chunk.ChunkTask
    Plugins._scan_all_plugins([hydra_plugins])
    assert "probe" in chunk._BASES and chunk.ChunkTask is cls
    assert type(cloudpickle.loads(cloudpickle.dumps(chunk.ChunkTask(len)))) is cls


def test_chunks_hold_every_cell_once_and_keep_a_settled_state_together():
    from pipeline.study.design import CELLS

    groups = [json.dumps(settling_read(c.overrides)) for c in CELLS]
    # near and far settle alike (the headrest is placed after settling), and so do the two recliners, whose
    # settling stays elastic within both yield moments
    assert len(set(groups)) == 4
    for size in (1, 2, 3, 4, 5, 16, 40):
        chunks = cs.plan(groups, size)
        assert sorted(i for c in chunks for i in c) == list(range(16)) and max(map(len, chunks)) <= size
        if size % 4 == 0:  # room for whole groups: no group split
            assert all(len({groups[i] for i in c} & {groups[j] for j in d}) == 0
                       for a, c in enumerate(chunks) for d in chunks[a + 1:])
    assert settling_read(["d_x=far", "design.d_x.distance=0.1", "pulse.duration=0.1", "+pulse.scale=0.9",
                          "solver.duration=0.2", "k_joint=soft", "design.k_joint.yield_moment=900",
                          "k_upper=stiff", "solver.dt=1e-5"]) == ["k_upper=stiff", "solver.dt=1e-5"]


def test_the_chunk_size_follows_the_cells_and_the_workers():
    assert cs.auto_size(16, 2) == 4 and cs.auto_size(512, 2) == 22 and cs.auto_size(1, 8) == 1
    assert cs.auto_size(3, 8) == 1  # more workers than cells: one cell a job
    for n, w in ((16, 2), (512, 2), (7168, 2), (100, 64)):
        size = cs.auto_size(n, w)
        assert -(-n // size) >= w  # every worker has a chunk
    j = OmegaConf.create({"n_jobs": -1})
    assert cs.workers(j) == os.cpu_count() and cs.workers(OmegaConf.create({"array_parallelism": 64})) == 64
    assert cs.workers(OmegaConf.create({"n_jobs": 3})) == 3 and cs.workers(OmegaConf.create({})) == 1


def test_a_job_time_limit_grows_with_its_chunk(tmp_path, monkeypatch):
    seen = {}

    def instantiate_launcher(hydra_context, task_function, config):
        seen["timeout"] = config.hydra.launcher.timeout_min
        return types.SimpleNamespace(launch=lambda batch, initial_job_idx: seen.setdefault("batch", batch))

    monkeypatch.setattr(cs.Plugins, "instance", lambda: types.SimpleNamespace(
        instantiate_launcher=instantiate_launcher))
    (tmp_path / "cells.json").write_text(json.dumps([[f"x={i}"] for i in range(10)]))
    sw = cs.CellsSweeper(cells_file=str(tmp_path / "cells.json"), chunk_size=4, minutes_per_cell=2.0)
    sw.setup(hydra_context=None, task_function=None, config=OmegaConf.create(
        {"hydra": {"launcher": {"timeout_min": 20}, "sweep": {"dir": str(tmp_path / "s")}}}))
    sw.sweep(["y=1"])
    assert seen["timeout"] == 20 + 2 * 4 and len(seen["batch"]) == 3
    plan = json.loads((tmp_path / "s" / cs.PLAN).read_text())
    assert plan["chunks"] == [[0, 1, 2, 3], [4, 5, 6, 7], [8, 9]] and plan["cells"][9] == ["y=1", "x=9"]


# ----------------------------------------------------------------------------- a small app through the sweeper
APP = '''
import json, os, sys
from pathlib import Path
import hydra
from hydra.core.hydra_config import HydraConfig

@hydra.main(config_path="conf", config_name="config", version_base="1.3")
def main(cfg):
    out = Path(HydraConfig.get().runtime.output_dir)
    if cfg.x == cfg.crash_at:
        os._exit(3)  # the process dies (a segfault, memory)
    if cfg.x == cfg.fail_at:
        raise ValueError(f"x = {cfg.x}: refused")
    (out / "indicators.json").write_text(json.dumps({"x": cfg.x, "y": cfg.y, "pid": os.getpid(),
                                                    "tag": cfg.tag, "task": list(HydraConfig.get().overrides.task)}))
    return {"x": cfg.x}

if __name__ == "__main__":
    main()
'''


@pytest.fixture()
def app(tmp_path):
    (tmp_path / "conf").mkdir()
    (tmp_path / "conf" / "config.yaml").write_text("x: 0\ny: 0\ntag: none\ncrash_at: -1\nfail_at: -1\n")
    (tmp_path / "app.py").write_text(textwrap.dedent(APP))
    return tmp_path


def _sweep(app, cells, *more, launcher="joblib"):
    (app / "cells.json").write_text(json.dumps(cells))
    sweep_dir = app / "sweep"
    cmd = [sys.executable, str(app / "app.py"), "-m", "hydra/sweeper=cells",
           f"hydra.sweeper.cells_file={app / 'cells.json'}",
           f"hydra.sweep.dir={sweep_dir}", f"hydra/launcher={launcher}", "y=7", *more]
    p = subprocess.run(cmd, cwd=app, env=dict(os.environ, PYTHONPATH=str(ROOT)), capture_output=True, text=True,
                       timeout=300)
    return p, sweep_dir


def test_a_chunk_runs_its_cells_in_one_process_each_with_its_own_record(app):
    cells = [[f"x={i}", f"tag='a, {i}'"] for i in range(1, 6)]
    p, d = _sweep(app, cells, "hydra.sweeper.chunk_size=3", "hydra.launcher.n_jobs=2")
    assert p.returncode == 0, p.stderr[-2000:]
    results, failed = gather(d, ["x", "tag"])
    assert not failed and sorted(int(c["x"]) for c in results) == [1, 2, 3, 4, 5]
    for cell, ind in results.items():
        assert ind["y"] == 7 and ind["tag"] == f"a, {cell['x']}" and ind["task"] == ["y=7", f"x={cell['x']}",
                                                                                    f"tag='a, {cell['x']}'"]
    pids = [json.loads((d / str(i) / "indicators.json").read_text())["pid"] for i in range(5)]
    assert len(set(pids[:3])) == 1 and len(set(pids[3:])) == 1  # a chunk in one process
    assert sorted(p.name for p in d.iterdir() if p.is_dir()) == [".chunk0", ".chunk1", "0", "1", "2", "3", "4"]


def test_a_failing_cell_fails_alone_and_is_reported_by_its_overrides(app):
    p, d = _sweep(app, [["x=1"], ["x=2"], ["x=3"]], "fail_at=1", "hydra.sweeper.chunk_size=3")
    assert p.returncode == 0, p.stderr[-2000:]
    results, failed = gather(d, ["x"])
    assert sorted(int(c["x"]) for c in results) == [2, 3]
    assert len(failed) == 1 and failed[0]["cell"] == ["x=1"] and "x = 1: refused" in failed[0]["error"]
    assert failed[0]["overrides"] == ["y=7", "fail_at=1", "x=1"]
    assert "[cell: y=7 fail_at=1 x=1]" in p.stderr


def test_a_chunk_whose_process_dies_leaves_its_unrun_cells_missing(app):
    p, d = _sweep(app, [["x=1"], ["x=2"], ["x=3"], ["x=4"]], "crash_at=2", "hydra.sweeper.chunk_size=4",
                  launcher="basic")
    assert p.returncode != 0
    results, failed = gather(d, ["x"])
    assert [int(c["x"]) for c in results] == [1] and failed == []  # 2 died running, 3 and 4 never ran
    partial, _ = gather(d, ["x"], partial=True)
    assert list(partial) == list(results)


def test_submitit_local_runs_the_same_chunks(app):
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    cells = [[f"x={i}"] for i in range(1, 5)]
    p, d = _sweep(app, cells, "hydra.sweeper.chunk_size=2", launcher="submitit_local")
    assert p.returncode == 0, p.stderr[-2000:]
    results, failed = gather(d, ["x"])
    assert not failed and sorted(int(c["x"]) for c in results) == [1, 2, 3, 4]
    pids = [json.loads((d / str(i) / "indicators.json").read_text())["pid"] for i in range(4)]
    assert pids[0] == pids[1] and pids[2] == pids[3]


def test_a_stages_sweep_master_checks_its_arguments_without_loading_the_physics(tmp_path):
    (tmp_path / "cells.json").write_text("[]")
    base = [sys.executable, "-X", "importtime", "-m", "pipeline.simulate", "-m", "hydra/sweeper=cells",
            f"hydra.sweeper.cells_file={tmp_path / 'cells.json'}", f"hydra.sweep.dir={tmp_path / 's'}"]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.run(base + ["output.channels=false"], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "| models.scene" not in p.stderr and "| pybullet" not in p.stderr
    q = subprocess.run(base + ["solver.dt=-1"], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert q.returncode == 2 and "solver.dt" in q.stderr.splitlines()[-1]


@pytest.mark.parametrize("value", ["0", "-2", "two", "1.5", "true"])
def test_a_bad_chunk_size_is_refused_with_one_line(tmp_path, value):
    p = subprocess.run([sys.executable, "-m", "pipeline.matrix", f"chunk_size={value}", f"output_dir={tmp_path / 'm'}",
                        f"hydra.run.dir={tmp_path / 'h'}"], cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)),
                       capture_output=True, text=True, timeout=300)
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert p.returncode == 2 and len(lines) == 1 and "chunk_size" in lines[0], p.stderr
    assert not (tmp_path / "m").exists()


def test_a_failed_sweep_is_told_by_its_cause_not_by_a_warning_after_it():
    from pipeline.runs.sweep import cause

    log = textwrap.dedent("""\
        [2026-12-24 10:00:00,000][HYDRA] Joblib.Parallel(n_jobs=2,backend=loky) is launching 4 jobs
        Traceback (most recent call last):
          File "chunk.py", line 1, in <module>
        joblib.externals.loky.process_executor.TerminatedWorkerError: A worker process was killed (SIGKILL)
        /usr/lib/python3.11/multiprocessing/resource_tracker.py:254: UserWarning: leaked semaphore objects
          warnings.warn('resource_tracker: There appear to be %d '
        """)
    assert cause(log).startswith("joblib.externals.loky.process_executor.TerminatedWorkerError: A worker")
    assert cause("config error: solver.dt = 0: accepted range (0, 1e-3] s\nUserWarning: x\n") \
        .startswith("config error: solver.dt")
    assert cause("[2026-12-24 10:00:00,000][HYDRA][INFO] - launching\nkilled\nDeprecationWarning: y\n") == "killed"
    assert cause("") == "no message"
