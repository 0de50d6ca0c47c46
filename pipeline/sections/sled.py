"""Section: the component rigs and the sled runs of the two seatback models."""
from __future__ import annotations

import pandas as pd
from omegaconf import DictConfig, OmegaConf

from pipeline.document import glossary
from pipeline.document.model import Col, Paragraph, Table, fmt, quantity
from pipeline.sections import section
from pipeline.sections.common import CRIT, ROOT, refs_to
from pipeline.sections.context import Context, NotRun


# a channel whose peak is one of the study's criteria goes by that criterion's name (one name an indicator)
SLED_CHANNELS = {"head_ax": ("head x acceleration", "m/s^2"), "t1_ax": ("T1 x acceleration", "m/s^2"),
                 **{ch: (CRIT[c][0], CRIT[c][1]) for ch, c in (("head_torso_angle", "head_angle"), ("oc_my", "my_sup"),
                                                              ("oc_fx", "fx_sup"), ("c7t1_my", "my_inf"),
                                                              ("c7t1_fx", "fx_inf"))},
                 "recliner_rot": ("seatback rotation", "deg"), "f_thorax_upper_plane": ("thorax on the upper plane", "N"),
                 "f_pelvis_lower_plane": ("pelvis on the lower plane", "N"),
                 "f_thorax_total": ("thorax on the upper seatback", "N"),
                 "f_pelvis_total": ("pelvis on the lower seatback", "N"), "f_head_headrest": ("head on the headrest", "N")}


NECK_CHANNELS = ("head_torso_angle", "oc_my", "oc_fx", "c7t1_my", "c7t1_fx")


def _sled_neck() -> str:
    """The neck of the sled validation: conf/validate_sled.yaml's fixed neck, else conf/config.yaml's default."""
    fixed = [str(o) for o in OmegaConf.load(ROOT / "conf" / "validate_sled.yaml").get("fixed") or []]
    for o in fixed:
        if o.startswith("neck="):
            return o.split("=", 1)[1]
    for d in OmegaConf.load(ROOT / "conf" / "config.yaml").defaults:
        if isinstance(d, DictConfig) and "neck" in d:
            return str(d["neck"])
    return "default"


def _iso_words(rows: pd.DataFrame) -> str:
    """The ISO/TS 18571 rating of one seatback model against the other over the rated channels (the sled
    comparison's iso_* columns), "" when the stage did not rate them."""
    if "iso_rating" not in rows or rows["iso_rating"].isna().all():
        return ""
    r = rows["iso_rating"].dropna()
    return (f"; rated against each other by ISO/TS 18571 {{cite:iso18571}}, their {len(r)} channels score "
            f"{r.min():.2f} to {r.max():.2f} (mean {r.mean():.2f}; 1 is identical)")


@section("sled", "Component verification and the two seatback models compared", stage="pipeline.validate_sled",
         about="the seatback, recliner and headrest component rigs against their configured curves, and the "
               "sled runs of the global and the advanced seatback model side by side")
def sled_section(ctx: Context) -> list:
    out = _components(ctx)
    try:
        sc = ctx.csv("sled", "sled_comparison.csv")
    except NotRun:
        return out
    return out + _sled_runs(ctx, sc)


def _components(ctx: Context) -> list:
    """The component rigs against their configured curves: the paragraph, the table and the figure."""
    comp = ctx.csv("sled", "components.csv")
    comp = comp.assign(part=comp["rig"].str.replace("_", " "),
                       peak_txt=[quantity(p, u)[0] + " " + quantity(p, u)[1] for p, u in zip(comp["peak"], comp["unit"])],
                       err_txt=[quantity(e, u)[0] + " " + quantity(e, u)[1]
                                for e, u in zip(comp["max_abs_error"], comp["unit"])])
    worst = comp.loc[comp["rel_error"].idxmax()]
    ctx.status["components"] = (f"Verification ({{sec:sled}}): the {len(comp)} component rigs reproduce their own "
                                f"input curves within {fmt(worst['rel_error'], 'pct')[0]} % (worst: "
                                f"{worst['model']} {worst['part']}); this checks the implementation, not the seat.")
    try:
        comp_fig = [ctx.figure("components", "Component rigs: simulated and configured load-deflection "
                               "(moment-rotation) curves of both seatback models" + (
                                   " (solid: the global model, dashed: the advanced; a colour a part; full colour "
                                   "the loading, which the table compares with the configured loading law, dotted; "
                                   "lighter the unloading, which follows the part's hysteresis)." if _printed(ctx, "components") else "."), "sled",
                               "components")]
    except NotRun:
        comp_fig = []
    refs = "{tab:components}" + (f" and {refs_to(comp_fig)}" if comp_fig else "")
    out = [Paragraph(f"The {len(comp)} component rigs reproduce the curves the model is given to within "
                     f"{fmt(worst['rel_error'], 'pct')[0]} % of the peak ({refs}): the parts do what their laws say. The study's own component and sled test curves are not "
                     "available, so the sled runs compare the two seatback models with each other, not with tests."),
           Table("components", "Component rigs: the simulated load (moment, deflection) against the configured "
                 "curve.", comp, {"part": Col("Rig", width=14), "model": Col("Seatback model", width=10),
                                  "peak_txt": Col("Peak reached", width=10, align="right"),
                                  "err_txt": Col("Largest error", width=10, align="right"),
                                  "rel_error": Col("Error of the peak (%)", "pct", width=10)})]
    return out + comp_fig


