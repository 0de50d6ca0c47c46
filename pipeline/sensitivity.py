"""Global sensitivity of the neck criteria over the seat's parameter ranges, as a Hydra app:
`python -m pipeline.sensitivity [method.name=sobol method.n=512] [optimise=true]` (conf/sensitivity.yaml).

The parameters are continuous config keys with ranges (the recliner yield, the headrest distance, the upper
frame, the lower frame curve's level or a blend between two of its curves, the headrest support, the pulse's
velocity change ...). SALib draws the points (Morris trajectories for a screening, or Saltelli's sample for
Sobol indices, pipeline/study/gsa.py); every point is a sled run through the matrix's machinery: the result cache, and
ONE Hydra multirun of pipeline.simulate over the points the cache does not hold, through the configured
launcher (the cells sweeper; joblib on this machine's cores, `launcher=slurm` on a cluster). A rerun computes
nothing; a larger N reuses the runs it has (SALib's samples of one seed nest, pipeline/study/gsa.py). The matrix's
fixed overrides (conf/matrix.yaml: the advanced seatback, the biofidelic neck) and `base` (the study's discrete
factors not varied) apply to every point.

Then, for every output (the study's five indicators, NIC, Nkm, rebound velocity, T1 acceleration, head-restraint
contact start and end, and the criteria the rating limits read): the indices with bootstrap confidence
intervals, a response surface (Gaussian process or polynomial) with its cross-validated error, design maps over
pairs of parameters (the others held) with every limited criterion's contours and the region meeting all the
rating limits of conf/ratings, the simulated points drawn on them; with optimise=true the surface's optimum
within the bounds, subject to the limits, checked by a real sled run reported beside the prediction.

Outputs in output_dir: samples.csv (every point: its parameter values and all its indicators and criteria),
indices.csv (output, parameter, index, value, conf), rankings.csv, surface.csv (cross-validated error per
output), optimum.csv (prediction, its error and the sled run, per output), metrics.json (the headline numbers),
details.json (every summary figure: the rankings' leaders, each output's Q2, the maps, the optimum's values),
failed.csv (points whose run failed), indices.png, interactions.png (Sobol S2), surface.png, maps/<a>__<b>.png.

`evaluator=function function=SALib.test_functions.Ishigami.evaluate` evaluates a Python function instead of the
sled through the same sampling, indices, surface and outputs (a function with known indices checks them).
"""
from __future__ import annotations

import difflib
import itertools
import json
import math
import shutil
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import DictConfig, ListConfig, OmegaConf

import models.schema  # noqa: F401  (registers the structured configs the points compose)
from models.indicators import STUDY_KEYS
from pipeline.frame import runlog
from pipeline.frame.app import stage
from pipeline.frame.checks import check_choice, check_n_jobs, check_option, check_overrides, check_sim
from pipeline.frame.messages import Refusal, warn
from pipeline.frame.output import atomic_output
from pipeline.study import gsa, gsa_compare
from pipeline.study.evaluators import FunctionEvaluator, Parameters, SledEvaluator, load_function
from pipeline.document.gsa_figures import design_map, fig_indices, fig_interactions, fig_surface
from pipeline.study.space import Space

ROOT = Path(__file__).resolve().parents[1]
MAX_PARAMETERS = 12
OPEN_KEYS = ("parameters", "hold", "maps.at")  # mappings that are data: a parameter may be added with +parameters.<name>=...


# ----------------------------------------------------------------------------- the precheck
def _outputs(cfg) -> list[str]:
    return [str(o) for o in cfg.outputs]


def known_outputs() -> list[str]:
    from models.criteria import UNITS as CU
    from models.indicators import UNITS as IU

    return sorted(set(STUDY_KEYS) | set(IU) | {k for k, u in CU.items() if u})


def _rating(cfg):
    from models.ratings import load_limits

    path = Path(str(cfg.ratings.file)) if cfg.ratings.file else None
    return load_limits(str(cfg.ratings.severity), path)


