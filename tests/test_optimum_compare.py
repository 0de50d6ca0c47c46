"""The rating's optimum beside the study's indicators' optimum (pipeline/study/gsa_compare.py, the report's
pipeline/sections/optimum_compare.py): the derived objective is what the optimiser minimises, the breakdown rates
a run as models.ratings does, the swap's driver is the criterion losing points (else the capping margin
shrinking most), and the report's sentence follows the stage's numbers (change one, the sentence changes)."""
import copy

import numpy as np
import pandas as pd
import pytest

from models.ratings import load_limits
from pipeline.study import gsa, gsa_compare

RATING = load_limits("medium")
RUN = dict(nic=5.4, oc_fx_max=61.6, oc_fz_max=44.1, nkm=0.157, rebound_velocity=2.68, t1_ax_max=99.9,
           headrest_contact_start=0.0413, oc_fx_min=-85.9, c7t1_fx_max=139.5, c7t1_fx_min=-94.8, c7t1_my_min=-7.58,
           c7t1_my_max=8.86)


def test_the_optimiser_minimises_the_derived_objective_not_an_output():
    """Two outputs on the unit square, a = x and b = (1 - x) * 3: the least a alone is at x = 0, the least sum of
    each over its mean (means 0.5 and 1.5: a / 0.5 + b / 1.5 = 2 x + 2 (1 - x) = 2, flat) is anywhere; with b's
    mean halved the sum is 2 x + 4 (1 - x), least at x = 1. The optimiser follows the derived objective."""
    x = np.linspace(0, 1, 11)
    u = np.column_stack([x, np.full_like(x, 0.5)])
    y = pd.DataFrame({"a": x, "b": 3 * (1 - x)})
    s = gsa.Surface("poly", degree=1, folds=3).fit(u, y)
    alone = gsa.optimum(s, 2, "a", [], [], fixed={1: 0.5})
    assert alone["unit"][0] == pytest.approx(0.0, abs=1e-6)
    means = {"a": 0.5, "b": 0.75}
    best = gsa.optimum(s, 2, "indicators", [], [], fixed={1: 0.5}, derived=gsa_compare.derived(means))
    assert best["unit"][0] == pytest.approx(1.0, abs=1e-6)
    assert best["objective"] == pytest.approx(2.0, abs=1e-6)  # 2 * 1 + 4 * 0


def test_the_indicator_means_refuse_a_mean_that_cannot_scale_a_term():
    y = pd.DataFrame({"head_angle": [0.0, 0.0], "my_inf": [10.0, 30.0]})
    assert gsa_compare.indicator_means(["my_inf"], y) == {"my_inf": 20.0}
    with pytest.raises(ValueError, match="head_angle has mean 0"):
        gsa_compare.indicator_means(["head_angle", "my_inf"], y)


def test_the_breakdown_rates_a_run_criterion_by_criterion_as_the_rating_does():
    from models.ratings import rate

    rows = {r["criterion"]: r for r in gsa.breakdown(RUN, RATING)}
    ref = rate(RUN, RATING)["criteria"]
    assert set(rows) == set(ref)
    for n, r in rows.items():
        assert r["points"] == ref[n]["points"] and r["capped"] == ref[n]["capped"]
    fx = rows["upper_neck_fx"]  # 61.6 N on the 30 / 190 N scale: 1 - 31.6 / 160 points
    assert fx["points"] == pytest.approx(1 - 31.6 / 160)
    assert rows["lower_neck_my_flexion"]["capping_margin"] == pytest.approx((30 - 8.86) / 30)
    over = gsa.breakdown({**RUN, "c7t1_my_max": 37.8}, RATING)
    flex = next(r for r in over if r["criterion"] == "lower_neck_my_flexion")
    assert flex["capping_margin"] < 0 and flex["capped"]