def _sled_runs(ctx: Context, sc: pd.DataFrame) -> list:
    """The sled runs of the two seatback models: the comparison's paragraph and table, the runs' figures."""
    sc["base"] = sc["channel"].str.replace(r"_cfc\d+$", "", regex=True)
    sc["cfc"] = sc["channel"].str.extract(r"_cfc(\d+)$")[0]
    rows = []
    for _, r in sc.iterrows():
        label, unit = SLED_CHANNELS.get(r["base"], (r["base"], ""))
        g, u = quantity(r["peak_global"], unit)
        a, _ = quantity(r["peak_advanced"], unit)
        rows.append({"sev": f"{r['severity_kmh']:g} km/h", "channel": label + (f" (CFC {r['cfc']})" if
                                                                              isinstance(r["cfc"], str) else ""),
                     "unit": u, "global": g, "advanced": a, "rel": r["relative_difference"],
                     "dt": r["time_difference"], "iso": r.get("iso_rating", float("nan"))})
    t15 = sc[sc["severity_kmh"] == sc["severity_kmh"].max()]
    neck = t15[t15["base"].isin(NECK_CHANNELS)]
    wn = neck.loc[neck["relative_difference"].abs().idxmax()] if len(neck) else None
    wa = t15.loc[t15["relative_difference"].abs().idxmax()]
    sev = f"{t15['severity_kmh'].iloc[0]:g} km/h"
    neck_txt = (f"in neck loads and head angle by up to {fmt(abs(wn['relative_difference']), 'pct')[0]} % "
                f"({SLED_CHANNELS.get(wn['base'], (wn['base'],))[0]})") if wn is not None else "in their peaks"
    iso = _iso_words(t15)
    ctx.status["sled"] = (f"Model-to-model comparison ({{sec:sled}}; no test curves available): at {sev} the advanced "
                          f"and the global seatback model differ {neck_txt}{iso}.")
    sled_neck = glossary.neck(_sled_neck())
    out = [Paragraph(f"At {sev} the two seatback models differ {neck_txt}; their largest difference is "
                     f"{fmt(abs(wa['relative_difference']), 'pct')[0]} % "
                     f"({SLED_CHANNELS.get(wa['base'], (wa['base'],))[0]}): the advanced model splits each seatback "
                     f"load between the plane and the frame beam ({{tab:sled_compare}}). The sled runs use the "
                     f"{sled_neck}."),
           Table("sled_compare", "Peaks of the sled runs, global and advanced seatback model: the difference is "
                 "advanced minus global, relative to global; the time difference is that of the peaks.",
                 pd.DataFrame(rows), {"channel": Col("Channel", width=24), "unit": Col("Unit", width=4),
                                      "global": Col("Global", width=7, align="right"),
                                      "advanced": Col("Advanced", width=7, align="right"),
                                      "rel": Col("Difference (%)", "pct", signed=True, width=8),
                                      "dt": Col("Time difference (ms)", "ms", signed=True, width=8),
                                      **({"iso": Col("ISO/TS 18571 rating", "2", width=8)}
                                         if "iso_rating" in sc and sc["iso_rating"].notna().any() else {})},
                 group="sev")]
    runs = []
    for v in sorted(sc["severity_kmh"].unique(), reverse=True):
        try:
            runs.append(ctx.figure(f"sled_{v:g}", f"Sled runs at {v:g} km/h, global and advanced seatback model "
                                   f"({sled_neck}): " + ("head-to-torso extension, upper and lower neck moments "
                                   "and seatback rotation against time (the accelerations and contact forces are "
                                   "in the comparison table)." if _printed(ctx, f"sled_{v:g}kmh") else
                                   "accelerations, head-to-torso extension, neck loads, seatback rotation and "
                                   "contact forces against time."), "sled", f"sled_{v:g}kmh"))
        except NotRun:
            pass
    if runs:
        out.append(Paragraph(f"{refs_to(runs)} show{'s' if len(runs) == 1 else ''} the runs' time histories."))
    return out + runs


def _printed(ctx: Context, stem: str) -> bool:
    """Whether the sled stage drew this figure for print (its PDF beside the SVG)."""
    try:
        ctx.path("sled", f"{stem}.pdf")
        return True
    except NotRun:
        return False