def check(cfg, ctx) -> None:
    """The precheck: the evaluator, the parameters (keys the config knows holding numbers, or a blend between
    two options of a curve group; bounds), the method and its sample size, the outputs, the ratings and their
    limits, the objective, the maps, the surface; then the base point and the box's two extreme corners are
    composed and validated, so a point that cannot run is refused with the parameter that makes it so. The types
    and the numbers' ranges are the schema's (pipeline/frame/configs.py)."""
    from pipeline.frame import configs

    configs.check("sensitivity", cfg)
    check_choice("evaluator", cfg.evaluator, ("sled", "function"))
    params = _check_parameters(cfg)
    _check_method(cfg.method)
    _check_maps(cfg, params)
    _check_across(cfg, params)
    if cfg.evaluator == "function":
        if not cfg.function:
            raise Refusal("function: empty; give the importable function of evaluator=function (module:name, e.g. "
                          "SALib.test_functions.Ishigami:evaluate)")
        try:
            load_function(str(cfg.function))
        except (ImportError, AttributeError, TypeError, ValueError) as e:
            raise Refusal(f"function = {cfg.function}: cannot import it ({e}); give module:name") from None
        return
    _check_outputs(cfg)
    common, base = _check_common(cfg, ctx)
    _check_points(params, common, base, ctx)


def _check_parameters(cfg):
    """The parameters: a mapping of at most MAX_PARAMETERS, each with known fields and bounds [low, high]; for the
    sled either keys or a blend (a weight in [0, 1])."""
    params = cfg.parameters
    if not isinstance(params, DictConfig) or not params:
        raise Refusal("parameters: empty; give at least one parameter (keys or blend, bounds)")
    if len(params) > MAX_PARAMETERS:
        raise Refusal(f"parameters: {len(params)} given; accepted: at most {MAX_PARAMETERS}")
    for name, p in params.items():
        if not isinstance(p, DictConfig):
            raise Refusal(f"parameters.{name} = {p}: give a mapping with keys (or blend) and bounds")
        unknown = sorted(set(p) - {"keys", "blend", "bounds", "unit", "reason", "label"})
        if unknown:
            raise Refusal(f"parameters.{name}: unknown field {unknown[0]}; accepted: keys, blend, bounds, unit, reason, "
                          "label")
        if "label" in p and not (isinstance(p.label, str) and p.label.strip()):
            raise Refusal(f"parameters.{name}.label = {p.label}: give the reader's name of the parameter (text)")
        b = list(p.get("bounds") or [])
        if len(b) != 2 or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                                  for v in b) or not b[0] < b[1]:
            raise Refusal(f"parameters.{name}.bounds = {b}: give [low, high] with low < high")
        if cfg.evaluator == "sled":
            if bool(p.get("keys")) == bool(p.get("blend")):
                raise Refusal(f"parameters.{name}: give either keys (config keys set to the value) or blend "
                              "(a weight between two options of a curve group)")
            if p.get("blend") and not (0.0 <= b[0] and b[1] <= 1.0):
                raise Refusal(f"parameters.{name}.bounds = {b}: a blend weight lies in [0, 1] (0: the first end, "
                              "1: the second)")
    return params


def _check_method(m) -> None:
    """The sampling method, a Morris grid's even levels, a Sobol sample's power of 2 (the sizes' ranges: the
    schema's rules)."""
    check_choice("method.name", m.name, gsa.METHODS)
    if m.name == "sobol" and m.n & (m.n - 1):
        warn(f"method.n = {m.n}: not a power of 2; Saltelli's sample loses the Sobol sequence's balance "
             f"(e.g. {1 << (m.n.bit_length() - 1)} or {1 << m.n.bit_length()})")
    if m.levels % 2:
        raise Refusal(f"method.levels = {m.levels}: an even whole number >= 2 is expected (Morris grid levels)")


