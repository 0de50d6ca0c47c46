"""The rating's optimum beside the study's indicators' optimum (pipeline.sensitivity compare): both optima side by
side, the rating broken down by criterion at each, and the runs that move one parameter (the swaps) read for the
criterion that wants its value; the sentence the summary's implications carry. Every number is read from the
sensitivity stage's details.json and breakdown.csv."""
from __future__ import annotations

import numpy as np
import pandas as pd

from models.indicators import STUDY_KEYS
from models.ratings import load_limits
from pipeline.document import glossary
from pipeline.document.model import Col, Paragraph, Table
from pipeline.sections.common import joined, shown, with_unit
from pipeline.sections.context import Context, NotRun
from pipeline.study.score import main_effect

RUN_NAMES = {"optimum": "Rating optimum", "optimum:indicators": "Indicators' optimum"}


def _value(v: float, unit: str) -> str:
    return with_unit(v, {"m^2/s^2": "m^2/s^2", "1": ""}.get(unit, unit)) if unit not in ("g", "ms") else \
        f"{v:.1f} {unit}" if unit == "g" else f"{v:.0f} ms"


def facts(ctx: Context) -> dict | None:
    """The comparison's numbers (`facts_of`) from the sensitivity stage's details.json; None when the stage did
    not run or ran without a comparison."""
    try:
        m = ctx.json("sensitivity", "details.json")
    except NotRun:
        return None
    return facts_of(ctx, m)


def facts_of(ctx: Context, m: dict) -> dict | None:
    """The comparison's numbers from the stage's details `m` (its details.json, read by the caller): the runs (by
    name), the far-end swap of each swapped parameter (its points lost, the criterion losing most, the capping
    limits it breaks), the parameter's mean Morris effect signs on the study's indicators and its matrix factor's
    signs, the rating's limits of the stage's severity; None when the stage ran without a comparison."""
    c = m.get("compare")
    if not c or not c.get("runs"):
        return None
    runs = {r["run"]: r for r in c["runs"]}
    bd = ctx.csv("sensitivity", "breakdown.csv")
    idx = ctx.csv("sensitivity", "indices.csv")
    swaps = []
    for s in c["swaps"]:
        if s["objective"] != "end":
            continue
        p, run = s["parameter"], runs[s["run"]]
        rows = bd[bd["run"] == s["run"]]
        over = rows[rows["capping_margin"] < 0]
        crit = {x["criterion"]: x for x in s["criteria"]}
        mu = idx[(idx["parameter"] == p) & (idx["index"] == "mu") & idx["output"].isin(STUDY_KEYS)]
        swaps.append({"parameter": p, "value": run[p], "points": run["rating_points"],
                      "indicators": run["indicators"], "driver": s["driver"], "driver_by": s["driver_by"],
                      "lost": runs["optimum"]["rating_points"] - run["rating_points"],
                      "driver_row": crit.get(s["driver"]), "over": over.to_dict(orient="records"),
                      "mu_negative": int((mu["value"] < 0).sum()), "mu_count": len(mu)})
    return {"runs": runs, "bounds": m["bounds"], "swaps": swaps, "means": c["indicator_means"],
            "across": c.get("across") or [], "across_parameter": c.get("across_parameter"),
            "limits": load_limits((m.get("limits") or {}).get("severity", "medium"))}


def across_words(f: dict, s: dict) -> tuple[str, bool] | None:
    """How the swapped parameter's effect on the study's indicators (from the far end of its range to the
    optimum's value, the rest of the optimum held) changes with the across parameter's value, in words, and
    whether it turns there; None without those runs."""
    p = s["parameter"]
    rows = sorted((r for r in f["across"] if r["parameter"] == p), key=lambda r: r["value"])
    a = f.get("across_parameter")
    if len(rows) < 2 or not a or a not in f["bounds"]:
        return None
    ua, up = f["bounds"][a][2], f["bounds"][p][2]
    counts = [(r["value"], sum(int(v < 0) for v in r["change"].values()), len(r["change"])) for r in rows]
    parts = [f"{n} at {shown(v, ua)}" for v, n, _ in counts]
    parts[0] = f"{counts[0][1]} of the {counts[0][2]} indicators with the {glossary.parameter(a)} at " \
        f"{shown(counts[0][0], ua)}"
    turn = next(((counts[k][0], counts[k + 1][0]) for k in range(len(counts) - 1)
                 if (counts[k][1] > counts[k][2] / 2) != (counts[k + 1][1] > counts[k + 1][2] / 2)), None)
    text = (f"At the rating optimum's seat, raising the {glossary.parameter(p)} from {shown(s['value'], up)} to "
            f"{shown(f['runs']['optimum'][p], up)} lowers {joined(parts)}")
    return text + (f": its sign turns between {shown(turn[0], ua)} and {shown(turn[1], ua)}" if turn else
                   ": its sign holds over these values"), turn is not None


