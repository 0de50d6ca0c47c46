"""The result cache: keyed by config and model code, robust to damaged entries and concurrent writers."""
import os
import subprocess
import sys

import joblib
import pytest

from conftest import ROOT, make_cfg
from models.errors import ConfigError
from pipeline.runs import cache as cache_mod
from pipeline.runs.cache import cached_simulation

SHORT = ("solver.duration=0.01",)


def _entry_files(loc):  # result entries (settled states are kept beside them, see _settle_files)
    return sorted(f for f in (loc / "joblib").rglob("output.pkl") if "_simulate" in f.parts)


def _settle_files(loc):
    return sorted(f for f in (loc / "joblib").rglob("output.pkl") if "_settled" in f.parts)


def test_hit_after_compute_and_code_change_invalidates(tmp_path, monkeypatch):
    cfg = make_cfg(*SHORT)
    a, hit = cached_simulation(cfg, tmp_path)
    assert not hit
    b, hit = cached_simulation(cfg, tmp_path)
    assert hit and b["indicators"] == a["indicators"]
    monkeypatch.setattr(cache_mod, "code_fingerprint", lambda: "another-model-code")
    _, hit = cached_simulation(cfg, tmp_path)
    assert not hit


def test_the_fingerprint_follows_the_code_not_its_comments_and_docstrings(tmp_path):
    models = tmp_path / "models"
    models.mkdir()
    src = ('"""A law."""\nK = 2.0  # N/m\n\n\ndef load(x):\n    """Spring load."""\n    return K * x\n\n\n'
           'class Law:\n    """A class."""\n\n    def f(self):\n        return "a string value"\n')
    (models / "law.py").write_text(src)
    base = cache_mod.code_fingerprint(models)
    cases = {"comment": src.replace("# N/m", "# N per m, the law's slope"),
             "docstrings": src.replace("A law.", "A linear law.").replace("Spring load.", "The load (N).")
             .replace("A class.", "Another text."),
             "a value": src.replace("K = 2.0", "K = 2.5"),
             "a string the code returns": src.replace("a string value", "another value"),
             "an operator": src.replace("K * x", "K + x")}
    for what, text in cases.items():
        folder = tmp_path / what.replace(" ", "_")
        folder.mkdir()
        (folder / "law.py").write_text(text)
        same = cache_mod.code_fingerprint(folder) == base
        assert same == (what in ("comment", "docstrings")), what
    (memo,) = (models / "__pycache__").glob("code-fingerprint-*.txt")  # the parse is kept for these exact files
    memo.write_text("garbled")
    cache_mod.code_fingerprint.cache_clear()
    assert cache_mod.code_fingerprint(models) == base  # a garbled record is parsed again, not trusted
    (models / "parts").mkdir()  # a subpackage's code is the simulation's too: it keys the cache
    (models / "parts" / "__init__.py").write_text("")
    (models / "parts" / "pad.py").write_text("K = 1.0\n")
    cache_mod.code_fingerprint.cache_clear()
    with_pad = cache_mod.code_fingerprint(models)
    (models / "parts" / "pad.py").write_text("K = 3.0\n")
    cache_mod.code_fingerprint.cache_clear()
    assert base != with_pad != cache_mod.code_fingerprint(models)


def test_truncated_and_garbled_entries_are_recomputed(tmp_path):
    cfg = make_cfg(*SHORT)
    a, _ = cached_simulation(cfg, tmp_path)
    (f,) = _entry_files(tmp_path)
    f.write_bytes(f.read_bytes()[:100])  # truncated: does not load
    b, _ = cached_simulation(cfg, tmp_path)
    assert b["indicators"] == a["indicators"]
    payload = joblib.load(f)
    payload["indicators"]["my_inf"] = 1e9  # garbled: loads, fails its checksum
    joblib.dump(payload, f)
    c, hit = cached_simulation(cfg, tmp_path)
    assert not hit and c["indicators"] == a["indicators"]
    d, hit = cached_simulation(cfg, tmp_path)
    assert hit and d["indicators"] == a["indicators"]


def test_bad_config_leaves_no_entry(tmp_path):
    with pytest.raises(ConfigError):
        cached_simulation(make_cfg("design.k_upper.stiffness=-1"), tmp_path)
    assert _entry_files(tmp_path) == []


def test_two_processes_computing_one_cell_leave_one_valid_entry(tmp_path):
    code = ("import sys; sys.path.insert(0, 'tests'); sys.path.insert(0, '.');"
            "from conftest import make_cfg; from pipeline.runs.cache import cached_simulation;"
            f"p, _ = cached_simulation(make_cfg('{SHORT[0]}'), r'{tmp_path}'); print(p['indicators']['my_inf'])")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    procs = [subprocess.Popen([sys.executable, "-c", code], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=300) for p in procs]
    assert all(p.returncode == 0 for p in procs), [o[1][-500:] for o in outs]
    assert outs[0][0] == outs[1][0]
    assert len(_entry_files(tmp_path)) == 1
    p, hit = cached_simulation(make_cfg(*SHORT), tmp_path)
    assert hit and repr(p["indicators"]["my_inf"]) == outs[0][0].strip()


