"""The factorial study: the multirun path and pipeline.matrix agree, the cache serves reruns, failures are
reported by their cell."""
import os
import subprocess
import sys
import time

import pandas as pd
import pytest
import yaml

from conftest import ROOT
from pipeline.runs.cache import runs_folder
from pipeline.runs.sweep import gather
from pipeline.runs.cells import Cell

SHORT = ["solver.duration=0.02"]
REFERENCE_COLUMNS = ["test", "k_joint", "d_x", "k_lower", "k_upper", "head_angle", "my_inf", "fx_inf", "my_sup",
                     "fx_sup"]


def _env():
    return dict(os.environ, PYTHONPATH=str(ROOT))


def _matrix(tmp, name, design, fixed, launcher="joblib", expect=0, **more):
    conf = tmp / "conf"
    conf.mkdir(exist_ok=True)
    (conf / f"{name}.yaml").write_text(yaml.safe_dump({
        "design": design, "fixed": fixed, "launcher": launcher, "n_jobs": 2, "output_dir": str(tmp / name),
        "reference": "", "figures": False, **more,
        "hydra": {"run": {"dir": str(tmp / "hydra" / name)}, "job": {"chdir": False}}}))
    t0 = time.time()
    p = subprocess.run([sys.executable, "-m", "pipeline.matrix", "--config-dir", str(conf), "--config-name", name],
                       cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=900)
    assert p.returncode == expect, p.stderr[-3000:]
    return p, time.time() - t0


def _entries(cache):
    d = runs_folder(cache)
    return {p.name for p in d.iterdir() if p.is_dir()} if d.is_dir() else set()


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("matrix")
    cache = tmp / "cache"
    design = {"d_x": ["near", "far"], "k_upper": ["soft", "stiff"]}
    fixed = SHORT + [f"cache.dir={cache}"]
    p, cold = _matrix(tmp, "small", design, fixed)
    return dict(tmp=tmp, cache=cache, design=design, fixed=fixed, cold=cold, p=p)


def test_stage_writes_the_reference_columns_and_shows_progress(small):
    df = pd.read_csv(small["tmp"] / "small" / "table1.csv")
    assert len(df) == 4 and list(df["test"]) == [1, 2, 3, 4]
    cols = [c for c in REFERENCE_COLUMNS if c not in ("k_joint", "k_lower")]
    assert list(df.columns[: len(cols)]) == cols
    assert list(df["d_x"]) == ["near", "near", "far", "far"] and list(df["k_upper"]) == ["soft", "stiff"] * 2
    assert "matrix: 4/4 cells done" in small["p"].stderr


def test_multirun_path_gives_identical_results(small):
    tmp = small["tmp"]
    sweep = tmp / "direct"
    p = subprocess.run([sys.executable, "-m", "pipeline.simulate", "-m", "d_x=near,far", "k_upper=soft,stiff",
                        *SHORT, f"cache.dir={tmp / 'cache_direct'}", "output.figures=false",
                        f"hydra.sweep.dir={sweep}", "hydra.launcher.n_jobs=2"],
                       cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-3000:]
    results, failed = gather(sweep, small["design"])
    assert not failed and len(results) == 4
    df = pd.read_csv(small["tmp"] / "small" / "table1.csv", dtype={"d_x": str, "k_upper": str})
    for _, row in df.iterrows():
        ind = results[Cell.of({"d_x": row["d_x"], "k_upper": row["k_upper"]})]
        for k in ("head_angle", "my_inf", "fx_inf", "my_sup", "fx_sup"):
            assert row[k] == pytest.approx(ind[k], rel=1e-5), k  # table1.csv keeps 6 significant digits


def test_rerun_is_served_from_the_cache_and_faster(small):
    before = _entries(small["cache"])
    p, warm = _matrix(small["tmp"], "small", small["design"], small["fixed"])
    assert "served from the cache" in p.stderr
    assert _entries(small["cache"]) == before
    assert warm < 0.5 * small["cold"]


def test_a_new_factor_reruns_only_its_new_cells(small):
    before = _entries(small["cache"])
    design = dict(small["design"], **{"pulse.scale": [1.0, 0.9]})  # scale 1.0 cells are the cached ones
    _matrix(small["tmp"], "five", design, small["fixed"])
    assert len(_entries(small["cache"]) - before) == 4
    df = pd.read_csv(small["tmp"] / "five" / "table1.csv")
    assert len(df) == 8 and "pulse.scale" in df.columns


