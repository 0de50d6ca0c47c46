"""Identification of unpublished inputs as a Hydra app: `python -m pipeline.identify [write=true]`.

The study gives many of its inputs only as figures (foam, frame, headrest and recliner curves, the pulse shape).
This stage fits a few of them, each bounded by a physical argument (conf/identify.yaml), on one half fraction of
the study's 2^4 matrix (by default the eight cells with an even number of high levels: tests 1, 4, 6, 7, 10, 11,
13, 16) and then predicts the other half, which the fit never sees. The study's stated values are never
fitted.

Objective, over the fit half only: J = w_cells mean_{cells, criteria} ((y - y_study) / s_c)^2 + w_effects
mean_{criteria, factors} ((e - e_study) / s_c)^2, y the five criteria of a cell, e the main effects the half
estimates (mean at the high level minus mean at the low level), s_c the spread of criterion c over the half's
cells of the study. Search: a scrambled Sobol design in the bounds (scipy.stats.qmc) and the start point, run
as one sweep, then Nelder-Mead from the best (scipy.optimize) in the unit box (log-scaled where the parameter
says so). Every evaluation runs its cells through the matrix's machinery: the result cache, and one Hydra
multirun of pipeline.simulate through the matrix's launcher (the cells sweeper, hydra_plugins/cells_sweeper).

Outputs in output_dir: evaluations.csv (every point and its J), table.csv (all sixteen cells at the fitted
values, with the half each belongs to), details.json (the fitted values and their bounds, the bounds hit, J at
the start and the end, the scores of the fit half and of the held-out half, separately, and at the start),
metrics.json (the headline numbers of it), fit.png. With
write=true, and only when J improved on the start and the component rigs at the fitted values still meet their
configured curves (models/rigs.py, within rig_tolerance), the values go to conf/identified/study.yaml (and the
record beside it, study.json, which the report reads), which every run composes (config group `identified`; `identified=none` runs without them; `write_to` names another file).

With target=test the parameters are fitted to physical tests instead (ISO-MME test sets, rated by ISO/TS 18571;
pipeline/study/seat_fit.py).
"""
from __future__ import annotations

import datetime
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

import models.schema  # noqa: F401  (registers the structured configs the cells compose)
from models.indicators import STUDY_KEYS as CRITERIA
from pipeline.frame import runlog
from pipeline.frame.app import pyplot, stage
from pipeline.frame.messages import Refusal
from pipeline.frame.output import atomic_output
from pipeline.runs.sweep import Interrupted, end_interrupted
from pipeline.study.design import HALF_EVEN, HALF_ODD, REFERENCE, reference, stated
from pipeline.study.evaluators import Evaluator
from pipeline.study.score import main_effects, score, summary_line
from pipeline.study.space import NEAR_BOUND, Space, at_bound, check_parameters, near_bound

ROOT = Path(__file__).resolve().parents[1]
MAX_PARAMETERS = 8
PENALTY = 1.0e3  # J of a point whose cells do not all run


def objective(df: pd.DataFrame | None, table1: pd.DataFrame, weights) -> float:
    if df is None or len(df) == 0:
        return PENALTY
    ref = table1.set_index("test").loc[df["test"]]
    s = {c: max(float(ref[c].std(ddof=0)), 1e-9) for c in CRITERIA}
    cells = np.mean([((df[c].to_numpy() - ref[c].to_numpy()) / s[c]) ** 2 for c in CRITERIA])
    em = main_effects(df)
    es = main_effects(ref.reset_index())
    eff = np.mean([((em[k] - es[k]) / s[k[0]]) ** 2 for k in em])
    return float(weights.cells * cells + weights.effects * eff)


# ----------------------------------------------------------------------------- the stage
def check(cfg, ctx) -> None:
    """The precheck: at most eight parameters, each with keys the config knows and bounds that hold the start;
    a known half; a search of at least one evaluation (target=test: `check_test`)."""
    from pipeline.frame import configs
    from pipeline.frame.checks import check_choice, check_search

    configs.check("identify", cfg)  # the types and the numbers' ranges, fit (pipeline/frame/configs.py)
    check_choice("target", cfg.target, ("study", "test"))
    if cfg.target == "test":
        from pipeline.study import seat_fit

        return seat_fit.check(cfg, ctx)
    params = cfg.parameters
    if not params:
        raise Refusal("parameters: empty; give at least one parameter (keys, bounds)")
    if len(params) > MAX_PARAMETERS:
        raise Refusal(f"parameters: {len(params)} given; accepted: at most {MAX_PARAMETERS} (identification fits "
                      "a few inputs on eight cells)")
    base = ctx.compose("config", ["identified=none"], where="parameters: ")
    check_parameters(params, base, stated(), "is the study's stated value or the occupant's and neck's own (validated "
                     "on their rigs); accepted: seat, headrest, pulse and K-lower curve inputs")
    check_search("search", cfg.search)
    ref = Path(cfg.reference) if cfg.reference else REFERENCE
    if not (ref / "paper_table1.csv").is_file():
        raise Refusal(f"reference = {ref}: no paper_table1.csv there (the study's Table 1)", "input")


