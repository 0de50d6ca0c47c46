"""Optima of several objectives on one response surface, side by side, with the rating broken down by criterion.

The sensitivity stage optimises one objective (conf/sensitivity.yaml `objective`): the rating's points, the
study's indicators (`indicators`: the sum of each indicator over its mean over the samples) or one output. Two
objectives can want different seats (the rating's criteria are not the study's indicators), so with
`compare.objectives` the stage optimises each of them on the same surfaces, checks every optimum by a sled run
and rates every run criterion by criterion (`breakdown`); with `compare.swap` it runs the first optimum with one
parameter moved to the compared optimum's value and to the end of its range farther from the optimum, so that the
criteria that parameter moves are read off pairs of runs (everything else held), not off two optima that differ
in every parameter.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from pipeline.study import gsa

INDICATORS = "indicators"  # the objective (and the output) of the study's indicators' relative sum


def indicator_means(keys, y: pd.DataFrame) -> dict:
    """Each indicator's mean over the samples (the scale of its term in the sum); a mean that is not positive
    cannot scale a term and is refused."""
    means = {}
    for k in keys:
        m = float(np.nanmean(y[k].to_numpy(float))) if k in y.columns else math.nan
        if not (math.isfinite(m) and m > 0):
            raise ValueError(f"indicators: {k} has mean {m:g} over the samples; the sum needs a positive mean "
                             "(give outputs that are magnitudes, e.g. head_angle, my_inf)")
        means[k] = m
    return means


def derived(means: dict) -> dict:
    """The derived objectives gsa.optimum accepts: the indicators' relative sum."""
    return {INDICATORS: (list(means), lambda p: gsa.indicator_sum(p, means))}


def objective_value(name: str, values: pd.DataFrame, rating, means: dict) -> np.ndarray:
    """An objective on rows of outputs, as it is reported: the rating's points (maximised), the indicators'
    relative sum or the output (minimised)."""
    if name == "rating":
        return gsa.points_fast(values, rating)
    if name == INDICATORS:
        return gsa.indicator_sum(values, means)
    return values[name].to_numpy(float)


def plan(res: dict, cfg, space, rating, means: dict, held: dict) -> dict:
    """The runs beside the stage's optimum (res["optimum"], its values and prediction): the other objectives'
    optima, the swaps and the across runs, each with its prediction; {"runs": [(name, objective, values,
    predicted)], the optimum first, "compared": how many of them the breakdown rates (the across runs follow)}.
    The stage runs the optimum and these in one sweep (`compare` reads them)."""
    main = res["optimum"]
    lims, groups, surface = res["limits"], res["groups"], res["surface"]
    first = str(cfg.objective)
    runs = [("optimum", first, np.asarray(main["values"], float), main["predicted"])]
    swap = [str(p) for p in cfg.compare.swap if str(p) in space.names]  # as `hold`: other names have no effect

    def swapped(name, i, value):
        w = runs[0][2].copy()
        w[i] = value
        w = gsa.round6(w)
        runs.append((name, first, w, surface.predict(space.unit(w)[None, :]).iloc[0].to_dict()))

    for obj in [str(o) for o in cfg.compare.objectives if str(o) != first]:
        b = gsa.optimum(surface, space.d, obj, lims, groups, rating, seed=int(cfg.surface.seed), fixed=held,
                        derived=derived(means))
        v = gsa.round6(space.values(b["unit"]))
        runs.append((f"optimum:{obj}", obj, v, b["predicted"]))
        for p in swap:
            swapped(f"swap:{obj}:{p}", space.names.index(p), v[space.names.index(p)])
    for p in swap:  # the end of the parameter's range farther from the optimum's value
        i = space.names.index(p)
        swapped(f"swap:end:{p}", i, far_end(space, i, runs[0][2][i]))
    n_cmp = len(runs)
    for name, w in _across(cfg, space, runs[0][2], swap):
        runs.append((name, first, w, surface.predict(space.unit(w)[None, :]).iloc[0].to_dict()))
    return {"runs": runs, "compared": n_cmp}