def _check_maps(cfg, params) -> None:
    """The held values, the surface's kind and the design maps (pairs of parameters, held values)."""
    for k, v in (cfg.get("hold") or {}).items():  # a held name that is not a parameter is not held (no effect)
        if k in params:
            lo, hi = list(params[k].bounds)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
                raise Refusal(f"hold.{k} = {v}: a value within parameters.{k}.bounds [{lo:g}, {hi:g}] is expected")
    check_choice("surface.kind", cfg.surface.kind, ("gp", "poly"))
    names = list(params)
    pairs = cfg.maps.pairs or []
    for i, pr in enumerate(pairs):
        if not isinstance(pr, (list, ListConfig)) or len(pr) != 2 or pr[0] == pr[1]:
            raise Refusal(f"maps.pairs[{i}] = {pr}: give two different parameter names, e.g. [{names[0]}, "
                          f"{names[-1]}]")
        for n in pr:
            if n not in names:
                close = difflib.get_close_matches(str(n), names, n=1)
                raise Refusal(f"maps.pairs[{i}]: unknown parameter {n}" + (f" (did you mean {close[0]}?)" if close
                              else "") + f"; accepted: {', '.join(names)}")
    for k, v in (cfg.maps.get("at") or {}).items():
        if k not in names:
            close = difflib.get_close_matches(str(k), names, n=1)
            raise Refusal(f"maps.at.{k}: unknown parameter" + (f" (did you mean {close[0]}?)" if close else "")
                          + f"; accepted: {', '.join(names)}")
        lo, hi = list(params[k].bounds)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
            raise Refusal(f"maps.at.{k} = {v}: a value within parameters.{k}.bounds [{lo:g}, {hi:g}] is expected")


def _check_across(cfg, params) -> None:
    """compare.across: values within its parameter's bounds. A name that is not a parameter of the space runs
    nothing, as `hold` and `compare.swap` (one default for every space)."""
    ac = (cfg.get("compare") or {}).get("across") or {}
    a = ac.get("parameter")
    if not a or a not in params:
        return
    lo, hi = list(params[a].bounds)
    for i, v in enumerate(ac.get("values") or []):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
            raise Refusal(f"compare.across.values[{i}] = {v}: a value within parameters.{a}.bounds [{lo:g}, {hi:g}] "
                          "is expected")


def _check_outputs(cfg) -> None:
    """The outputs, the rating (file, severity, limit, criteria) and the objective."""
    outs = _outputs(cfg)
    known = known_outputs()
    if not outs:
        raise Refusal(f"outputs: empty; give indicator or criterion names, e.g. [{', '.join(STUDY_KEYS)}]")
    for o in outs:
        if o not in known:
            close = difflib.get_close_matches(o, known, n=1)
            raise Refusal(f"outputs: unknown output {o}" + (f" (did you mean {close[0]}?)" if close else "")
                          + f"; accepted: {', '.join(known)}")
    if cfg.ratings.file and not Path(str(cfg.ratings.file)).is_file():
        raise Refusal(f"ratings.file = {cfg.ratings.file}: no such file", "input")
    try:
        rating = _rating(cfg)
    except (KeyError, ValueError) as e:
        raise Refusal(f"ratings.severity = {cfg.ratings.severity}: {str(e).strip(chr(34))}") from None
    check_choice("ratings.limit", cfg.ratings.limit, ("capping", "lpl", "hpl"))
    crit = cfg.ratings.criteria
    if crit is not None and str(crit) != "all":
        for c in check_list_names("ratings.criteria", crit, list(rating["criteria"])):
            pass
    for where, obj in [("objective", str(cfg.objective))] + [(f"compare.objectives[{i}]", str(o)) for i, o in
                                                              enumerate(cfg.compare.objectives)]:
        if obj not in ("rating", gsa_compare.INDICATORS) and obj not in known:
            close = difflib.get_close_matches(obj, known + ["rating", gsa_compare.INDICATORS], n=1)
            raise Refusal(f"{where} = {obj}: unknown" + (f" (did you mean {close[0]}?)" if close else "")
                          + "; accepted: rating (the rating's points, maximised), indicators (the sum of each of "
                          "`indicators` over its mean, minimised) or an output to minimise, e.g. my_inf")
    for i, o in enumerate(cfg.indicators):
        if str(o) not in known:
            raise Refusal(f"indicators[{i}] = {o}: unknown output; accepted: {', '.join(known)}")
    if not cfg.indicators:
        raise Refusal(f"indicators: empty; give the outputs of the indicators' sum, e.g. [{', '.join(STUDY_KEYS)}]")