def _cmp(swap_run: dict) -> dict:
    """A comparison of the optimum and one far-end swap (gsa_compare.compare's form)."""
    pts = pd.DataFrame([{"run": "optimum", "objective": "rating", "upper_frame": 47000.0, "rating_points": 2.8,
                         "indicators": 1.3},
                        {"run": "swap:end:upper_frame", "objective": "rating", "upper_frame": 5000.0,
                         "rating_points": 2.6, "indicators": 2.7}])
    bd = pd.DataFrame([{"run": "optimum", **r} for r in gsa.breakdown(RUN, RATING)]
                      + [{"run": "swap:end:upper_frame", **r} for r in gsa.breakdown(swap_run, RATING)])
    return {"points": pts, "breakdown": bd}


def test_the_swap_s_driver_is_the_criterion_losing_points_else_the_margin_shrinking_most():
    s = gsa_compare.summary(_cmp({**RUN, "oc_fx_max": 82.5}), {"my_inf": 20.0})["swaps"][0]
    assert (s["driver"], s["driver_by"], s["parameter"]) == ("upper_neck_fx", "points", "upper_frame")
    s = gsa_compare.summary(_cmp({**RUN, "c7t1_my_max": 20.0}), {"my_inf": 20.0})["swaps"][0]
    assert (s["driver"], s["driver_by"]) == ("lower_neck_my_flexion", "capping_margin")


class _Ctx:
    """The parts of a report Context the comparison reads: the sensitivity stage's files and the matrix."""

    def __init__(self, details, breakdown, indices, table):
        self.files = {"details.json": details, "breakdown.csv": breakdown, "indices.csv": indices}
        self.matrix = type("M", (), {"table": table})()

    def json(self, key, name):
        return copy.deepcopy(self.files[name])

    def csv(self, key, name):
        return self.files[name].copy()


def _ctx(swap_run: dict, mu: float):
    cmp = _cmp(swap_run)
    details = {"bounds": {"upper_frame": [5000.0, 50000.0, "N/m"]}, "limits": {"severity": "medium"},
               "compare": gsa_compare.summary(cmp, {"my_inf": 20.0})}
    details["compare"]["runs"][0]["upper_frame"] = 47000.0
    idx = pd.DataFrame([{"output": k, "parameter": "upper_frame", "index": "mu", "value": mu, "conf": np.nan}
                        for k in ("head_angle", "my_inf", "fx_inf", "my_sup", "fx_sup")])
    cells = pd.DataFrame([{"k_joint": j, "d_x": d, "k_lower": lo, "k_upper": up,
                           **{k: 10.0 + (5.0 if up == "stiff" else 0.0) for k in
                              ("head_angle", "my_inf", "fx_inf", "my_sup", "fx_sup")}}
                          for j in ("soft", "stiff") for d in ("near", "far") for lo in ("soft", "stiff")
                          for up in ("soft", "stiff")])
    return _Ctx(details, cmp["breakdown"], idx, cells)


def test_the_report_says_which_criterion_wants_the_stiff_upper_frame_with_the_run_s_numbers():
    from pipeline.sections import optimum_compare

    def said(swap_run, mu=-3.0):
        ctx = _ctx(swap_run, mu)
        return " ".join(optimum_compare.sentence(ctx, optimum_compare.facts(ctx), short=True))

    a = said({**RUN, "oc_fx_max": 82.5})
    assert "the rating's optimum puts it at 470 N/cm" in a
    assert "At 50 N/cm" in a and "loses 0.20 of its 2.80 points" in a
    assert "upper neck Fx+ loses 0.13 of them (62 N → 82 N)" in a
    assert "capping" not in a
    assert "lowers 5 of the 5 indicators" in a and "raises 5 of 5" in a and "depends on the rest of the seat" in a
    long = " ".join(optimum_compare.sentence(_ctx({**RUN, "oc_fx_max": 82.5}, -3.0),
                                             optimum_compare.facts(_ctx({**RUN, "oc_fx_max": 82.5}, -3.0))))
    assert "Moved to 50 N/cm" in long and "the indicators' sum rises from 1.30 to 2.70" in long
    b = said({**RUN, "oc_fx_max": 82.5, "c7t1_my_max": 37.8})  # a capping limit broken in the swap: said
    assert "lower neck My flexion exceeds its capping (37.8 N m against 30.0 N m), which zeroes the rating" in b
    ctx = _ctx({**RUN, "oc_fx_max": 82.5}, -3.0)  # the whole loss from one criterion: said so
    ctx.files["details.json"]["compare"]["runs"][1]["rating_points"] = 2.8 - 0.1306
    whole = " ".join(optimum_compare.sentence(ctx, optimum_compare.facts(ctx), short=True))
    assert "loses 0.13 of its 2.80 points: all of them upper neck Fx+'s (62 N → 82 N)" in whole
    c = said({**RUN, "oc_fx_max": 82.5}, mu=+3.0)  # the sensitivity's mean effect as the matrix's: no contrast
    assert "raises 5 of 5" in c and "depends on the rest of the seat" not in c
    assert len({a, b, c}) == 3


