"""The summary's answer to the engineer (the first pages, pipeline/sections/summary.py): the design levers ranked by
effect and by how robust their sign is over the unpublished inputs, each conclusion's state as the analysis judges
it, how sure the model is (the identification's held-out half beside its fitted half, the magnitude bias), the
design implications tied to their evidence, and the limits. Every number is read from the stage outputs; a part
whose input is absent says so in one line."""
from __future__ import annotations

import numpy as np
import pandas as pd

from models.indicators import STUDY_KEYS as CRITERIA
from pipeline.document import glossary
from pipeline.document.model import Col, Table, fmt
from pipeline.sections import motion, optimum_compare
from pipeline.sections.common import CRIT, CRIT_SHORT, FACTOR_SHORT, joined, shown
from pipeline.sections.context import Context, NotRun
from pipeline.sections.joint_mechanism import UPPER_WHERE, joint_pairs, reach_effects
from pipeline.sections.neck import mertz_sentence
from pipeline.sections.trends import trend_effects
from pipeline.study.design import FACTORS
from pipeline.study.score import CONCLUSIONS, main_effect

# what each design lever is, in a seat engineer's words: (the lever, its low level's design, its high level's)
LEVERS = {"k_joint": ("recliner yield", "a recliner that yields early (soft)", "a recliner that holds (stiff)"),
          "d_x": ("head-to-headrest distance", "the headrest close to the head (near)",
                  "the headrest farther back (far)"),
          "k_lower": ("lower seatback frame", "a soft lower seatback frame", "a stiff lower seatback frame"),
          "k_upper": ("upper seatback frame", "a soft upper seatback frame", "a stiff upper seatback frame")}
SHOWN = ("head_angle", "my_inf", "my_sup")   # the criteria the lever table shows (the study's conclusions' own)
MERTZ = ("validate_neck.yaml", "mertz.corridor")  # the assumption of the reconstructed corridor (file, key)
BIAS = 0.15                                  # a mean ratio further than this from 1 is called a bias


def lever_rows(ctx: Context) -> list[dict]:
    """Per factor: its main effects, their size relative to each criterion's mean over the cells (averaged over
    the five criteria), the signs shared with the study, and how robust its signs are over the trends' points;
    largest effect first."""
    t = ctx.matrix.table
    try:
        d, eff = trend_effects(ctx)
        share = {(r.criterion, r.factor): r.share_model_sign for r in eff.itertuples()}
        robust, points = float(d["robust_share"]), d["points"] - d["failed"]
    except NotRun:
        share, robust, points = {}, None, 0
    rows = []
    for f in FACTORS:
        e = {c: main_effect(t, c, f) for c in CRITERIA}
        s = {c: main_effect(ctx.study[0], c, f) for c in CRITERIA}
        shares = [share[c, f] for c in CRITERIA if (c, f) in share]
        rows.append({"factor": f, "effects": e, "study": s,
                     "size": float(np.mean([abs(e[c]) / abs(t[c].mean()) for c in CRITERIA])),
                     "as_study": (sum(int(np.sign(e[c]) == np.sign(s[c])) for c in CRITERIA), len(CRITERIA)),
                     "robust": (sum(int(x >= robust) for x in shares), len(shares)) if shares else None,
                     "least_share": min(shares) if shares else None, "robust_share": robust, "points": points})
    return sorted(rows, key=lambda r: -r["size"])


def levers_table(ctx: Context, rows: list[dict]) -> Table:
    data = []
    for i, r in enumerate(rows, 1):
        lo, hi = FACTORS[r["factor"]]
        row = {"rank": i, "lever": f"{FACTOR_SHORT[r['factor']]}: {lo} → {hi}, {LEVERS[r['factor']][0]}",
               "size": r["size"], "as_study": r["as_study"], "robust": r["robust"] or "not run",
               "least": r["least_share"]}
        row.update({c: fmt(r["effects"][c], CRIT[c][2], True)[0] for c in SHOWN})
        data.append(row)
    r0 = rows[0]
    over = (f"at {r0['robust_share']:.0%} or more of the {r0['points']} points of the unpublished inputs' ranges"
            if r0["robust"] else "over the unpublished inputs (not run)")
    cols = {"rank": Col("#", "int", width=2), "lever": Col("Design lever", width=30)}
    cols.update({c: Col(f"{CRIT_SHORT[c]} ({CRIT[c][1]})", width=6, align="right") for c in SHOWN})
    cols.update({"size": Col("Size (% of the mean)", "pct", width=7), "as_study": Col("Signs as the study", "count",
                                                                                        width=7),
                 "robust": Col("Signs that hold", "count", width=7), "least": Col("Least share (%)", "pct", width=7)})
    return Table("levers", "The design levers, largest first: size, the mean over the five criteria of the main effect "
                 "relative to the criterion's mean; signs, of the five, as the study's and keeping this model's "
                 f"{over} (least: the lowest share of the five).",
                 pd.DataFrame(data), cols)