def _check_common(cfg, ctx) -> tuple[list, object]:
    """The overrides every point has (the matrix's fixed and extra, base, extra), the launcher, the workers; the
    base point composed and validated. Returns the overrides and the base config."""
    mcfg = ctx.compose(str(cfg.matrix), [], where="matrix: ")
    fixed = check_overrides("matrix.fixed", mcfg.fixed, ctx) + check_overrides("matrix.extra", mcfg.get("extra") or [],
                                                                                ctx)
    common = fixed + check_overrides("base", cfg.base, ctx) + check_overrides("extra", cfg.extra, ctx)
    launcher = str(cfg.launcher or mcfg.launcher)
    check_option("launcher", launcher, ctx, "hydra/launcher")
    check_n_jobs(cfg.n_jobs, null="the matrix's")
    base = ctx.compose("config", common, where="base/extra: ")
    check_sim(base, where="base/extra: ", ctx=ctx)
    return common, base


def _check_points(params, common, base, ctx) -> None:
    """Each parameter's keys hold numbers in the base config (a blend's ends are two curves of its group); the box's
    two extreme corners compose and validate, so a point that cannot run is refused before any runs."""
    from pipeline.frame.precheck import closed_key

    ends = {}
    for name, p in params.items():
        if p.get("blend"):
            bl = p.blend
            for k in ("key", "group", "ends"):
                if k not in bl:
                    raise Refusal(f"parameters.{name}.blend.{k}: missing; give key (the curve's key, e.g. "
                                  "design.k_lower.curve), group (e.g. k_lower) and ends (two of its options)")
            if not ctx.is_group(str(bl.group)):
                raise Refusal(f"parameters.{name}.blend.group = {bl.group}: not a config group")
            if len(bl.ends) != 2:
                raise Refusal(f"parameters.{name}.blend.ends = {list(bl.ends)}: give two options of {bl.group}")
            curves = []
            for e in bl.ends:
                check_option(f"parameters.{name}.blend.ends", e, ctx, str(bl.group))
                c = OmegaConf.select(ctx.compose("config", common + [f"{bl.group}={e}"]), str(bl.key))
                if not isinstance(c, DictConfig) or "deflection_m" not in c or "load_N" not in c:
                    raise Refusal(f"parameters.{name}.blend.key = {bl.key}: not a load curve (deflection_m, "
                                  f"load_N) with {bl.group}={e}")
                curves.append({"deflection_m": list(c.deflection_m), "load_N": list(c.load_N)})
            ends[name] = tuple(curves)
        else:
            for k in p["keys"]:
                closed_key(base, str(k), f"parameters.{name}.keys: {k}")
                node = OmegaConf.select(base, str(k))
                if isinstance(node, bool) or not isinstance(node, (int, float)):
                    raise Refusal(f"parameters.{name}.keys: {k} holds {node!r}, not a number")
    pp = Parameters(OmegaConf.to_container(params), ends)
    sp = pp.space
    for label, v in (("low", sp.lo), ("high", sp.hi)):
        ov = pp.overrides(v)
        where = f"parameters at their {label} bounds: "
        check_sim(ctx.compose("config", common + ov, where=where), where=where, ctx=ctx)


def check_list_names(key, value, accepted):
    if not isinstance(value, (list, ListConfig)) or not value:
        raise Refusal(f"{key} = {value}: give all, or a list of the rating's criteria ({', '.join(accepted)})")
    for v in value:
        check_choice(key, v, accepted)
    return list(value)