def test_the_summary_s_optimum_sentence_follows_the_stage_s_optimum():
    """advice's implication on the rating's optimum: said when the optimum presses on a bound, with the comparison's
    numbers; another swap run, another sentence; no comparison run, the sentence says so."""
    from pipeline.sections import advice

    ctx = _ctx({**RUN, "oc_fx_max": 82.5}, -3.0)
    ctx.files["details.json"].update(optimum={"values": {"upper_frame": 47000.0}, "held": {}})
    a = advice._rating_optimum(ctx)
    assert len(a) == 1 and "upper neck Fx+ loses 0.13 of them (62 N → 82 N)" in a[0]
    ctx2 = _ctx({**RUN, "oc_fx_max": 100.0}, -3.0)
    ctx2.files["details.json"].update(optimum={"values": {"upper_frame": 47000.0}, "held": {}})
    b = advice._rating_optimum(ctx2)
    assert "upper neck Fx+ loses 0.24 of them (62 N → 100 N)" in b[0]
    ctx.files["details.json"].pop("compare")
    c = advice._rating_optimum(ctx)
    assert "which criterion wants this was not run" in c[0] and "upper frame stiffness at 470 N/cm of at most " \
        "500 N/cm" in c[0]
    ctx.files["details.json"]["optimum"]["values"]["upper_frame"] = 20000.0  # inside its range: nothing to say
    assert advice._rating_optimum(ctx) == []


def test_the_limits_follow_the_pulse_and_the_recliner_s_state():
    """advice's limits: the pulse's numbers from the config, the open recliner mechanism only when the analysis
    finds conclusion 3 unresolved."""
    from omegaconf import OmegaConf

    from pipeline.sections import advice
    from pipeline.sections.context import NotRun

    class C:
        neck, assumptions = "rid3", []

        def __init__(self, dv, ms):
            self.cfg = OmegaConf.create({"pulse": {"delta_v_kmh": dv, "kind": "half_sine", "duration": ms / 1e3}})

        def csv(self, *a):
            raise NotRun("no neck table")

    a = " ".join(advice.limits(C(15.0, 100.0), ["reproduced"] * 4))
    b = " ".join(advice.limits(C(24.0, 80.0), ["reproduced", "reproduced", "unresolved", "reproduced"]))
    assert "One pulse: 15 km/h, a half-sine of 100 ms" in a and "One pulse: 24 km/h, a half-sine of 80 ms" in b
    assert "The recliner's mechanism is open" in b and "The recliner's mechanism is open" not in a


def _space():
    from types import SimpleNamespace

    return SimpleNamespace(names=["headrest_distance", "upper_frame"], lo=np.array([0.005, 5000.0]),
                           hi=np.array([0.12, 50000.0]), d=2)


def test_the_across_runs_hold_the_optimum_and_move_the_two_parameters():
    """compare.across: at each value of the other parameter, the optimum with the swapped one at its value and at
    the far end of its range; nothing when the parameter is empty."""
    from omegaconf import OmegaConf

    cfg = OmegaConf.create({"compare": {"across": {"parameter": "headrest_distance", "values": [0.005, 0.05]}}})
    runs = dict(gsa_compare._across(cfg, _space(), np.array([0.005, 47000.0]), ["upper_frame"]))
    assert list(runs) == ["across:upper_frame:0.005:optimum", "across:upper_frame:0.005:end",
                          "across:upper_frame:0.05:optimum", "across:upper_frame:0.05:end"]
    assert runs["across:upper_frame:0.05:optimum"].tolist() == [0.05, 47000.0]
    assert runs["across:upper_frame:0.05:end"].tolist() == [0.05, 5000.0]  # 47000 is nearer 50000: far end 5000
    assert gsa_compare._across(OmegaConf.create({"compare": {"across": {"parameter": ""}}}), _space(),
                               np.array([0.005, 47000.0]), ["upper_frame"]) == []


