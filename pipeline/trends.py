"""How far the design trends depend on the inputs the study does not publish, as a Hydra app:
`python -m pipeline.trends [points=N] [seed=S]` (conf/trends.yaml).

The matrix runs the model at one choice of every unpublished input (the YAML's values, some identified on half
the study's matrix). Whether a design trend it shows, the sign of a main effect, belongs to the model's
mechanisms or to that one choice is what this stage measures: a Latin hypercube (SALib.sample.latin) over the
unpublished inputs, each within the bounds a physical argument gives it (the identification's parameters of
conf/identify.yaml and the `more` of conf/trends.yaml), and at every point the study's sixteen cells, run
through the matrix's result cache and launcher (pipeline.study.evaluators.Evaluator, one sweep for every point). Nothing
is fitted: the study's Table 1 is only compared with.

For each of the twenty main effects (mean at the high level minus mean at the low level, as the study's Figure
16): its 5th, 50th and 95th percentile over the points, the share of points at which it has the study's sign
and the share at which it has the model's (the matrix stage's table at the configured values), whether that
sign is robust (at least `robust` of the points), and the input that decides it most: the largest Spearman
rank correlation between an input and the effect over the points, with its p-value (scipy.stats.spearmanr).

Outputs in output_dir: samples.csv (every point: its inputs, `failed`, and its twenty effects as
criterion:factor), effects.csv (one row per effect), drivers.csv (every input's rank correlation with every
effect), details.json (the inputs and their bounds, the points, the failures, every effect's row),
metrics.json (the headline counts), trends.png (every effect's spread against the model's and the study's).
"""
from __future__ import annotations

import json
import shutil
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
from pipeline.frame.checks import check_overrides, check_sim
from pipeline.frame.messages import Refusal
from pipeline.frame.output import atomic_output
from pipeline.runs.sweep import Interrupted, end_interrupted
from pipeline.study import gsa
from pipeline.study.design import FACTORS, REFERENCE, MatrixError, design_of, reference, stated, validate
from pipeline.study.evaluators import Evaluator
from pipeline.study.score import main_effects
from pipeline.study.space import Space, check_parameters



def effect_name(criterion: str, factor: str) -> str:
    return f"{criterion}:{factor}"


def parameters(cfg, compose) -> dict:
    """The inputs varied: the `parameters_from` config's parameters, then `more` (a name in both: more's)."""
    out = {}
    if cfg.parameters_from:
        out.update(OmegaConf.to_container(compose(str(cfg.parameters_from)).parameters))
    out.update(OmegaConf.to_container(cfg.more) if cfg.more else {})
    return out


def sample(space: Space, points: int, seed: int) -> np.ndarray:
    """Latin hypercube points in the unit box (SALib), rounded as the runs' overrides write their values."""
    from SALib.sample import latin

    problem = {"num_vars": len(space.names), "names": list(space.names), "bounds": [[0.0, 1.0]] * len(space.names)}
    return gsa.round6(space.values(latin.sample(problem, int(points), seed=int(seed))))


def effects_of(df: pd.DataFrame | None) -> dict:
    """The twenty main effects of a sixteen-cell table, by criterion:factor (NaN for a point that failed)."""
    keys = [effect_name(c, f) for c in CRITERIA for f in FACTORS]
    if df is None:
        return dict.fromkeys(keys, float("nan"))
    return {effect_name(c, f): v for (c, f), v in main_effects(df).items()}


def analyse(samples: pd.DataFrame, names: list[str], study_eff: dict, model_eff: dict, robust: float):
    """(effects, drivers): per effect its percentiles over the points that ran, the shares of points with the
    study's and with the model's sign, whether the model's sign is robust, and the input with the largest rank
    correlation; per effect and input the Spearman correlation and its p-value."""
    from scipy.stats import spearmanr

    ok = samples[~samples["failed"]]
    rows, drv = [], []
    for c in CRITERIA:
        for f in FACTORS:
            k = effect_name(c, f)
            v = ok[k].to_numpy(float)
            s_st, s_mo = np.sign(study_eff[k]), np.sign(model_eff[k])
            share_st = float(np.mean(np.sign(v) == s_st)) if len(v) and s_st else float("nan")
            share_mo = float(np.mean(np.sign(v) == s_mo)) if len(v) and s_mo else float("nan")
            best = (None, float("nan"), float("nan"))
            for n in names:
                x = ok[n].to_numpy(float)
                if len(v) < 3 or np.ptp(x) == 0 or np.ptp(v) == 0:
                    rho, p = float("nan"), float("nan")
                else:
                    rho, p = (float(a) for a in spearmanr(x, v))
                drv.append({"criterion": c, "factor": f, "parameter": n, "rho": rho, "p": p})
                if np.isfinite(rho) and not abs(rho) <= abs(best[1]):  # (a NaN best: the first finite one)
                    best = (n, rho, p)
            rows.append({"criterion": c, "factor": f, "study": study_eff[k], "model": model_eff[k],
                         "p05": float(np.percentile(v, 5)) if len(v) else float("nan"),
                         "median": float(np.median(v)) if len(v) else float("nan"),
                         "p95": float(np.percentile(v, 95)) if len(v) else float("nan"),
                         "share_study_sign": share_st, "share_model_sign": share_mo,
                         "model_agrees": bool(s_mo == s_st),
                         "robust": bool(np.isfinite(share_mo) and share_mo >= robust),
                         "driver": best[0], "driver_rho": best[1], "driver_p": best[2]})
    return pd.DataFrame(rows), pd.DataFrame(drv)