# ----------------------------------------------------------------------------- the study (any evaluator)
def run(cfg, evaluator, space: Space, outputs: list[str], rating: dict | None) -> dict:
    """Sample, evaluate, analyse, fit the surface, optimise: the results as tables (no file written)."""
    m = cfg.method
    x = gsa.sample(space, m.name, m.n, m.seed, m.levels, m.second_order)
    y, failed = evaluator.evaluate(x)
    for o in outputs:
        if o not in y.columns:
            y[o] = math.nan
    samples = pd.concat([pd.DataFrame(x, columns=space.names), y], axis=1)
    samples.insert(0, "point", np.arange(len(samples)))
    idx, skipped = gsa.indices(space, m.name, x, y[outputs], levels=m.levels, second_order=m.second_order,
                               resamples=m.bootstrap, confidence=m.confidence, seed=m.seed)
    lims, groups = ([], [])
    if rating is not None:
        lims, groups = gsa.limits(rating, str(cfg.ratings.limit), None if cfg.ratings.criteria in (None, "all")
                                  else list(cfg.ratings.criteria))
    ind = [str(k) for k in cfg.indicators] if cfg.optimise and rating is not None else []  # the sum's terms
    fitted = list(dict.fromkeys(outputs + [lm.key for lm in lims] + ind +
                                ([str(cfg.objective)] if str(cfg.objective) in y.columns else []) +
                                ([c["key"] for c in rating["criteria"].values() if c["hpl"] is not None]
                                 if rating is not None else [])))
    fitted = [f for f in fitted if f in y.columns]
    s = cfg.surface
    surface = gsa.Surface(s.kind, s.degree, s.folds, s.max_samples, s.seed).fit(space.unit(x), y[fitted])
    if rating is not None:
        scored = [c["key"] for c in rating["criteria"].values() if c["hpl"] is not None]
        surface.derived("rating_points", scored, lambda df: gsa.points_fast(df, rating))
    res = {"x": x, "y": y, "samples": samples, "indices": idx, "skipped": skipped, "failed": failed,
           "rankings": gsa.rankings(idx, m.name, space.names), "surface": surface, "limits": lims,
           "groups": groups, "fitted": fitted}
    if rating is not None:
        mg = gsa.margins(y, lims)
        samples["meets_limits"] = gsa.feasible(mg, groups) & np.isfinite(y[[lm.key for lm in lims]]).all(axis=1)
        samples["rating_points"] = gsa.points_fast(y, rating)
    if cfg.optimise:
        obj = str(cfg.objective) if rating is not None else outputs[0]
        held = {space.names.index(k): float(space.unit(np.where(np.array(space.names) == k, float(v), space.lo))
                                              [space.names.index(k)])
                for k, v in (cfg.get("hold") or {}).items() if k in space.names}
        means = gsa_compare.indicator_means(ind, y)
        best = gsa.optimum(surface, space.d, obj, lims, groups, rating, seed=int(s.seed), fixed=held,
                           derived=gsa_compare.derived(means))
        best["held"] = {space.names[i]: float(space.values(np.full(space.d, u))[i]) for i, u in held.items()}
        v = gsa.round6(space.values(best["unit"]))
        best["values"], best["objective_name"] = v, obj
        res["optimum"] = best
        # the optimum's run and the compared ones (with a rating): one sweep
        planned = gsa_compare.plan(res, cfg, space, rating, means, held) if rating is not None else None
        yv, fl = evaluator.evaluate(np.array([r[2] for r in planned["runs"]]) if planned else v[None, :])
        best.update(simulated=yv.iloc[0].to_dict() if len(yv) else {}, failed=fl)
        if rating is not None and len(yv):
            best["simulated_feasible"] = bool(gsa.feasible(gsa.margins(yv.iloc[:1], lims), groups)[0])
            best["simulated_points"] = float(gsa.points_fast(yv.iloc[:1], rating)[0])
            if obj == gsa_compare.INDICATORS:
                best["simulated"][obj] = float(gsa.indicator_sum(yv.iloc[:1], means)[0])
                best["error_indicators"] = surface.derived_cv(ind, lambda df: gsa.indicator_sum(df, means))
            # the optimum's breakdown (breakdown.csv), and the compared ones
            sims = [best["simulated"]] + [yv.iloc[k].to_dict() for k in range(1, len(yv))]
            res["compare"] = gsa_compare.compare(res, cfg, space, rating, means, planned, sims, fl)
            res["compare_summary"] = gsa_compare.summary(res["compare"], means)
        # the optimum's and the comparison's runs that failed are listed with the sample's (failed.csv)
        res["failed"] = list(failed) + list(fl)
    return res