def _matrix_signs(ctx: Context, factor: str) -> tuple[int, int] | None:
    """How many of the study's indicators the matrix's factor raises from its low level to its high one."""
    try:
        t = ctx.matrix.table
    except (NotRun, AttributeError):
        return None
    return sum(int(main_effect(t, k, factor) > 0) for k in STUDY_KEYS), len(STUDY_KEYS)


FACTOR_OF = {"upper_frame": "k_upper", "lower_frame_scale": "k_lower", "headrest_distance": "d_x",
             "recliner_yield": "k_joint"}  # the matrix factor a sensitivity parameter varies continuously


def sentence(ctx: Context, f: dict, short: bool = False) -> list[str]:
    """Per swapped parameter: which objective wants what value and which criterion of the rating wants it, read
    off the run with it at the far end of its range, the rest of the rating's optimum held; `short`: the summary's
    form (without the indicators' sums and the parameters held)."""
    out = []
    r0, r1 = f["runs"]["optimum"], f["runs"].get("optimum:indicators")
    lim = f["limits"]
    for s in f["swaps"]:
        p, u = s["parameter"], f["bounds"][s["parameter"]][2]
        name = glossary.parameter(p)
        lo, hi = f["bounds"][p][:2]
        side = {k: "high" if (r[p] - lo) / (hi - lo) > 0.5 else "low" for k, r in (("rating", r0), ("ind", r1 or r0))}
        wants = (f"Both the rating and the study's indicators want the {name} {side['rating']}" if
                 side["rating"] == side["ind"] else f"The rating wants the {name} {side['rating']}, the study's "
                 f"indicators {side['ind']}")
        both = (f"the rating's optimum puts it at {shown(r0[p], u)}"
                + (f", the indicators' optimum{'' if short else ' (the least sum of each indicator over its mean over the runs)'} at "
                   f"{shown(r1[p], u)}" if r1 else ""))
        d = s["driver_row"]
        change = f"({_value(d['value_optimum'], d['unit'])} → {_value(d['value_swap'], d['unit'])})" if d else ""
        why = ("no scored criterion loses points" if s["driver_by"] != "points" or not d else
               f"all of them {glossary.rated(s['driver'], lim)}'s {change}" if abs(-d["points"] - s["lost"]) < 0.005
               else f"{glossary.rated(s['driver'], lim)} loses {-d['points']:.2f} of them {change}")
        caps = (", and " + joined(f"{glossary.rated(o['criterion'], lim)} exceeds its capping{'' if short else ' limit'} "
                                  f"({_value(o['value'], o['unit'])} against {_value(o['capping'], o['unit'])})"
                                  for o in s["over"])
                + ((", which zeroes the rating" if short else ", which sets the rating to zero")
                   if any(o["capped"] for o in s["over"]) else "")) \
            if s["over"] else ""
        ind = "" if short else (f"; the indicators' sum rises from {r0['indicators']:.2f} to "
                                f"{s['indicators']:.2f} ({{tab:sens_compare}})")
        text = (f"{wants}: {both}. Moved to {shown(s['value'], u)}, the rest of the rating's optimum kept, the run "
                f"loses {s['lost']:.2f} of the rating's {r0['rating_points']:.2f} points: {why}{caps}{ind}."
                if not short else
                f"{wants} in the sensitivity's seat: {both}. At {shown(s['value'], u)}, the rest kept, the rating "
                f"loses {s['lost']:.2f} of its {r0['rating_points']:.2f} points: {why}{caps}.")
        signs = _matrix_signs(ctx, FACTOR_OF[p]) if p in FACTOR_OF else None
        if s["mu_count"]:
            turned = signs is not None and (s["mu_negative"] > s["mu_count"] / 2) == (signs[0] > signs[1] / 2)
            text += (f" There raising it lowers {s['mu_negative']} of the {s['mu_count']} indicators on average"
                     if short else f" Over the sensitivity's ranges raising it lowers {s['mu_negative']} of the "
                     f"{s['mu_count']} indicators on average (Morris mean effect)")
            walk = across_words(f, s)
            why = (f"turns with the {glossary.parameter(f['across_parameter'])}" if walk and walk[1] else
                   "depends on the rest of the seat")
            text += ((f", while the matrix's high level raises {signs[0]} of {signs[1]}: the lever's sign {why}"
                      if short else
                      f", while in the matrix's cells the study's high level raises {signs[0]} of {signs[1]}: the "
                      f"lever's sign {why}{_held(f)}, so the matrix's conclusion on it "
                      "holds for the study's seats, not for every seat") if turned else
                     f"; in the matrix's cells the study's high level raises {signs[0]} of {signs[1]}" if signs
                     else "")
            text += " ({sec:sensitivity})." if short else "."
            if walk:
                text += f" {walk[0]}" + (" ({sec:sensitivity})." if short else " (sled runs).")
        out.append(text)
    return out


