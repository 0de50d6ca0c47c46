"""The headrest's Winkler point law is solved once (scipy's lsq_linear) and kept on disk (joblib.Memory, beside the
numba kernels' cache): a law read back is the law solved, and a process that finds it there does not import
scipy.optimize to build a scene."""
import os
import subprocess
import sys

import numpy as np

import models.curves as curves
from conftest import ROOT

TOTAL = curves.Curve.from_points([0.0, 0.01, 0.02, 0.03, 0.04], [0.0, 60.0, 180.0, 450.0, 1200.0])
GAPS = [0.0, 0.001, 0.004, 0.009, 0.016, 0.025]


def _law(where, monkeypatch):
    monkeypatch.setattr(curves, "LAW_CACHE", where)
    curves._kept_solver.cache_clear()
    curves._SHARES.clear()  # the process's own memo of solved laws: solve (or read back) here
    try:
        return curves.winkler_share(TOTAL, GAPS)
    finally:
        curves._kept_solver.cache_clear()


def test_a_law_read_back_is_the_law_solved(tmp_path, monkeypatch):
    unwritable = tmp_path / "file"
    unwritable.write_text("")  # a file where the folder would go: nothing can be kept, every law is solved
    solved = _law(unwritable / "laws", monkeypatch)
    first = _law(tmp_path / "laws", monkeypatch)
    assert any((tmp_path / "laws").rglob("output.pkl"))
    again = _law(tmp_path / "laws", monkeypatch)
    for c in (first, again):
        assert np.array_equal(c.x, solved.x) and np.array_equal(c.y, solved.y)
    # and it is the law asked for: pressing the points in together gives the total within 3 % past 1 cm
    d = np.linspace(0.01, 0.04, 7)
    together = sum(solved(np.maximum(d - g, 0.0)) for g in GAPS)
    assert np.allclose(together, TOTAL(d), rtol=0.03)


def test_a_scene_whose_law_is_kept_does_not_import_scipy_optimize():
    code = ("import sys; sys.path.insert(0, 'tests'); import conftest; from models.scene import Scene; "
            "from models.schema import validate; c = conftest.make_cfg(); validate(c); Scene(c); "
            "print('scipy.optimize' in sys.modules)")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    runs = [subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True,
                           timeout=300) for _ in range(2)]
    for p in runs:
        assert p.returncode == 0, p.stderr[-2000:]
    assert runs[1].stdout.split()[-1] == "False", runs[1].stdout  # the first may have solved it