def conclusion_state(ctx: Context, i: int, c: dict) -> str:
    """A conclusion's state as the analysis judges it: reproduced; unresolved (not reproduced with the headrest
    in reach, but with the study's signs once the headrest is out of the head's reach: the mechanism is found,
    not settled); or not reproduced."""
    if c["verdict"]:
        return "reproduced"
    if i == 2 and c["verdict"] is not None:
        try:
            tab, _ = reach_effects(ctx)
        except NotRun:
            return "not reproduced"
        r = {x.criterion: x for x in tab.itertuples() if x.where == UPPER_WHERE[2][1]}
        if all(np.sign(r[k].out_of_reach) == np.sign(r[k].study) for k in c["criteria"]):
            return "unresolved"
    return "not reproduced" if c["verdict"] is not None else "not judged"


def how_sure(ctx: Context) -> list[str]:
    """The identification's record: the held-out half's scores beside the fitted half's, and the magnitude bias
    in one sentence (empty when the identification did not run)."""
    try:
        d = ctx.json("identify", "study.json")
    except NotRun:
        return ["How sure: the identification did not run, so no half of the study's matrix was predicted unseen."]
    fit, held = d["scores"]["fit"], d["scores"]["held_out"]
    rho = joined(f"{CRIT_SHORT[c]} {held['spearman'][c]:.2f} ({fit['spearman'][c]:.2f})" for c in CRITERIA)
    first = (f"Eight inputs the study does not publish were identified on half of its matrix (tests "
             f"{', '.join(map(str, fit['cells']))}; {{sec:identify}}); on the other half, which the fit never saw, "
             f"{held['main_effect_signs_agree']} of the {held['main_effects']} main-effect signs are the study's "
             f"({fit['main_effect_signs_agree']} on the fitted half), and the rank correlations with the study's "
             f"cells are {rho} (fitted half in brackets).")
    ratio = held["mean_ratio"]
    high = [c for c in CRITERIA if ratio[c] > 1 + BIAS]
    low = [c for c in CRITERIA if ratio[c] < 1 - BIAS]
    parts = []
    if high:
        parts.append(f"{joined(CRIT_SHORT[c] for c in high)} about {np.mean([ratio[c] for c in high]):.1f} times "
                     f"the study's")
    if low:
        parts.append(f"{joined(CRIT_SHORT[c] for c in low)} about {np.mean([ratio[c] for c in low]):.1f} times")
    bias = (f"Magnitudes are biased: on the held-out half the model's mean {'; its '.join(parts)}, so read its "
            "effects for their sign and order, not as the study's values." if parts else
            f"The model's means are within {BIAS:.0%} of the study's on the held-out half.")
    return [first, bias]


def _effects_words(r: dict) -> str:
    return ", ".join(f"{CRIT_SHORT[c]} by {fmt(r['effects'][c], CRIT[c][2], True)[0]} {CRIT[c][1]}" for c in SHOWN)


def implications(ctx: Context, rows: list[dict], states: list[str]) -> list[str]:
    """Plain sentences a seat engineer can act on, one per lever (largest first), each tied to its evidence."""
    out = []
    by_factor = {c["factor"]: (c, s) for c, s in zip(CONCLUSIONS[:3], states[:3])}
    figs = motion.drawn(ctx)
    seen = ", {fig:side_view}, {fig:histories}" if {"side_view", "histories"} <= figs else ""
    both = {f: ", {fig:dx_kupper}" for f in ("d_x", "k_upper") if "dx_kupper" in figs}  # the two levers together
    for r in rows:
        f = r["factor"]
        name, low, high = LEVERS[f]
        lo, hi = FACTORS[f]
        ups = sum(int(r["effects"][c] > 0) for c in CRITERIA)
        better, worse = (low, high) if ups > len(CRITERIA) / 2 else (high, low)
        robust = r["robust"] is not None and r["robust"][0] == r["robust"][1]
        held = (f"at {r['robust_share']:.0%} or more of the {r['points']} points of the unpublished inputs"
                if robust else
                f"{r['robust'][0] or 'none'} of its {r['robust'][1]} signs hold at {r['robust_share']:.0%} of the "
                f"points of the unpublished inputs (the least at {r['least_share']:.0%})" if r["robust"] else
                "its robustness over the unpublished inputs was not run")
        state = by_factor.get(f, (None, None))[1]
        if state == "unresolved":
            out.append(f"Do not choose the {name} from this model yet: with the headrest in reach the stiff joint "
                       f"changes {_effects_words(r)}, against the study; with the headrest out of the head's reach "
                       f"it has the study's signs. {_mechanism(ctx)} The mechanism is found, its size in a real seat "
                       f"is not ({{sec:joint_mechanism}}{seen}).")
        elif r["as_study"][0] == r["as_study"][1] and (robust or r["robust"] is None):
            out.append(f"Prefer {better} to {worse}: {lo} → {hi} changes {_effects_words(r)}, with the study's signs"
                       + (f" and this model's {held}" if robust else f"; {held}")
                       + f" ({{tab:levers}}, {{fig:headline}}{both.get(f, '')}).")
        else:
            out.append(f"The {name} is a weak or uncertain lever here: {lo} → {hi} changes "
                       f"{_effects_words(r)}; {r['as_study'][0]} of {r['as_study'][1]} signs are the study's and "
                       f"{held} ({{tab:levers}}{', {sec:trends}' if r['robust'] else ''}{both.get(f, '')}).")
    out += _rating_optimum(ctx)
    return out


