"""Seatback component rigs and sled validation as a Hydra app: `python -m pipeline.validate_sled`.

The study validated its two seatback models against quasi-static component tests and sled tests without tuning:
component values came from the component curves. Its test curves are not in this repository, so this stage
checks what can be checked and compares what cannot:

- component rigs (models/rigs.py) for each seatback model: the simulated load-deflection (moment-rotation) of
  the upper and lower seatback, the recliner, the headrest support and foam against the configured curve, with
  the error (components.csv, components.png);
- sled runs at each severity for both models (the RID3 neck; the study's matrix used the RID-based neck): time
  histories of the channels the study compares (head and T1 accelerations, head-to-torso angle, neck loads,
  seatback rotation, contact forces) overlaid (sled_<v>kmh.png), and the differences in peak and timing between
  the models, and the ISO/TS 18571 rating of the second model's channel against the first's
  (sled_comparison.csv; a model-to-model comparison: the first model takes the test's place);
- metrics.json for the DVC stage.
Outputs are written to a temporary directory and moved into output_dir once all exist.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
from hydra import compose
from omegaconf import DictConfig

import models.schema  # noqa: F401
from models import rigs
from models.errors import InstabilityError
from models.filters import column
from models.scene import Scene
from pipeline.frame.app import pyplot, stage
from pipeline.frame.checks import check_sim
from pipeline.frame.messages import Refusal
from pipeline.frame.output import atomic_output

FILTERED = {"oc_my", "oc_fx", "c7t1_my", "c7t1_fx"}  # compared on their filtered channels (models.filters)
CHANNELS = [  # (channel, label, how its peak is read)
    ("head_ax", "head x acceleration (m/s^2)", "max"),
    ("t1_ax", "T1 x acceleration (m/s^2)", "max"),
    ("head_torso_angle", "head-to-torso extension (deg)", "max"),
    ("oc_my", "My occipital condyle (N m)", "min"),
    ("oc_fx", "Fx occipital condyle (N)", "max"),
    ("c7t1_my", "My C7/T1 (N m)", "min"),
    ("c7t1_fx", "Fx C7/T1 (N)", "max"),
    ("recliner_rot", "seatback rotation (deg)", "max"),
    ("f_thorax_upper_plane", "thorax / upper plane (N)", "max"),
    ("f_pelvis_lower_plane", "pelvis / lower plane (N)", "max"),
    ("f_thorax_total", "thorax on the upper seatback, plane + cross member (N)", "max"),
    ("f_pelvis_total", "pelvis on the lower seatback, plane + beam (N)", "max"),
    ("f_head_headrest", "head / headrest (N)", "max"),
]


def with_totals(df: pd.DataFrame) -> pd.DataFrame:
    """Per-part seatback loads: the advanced model splits them between plane and beam."""
    df = df.copy()
    for who in ("thorax", "pelvis"):
        df[f"f_{who}_total"] = df[[c for c in df.columns if c.startswith(f"f_{who}_")]].sum(axis=1)
    return df


def _components_figure(all_curves, path):
    plt = pyplot()
    names = sorted({n for c in all_curves.values() for n in c})
    fig, ax = plt.subplots(1, len(names), figsize=(4.2 * len(names), 4))
    for a, name in zip(np.atleast_1d(ax), names):
        for model, curves in all_curves.items():
            if name not in curves:
                continue
            df, x, y, xu, yu = curves[name]
            up, down = df[df["phase"] == "load"], df[df["phase"] == "unload"]
            line, = a.plot(up[x], up[y], label=f"{model}: simulated, loading")
            a.plot(down[x], down[y], color=line.get_color(), alpha=0.45, lw=0.8, label=f"{model}: unloading")
            a.plot(up[x], up["expected"], "k--", lw=0.8, label=f"{model}: configured loading law")
            a.set_xlabel(f"{x} ({xu})")
            a.set_ylabel(f"{y} ({yu})")
        a.set_title(name.replace("_", " "))
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    _components_print(all_curves, path.with_suffix(""))


def _components_print(all_curves, stem: Path) -> None:
    """The rigs drawn for print (SVG and PDF, text as text, at most four panels): the rigs that share their axes
    (load against deflection ...) in one panel, a colour a part, solid the global model and dashed the advanced;
    the loading phase in full colour over the configured loading law (dotted black, which the table's errors
    compare it with), the unloading phase lighter (it follows the part's hysteresis, not the loading law);
    deflections in mm, rotations in deg."""
    from pipeline.document import study_figures as sf

    plt = pyplot()
    groups: dict = {}
    for model, curves in all_curves.items():
        for name, (df, x, y, xu, yu) in sorted(curves.items()):
            groups.setdefault((x, y, xu, yu), {}).setdefault(name, []).append((model, df))
    if len(groups) > sf.MAX_PANELS:
        raise ValueError(f"{len(groups)} kinds of rig: a printed figure has at most {sf.MAX_PANELS} panels")
    scale = {"m": (1e3, "mm"), "rad": (180 / np.pi, "deg")}
    colours = ("tab:blue", "tab:orange", "tab:green", "tab:purple")
    with plt.rc_context(sf.STYLE):
        fig, axs = plt.subplots(1, len(groups), figsize=(sf.WIDTH_IN, 2.4), squeeze=False)
        for a, ((x, y, xu, yu), parts) in zip(axs[0], groups.items()):
            fx, ux = scale.get(xu, (1.0, xu))
            fy, uy = scale.get(yu, (1.0, yu))
            for c, (name, runs) in zip(colours, parts.items()):
                for k, (model, df) in enumerate(runs):
                    up, down = df[df["phase"] == "load"], df[df["phase"] == "unload"]
                    a.plot(up[x] * fx, up[y] * fy, color=c, ls=("-", "--")[k % 2], lw=1.0,
                           label=name.replace("_", " ") if k == 0 else None)
                    a.plot(down[x] * fx, down[y] * fy, color=c, ls=("-", "--")[k % 2], lw=0.6, alpha=0.45)
                    a.plot(up[x] * fx, up["expected"] * fy, "k:", lw=0.8)  # the configured loading law
            a.set_xlabel(f"{x.removesuffix('_' + xu).replace('_', ' ')} ({ux})")  # rotation_deg: "rotation (deg)"
            a.set_ylabel(f"{y.removesuffix('_' + yu).replace('_', ' ')} ({uy})")
            a.grid(alpha=0.3, lw=0.5)
            a.legend(frameon=False, fontsize=7)
        fig.subplots_adjust(left=0.08, right=0.99, bottom=0.2, top=0.95, wspace=0.45)
    sf.save(fig, stem)


# the channels the printed sled figure shows (at most four panels): the study's indicators' channels and the seatback
PRINT_CHANNELS = ("head_torso_angle", "oc_my", "c7t1_my", "recliner_rot")


def _sled_print(results, severity, stem: Path) -> None:
    """The sled runs drawn for print: PRINT_CHANNELS against time, a line a seatback model."""
    from pipeline.document import glossary
    from pipeline.document import study_figures as sf

    plt = pyplot()
    label = {ch: lb for ch, lb, _ in CHANNELS}
    with plt.rc_context(sf.STYLE):
        fig, axs = plt.subplots(1, len(PRINT_CHANNELS), figsize=(sf.WIDTH_IN, 2.2), squeeze=False)
        for a, ch in zip(axs[0], PRINT_CHANNELS):
            for model, df in results.items():
                if ch in df:
                    col = column(df, ch) if ch in FILTERED else ch
                    a.plot(df["t"] * 1000, df[col], label=glossary.seatback(model))
            a.set_title("\n".join(_wrap(label[ch], 20)), pad=3)
            a.grid(alpha=0.3, lw=0.5)
        fig.supxlabel("time from pulse start (ms)", y=0.1, fontsize=8)
        h, lb = axs[0, 0].get_legend_handles_labels()
        fig.legend(h, lb, loc="lower center", ncol=len(lb), frameon=False, borderaxespad=0.1)
        fig.subplots_adjust(left=0.07, right=0.99, bottom=0.3, top=0.84, wspace=0.45)
    sf.save(fig, stem)


def _wrap(text: str, width: int) -> list[str]:
    import textwrap

    return textwrap.wrap(text, width)


def _peak(df, ch, how):
    s = df[ch]
    i = s.idxmax() if how == "max" else s.idxmin()
    return float(s[i]), float(df["t"][i])


def iso_rating(results, col, ref: str, cmp: str) -> dict:
    """ISO/TS 18571 rating of model `cmp`'s channel against model `ref`'s (a model-to-model comparison, not a
    validation: `ref`, the first of `models`, takes the place of the test), over the interval of evaluation the
    correlation of a test uses (from the pulse start to where `ref` last stands at 3 % of its peak)."""
    from pipeline.study import iso18571

    a, b = results[ref], results[cmp]
    t, y = a["t"].to_numpy(float), a[col].to_numpy(float)
    try:
        r = iso18571.rate(t, y, b["t"].to_numpy(float), b[col].to_numpy(float), *iso18571.window(t, y))
    except iso18571.RatingError:  # a channel that stays zero (no head contact, say): nothing to rate
        return {"iso_rating": float("nan"), "iso_grade": ""}
    return {f"iso_{k}": r[k] for k in (*iso18571.SCORES, "rating")} | {"iso_grade": r["grade"]}


def sled(results, severity, path) -> list:
    plt = pyplot()
    fig, ax = plt.subplots(4, 4, figsize=(18, 14), sharex=True)
    rows = []
    for a, (ch, label, how) in zip(ax.flat, CHANNELS):
        peaks = {}
        for model, df in results.items():
            if ch in df:
                col = column(df, ch) if ch in FILTERED else ch
                a.plot(df["t"] * 1000, df[col], label=model)
                peaks[model] = _peak(df, col, how)
        a.set_title(label, fontsize=9)
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
        if len(peaks) == 2:
            (m0, (p0, t0)), (m1, (p1, t1)) = peaks.items()
            rows.append({"severity_kmh": severity, "channel": col, f"peak_{m0}": p0, f"time_{m0}": t0,
                         f"peak_{m1}": p1, f"time_{m1}": t1, "peak_difference": p1 - p0,
                         "relative_difference": (p1 - p0) / max(abs(p0), 1e-9), "time_difference": t1 - t0,
                         **iso_rating(results, col, m0, m1)})
    for a in ax.flat[len(CHANNELS):]:
        a.axis("off")
    for a in ax[-1]:
        a.set_xlabel("time from pulse start (ms)")
    fig.suptitle(f"Sled validation, {severity:g} km/h: the two seatback models (no tuning)")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    _sled_print(results, severity, path.with_suffix(""))
    return rows


def check(vc, ctx) -> None:
    """The precheck: the models are seatback options, the severities and rig settings in their ranges (the
    stage config's rules, pipeline/frame/configs.py), the fixed overrides compose, and every sled run the stage
    makes composes and validates (with the pulse's warnings)."""
    from pipeline.frame import configs
    from pipeline.frame.checks import check_list, check_n_jobs, check_options, check_overrides

    check_options("models", vc.models, ctx, "seatback")
    check_list("severities_kmh", vc.severities_kmh, "velocity changes in km/h")
    configs.check("validate_sled", vc)
    fixed = check_overrides("fixed", vc.fixed, ctx)
    check_n_jobs(vc.n_jobs)
    for m in vc.models:
        for v in vc.severities_kmh:
            where = f"models {m}, {v:g} km/h, fixed: "
            check_sim(ctx.compose("config", [f"seatback={m}", f"pulse.delta_v_kmh={v}", *fixed], where=where),
                      where=where)


def _rigs(cfg, rig_settings) -> tuple[list, dict]:
    """One seatback model's component rigs (a joblib job)."""
    scene = Scene(cfg)
    try:
        return rigs.components(scene, rig_settings)
    finally:
        scene.close()


@stage("validate_sled", check=check)
def main(vc: DictConfig) -> None:
    from joblib import Parallel, delayed

    from models.schema import validate
    from pipeline.runs.cache import configured_run

    out = Path(vc.output_dir)
    try:
        with atomic_output(out) as tmp:
            comp, all_curves, sled_rows = [], {}, []
            rig_cfgs = [compose("config", overrides=[f"seatback={model}", *vc.fixed]) for model in vc.models]
            for cfg in rig_cfgs:
                validate(cfg)  # the rigs' config (the precheck validated the sled runs')
            runs = [(v, model) for v in vc.severities_kmh for model in vc.models]
            sim_cfgs = [compose("config", overrides=[f"seatback={model}", f"pulse.delta_v_kmh={v}", *vc.fixed])
                        for v, model in runs]
            # the rigs of each model and every sled run, side by side on joblib's workers (n_jobs)
            done = Parallel(n_jobs=int(vc.n_jobs))(
                [delayed(_rigs)(cfg, vc.rigs) for cfg in rig_cfgs] + [delayed(configured_run)(cfg) for cfg in sim_cfgs])
            for model, (rows, curves) in zip(vc.models, done[:len(rig_cfgs)]):
                comp += rows
                all_curves[model] = curves
            sled_runs = dict(zip(runs, done[len(rig_cfgs):]))
            pd.DataFrame(comp).to_csv(tmp / "components.csv", index=False)
            _components_figure(all_curves, tmp / "components.png")
            # metrics.json: the headline numbers (the largest relative rig error of each model, each model's head
            # extension per severity); the detail is in components.csv and sled_comparison.csv
            metrics = {"rig_error": {m: max(r["rel_error"] for r in comp if r["model"] == m) for m in vc.models},
                       "head_angle": {}}
            for v in vc.severities_kmh:
                results = {}
                for model in vc.models:
                    payload = sled_runs[(v, model)]
                    results[model] = with_totals(payload["channels"])
                    metrics["head_angle"][f"{model}_{v:g}kmh"] = payload["indicators"]["head_angle"]
                sled_rows += sled(results, v, tmp / f"sled_{v:g}kmh.png")
            table = pd.DataFrame(sled_rows)
            table.to_csv(tmp / "sled_comparison.csv", index=False)
            metrics["iso_rating"] = {f"{v:g}kmh": float(table[table["severity_kmh"] == v]["iso_rating"].mean())
                                     for v in vc.severities_kmh}  # mean over the channels, NaN left out
            (tmp / "metrics.json").write_text(json.dumps(metrics, indent=1))
    except InstabilityError as e:
        raise Refusal(str(e), "simulation") from None
    except OSError as e:
        raise Refusal(f"cannot write {e.filename or out}: {e.strerror or e}", "output") from None
    print(pd.DataFrame(comp).to_string(index=False))
    print(f"-> {out}")


if __name__ == "__main__":
    main()