def test_settling_does_not_read_the_keys_it_is_shared_over():
    """cache.SETTLE_FREE: configs that differ only there settle to bit-identical states."""
    import numpy as np

    from models.scene import Scene

    base = Scene(make_cfg(*SHORT)).settle()
    for other in (("d_x=near",), ("pulse.scale=0.5",), ("solver.duration=0.2", "solver.sample_rate=5000"),
                  ("filters.neck_force=600",)):
        st = Scene(make_cfg(*SHORT, *other)).settle()
        for k in ("q", "qd", "S"):  # S: the controllers' state (recliner set, friction springs, laws, energies)
            assert np.array_equal(st[k], base[k]), (other, k)
    # ... and a key it does read changes the state
    assert not np.array_equal(Scene(make_cfg(*SHORT, "solver.settle_time=0.7")).settle()["q"], base["q"])


def test_runs_that_differ_only_in_the_headrest_distance_share_one_settling(tmp_path):
    far, _ = cached_simulation(make_cfg(*SHORT, "d_x=far"), tmp_path)
    assert len(_settle_files(tmp_path)) == 1
    near, _ = cached_simulation(make_cfg(*SHORT, "d_x=near"), tmp_path)
    assert len(_settle_files(tmp_path)) == 1 and len(_entry_files(tmp_path)) == 2
    # the resumed run is the run: bit-identical to one that settles itself
    alone, _ = cached_simulation(make_cfg(*SHORT, "d_x=near"), tmp_path, enabled=False)
    assert near["channels"].equals(alone["channels"]) and near["indicators"] == alone["indicators"]
    assert near["settled"]["headrest_face"] != far["settled"]["headrest_face"]  # each placed its own headrest


def test_a_run_that_fails_after_settling_leaves_no_settled_state(tmp_path):
    bad = make_cfg(*SHORT, "design.d_x.distance=0.005", "headrest.face_angle_deg=40")  # placed inside the head
    with pytest.raises(ConfigError):
        cached_simulation(bad, tmp_path)
    assert _settle_files(tmp_path) == [] and _entry_files(tmp_path) == []


def test_a_settled_state_that_does_not_fit_is_settled_again(tmp_path):
    cfg = make_cfg(*SHORT, "d_x=far")
    a, _ = cached_simulation(cfg, tmp_path)
    (f,) = _settle_files(tmp_path)
    state = joblib.load(f)
    joblib.dump(dict(state, q=state["q"][:-1]), f)  # loads, but not this scene's state
    b, hit = cached_simulation(make_cfg(*SHORT, "d_x=near"), tmp_path)
    alone, _ = cached_simulation(make_cfg(*SHORT, "d_x=near"), tmp_path, enabled=False)
    assert not hit and b["indicators"] == alone["indicators"]
    assert len(joblib.load(f)["q"]) == len(state["q"])  # stored again, whole


def test_the_settling_reads_the_recliner_yield_only_where_the_recliner_yields():
    """cache.SETTLE_ELASTIC: a settling whose recliner stays elastic is the same, bit for bit, at every yield moment
    at least its largest trial moment; a yield moment below that moment changes it."""
    import numpy as np

    from models.scene import Scene

    scene = Scene(make_cfg(*SHORT, "k_joint=soft"))
    soft = scene.settle()
    reach = cache_mod.recliner_reach(scene, soft)
    assert 10.0 < reach < 700.0  # the occupant's weight loads the recliner, far below the study's soft yield
    for other in (("k_joint=stiff",), (f"design.k_joint.yield_moment={reach!r}",)):
        st = Scene(make_cfg(*SHORT, *other)).settle()
        for k in ("q", "qd", "S"):
            assert np.array_equal(st[k], soft[k]), (other, k)
    low = Scene(make_cfg(*SHORT, f"design.k_joint.yield_moment={0.5 * reach:.6f}")).settle()
    assert not np.array_equal(low["q"], soft["q"])


def test_runs_that_differ_only_in_the_recliner_yield_share_an_elastic_settling(tmp_path):
    stiff, _ = cached_simulation(make_cfg(*SHORT, "k_joint=stiff"), tmp_path)
    soft, _ = cached_simulation(make_cfg(*SHORT, "k_joint=soft"), tmp_path)
    assert len(_settle_files(tmp_path)) == 1 and len(_entry_files(tmp_path)) == 2
    alone, _ = cached_simulation(make_cfg(*SHORT, "k_joint=soft"), tmp_path, enabled=False)
    assert soft["channels"].equals(alone["channels"]) and soft["indicators"] == alone["indicators"]
    # a recliner that yields while settling settles alone, and keeps its state to its own yield moment
    low = make_cfg(*SHORT, "design.k_joint.yield_moment=20")
    yielded, _ = cached_simulation(low, tmp_path)
    assert len(_settle_files(tmp_path)) == 2
    alone, _ = cached_simulation(low, tmp_path, enabled=False)
    assert yielded["channels"].equals(alone["channels"])
    assert not yielded["channels"].equals(soft["channels"])
    again, _ = cached_simulation(make_cfg(*SHORT, "d_x=near", "design.k_joint.yield_moment=20"), tmp_path)
    assert len(_settle_files(tmp_path)) == 2  # resumed from its own
    alone, _ = cached_simulation(make_cfg(*SHORT, "d_x=near", "design.k_joint.yield_moment=20"), tmp_path,
                                 enabled=False)
    assert again["channels"].equals(alone["channels"])