def _across_rows(changes: dict) -> list:
    """across runs (gsa_compare.compare's form): per distance, my_inf at the optimum's value and at the far end."""
    rows = []
    for v, d in changes.items():
        rows += [{"run": f"across:upper_frame:{v:g}:optimum", "my_inf": 20.0 + d, "head_angle": 10.0 + d},
                 {"run": f"across:upper_frame:{v:g}:end", "my_inf": 20.0, "head_angle": 10.0}]
    return rows


def test_the_across_summary_gives_the_change_and_leaves_out_a_failed_run():
    means = {"my_inf": 20.0, "head_angle": 10.0}
    rows = _across_rows({0.005: -3.0, 0.05: 4.0})
    rows[-1]["my_inf"] = float("nan")  # the 5 cm far-end run failed
    s = gsa_compare.across_summary(rows, means)
    assert len(s) == 1 and s[0]["value"] == 0.005 and s[0]["change"] == {"my_inf": -3.0, "head_angle": -3.0}


def test_the_report_says_where_the_upper_frame_s_effect_turns_with_the_headrest_distance():
    """The sentence follows the across runs: the count of indicators lowered at each distance, and the two
    distances between which the effect turns; another set of runs, another sentence."""
    from pipeline.sections import optimum_compare

    def said(changes):
        ctx = _ctx({**RUN, "oc_fx_max": 82.5}, -3.0)
        c = ctx.files["details.json"]["compare"]
        c["across"] = gsa_compare.across_summary(_across_rows(changes), {"my_inf": 20.0, "head_angle": 10.0})
        c["across_parameter"] = "headrest_distance"
        ctx.files["details.json"]["bounds"]["headrest_distance"] = [0.005, 0.12, "m"]
        return " ".join(optimum_compare.sentence(ctx, optimum_compare.facts(ctx), short=True))

    a = said({0.005: -3.0, 0.02: -1.0, 0.035: 2.0, 0.05: 4.0})
    assert "raising the upper frame stiffness from 50 N/cm to 470 N/cm lowers 2 of the 2 indicators with the " \
        "head-to-headrest distance at 0.5 cm, 2 at 2 cm, 0 at 3.5 cm and 0 at 5 cm" in a
    assert "its sign turns between 2 cm and 3.5 cm" in a and "the lever's sign turns with the head-to-headrest" in a
    b = said({0.005: -3.0, 0.02: 1.0, 0.05: 4.0})
    assert "turns between 0.5 cm and 2 cm" in b
    c = said({0.005: -3.0, 0.05: -4.0})
    assert "its sign holds over these values" in c and "depends on the rest of the seat" in c and "turns" not in c
    assert len({a, b, c}) == 3


def test_a_bad_across_is_refused_with_its_key_and_range():
    """A value outside its parameter's bounds is refused in one line; a name the space does not have runs nothing
    (as hold and swap: one default for every space)."""
    from omegaconf import OmegaConf

    from pipeline import sensitivity
    from pipeline.frame.messages import Refusal

    params = OmegaConf.create({"headrest_distance": {"bounds": [0.005, 0.12]}, "upper_frame": {"bounds": [5e3, 5e4]}})
    for v in (0.5, "near", True):
        with pytest.raises(Refusal, match=r"compare\.across\.values\[0\]") as e:
            sensitivity._check_across(OmegaConf.create({"compare": {"across": {"parameter": "headrest_distance",
                                                                               "values": [v]}}}), params)
        assert "parameters.headrest_distance.bounds [0.005, 0.12]" in str(e.value) and "\n" not in str(e.value)
    for a in ("", "d_x"):
        sensitivity._check_across(OmegaConf.create({"compare": {"across": {"parameter": a, "values": [9.0]}}}),
                                  params)
    cfg = OmegaConf.create({"compare": {"across": {"parameter": "d_x", "values": [0.05]}}})
    assert gsa_compare._across(cfg, _space(), np.array([0.005, 47000.0]), ["upper_frame"]) == []


