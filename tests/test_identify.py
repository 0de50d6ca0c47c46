"""Identification: the halves, the parameter space, the objective, and the stage through its command line."""
import json

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import ROOT, assert_refused, run_app
from pipeline.study.design import CELLS, FACTORS, HALF_EVEN, HALF_ODD, reference
from pipeline.study.space import Space
from pipeline.identify import objective


def test_the_halves_are_the_studys_half_fractions():
    assert HALF_EVEN == (1, 4, 6, 7, 10, 11, 13, 16)  # an even number of high levels
    assert set(HALF_EVEN) | set(HALF_ODD) == set(range(1, 17))
    assert not set(HALF_EVEN) & set(HALF_ODD)
    # a half fraction estimates every main effect from balanced cells: each factor four times at each level
    for half in (HALF_EVEN, HALF_ODD):
        for f, (lo, hi) in FACTORS.items():
            assert sum(CELLS[t - 1][f] == hi for t in half) == 4


def test_space_maps_the_unit_box_onto_the_bounds():
    sp = Space({"a": {"keys": ["x.a"], "bounds": [0.01, 0.06]},
                "b": {"keys": ["x.b", "x.c"], "bounds": [2e4, 2e5], "log": True}})
    assert np.allclose(sp.values([0, 0]), [0.01, 2e4]) and np.allclose(sp.values([1, 1]), [0.06, 2e5])
    assert sp.values([0.5, 0.5])[1] == pytest.approx(np.sqrt(2e4 * 2e5))  # log: the geometric middle
    v = np.array([0.03, 5e4])
    assert np.allclose(sp.values(sp.unit(v)), v)
    assert sp.overrides(v) == ["x.a=0.03", "x.b=50000", "x.c=50000"]  # a tied parameter sets every key


def test_bound_positions_place_a_record_in_its_box_log_scaled_where_the_search_is():
    from pipeline.study.space import bound_positions
    rec = {"a": {"keys": ["x.a"], "bounds": [0.01, 0.06], "value": 0.011},            # linear, 2 % from its low end
           "b": {"keys": ["x.b"], "bounds": [2e4, 2e5], "value": 1.8e5, "log": True},  # log: 0.954
           "c": {"keys": ["x.c"], "bounds": [0.5, 3.0], "value": 3.0, "position": 1.0}}
    pos = bound_positions(rec)
    assert pos["a"] == pytest.approx(0.02) and pos["c"] == 1.0
    assert pos["b"] == pytest.approx(np.log(9) / np.log(10))
    # a record written before the log flag was kept takes it from the stage's parameters
    old = {"b": {k: v for k, v in rec["b"].items() if k != "log"}}
    assert bound_positions(old)["b"] == pytest.approx((1.8e5 - 2e4) / (2e5 - 2e4))  # linear without the flag
    assert bound_positions(old, {"b": {"log": True}})["b"] == pytest.approx(pos["b"])


def test_objective_is_zero_at_the_study_and_grows_away_from_it():
    t1, _ = reference()
    w = type("W", (), {"cells": 1.0, "effects": 1.0})
    half = t1[t1["test"].isin(HALF_EVEN)].reset_index(drop=True)
    assert objective(half, t1, w) == pytest.approx(0.0)
    off = half.copy()
    off["head_angle"] += 5.0  # a uniform offset: the cells' term, not the effects'
    j1 = objective(off, t1, w)
    assert j1 > 0
    tilted = half.copy()
    tilted.loc[tilted["k_joint"] == "stiff", "my_sup"] += 5.0  # a changed effect: both terms
    assert objective(tilted, t1, w) > 0
    assert objective(None, t1, w) >= 1e3  # a point whose cells did not run


def _run(*args, **kw):
    return run_app("identify", *args, **kw)


@pytest.mark.parametrize("args, expect", [
    (["parameters.k_lower.keys=[design.k_upper.stiffness]"], "design.k_upper.stiffness is the study's stated"),
    (["parameters.k_lower.keys=[seatback.upper.foam_los]"], "seatback.upper.foam_los"),
    (["parameters.k_lower.bounds=[2.0,0.25]"], "parameters.k_lower.bounds"),
    (["fit=all"], "fit = all"),
    (["search.initial=0", "search.local=0"], "search"),
    (["search.initial=true"], "search.initial = True: must be a whole number"),  # not a count (the schema)
    (["rigs.speed=0"], "rigs.speed = 0"),
])
def test_bad_input_is_refused_in_one_line(tmp_path, args, expect):
    assert_refused(_run(*args, f"output_dir={tmp_path / 'out'}"), expect, tmp_path / "out")