def headline(eff: pd.DataFrame, points: int, failed: int, robust: float) -> dict:
    """The few numbers an experiment is compared by (dvc metrics / exp show)."""
    r = eff["robust"]
    return {"points": points, "failed": failed, "robust_share": robust, "effects": len(eff),
            "robust_signs": int(r.sum()),
            "robust_and_as_study": int((r & eff["model_agrees"]).sum()),
            "robust_against_study": int((r & ~eff["model_agrees"]).sum()),
            "study_sign_reached_somewhere": int((eff["share_study_sign"] > 0).sum()),
            "study_sign_at_half_or_more": int((eff["share_study_sign"] >= 0.5).sum())}


def _figure(eff: pd.DataFrame, path: Path) -> None:
    """Every main effect over the points, a panel per criterion (the reader's names and units), drawn at the
    report's print width: PNG (the stage's overview, DVC's plot) and SVG and PDF beside it (text as text)."""
    from models.indicators import UNITS
    from pipeline.document import glossary
    from pipeline.document import study_figures as sf

    plt = pyplot()
    factors = list(FACTORS)
    with plt.rc_context(sf.STYLE):
        fig, axes = plt.subplots(1, len(CRITERIA), figsize=(sf.WIDTH_IN, 2.3), sharey=True)
        fig.subplots_adjust(left=0.1, right=0.99, bottom=0.33, top=0.9, wspace=0.18)
        for ax, c in zip(axes, CRITERIA):
            d = eff[eff["criterion"] == c].set_index("factor").loc[factors]
            y = np.arange(len(factors))
            ax.hlines(y, d["p05"], d["p95"], color="0.55", lw=4, alpha=0.6, label="5-95 % of the points")
            ax.plot(d["median"], y, "|", color="k", ms=9, label="median")
            ax.plot(d["model"], y, "o", color="#1f5fa8", ms=3.5, label="model (configured)")
            ax.plot(d["study"], y, "*", color="#c8611d", ms=6, label="study")
            ax.axvline(0.0, color="k", lw=0.6)
            ax.set_title(f"{glossary.indicator(c, 'sentence')} ({UNITS[c]})", pad=3)
            ax.grid(alpha=0.3, axis="x", lw=0.5)
        axes[0].set_yticks(np.arange(len(factors)), [glossary.factor(f) for f in factors])
        axes[0].invert_yaxis()
        fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=4, frameon=False,
                   borderaxespad=0.2)
        fig.text(0.545, 0.12, "main effect: mean at the high level (stiff, far) minus mean at the low level",
                 ha="center")
        fig.savefig(path, dpi=150)
    sf.save(fig, path.with_suffix(""))



# ----------------------------------------------------------------------------- the stage
def check(cfg, ctx) -> None:
    """The precheck: the inputs (keys the matrix's config knows, holding numbers, none of the study's stated
    values; bounds), the sample, the robust share, the model's table and the study's; then the configs at the
    inputs' low and high bounds are composed and built, so a point that cannot run is refused before any. The
    types and the numbers' ranges (points, seed, robust) are the schema's (pipeline/frame/configs.py)."""
    from pipeline.frame import configs

    configs.check("trends", cfg)
    if cfg.parameters_from and str(cfg.parameters_from) not in ("identify",):
        raise Refusal(f"parameters_from = {cfg.parameters_from}: accepted: identify (conf/identify.yaml's "
                      "parameters) or \"\" (only `more`)")
    params = parameters(cfg, lambda name: ctx.compose(name, [], where="parameters_from: "))
    if not params:
        raise Refusal("parameters_from and more: no input to vary; give parameters_from=identify or inputs in more")
    mcfg = ctx.compose(str(cfg.matrix), [], where="matrix: ")
    fixed = (check_overrides("matrix.fixed", mcfg.fixed, ctx) + check_overrides("matrix.extra", mcfg.get("extra") or [],
                                                                                  ctx)
             + check_overrides("extra", cfg.extra, ctx))
    base = ctx.compose("config", fixed + ["identified=none"], where="extra: ")
    check_parameters(params, base, stated(allow=("occupant.",)), "is a design factor the trends are of, or the neck's own (validated "
                     "on its rigs); accepted: seat, headrest, occupant, pulse and K-lower curve inputs")
    space = Space(params)
    for label, v in (("low", space.lo), ("high", space.hi)):
        where = f"parameters at their {label} bounds: "
        check_sim(ctx.compose("config", fixed + ["identified=none"] + space.overrides(v), where=where), where=where,
                  ctx=ctx)
    if not Path(cfg.model_table).is_file():
        raise Refusal(f"model_table = {cfg.model_table}: no such file; run the matrix first (python -m "
                      "pipeline.matrix)", "input")
    try:
        table = validate(pd.read_csv(cfg.model_table, dtype={f: str for f in FACTORS}))
        why = "" if sorted(design_of(table)) == sorted(FACTORS) and len(table) == 16 else \
            f"its factors are {', '.join(design_of(table))}"
    except (MatrixError, pd.errors.ParserError, pd.errors.EmptyDataError, KeyError) as e:
        why = str(e)
    if why:
        raise Refusal(f"model_table = {cfg.model_table}: not the study's sixteen-cell matrix ({why})", "input")
    ref = Path(cfg.reference) if cfg.reference else REFERENCE
    if not (ref / "paper_table1.csv").is_file():
        raise Refusal(f"reference = {ref}: no paper_table1.csv there (the study's Table 1)", "input")