def test_the_advice_reads_the_stage_s_details_once_and_says_the_comparison_s_sentence():
    """The advice's rating optimum (pipeline.sections.advice) reads details.json once, and gives the
    comparison's own short sentence for the same details."""
    from pipeline.sections import advice, optimum_compare

    ctx = _ctx({**RUN, "oc_fx_max": 82.5}, -3.0)
    ctx.files["details.json"]["optimum"] = {"values": {"upper_frame": 47000.0}, "held": {}}  # 93 % of its range
    reads = []
    read = ctx.json
    ctx.json = lambda key, name: reads.append(name) or read(key, name)
    said = advice._rating_optimum(ctx)
    assert reads == ["details.json"]
    assert said == optimum_compare.sentence(ctx, optimum_compare.facts(ctx), short=True)
    assert "upper neck Fx+" in " ".join(said)


def test_the_optimum_and_its_compared_runs_are_one_sweep_each_rated_from_its_own_run():
    """sensitivity.run with optimise=true and the rating, on an evaluator that records its sweeps: the sample is
    one sweep, the optimum with every compared run (the other objective's optimum, the swaps, the across runs) one
    more; the optimum's outputs and every compared run's rating points and indicators' sum are those of its own
    run (the evaluator's outputs at its values)."""
    from conftest import ROOT
    from omegaconf import OmegaConf

    from pipeline import sensitivity
    from pipeline.study.space import Space

    cfg = OmegaConf.load(ROOT / "conf" / "sensitivity.yaml")
    cfg.pop("defaults")
    cfg.parameters = {"headrest_distance": {"bounds": [0.005, 0.12]}, "upper_frame": {"bounds": [5000.0, 50000.0]}}
    cfg.optimise, cfg.method.bootstrap, cfg.surface.kind = True, 50, "poly"
    space = Space(OmegaConf.to_container(cfg.parameters))
    base = {**RUN, "head_angle": 40.0, "my_inf": 50.0, "fx_inf": 400.0, "my_sup": 27.0, "fx_sup": 380.0,
            "headrest_contact_end": 0.15}
    rating = sensitivity._rating(cfg)
    keys = list(dict.fromkeys(list(cfg.outputs) + [c["key"] for c in rating["criteria"].values()]))

    def outputs_at(x):  # every output a smooth positive multiple of its base value, different for each output
        u = space.unit(np.atleast_2d(np.asarray(x, float)))
        return pd.DataFrame({k: base[k] * (0.6 + (0.2 + 0.05 * j) * u[:, 0] + (0.5 - 0.04 * j) * u[:, 1] ** 2)
                             for j, k in enumerate(keys)})

    class Recording:
        sweeps: list = []

        def evaluate(self, x):
            self.sweeps.append(len(x))
            return outputs_at(x), []

    ev = Recording()
    res = sensitivity.run(cfg, ev, space, list(cfg.outputs), rating)
    pts, across = res["compare"]["points"], res["compare"]["across"]
    assert list(pts["run"]) == ["optimum", "optimum:indicators", "swap:indicators:upper_frame",
                                "swap:end:upper_frame"]
    assert len(across) == 2 * len(cfg.compare.across["values"])
    assert ev.sweeps == [len(res["x"]), len(pts) + len(across)]  # the sample, then the optimum and the compared
    opt = outputs_at(res["optimum"]["values"]).iloc[0]
    assert all(res["optimum"]["simulated"][k] == pytest.approx(opt[k], rel=1e-12) for k in keys)
    means = res["compare_summary"]["indicator_means"]
    for r in pts.itertuples():
        own = outputs_at([getattr(r, n) for n in space.names])
        assert r.rating_points == pytest.approx(float(gsa.points_fast(own, rating)[0]), rel=1e-9)
        assert r.indicators == pytest.approx(float(gsa.indicator_sum(own, means)[0]), rel=1e-5)
    for row in across:
        own = outputs_at([row[n] for n in space.names]).iloc[0]
        assert row["my_inf"] == pytest.approx(own["my_inf"], rel=1e-12)