def test_a_failing_cell_is_reported_and_the_rest_finish(small):
    # a headrest tilted into the head at the short distance: valid values that only the scene refuses, in its
    # job (a value the precheck refuses, such as a negative distance, stops the matrix before it starts)
    design = {"design.d_x.distance": [0.1, 0.005]}
    p, _ = _matrix(small["tmp"], "failing", design, small["fixed"] + ["headrest.face_angle_deg=40"], expect=1)
    assert "cell failed [design.d_x.distance=0.005]" in p.stderr and "design.d_x.distance" in p.stderr
    df = pd.read_csv(small["tmp"] / "failing" / "table1.csv")
    assert len(df) == 1 and df["design.d_x.distance"].iloc[0] == 0.1
    failed = pd.read_csv(small["tmp"] / "failing" / "failed.csv")
    assert list(failed["overrides"]) == ["design.d_x.distance=0.005"]


@pytest.mark.slow
def test_submitit_local_launcher_gives_the_same_results(small):
    design = {"d_x": ["near"], "k_upper": ["soft", "stiff"]}
    fixed = SHORT + [f"cache.dir={small['tmp'] / 'cache_submitit'}"]
    _matrix(small["tmp"], "submitit", design, fixed, launcher="submitit_local")
    a = pd.read_csv(small["tmp"] / "submitit" / "table1.csv")
    b = pd.read_csv(small["tmp"] / "small" / "table1.csv")
    b = b[b["d_x"] == "near"].reset_index(drop=True)
    for k in ("head_angle", "my_inf", "fx_sup"):
        assert list(a[k]) == pytest.approx(list(b[k]), rel=1e-9)