@stage("identify", check=check)
def main(cfg: DictConfig) -> None:
    try:
        if cfg.target == "test":
            from pipeline.study import seat_fit

            seat_fit.identify(cfg)
        else:
            identify(cfg)
    except (Interrupted, KeyboardInterrupt):  # Ctrl-C during a sweep (its processes are ended) or between sweeps
        end_interrupted("identify", Path(cfg.output_dir))


def search(evaluate, x0: np.ndarray, search_cfg) -> None:
    """The search in the unit box: the start and a scrambled Sobol design (scipy.stats.qmc) as one batch, then
    Nelder-Mead (scipy.optimize) from the best of them; `evaluate(units, phase) -> objectives` runs and records
    every point (the best is read from its records)."""
    from scipy.optimize import minimize
    from scipy.stats import qmc

    d = len(x0)
    pts = [x0]
    if search_cfg.initial:
        pts += list(qmc.Sobol(d, scramble=True, seed=int(search_cfg.seed)).random(int(search_cfg.initial)))
    js = evaluate(pts, "initial")
    best = pts[int(np.argmin(js))]
    if search_cfg.local:
        def f(u):
            return evaluate([np.clip(u, 0.0, 1.0)], "local")[0]

        simplex = [best] + [np.clip(best + 0.15 * np.eye(d)[i] * (1 if best[i] < 0.85 else -1), 0, 1)
                            for i in range(d)]
        minimize(f, best, method="Nelder-Mead", bounds=[(0.0, 1.0)] * d,
                 options={"maxfev": int(search_cfg.local), "initial_simplex": np.array(simplex), "xatol": 0.01,
                          "fatol": 1e-3})


def halves_scored(table: pd.DataFrame | None, table1, table2, fit_cells, held) -> dict | None:
    """The score against the study (pipeline.study.score) of the fit half, the held-out half and all sixteen."""
    if table is None:
        return None
    return {"fit": score(table, table1, table2, cells=fit_cells), "held_out": score(table, table1, table2, cells=held),
            "all_sixteen": score(table, table1, table2)}


def fitted_record(space: Space, best_vals, start_vals) -> tuple[dict, list, list]:
    """(every parameter's value, start, bounds, unit, keys, scale, position in its box and whether it presses on
    a bound; the bounds hit; the bounds neared)."""
    pos = space.unit(best_vals)
    bounds_hit = [n for n, u in zip(space.names, pos) if at_bound(u)]
    near_bounds = [n for n, u in zip(space.names, pos) if near_bound(u)]
    fitted = {n: {"value": float(v), "start": float(s), "bounds": [float(a), float(b)], "unit": u,
                  "keys": k, "log": bool(lg), "position": float(x), "at_bound": n in bounds_hit,
                  "near_bound": n in near_bounds}
              for n, v, s, a, b, u, k, lg, x in zip(space.names, best_vals, start_vals, space.lo, space.hi,
                                                    space.units, space.keys, space.log, pos)}
    return fitted, bounds_hit, near_bounds