def _held(f: dict) -> str:
    """The parameters both optima put within a tenth of their range of one bound, in words ("" if none)."""
    r0, r1 = f["runs"]["optimum"], f["runs"].get("optimum:indicators") or f["runs"]["optimum"]
    at = []
    for p, (lo, hi, u) in f["bounds"].items():
        ends = [lo if (r[p] - lo) / (hi - lo) < 0.1 else hi if (hi - r[p]) / (hi - lo) < 0.1 else None
                for r in (r0, r1)]
        if ends[0] is not None and ends[0] == ends[1]:
            at.append(f"the {glossary.parameter(p)} at {shown(r0[p], u)}")
    return f" (both optima put {joined(at)})" if at else ""


def blocks(ctx: Context) -> list:
    """The section's paragraph and table of both optima, criterion by criterion."""
    f = facts(ctx)
    if f is None:
        return []
    bd = ctx.csv("sensitivity", "breakdown.csv")
    lim = f["limits"]
    names = [n for n in RUN_NAMES if n in set(bd["run"])] + [s for s in dict.fromkeys(bd["run"])
                                                              if s not in RUN_NAMES]
    head = {}
    for n in names:
        if n in RUN_NAMES:
            head[n] = RUN_NAMES[n]
        else:
            p = n.split(":")[2]
            v = f["runs"][n][p]
            head[n] = f"{glossary.parameter(p).capitalize()} {shown(v, f['bounds'][p][2])}"
    rows = []
    for c, g in bd.groupby("criterion", sort=False):
        g = g.set_index("run")
        r = g.iloc[0]
        row = {"criterion": glossary.rated(c, lim) + ("" if pd.isna(r["hpl"]) else " (scored)"),
               "capping": _value(r["capping"], r["unit"]) if np.isfinite(r["capping"]) else "–"}
        for k, n in enumerate(names):
            x = g.loc[n]
            row[f"r{k}"] = _value(x["value"], x["unit"]) + ("" if pd.isna(x["points"]) else f" ({x['points']:.2f})") \
                + (" over" if x["capping_margin"] < 0 else "")
        rows.append(row)
    rows.append({"criterion": "Rating points", "capping": "–",
                 **{f"r{k}": f"{f['runs'][n]['rating_points']:.2f}" for k, n in enumerate(names)}})
    rows.append({"criterion": "Indicators' sum", "capping": "–",
                 **{f"r{k}": f"{f['runs'][n]['indicators']:.2f}" for k, n in enumerate(names)}})
    cols = {"criterion": Col("Criterion", width=16), "capping": Col("Capping", width=7, align="right")}
    cols.update({f"r{k}": Col(head[n], width=10, align="right") for k, n in enumerate(names)})
    par = joined(f"{glossary.parameter(p)} {shown(v, f['bounds'][p][2])}" for p, v in f["runs"]["optimum"].items()
                 if p in f["bounds"])
    return [Paragraph("The rating's criteria are not the study's indicators, so the stage optimises both on the same "
                      "surfaces and runs each optimum on the sled: the rating's points, and the sum of each of the "
                      "five indicators over its mean over the runs. It then runs the rating's optimum with one "
                      "parameter moved, to the other optimum's value and to the far end of its range, the rest "
                      f"held ({par}). " + " ".join(sentence(ctx, f))),
            Table("sens_compare", "The rating criterion by criterion at the rating's optimum, at the indicators' "
                  "optimum and with one parameter of the rating's optimum moved (sled runs; points of a scored "
                  "criterion in brackets, 'over': at or above its capping limit; the rating's points before its "
                  "capping).", pd.DataFrame(rows), cols,
                  small=True)]