def optimum_table(res: dict, outputs: list[str], rating) -> pd.DataFrame:
    best, surface = res["optimum"], res["surface"]
    rows = []
    lim = {lm.key: lm for lm in res["limits"]}
    for o in res["fitted"]:
        p, e = float(best["predicted"][o]), surface.error(o)
        sim = best["simulated"].get(o, math.nan)
        rows.append({"output": o, "predicted": p, "error95": e, "simulated": sim, "difference": sim - p,
                     "within_error": bool(abs(sim - p) <= e) if np.isfinite(sim) else False,
                     "limit": lim[o].limit / lim[o].factor * lim[o].sign if o in lim else math.nan})
    if rating is not None and "simulated_points" in best and "rating_points" in set(surface.cv["output"]):
        p = float(gsa.points_fast(pd.DataFrame([best["predicted"]]), rating)[0])
        e, sim = surface.error("rating_points"), best["simulated_points"]
        rows.append({"output": "rating_points", "predicted": p, "error95": e, "simulated": sim,
                     "difference": sim - p, "within_error": bool(abs(sim - p) <= e), "limit": math.nan})
    if best.get("error_indicators") is not None:  # objective=indicators: the sum, its error from the folds
        p, e = float(best["objective"]), float(best["error_indicators"][2]["err95"])
        sim = best["simulated"][gsa_compare.INDICATORS]
        rows.append({"output": gsa_compare.INDICATORS, "predicted": p, "error95": e, "simulated": sim,
                     "difference": sim - p, "within_error": bool(abs(sim - p) <= e), "limit": math.nan})
    return pd.DataFrame(rows)


def default_pairs(res, space, outputs, k: int = 3) -> list:
    """The pairs among the k most influential parameters (mean normalised ranking index over the outputs)."""
    r = res["rankings"]
    if not len(r):
        return [list(p) for p in itertools.combinations(space.names[:k], 2)]
    key = [c for c in r.columns if c not in ("output", "rank", "parameter") and not c.endswith("_conf")][0]
    r = r.assign(norm=r.groupby("output")[key].transform(lambda s: s / max(float(s.max()), 1e-12)))
    top = list(r.groupby("parameter")["norm"].mean().sort_values(ascending=False).index[:k])
    return [list(p) for p in itertools.combinations(top, 2)]


def headline(m: dict) -> dict:
    """The few numbers of metrics.json (dvc metrics show, dvc exp show): the size of the study, the surface's
    worst cross-validated Q2, the runs meeting the limits, the optimum against its sled run; the rest
    (rankings, every output's Q2, the maps, the optimum's values) is in details.json."""
    out = {k: m[k] for k in ("method", "n", "points", "failed") if k in m}
    out["surface_q2_min"] = m["surface"]["q2_min"]
    if "limits" in m:
        out["points_meeting_limits"] = m["limits"]["points_meeting_all"]
    if "optimum" in m:
        o = m["optimum"]
        out["optimum"] = {k: o[k] for k in ("objective", "predicted", "simulated", "error95", "within_error",
                                            "outputs_within_error")}
    return out


# ----------------------------------------------------------------------------- the stage
def _evaluator(cfg):
    """(parameters, evaluator, outputs, rating) of the stage's config: a Python function, or sled runs through the
    result cache and one sweep (the matrix's fixed overrides, base and extra on every point)."""
    from hydra import compose

    from pipeline.runs.sweep import runs_dir

    params = OmegaConf.to_container(cfg.parameters)
    if cfg.evaluator == "function":
        ev = FunctionEvaluator(load_function(str(cfg.function)))
        return Parameters(params), ev, ev.outputs, None
    mcfg = compose(str(cfg.matrix))
    common = list(mcfg.fixed) + list(mcfg.get("extra") or []) + list(cfg.base) + list(cfg.extra)
    ends = {}
    for name, p in params.items():
        if p.get("blend"):
            bl = p["blend"]
            ends[name] = tuple({"deflection_m": list(c.deflection_m), "load_N": list(c.load_N)} for c in
                               (OmegaConf.select(compose("config", overrides=common + [f"{bl['group']}={e}"]),
                                                 bl["key"]) for e in bl["ends"]))
    pp = Parameters(params, ends)
    ev = SledEvaluator(pp, common, str(cfg.launcher or mcfg.launcher),
                       cfg.n_jobs if cfg.n_jobs is not None else mcfg.n_jobs, runs_dir(Path(cfg.output_dir)))
    return pp, ev, _outputs(cfg), _rating(cfg)