def identify(cfg: DictConfig) -> None:
    """The search, the full matrix at its best point, the outputs (and with write=true the YAML)."""
    from hydra import compose

    t0 = time.time()
    out = Path(cfg.output_dir)
    space = Space(OmegaConf.to_container(cfg.parameters))
    mcfg = compose(cfg.matrix)
    fixed = list(mcfg.fixed) + list(mcfg.get("extra") or []) + list(cfg.extra)
    base = compose("config", overrides=fixed + ["identified=none"])
    table1, table2 = reference(cfg.reference or None)
    fit_cells = HALF_EVEN if cfg.fit == "even" else HALF_ODD
    held = tuple(t for t in range(1, 17) if t not in fit_cells)
    ev = Evaluator(space, fixed, mcfg.launcher, mcfg.n_jobs, out)
    rows = []

    def evaluate(units: list[np.ndarray], phase: str) -> list[float]:
        vals = [space.values(u) for u in units]
        dfs = ev.run(vals, fit_cells)
        js = [objective(df, table1, cfg.objective) for df in dfs]
        for v, j in zip(vals, js):
            rows.append({"evaluation": len(rows), "phase": phase, "objective": j,
                         **{n: float(x) for n, x in zip(space.names, v)}})
            print(f"identify: {len(rows):3d} {phase:7s} J = {j:8.4f}  " +
                  " ".join(f"{n}={x:.4g}" for n, x in zip(space.names, v)), file=sys.stderr, flush=True)
        return js

    x0 = space.unit(space.held(base))
    search(evaluate, x0, cfg.search)
    evals = pd.DataFrame(rows)
    j_start = float(evals.loc[0, "objective"])
    i_best = int(evals["objective"].idxmin())
    best_vals = evals.loc[i_best, space.names].to_numpy(float)
    j_best = float(evals.loc[i_best, "objective"])

    # all sixteen cells at the fitted values: the fit half (seen) and the held-out half (predicted)
    full = ev.run([best_vals], tuple(range(1, 17)))[0]
    if full is None:
        raise Refusal("a cell failed at the fitted values; see the cell failures above", "identify")
    full["half"] = ["fit" if t in fit_cells else "held-out" for t in full["test"]]
    start_full = ev.run([space.values(x0)], tuple(range(1, 17)))[0]
    scores = halves_scored(full, table1, table2, fit_cells, held)
    fitted, bounds_hit, near_bounds = fitted_record(space, best_vals, space.values(x0))
    improved = j_best < j_start
    rigs_ok, rig_rows = (_rigs(fixed, space, best_vals, float(cfg.rig_tolerance), cfg.rigs) if cfg.write
                         else (None, []))
    metrics = {"fit_half": list(fit_cells), "held_out_half": list(held), "objective_start": j_start,
               "objective": j_best, "improved": improved, "evaluations": len(evals), "parameters": fitted,
               "bounds_hit": bounds_hit, "near_bounds": near_bounds, "scores": scores,
               "scores_start": halves_scored(start_full, table1, table2, fit_cells, held),
               "rigs_pass": rigs_ok, "rigs": rig_rows, "written": False}
    write = bool(cfg.write) and improved and rigs_ok
    with atomic_output(out) as tmp:
        evals.to_csv(tmp / "evaluations.csv", index=False, float_format="%.6g")
        full.to_csv(tmp / "table.csv", index=False, float_format="%.6g")
        _figure(full, table1, tmp / "fit.png")
        if write:
            metrics["written"] = True
            _write_yaml(space, best_vals, metrics, cfg.fit, Path(cfg.write_to))
        (tmp / "details.json").write_text(json.dumps(metrics, indent=1))
        (tmp / "metrics.json").write_text(json.dumps(headline(metrics), indent=1))
    shutil.rmtree(ev.work, ignore_errors=True)
    print(f"identify: J {j_start:.3f} -> {j_best:.3f} after {len(evals)} evaluations; bounds hit: "
          f"{', '.join(bounds_hit) or 'none'}; within {NEAR_BOUND * 100:.0f} % of a bound: {', '.join(near_bounds) or 'none'}")
    for half in ("fit", "held_out"):
        print(f"  {half:8s} " + summary_line(scores[half]))
    if cfg.write and not write:
        why = "the objective did not improve" if not improved else "a component rig left its tolerance"
        print(f"identify: {cfg.write_to} left as it was: {why}", file=sys.stderr)
    elif write:
        print(f"identify: fitted values written to {cfg.write_to}")
    runlog.write("identify", out, seconds=round(time.time() - t0, 1))  # not in the outputs: dvc.yaml
    print(f"-> {out / 'metrics.json'} ({time.time() - t0:.0f} s)")


def headline(m: dict) -> dict:
    """The few numbers an experiment is compared by (dvc metrics / exp show); the rest is in details.json."""
    out = {"objective": m["objective"], "objective_start": m["objective_start"], "evaluations": m["evaluations"],
           "bounds_hit": len(m["bounds_hit"]), "near_bounds": len(m["near_bounds"]), "written": m["written"]}
    for half in ("fit", "held_out"):
        s = m["scores"][half]
        out[f"{half}_signs"] = s["main_effect_signs_agree"]
        out[f"{half}_spearman_min"] = min(s["spearman"].values())
    out.update({f"value_{k}": v["value"] for k, v in m["parameters"].items()})
    return out


