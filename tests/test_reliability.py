"""Numerical trust and faults: determinism, convergence at dt/4, a killed matrix resumed, output directories
that cannot be written."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from conftest import ROOT, make_cfg, sled

KEYS = ("head_angle", "my_sup", "my_inf", "fx_sup", "fx_inf")
SHORT = "solver.duration=0.12"


def _env():
    return dict(os.environ, PYTHONPATH=str(ROOT))


def test_same_config_gives_bit_identical_indicators_across_runs_and_processes(tmp_path):
    from models.scene import Scene

    a = Scene(make_cfg(SHORT)).run().indicators
    b = Scene(make_cfg(SHORT)).run().indicators
    assert a == b  # exact: same floats in the same process
    code = ("import sys, json; sys.path.insert(0, 'tests'); sys.path.insert(0, '.');"
            "from conftest import make_cfg; from models.scene import Scene;"
            f"print(json.dumps(Scene(make_cfg('{SHORT}')).run().indicators))")
    p = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=_env(), capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr[-1000:]
    c = json.loads(p.stdout.strip().splitlines()[-1])
    assert c == json.loads(json.dumps(a))  # exact across processes (JSON keeps every float digit)


@pytest.mark.slow
def test_indicators_converge_at_dt_half_and_quarter():
    r = [sled(*o).indicators for o in ((), ("solver.dt=2.5e-5",), ("solver.dt=1.25e-5",))]
    for k in KEYS:
        assert r[1][k] == pytest.approx(r[0][k], rel=0.02), k
        assert r[2][k] == pytest.approx(r[1][k], rel=0.01), k  # and the change shrinks


def _matrix_conf(tmp, name, cache):
    conf = tmp / "conf"
    conf.mkdir(exist_ok=True)
    (conf / f"{name}.yaml").write_text(yaml.safe_dump({
        "design": {"d_x": ["near", "far"], "k_upper": ["soft", "stiff"]}, "launcher": "joblib", "n_jobs": 2,
        "fixed": ["solver.duration=0.02", f"cache.dir={cache}"], "output_dir": str(tmp / name), "reference": "",
        "figures": False, "hydra": {"run": {"dir": str(tmp / "h" / name)}, "job": {"chdir": False}}}))
    return [sys.executable, "-m", "pipeline.matrix", "--config-dir", str(conf), "--config-name", name]


def _entries(cache):  # result entries (not the settled states beside them)
    return sorted(p.parent.name for p in cache.rglob("output.pkl") if "_simulate" in p.parts)


def test_killed_matrix_resumes_with_only_the_missing_cells(tmp_path):
    cache = tmp_path / "cache"
    cmd = _matrix_conf(tmp_path, "m", cache)
    p = subprocess.Popen(cmd, cwd=ROOT, env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    t0 = time.time()
    while len(_entries(cache)) < 1 and time.time() - t0 < 120:
        time.sleep(0.1)
    os.killpg(p.pid, signal.SIGKILL)  # the launcher, its sweep and its workers
    p.wait()
    done = _entries(cache)
    assert 1 <= len(done) < 4, done
    q = subprocess.run(cmd, cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=600)
    assert q.returncode == 0, q.stderr[-2000:]
    assert len(_entries(cache)) == 4 and set(done) <= set(_entries(cache))
    # the same numbers as an uninterrupted run on a fresh cache
    fresh = subprocess.run(_matrix_conf(tmp_path, "fresh", tmp_path / "cache2"), cwd=ROOT, env=_env(),
                           capture_output=True, text=True, timeout=600)
    assert fresh.returncode == 0, fresh.stderr[-2000:]
    a = (tmp_path / "m" / "table1.csv").read_text()
    b = (tmp_path / "fresh" / "table1.csv").read_text()
    assert a == b


def _mount_tmpfs(path, opts):
    path.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(path)], capture_output=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.decode().strip()}")
    return path


@pytest.mark.parametrize("kind, opts", [("read-only", "ro,size=1m"), ("full", "size=16k")])
def test_unwritable_output_gives_a_clear_error(tmp_path, kind, opts):
    mnt = _mount_tmpfs(tmp_path / "mnt", opts)
    try:
        p = subprocess.run([sys.executable, "-m", "pipeline.simulate", "solver.duration=0.01",
                            f"hydra.run.dir={mnt}/run", f"cache.dir={tmp_path / 'cache'}"], cwd=ROOT, env=_env(),
                           capture_output=True, text=True, timeout=300)
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        assert p.returncode == 2 and len(lines) == 1, p.stderr[-2000:]
        assert lines[0].startswith("output error:") and ("Read-only" in lines[0] or "No space" in lines[0])
        assert not (mnt / "run").exists() or not any((mnt / "run").iterdir())
    finally:
        subprocess.run(["umount", str(mnt)])