@stage("trends", check=check, open_keys=("more",))
def main(cfg: DictConfig) -> None:
    from hydra import compose

    t0 = time.time()
    out = Path(cfg.output_dir)
    params = parameters(cfg, compose)
    space = Space(params)
    mcfg = compose(cfg.matrix)
    fixed = list(mcfg.fixed) + list(mcfg.get("extra") or []) + list(cfg.extra)
    table1, _ = reference(cfg.reference or None)
    model = pd.read_csv(cfg.model_table, dtype={f: str for f in FACTORS})
    study_eff, model_eff = effects_of(table1), effects_of(model)
    pts = sample(space, int(cfg.points), int(cfg.seed))
    ev = Evaluator(space, fixed, mcfg.launcher, mcfg.n_jobs, out, label="trends")
    print(f"trends: {len(pts)} points x 16 cells over {len(space.names)} inputs", file=sys.stderr, flush=True)
    try:
        tables = ev.run(list(pts), tuple(range(1, 17)), lookup=False)  # 16 x points cells: the workers compose
    except (Interrupted, KeyboardInterrupt):  # during the sweep (its processes are ended) or before it starts
        end_interrupted("trends", out)
    rows = []
    for i, (v, df) in enumerate(zip(pts, tables)):
        rows.append({"point": i, **{n: float(x) for n, x in zip(space.names, v)}, "failed": df is None,
                     **effects_of(df)})
    samples = pd.DataFrame(rows)
    n_failed = int(samples["failed"].sum())
    if n_failed == len(samples):
        raise Refusal("every point failed; see the cell failures above", "trends")
    eff, drv = analyse(samples, space.names, study_eff, model_eff, float(cfg.robust))
    m = headline(eff, len(samples), n_failed, float(cfg.robust))
    details = {"inputs": {n: {"keys": k, "bounds": [float(a), float(b)], "log": bool(lg), "unit": u,
                              "reason": str(params[n].get("reason", ""))}
                          for n, k, a, b, lg, u in zip(space.names, space.keys, space.lo, space.hi, space.log,
                                                       space.units)},
               "sample": {"method": "latin", "points": int(cfg.points), "seed": int(cfg.seed)},
               "model_table": str(cfg.model_table), **m, "effects_table": eff.to_dict("records")}
    with atomic_output(out) as tmp:
        samples.to_csv(tmp / "samples.csv", index=False, float_format="%.6g")
        eff.to_csv(tmp / "effects.csv", index=False, float_format="%.6g")
        drv.to_csv(tmp / "drivers.csv", index=False, float_format="%.6g")
        _figure(eff, tmp / "trends.png")
        (tmp / "details.json").write_text(json.dumps(details, indent=1, default=float))
        (tmp / "metrics.json").write_text(json.dumps(m, indent=1))
    shutil.rmtree(ev.work, ignore_errors=True)
    print(f"trends: {m['robust_signs']} of 20 effect signs robust (at {cfg.robust:.0%} of {len(samples) - n_failed} "
          f"points), {m['robust_and_as_study']} of them the study's; the study's sign reached at some point for "
          f"{m['study_sign_reached_somewhere']}, at half the points or more for {m['study_sign_at_half_or_more']}")
    wall = time.time() - t0  # in the run log, not the tracked outputs (their bytes depend on their inputs only)
    runlog.write("trends", out, seconds=round(wall, 1), points=len(pts), failed=n_failed)
    print(f"-> {out / 'metrics.json'} ({wall:.0f} s)")


if __name__ == "__main__":
    main()