def _rigs(fixed, space, vals, tol, settings) -> tuple[bool, list]:
    """The component rigs of both seatback models at the fitted values, against their configured curves; the
    rigs as the validate_sled stage runs them, with `settings` (max_load, speed, dt) in place of its own."""
    from hydra import compose

    from models import rigs
    from models.scene import Scene
    from models.schema import validate
    from models.seat_parts import Model

    vc = compose("validate_sled")
    rc = OmegaConf.merge(vc.rigs, {k: v for k, v in settings.items() if v is not None})
    rows = []
    for model in Model:  # every seatback model (models/seat_parts.py)
        cfg = compose("config", overrides=fixed + ["identified=none", f"seatback={model}"] + space.overrides(vals))
        validate(cfg)
        scene = Scene(cfg)
        r, _ = rigs.components(scene, rc)
        rows += r
    return all(r["rel_error"] <= tol for r in rows), rows


def _figure(full: pd.DataFrame, table1: pd.DataFrame, path: Path) -> None:
    plt = pyplot()

    ref = table1.set_index("test")
    fig, axes = plt.subplots(1, len(CRITERIA), figsize=(15, 3.4))
    for ax, c in zip(axes, CRITERIA):
        for half, mk in (("fit", "o"), ("held-out", "s")):
            d = full[full["half"] == half]
            ax.scatter(ref.loc[d["test"], c], d[c], marker=mk, label=half, alpha=0.8)
        lim = [0, max(full[c].max(), ref[c].max()) * 1.1]
        ax.plot(lim, lim, "k:", lw=0.8)
        ax.set_title(c)
        ax.set_xlabel("study")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("model")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _write_yaml(space: Space, vals, metrics: dict, half: str, target: Path) -> None:
    """The identified config (conf/identified/study.yaml by default): the fitted values at their keys, the
    record in its header."""
    def commit():
        try:
            return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                  text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return "unknown"

    sc = metrics["scores"]
    lines = ["# @package _global_",
             "# GENERATED by `python -m pipeline.identify write=true` (pipeline/identify.py): inputs the study does",
             f"# not publish, fitted on the {half} half of its matrix (tests "
             + ", ".join(map(str, metrics["fit_half"])) + "), the other half predicted unseen.",
             "# Every run composes this file (config group `identified`); `identified=none` runs without it.",
             "# identification record (not read by the model):",
             f"#   date: {datetime.date.today().isoformat()}",
             f"#   commit: {commit()}",
             f"#   objective: {metrics['objective']:.4f}",
             f"#   objective_start: {metrics['objective_start']:.4f}",
             f"#   evaluations: {metrics['evaluations']}",
             f"#   bounds_hit: {', '.join(metrics['bounds_hit']) or 'none'}",
             f"#   near_bounds: {', '.join(metrics['near_bounds']) or 'none'}",
             f"#   held_out_signs: {sc['held_out']['main_effect_signs_agree']}/{sc['held_out']['main_effects']}",
             f"#   fit_signs: {sc['fit']['main_effect_signs_agree']}/{sc['fit']['main_effects']}"]
    tree: dict = {}
    for name, keys, v, u in zip(space.names, space.keys, vals, space.units):
        for k in keys:
            node = tree
            parts = k.split(".")
            for p in parts[:-1]:
                node = node.setdefault(p, {})
            node[parts[-1]] = (float(f"{v:.6g}"), f"IDENTIFIED ({name}, {u}) in [{space.lo[space.names.index(name)]:g}, "
                                                  f"{space.hi[space.names.index(name)]:g}]")

    def emit(node, indent):
        for k, v in node.items():
            if isinstance(v, dict):
                lines.append(" " * indent + f"{k}:")
                emit(v, indent + 2)
            else:
                lines.append(" " * indent + f"{k}: {v[0]!r}   # {v[1]}")

    emit(tree, 0)
    target = target if target.is_absolute() else ROOT / target
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text("\n".join(lines) + "\n")
    target.with_suffix(".json").write_text(json.dumps(metrics, indent=1))  # the record in full, for the report


if __name__ == "__main__":
    main()