def _mechanism(ctx: Context) -> str:
    """The mechanism found so far, from the cells' time histories (joint_mechanism): how far the soft joint's
    seatback carries the headrest away against the stiff one's."""
    try:
        _, _, pairs = joint_pairs(ctx)
    except NotRun:
        return "The cells' time histories that would show why are not available."
    p = pairs[0]
    s_, k_ = p["soft"], p["stiff"]
    return (f"In tests {s_['test']} and {k_['test']} (stiff upper, soft lower seatback, headrest {p['d_x']}) the "
            f"yielding joint lets the seatback carry the headrest {s_['travel'] * 100:.1f} cm rearward by the peak "
            f"extension against {k_['travel'] * 100:.1f} cm, so the headrest gives way instead of stopping the head.")


def _rating_optimum(ctx: Context) -> list[str]:
    """The rating's optimum (pipeline.sensitivity), when it presses on the bounds: a rating of today's criteria is
    not the study's indicators, and the two can want different seats."""
    try:
        m = ctx.json("sensitivity", "details.json")
    except NotRun:
        return []
    o, b = m.get("optimum"), m.get("bounds") or {}
    if not o or not b:
        return []
    pressed = [k for k, v in o["values"].items() if k in b and k not in (o.get("held") or {})
               and (v - b[k][0]) / (b[k][1] - b[k][0]) >= 0.9]
    if not pressed:
        return []
    words = joined(f"{glossary.parameter(k)} at {shown(o['values'][k], b[k][2])} of at most "
                   f"{shown(b[k][1], b[k][2])}" for k in pressed)
    f = optimum_compare.facts_of(ctx, m)  # the details.json read above, not a second read
    if f is None or not f["swaps"]:
        return [f"The rating of today's criteria wants another seat: its optimum on the response surface puts the "
                f"{words} ({{sec:sensitivity}}). The rating's criteria are not the study's indicators; which "
                "criterion wants this was not run (the sensitivity stage's comparison), so choose between the two "
                "with that in mind."]
    return optimum_compare.sentence(ctx, f, short=True)


def limits(ctx: Context, states: list[str]) -> list[str]:
    """Every limit of this model and this report, with its numbers where the stage outputs give them."""
    cfg = ctx.cfg
    out = ["A planar (sagittal) model: the occupant, seat and headrest move in one plane; no lateral or twisting "
           "motion, no offset impact.",
           "The occupant's torso is a Hybrid III 50th male's (its masses and its stiff spine), not a human's; the "
           f"neck is the {ctx.neck} variant ({{sec:model}}).",
           "No physical test data: the study's test curves are not available here; the rigs verify the parts "
           "against their own input curves and the sled runs compare two seatback models ({sec:sled}).",
           f"One pulse: {cfg.pulse.delta_v_kmh:g} km/h, a {str(cfg.pulse.kind).replace('_', '-')} of "
           f"{float(cfg.pulse.duration) * 1000:.0f} ms; the matrix's conclusions are for that pulse alone."]
    out += _mertz_limit(ctx)
    if "unresolved" in states:
        out.append("The recliner's mechanism is open: the model reverses the study's sign of the recliner yield "
                   "with the headrest in reach, and the reversal rests on how far the seatback carries the headrest "
                   "away ({sec:joint_mechanism}); the study does not say why its stiffer joint raises the loads. "
                   "The two explanations left were tested and neither turns the sign: the study's upper seatback "
                   "stiffness read as that of each of four springs fits the unpublished inputs and predicts the "
                   "unseen half worse, and the head's geometry lies within published data, the wrong effect "
                   "arising after the head meets the headrest {cite:recliner_record}.")
    out.append("The sign conventions of the neck loads (SAE J211 {cite:j211}) and of the criteria follow secondary "
               "descriptions of the standards, not verified against the primary texts.")
    return out


def _mertz_limit(ctx: Context) -> list[str]:
    """The Mertz corridor is reconstructed, and how the matrix's neck fares against it (its margins)."""
    a = next((a for a in ctx.assumptions if (a.file, a.key) == MERTZ), None)
    text = a.summary.rstrip(".") if a else "The Mertz corridor is an approximate reconstruction"
    try:
        said = mertz_sentence(ctx.csv("neck", "table.csv"), ctx.neck)
    except NotRun:
        said = ""
    return [text + (f"; the {ctx.neck} neck {said} ({{sec:neck}})." if said else ".")]