@pytest.mark.slow
def test_a_short_identification_fits_one_half_and_scores_both(tmp_path):
    """Two parameters, a Sobol point and two local steps, on short runs: the mechanism, not the fit."""
    out, target = tmp_path / "id", tmp_path / "identified.yaml"
    keep = ["frame_depth", "headrest_foam"]
    drop = [f"~parameters.{n}" for n in ("seat_foam", "foam_loss", "k_lower", "headrest_support",
                                         "recliner_stiffness", "frame_unloading")]
    p = _run(*drop, "search.initial=1", "search.local=2", "write=true", "rig_tolerance=1.0",
             "rigs.max_load=1000", "rigs.speed=0.05",
             f"output_dir={out}", f"write_to={target}",
             f"extra=['solver.duration=0.03','solver.settle_time=0.1','solver.settle_speed=100','cache.dir={tmp_path / 'c'}']")
    assert p.returncode == 0, p.stderr[-3000:]
    m = json.loads((out / "details.json").read_text())
    assert set(m["parameters"]) == set(keep)
    assert m["fit_half"] == list(HALF_EVEN) and m["held_out_half"] == list(HALF_ODD)
    ev = pd.read_csv(out / "evaluations.csv")
    assert 3 <= len(ev) <= 4 and m["evaluations"] == len(ev)
    assert m["objective"] == pytest.approx(ev["objective"].min(), rel=1e-5)  # (the table holds 6 digits)
    assert m["objective"] <= m["objective_start"]
    for k, v in m["parameters"].items():
        assert v["bounds"][0] <= v["value"] <= v["bounds"][1]
        e = min(v["position"], 1 - v["position"])  # where it lies in its box, and the flags that follow from it
        assert v["at_bound"] == (e < 0.01) and v["near_bound"] == (e < 0.05) and v["log"] == (k == "headrest_foam")
    assert m["near_bounds"] == [k for k, v in m["parameters"].items() if v["near_bound"]]
    assert m["scores"]["fit"]["cells"] == list(HALF_EVEN)  # the halves are scored apart
    assert m["scores"]["held_out"]["cells"] == list(HALF_ODD)
    table = pd.read_csv(out / "table.csv")
    assert sorted(table["test"]) == list(range(1, 17))
    assert set(table.loc[table["test"].isin(HALF_ODD), "half"]) == {"held-out"}
    assert {r["rig"] for r in m["rigs"]} >= {"upper_seatback", "lower_seatback", "recliner"}  # the write's check ran
    assert max(r["peak"] for r in m["rigs"] if r["rig"] == "upper_seatback") < 1500  # at rigs.max_load, not 4000
    if m["written"]:  # improved: the values at their keys, the record in the header
        assert json.loads(target.with_suffix(".json").read_text())["objective"] == m["objective"]
        text = target.read_text()
        assert text.startswith("# @package _global_") and "identification record" in text
        y = yaml.safe_load(text)
        assert y["seatback"]["upper"]["frame_depth"] == pytest.approx(m["parameters"]["frame_depth"]["value"],
                                                                      rel=1e-5)
        assert y["headrest"]["foam"]["scale"] == pytest.approx(m["parameters"]["headrest_foam"]["value"], rel=1e-5)
    else:
        assert not target.exists()


def test_both_searches_check_their_budget_with_one_rule():
    """identify's `search` and its target=test's `test_search` (pipeline.study.seat_fit): each count by the one
    rule of `Search` (pipeline/frame/configs.py), the budget of at least one evaluation by one check."""
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf, open_dict

    from pipeline.frame import configs
    from pipeline.frame.checks import check_search
    from pipeline.frame.messages import Refusal

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("identify")
    with open_dict(cfg):
        cfg.pop("hydra", None)
    for key in ("search", "test_search"):
        for k in ("initial", "local"):
            bad = cfg.copy()
            OmegaConf.update(bad, f"{key}.{k}", -1)
            with pytest.raises(Refusal) as e:
                configs.check("identify", bad)
            assert str(e.value).startswith(f"{key}.{k} = -1: accepted range [0, "), str(e.value)
        with pytest.raises(Refusal) as e:
            check_search(key, OmegaConf.create({"initial": 0, "local": 0}))
        line = f"{key}: initial + local = 0; accepted: at least one"
        assert str(e.value).startswith(line) and e.value.line() == f"config error: {e.value}", str(e.value)
        check_search(key, OmegaConf.create({"initial": 0, "local": 1}))