def _optimum_metrics(res, outputs, rating, space) -> dict:
    """The optimum's numbers: its values, the surface's prediction of the objective against the sled run at it,
    within the surface's cross-validated error or not, feasible or not, and how many outputs lie within theirs."""
    b = res["optimum"]
    rated = b["objective_name"] == "rating"
    sim_obj = b.get("simulated_points") if rated else b["simulated"].get(b["objective_name"])
    predicted = -b["objective"] if rated else b["objective"]
    tab = optimum_table(res, outputs, rating)
    err = float(tab.set_index("output")["error95"].get("rating_points" if rated else b["objective_name"], math.nan))
    return {"objective": b["objective_name"], "values": dict(zip(space.names, map(float, b["values"]))),
            "held": b.get("held", {}), "predicted": predicted, "simulated": sim_obj, "error95": err,
            "within_error": bool(abs(sim_obj - predicted) <= err) if sim_obj is not None and np.isfinite(err)
            else None,
            "feasible_on_surface": b["feasible"], "feasible_simulated": b.get("simulated_feasible"),
            "outputs_within_error": int(tab["within_error"].sum()), "outputs": int(len(tab))}


def _metrics(cfg, ev, space, res, outputs, rating) -> dict:
    """Every summary figure of the study (details.json; metrics.json is its `headline`)."""
    m = cfg.method
    key = gsa.ranking_index(m.name)
    metrics = {"method": m.name, "n": int(m.n), "parameters": space.names,
               "bounds": {nm: [float(a), float(b), u] for nm, a, b, u in zip(space.names, space.lo, space.hi,
                                                                               space.units)},
               "points": int(len(res["x"])), "failed": len(res["failed"])}
    top = res["rankings"][res["rankings"]["rank"] == 1] if len(res["rankings"]) else pd.DataFrame()
    metrics["most_influential"] = {r.output: {"parameter": r.parameter, key: round(float(getattr(r, key)), 6),
                                              "conf": round(float(getattr(r, f"{key}_conf")), 6)}
                                   for r in top.itertuples()}
    cv = res["surface"].cv.set_index("output")
    metrics["surface"] = {"kind": str(cfg.surface.kind), "q2_min": float(np.nanmin(cv["q2"].to_numpy()))
                          if np.isfinite(cv["q2"]).any() else None,
                          "q2": {o: (round(float(cv.loc[o, "q2"]), 4) if np.isfinite(cv.loc[o, "q2"]) else None)
                                 for o in outputs if o in cv.index}}
    if rating is not None:
        metrics["limits"] = {"severity": str(cfg.ratings.severity), "kind": str(cfg.ratings.limit),
                             "points_meeting_all": int(res["samples"]["meets_limits"].sum())}
    if res.get("optimum"):
        metrics["optimum"] = _optimum_metrics(res, outputs, rating, space)
    if res.get("compare_summary"):
        metrics["compare"] = res["compare_summary"]
    return metrics


def _write(cfg, res, space, outputs, rating, metrics, tmp: Path) -> None:
    """The stage's tables, figures and maps into `tmp` (metrics gets the maps' figures)."""
    m = cfg.method
    res["samples"].to_csv(tmp / "samples.csv", index=False, float_format="%.6g")
    res["indices"].to_csv(tmp / "indices.csv", index=False, float_format="%.6g")
    res["rankings"].to_csv(tmp / "rankings.csv", index=False, float_format="%.6g")
    res["surface"].cv.to_csv(tmp / "surface.csv", index=False, float_format="%.6g")
    if res["failed"]:
        pd.DataFrame(res["failed"]).to_csv(tmp / "failed.csv", index=False)
    if res.get("optimum"):
        optimum_table(res, outputs, rating).to_csv(tmp / "optimum.csv", index=False, float_format="%.6g")
    if res.get("compare"):
        res["compare"]["breakdown"].to_csv(tmp / "breakdown.csv", index=False, float_format="%.6g")
    fig_indices(res["indices"], m.name, space.names, outputs, tmp / "indices.png")
    fig_surface(res["surface"], outputs, tmp / "surface.png")
    if m.name == "sobol" and m.second_order:
        fig_interactions(res["indices"], space.names, outputs, tmp / "interactions.png")
    (tmp / "maps").mkdir()
    pairs = [list(p) for p in cfg.maps.pairs] if cfg.maps.pairs else default_pairs(res, space, outputs)
    at = np.array(res["optimum"]["unit"] if res.get("optimum") else np.full(space.d, 0.5), float)
    for k, v in (cfg.maps.get("at") or {}).items():  # held values the user gives
        i = space.names.index(k)
        at[i] = float(space.unit(np.where(np.arange(space.d) == i, float(v), space.lo))[i])
    metrics["maps"] = [design_map(res, space, a, b, at, int(cfg.maps.grid), tmp / "maps" / f"{a}__{b}.png",
                                  res["optimum"]["unit"] if res.get("optimum") else None) for a, b in pairs]
    metrics["maps_held_at"] = ("optimum" if res.get("optimum") else "centre of the box") + (
        f" ({', '.join(f'{k} = {v:g}' for k, v in cfg.maps.at.items())} as given)" if cfg.maps.get("at") else "")
    metrics["skipped_indices"] = res["skipped"]