def compare(res: dict, cfg, space, rating, means: dict, planned: dict, sims: list, failed: list) -> dict:
    """The compared optima and swaps beside the stage's optimum, each checked by its sled run (`planned`'s runs
    and their simulated outputs `sims`, in its order; `failed`: the runs that failed): {"points": one row per run
    (name, objective, parameter values, the rating's points and the indicators' sum, predicted and run),
    "breakdown": one row per run and criterion, "across": the across runs' rows}."""
    lims, groups = res["limits"], res["groups"]
    runs, n_cmp = planned["runs"], planned["compared"]
    across_rows = [{"run": name, **dict(zip(space.names, map(float, w))), **sim}
                   for (name, _, w, _), sim in zip(runs[n_cmp:], sims[n_cmp:])]
    runs, sims = runs[:n_cmp], sims[:n_cmp]
    points, rows = [], []
    for (name, obj, v, pred), sim in zip(runs, sims):
        s, p = pd.DataFrame([sim]), pd.DataFrame([pred])
        row = {"run": name, "objective": obj, **dict(zip(space.names, map(float, v))),
               "rating_points": float(gsa.points_fast(s, rating)[0]),
               "rating_points_predicted": float(gsa.points_fast(p, rating)[0]),
               INDICATORS: float(gsa.indicator_sum(s, means)[0]),
               f"{INDICATORS}_predicted": float(gsa.indicator_sum(p, means)[0]),
               "meets_limits": bool(gsa.feasible(gsa.margins(s, lims), groups)[0])}
        points.append(row)
        rows += [{"run": name, **r} for r in gsa.breakdown(sim, rating)]
    return {"points": pd.DataFrame(points), "breakdown": pd.DataFrame(rows), "failed": failed,
            "across": across_rows, "across_parameter": str((cfg.compare.get("across") or {}).get("parameter") or "")}


def far_end(space, i: int, value: float) -> float:
    """The end of parameter i's range farther from `value`."""
    return float(space.lo[i] if value - space.lo[i] > space.hi[i] - value else space.hi[i])


def _across(cfg, space, at, swap) -> list:
    """The runs that show whether a swapped parameter's effect turns with another parameter (`compare.across`):
    at each of its values, the first optimum with the swapped parameter at the optimum's value and at the far end
    of its range (everything else held): [(name "across:<swapped>:<value>:<optimum|end>", values)]."""
    ac = cfg.compare.get("across") or {}
    a = str(ac.get("parameter") or "")
    if not a or a not in space.names:
        return []
    ia, out = space.names.index(a), []
    for p in swap:
        i = space.names.index(p)
        for v in ac.get("values") or []:
            for which, x in (("optimum", at[i]), ("end", far_end(space, i, at[i]))):
                w = np.asarray(at, float).copy()
                w[ia], w[i] = float(v), x
                out.append((f"across:{p}:{float(v):g}:{which}", gsa.round6(w)))
    return out


def summary(cmp: dict, means: dict) -> dict:
    """details.json's record of the comparison: the rule of the indicators' sum, every run's values and
    objectives, and per swap every criterion's change from the optimum (points and capping margin) and the
    criterion that wants the optimum's value: the one losing most points in the swap, else (no point lost) the
    one whose capping margin shrinks most."""
    pts, bd = cmp["points"], cmp["breakdown"]
    out = {"indicator_means": {k: round(v, 6) for k, v in means.items()},
           "runs": pts.replace({np.nan: None}).to_dict(orient="records"), "swaps": []}
    base = bd[bd["run"] == "optimum"].set_index("criterion")
    for name in pts["run"]:
        if not name.startswith("swap:"):
            continue
        _, obj, par = name.split(":")
        s = bd[bd["run"] == name].set_index("criterion")
        d = pd.DataFrame({"points": s["points"] - base["points"],
                          "capping_margin": s["capping_margin"] - base["capping_margin"],
                          "value_optimum": base["value"], "value_swap": s["value"], "unit": base["unit"]})
        lost = d["points"].dropna()
        if len(lost) and lost.min() < 0:
            driver, by = str(lost.idxmin()), "points"
        else:
            m = d["capping_margin"].dropna()
            driver, by = (str(m.idxmin()), "capping_margin") if len(m) and m.min() < 0 else (None, None)
        out["swaps"].append({"run": name, "objective": obj, "parameter": par, "driver": driver, "driver_by": by,
                             "criteria": [{"criterion": c, **{k: (x if isinstance(x, str) else None if pd.isna(x)
                                                                  else round(float(x), 6)) for k, x in r.items()}}
                                          for c, r in d.iterrows()]})
    out["across"] = across_summary(cmp.get("across") or [], means)
    out["across_parameter"] = cmp.get("across_parameter") or None
    return out


def across_summary(rows: list, means: dict) -> list:
    """Per swapped parameter and value of the other: each study indicator at the swapped parameter's optimum value
    and at its far end, and the change from the far end to the optimum's value."""
    out = []
    by = {r["run"]: r for r in rows}
    for name, r in by.items():
        _, p, v, which = name.split(":")
        if which != "optimum" or f"across:{p}:{v}:end" not in by:
            continue
        e = by[f"across:{p}:{v}:end"]
        if not all(math.isfinite(float(x.get(k, math.nan))) for x in (r, e) for k in means):  # failed (failed.csv)
            continue
        out.append({"parameter": p, "value": float(v), "at_optimum": {k: round(float(r[k]), 6) for k in means},
                    "at_end": {k: round(float(e[k]), 6) for k in means},
                    "change": {k: round(float(r[k]) - float(e[k]), 6) for k in means}})
    return out
