"""One sled run builds one Scene: the precheck builds it, the run steps it and the kinematics figure draws it
(models.scene.scene_of); a run read from the cache builds only the precheck's, which the figure draws. A run's
Result carries its scene."""
import os
import re
import subprocess
import sys

from conftest import ROOT, sled

COUNT = r"""
import atexit, runpy, sys
import models.scene as s
n = [0]
init = s.Scene.__init__
def counted(self, *a, **k):
    n[0] += 1
    init(self, *a, **k)
s.Scene.__init__ = counted
atexit.register(lambda: print(f"scenes built: {n[0]}", file=sys.stderr))
sys.argv = ["simulate", *sys.argv[1:]]
runpy.run_module("pipeline.simulate", run_name="__main__")
"""
FAST = ["solver.duration=0.01", "solver.settle_time=0.05", "solver.settle_speed=10", "output.isomme=false",
        "output.channels=false"]


def _scenes(*args) -> int:
    p = subprocess.run([sys.executable, "-c", COUNT, *FAST, *args], cwd=ROOT, capture_output=True, text=True,
                       timeout=600, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert p.returncode == 0, p.stderr[-2000:]
    return int(re.search(r"scenes built: (\d+)", p.stderr).group(1))


def test_a_sled_run_builds_one_scene(tmp_path):
    cache = f"cache.dir={tmp_path / 'cache'}"
    assert _scenes(cache, f"hydra.run.dir={tmp_path / 'a'}") == 1  # precheck, run and figure
    assert (tmp_path / "a" / "kinematics.png").is_file()
    assert _scenes(cache, f"hydra.run.dir={tmp_path / 'b'}") == 1  # from the cache: precheck and figure
    assert (tmp_path / "b" / "kinematics.png").read_bytes() == (tmp_path / "a" / "kinematics.png").read_bytes()
    assert _scenes("cache.enabled=false", f"hydra.run.dir={tmp_path / 'c'}") == 1


def test_a_result_carries_its_scene():
    r = sled()
    assert r.scene is not None and r.scene.slide_names == ["upper_plane", "lower_plane", "headrest"]
    assert r.q_seat.shape[1] == r.scene.seat.tree.n