def _say(cfg, res, ev, metrics, out: Path, t_write: float, wall: float) -> None:
    """The stage's lines on stdout: the study, each output's most influential parameter, the optimum."""
    m = cfg.method
    key = gsa.ranking_index(m.name)
    q2 = metrics["surface"]["q2_min"]
    print(f"sensitivity: {m.name} N={m.n}, {len(res['x'])} points ({ev.computed} computed), "
          f"surface Q2 min {q2 if q2 is not None else float('nan'):.2f}, outputs and figures "
          f"{time.time() - t_write:.1f} s")
    for o, t in metrics["most_influential"].items():
        print(f"  {o}: {t['parameter']} ({key} {t[key]:.4g} +- {t['conf']:.2g})")
    if "optimum" in metrics:
        o = metrics["optimum"]
        print(f"  optimum ({o['objective']}): predicted {o['predicted']:.4g}, sled {o['simulated']}; "
              f"{o['outputs_within_error']}/{o['outputs']} outputs within the surface's error")
    print(f"-> {out / 'metrics.json'} ({wall:.0f} s)")


@stage("sensitivity", check=check, open_keys=OPEN_KEYS)
def main(cfg: DictConfig) -> None:
    from pipeline.runs.sweep import Interrupted, end_interrupted, runs_dir

    t0 = time.time()
    out = Path(cfg.output_dir)
    pp, ev, outputs, rating = _evaluator(cfg)
    try:
        res = run(cfg, ev, pp.space, outputs, rating)
    except (Interrupted, KeyboardInterrupt):  # during a sweep (its processes are ended) or between sweeps
        end_interrupted("sensitivity", out)
    metrics = _metrics(cfg, ev, pp.space, res, outputs, rating)
    t_write = time.time()
    m = cfg.method
    stale = (() if res["failed"] else ("failed.csv",)) + (() if res.get("optimum") else ("optimum.csv",)) + \
        (() if res.get("compare") else ("breakdown.csv",)) + \
        (() if m.name == "sobol" and m.second_order else ("interactions.png",))
    with atomic_output(out, remove=stale) as tmp:
        _write(cfg, res, pp.space, outputs, rating, metrics, tmp)
        (tmp / "details.json").write_text(json.dumps(metrics, indent=1))
        (tmp / "metrics.json").write_text(json.dumps(headline(metrics), indent=1))
    shutil.rmtree(runs_dir(out), ignore_errors=True)
    # what the run took and how much the result cache gave: the run log, not the tracked outputs (their bytes
    # depend on their inputs only, dvc.yaml)
    runlog.write("sensitivity", out, seconds=round(time.time() - t0, 1), runs_computed=int(ev.computed),
                 **({"from_cache": int(ev.from_cache)} if isinstance(ev, SledEvaluator) else {}))
    _say(cfg, res, ev, metrics, out, t_write, time.time() - t0)
    if res["failed"]:  # as the matrix: the outputs are written, the stage says which points failed and exits 1
        for f in res["failed"]:
            print(f"sensitivity: point failed [{f['overrides']}]: {f['error']}", file=sys.stderr)
        print(f"sensitivity: {len(res['failed'])} runs failed (of the sample's {len(res['x'])} points and the "
              f"optimum's runs): {out / 'failed.csv'}", file=sys.stderr)
        sys.exit(1)

if __name__ == "__main__":
    main()