def test_an_interrupted_matrix_stops_with_one_line_and_resumes_with_only_its_missing_cells(tmp_path):
    import signal

    cache = tmp_path / "cache"
    design = {"d_x": ["near", "far"], "k_upper": ["soft", "stiff"]}
    conf = tmp_path / "conf"
    conf.mkdir()
    (conf / "resume.yaml").write_text(yaml.safe_dump({
        "design": design, "fixed": [*SHORT, f"cache.dir={cache}"], "extra": [], "launcher": "joblib", "n_jobs": 1,
        "output_dir": str(tmp_path / "out"), "reference": "", "figures": False}))
    cmd = [sys.executable, "-m", "pipeline.matrix", "-cd", str(conf), "-cn", "resume",
           f"hydra.run.dir={tmp_path / 'hydra'}"]
    # its own process group, as a shell runs a foreground job: Ctrl-C is a SIGINT to that group. A foreground
    # job takes SIGINT's default action even when this test runs in the background (where a shell ignores
    # SIGINT, and a Python started so never raises KeyboardInterrupt)
    p = subprocess.Popen(cmd, cwd=ROOT, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    t0 = time.time()
    while not list((tmp_path / "out" / "sweep").glob("*/*/indicators.json")):
        assert p.poll() is None and time.time() - t0 < 300, "no cell finished"
        time.sleep(0.1)
    os.killpg(p.pid, signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err[-2000:]
    assert "Traceback" not in err and "KeyboardInterrupt" not in err
    last = err.strip().splitlines()[-1]
    done = int(last.split("interrupted with ")[1].split("/")[0])
    assert last.startswith("matrix: interrupted with ") and "rerun the same command to resume" in last, last
    assert 1 <= done < 4 and f"the {4 - done} missing cells" in last
    assert not (tmp_path / "out" / "sweep").exists()  # no sweep/multirun.yaml left behind
    before = _entries(cache)
    assert len(before) == done
    q = subprocess.run(cmd, cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=900)
    assert q.returncode == 0, q.stderr[-2000:]
    assert f"4 cells, {done} from the cache, {4 - done} to run" in q.stderr
    assert f"matrix: {4 - done}/{4 - done} cells done" in q.stderr
    assert len(_entries(cache) - before) == 4 - done and before <= _entries(cache)  # only the missing cells ran
    assert len(list((tmp_path / "out" / "sweep").glob("*/*/indicators.json"))) == 4 - done
    df = pd.read_csv(tmp_path / "out" / "table1.csv")
    assert list(df["test"]) == [1, 2, 3, 4] and df["head_angle"].notna().all()


def test_progress_says_nothing_of_nan_and_ends_once(small):
    err = small["p"].stderr
    assert "nan" not in err
    assert err.count("matrix: 4/4 cells done") == 1


def test_histories_hold_each_cell_s_cached_channels_at_1_ms(small):
    """histories.csv (the report's joint-mechanism figure): one block per cell on a 1 ms grid, its factor levels
    those of table1.csv, its values the cached run's channels at those times."""
    import joblib
    import numpy as np

    from pipeline.matrix import HISTORY

    out = small["tmp"] / "small"
    h, t1 = pd.read_csv(out / "histories.csv"), pd.read_csv(out / "table1.csv")
    assert list(h.columns) == ["test", "d_x", "k_upper", "t", *HISTORY]
    assert sorted(h["test"].unique()) == list(t1["test"])
    runs = [joblib.load(d / "output.pkl")["channels"]
            for d in runs_folder(small["cache"]).iterdir() if d.is_dir()]
    for test, block in h.groupby("test"):
        row = t1[t1["test"] == test].iloc[0]
        assert (block["d_x"] == row["d_x"]).all() and (block["k_upper"] == row["k_upper"]).all()
        assert np.allclose(block["t"], np.arange(len(block)) * 1e-3) and len(block) == 21  # 0 to 20 ms
        # the cell's own run, and no other, gives these samples
        match = [ch for ch in runs if all(np.allclose(np.interp(block["t"], ch["t"], ch[c]), block[c], rtol=1e-5,
                                                      atol=1e-9) for c in HISTORY)]
        assert len(match) == 1, test
        assert block["head_torso_angle"].max() <= row["head_angle"] + 1e-6  # the indicator is the run's peak


def test_without_the_cache_histories_hold_no_rows_and_nothing_stale(small):
    """Without the result cache there are no channels to read back: histories.csv (a DVC output) is its header
    only, and an earlier file is not left standing."""
    tmp = small["tmp"]
    out = tmp / "nocache"
    out.mkdir()
    (out / "histories.csv").write_text("stale\n")
    _matrix(tmp, "nocache", {"d_x": ["near"]}, SHORT + ["cache.enabled=false"])
    h = pd.read_csv(out / "histories.csv")
    assert (out / "table1.csv").is_file() and h.empty and list(h.columns[:3]) == ["test", "d_x", "t"]


def test_the_same_cells_with_the_headrest_out_of_reach_run_beside_the_matrix(tmp_path):
    """out_of_reach: the matrix's cells once more with the headrest that far behind the head (out_of_reach.csv,
    for the report's account of the seatback joint): there the head never meets the headrest and extends further
    than where the headrest, 5 cm behind it, stops it; the cells and their order are the matrix's. Without the
    key the file is its header only (a DVC output)."""
    fixed = ["solver.duration=0.12", "seatback=advanced", "neck=biofidelic", f"cache.dir={tmp_path / 'cache'}"]
    p, _ = _matrix(tmp_path, "reach", {"k_joint": ["soft", "stiff"]}, fixed, out_of_reach=0.3)
    t1 = pd.read_csv(tmp_path / "reach" / "table1.csv")
    free = pd.read_csv(tmp_path / "reach" / "out_of_reach.csv")
    assert list(free["test"]) == list(t1["test"]) == [1, 2] and list(free["k_joint"]) == ["soft", "stiff"]
    assert (free["headrest_distance"] == 0.3).all()
    assert t1["headrest_contact_time"].notna().all() and free["headrest_contact_time"].isna().all()
    assert (free["head_angle"] > t1["head_angle"] + 5.0).all(), (free["head_angle"], t1["head_angle"])
    assert "matrix: 4/4 cells done" in p.stderr  # the matrix and its twin in one sweep (they share settled states)
    plan = (tmp_path / "reach" / "sweep" / ".chunks.json").read_text()
    assert '"dirs": ["0/0", "0/1", "1/0", "1/1"]' in plan
    _matrix(tmp_path, "plain", {"k_joint": ["soft"]}, fixed)
    plain = pd.read_csv(tmp_path / "plain" / "out_of_reach.csv")
    assert plain.empty and list(plain.columns[:2]) == ["test", "k_joint"]


def test_a_headrest_not_out_of_reach_is_said_so(tmp_path):
    fixed = ["solver.duration=0.12", f"cache.dir={tmp_path / 'cache'}"]
    p, _ = _matrix(tmp_path, "near", {"k_joint": ["soft"]}, fixed, out_of_reach=0.02)
    assert "out_of_reach = 0.02 m: the head still reached the headrest in test(s) 1" in p.stderr
