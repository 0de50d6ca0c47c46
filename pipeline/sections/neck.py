"""Section: the neck variants against the neck corridors and the study's mini-sled tests."""
from __future__ import annotations

import re

import pandas as pd
from omegaconf import OmegaConf

from pipeline.document import glossary
from pipeline.document.model import Col, Paragraph, Table, fmt
from pipeline.sections import section
from pipeline.sections.common import ROOT, joined, refs_to
from pipeline.sections.context import Context, NotRun


TESTS = {"tarriere": "Tarriere", "pendulum_extension": "Pendulum, extension", "pendulum_flexion": "Pendulum, flexion",
         "minisled": "Mini-sled"}


def test_name(key: str) -> str:
    """The reader's name of a neck rig (the Mertz rigs are named by their severity: mertz_3.2g -> Mertz 3.2 g)."""
    m = re.fullmatch(r"mertz_([\d.]+)g", key)
    return f"Mertz {float(m.group(1)):g} g" if m else TESTS.get(key, key)


def neck_check_groups(checks: pd.DataFrame) -> dict:
    """(passed, run) of one neck variant's checks (rows of the neck stage's table.csv) by what they stand for:
    "biofidelity", the human corridors (Mertz, Tarriere), and "certification", the Hybrid III neck's pendulum
    certification; groups not run are left out."""
    test, ok = checks["test"].astype(str), checks["pass"].astype(str).eq("True")
    out = {}
    for name, rows in (("biofidelity", test.str.startswith("mertz") | test.eq("tarriere")),
                       ("certification", test.str.startswith("pendulum"))):
        if rows.any():
            out[name] = (int(ok[rows].sum()), int(rows.sum()))
    return out


def mertz_checks(table: pd.DataFrame, variant: str) -> dict:
    """One neck variant against the Mertz corridor (rows of the neck stage's table.csv): its moment checks (run,
    failed, the failed ones' margins in N m) and its angle checks (run, their widest bounds in deg)."""
    own = table[(table["variant"] == variant) & table["test"].astype(str).str.startswith("mertz")]
    moment, angle = own[own["unit"] == "N m"], own[own["unit"] == "deg"]
    failed = moment[~moment["pass"].astype(str).eq("True")]
    return {"moment": len(moment), "failed": len(failed), "margins": sorted(failed["margin"].abs()),
            "angle": len(angle), "angle_bounds": (float(angle["lower"].min()), float(angle["upper"].max()))
            if len(angle) else None}


def mertz_sentence(table: pd.DataFrame, variant: str) -> str:
    """How a neck fares against the Mertz corridor, plainly: the moment checks it fails and by how much, and the
    angle checks that can hardly fail ("" when the Mertz rig did not run)."""
    m = mertz_checks(table, variant)
    if not m["moment"]:
        return ""
    text = (f"fails {m['failed']} of its {m['moment']} Mertz moment checks, by {m['margins'][0]:.1f} to "
            f"{m['margins'][-1]:.1f} N m" if m["failed"] else f"meets its {m['moment']} Mertz moment checks")
    if m["angle"]:
        lo, hi = m["angle_bounds"]
        text += (f"; its {m['angle']} Mertz angle checks (the peak extension between {lo:g} and {hi:g} deg) can "
                 "hardly fail")
    return text


# the mini-sled's other seats (conf/validate_neck.yaml minisled.alternatives), in words
ALTERNATIVE_SEATS = {"rigid_seat": "on a rigid seat whose seatback does not turn under the headrest"}


def _rig_figures(ctx: Context) -> list:
    """The rigs' figures of every neck variant against their corridors, with the sentence that cites them."""
    out = []
    vc = OmegaConf.load(ROOT / "conf" / "validate_neck.yaml")  # the rigs' set-up, as the stage ran them
    mz, ta = vc.mertz, vc.tarriere
    figs = [("mertz", "Occipital extension moment against head-to-thorax extension in the Mertz rig at "
                      f"{joined(f'{g:g} g' for g in mz.severities_g)} mean over {mz.pulse_duration * 1000:.0f} ms, every "
                      "neck variant, against the (approximate) Mertz corridor."),
            ("tarriere", f"Head-to-torso extension in the Tarriere rig ({ta.mean_g:g} g mean over "
                         f"{ta.pulse_duration * 1000:.0f} ms), every neck variant, against the volunteers' peaks "
                         f"({min(ta.volunteers_deg):g}-{max(ta.volunteers_deg):g} deg at "
                         f"{ta.time_range_s[0] * 1000:.0f}-{ta.time_range_s[1] * 1000:.0f} ms) and the study's model."),
            ("pendulum", "The Hybrid III pendulum certification (49 CFR 572.33): head rotation and occipital moment "
                         "in extension and flexion, every neck variant, against the corridors.")]
    rig_figs = []
    for stem, cap in figs:
        try:
            rig_figs.append(ctx.figure(f"neck_{stem}", cap, "neck", stem))
        except NotRun:
            pass
    if rig_figs:
        out.append(Paragraph(f"{refs_to(rig_figs)} show the rigs' responses of every neck variant against the "
                             "corridors."))
        out += rig_figs
    return out


def _minisled(ctx: Context, mini: dict) -> list:
    """The study's mini-sled tests: how each neck separates the three headrests, on the assumed seat and on
    the others."""
    out = []
    sep = mini["separation"]
    figs = []
    for stem, cap in (("minisled", "Mini-sled headrest sensitivity (the study's Figure 2): occipital Fx and My, "
                                   "head x acceleration and head extension of both necks, three headrests."),
                      ("minisled_separation", "How strongly each neck separates the three headrests, per "
                                              "measure and on average.")):
        try:
            figs.append(ctx.figure(f"neck_{stem}", cap, "neck", stem))
        except NotRun:
            pass
    refs = " (" + ", ".join(f"{{fig:{f.id}}}" for f in figs) + ")" if figs else ""
    setup = mini.get("setup", {})
    necks = joined(f"the {glossary.neck(n)}" for n in setup.get("necks", sep))
    modes = joined(setup.get("modes", [])) or "three"
    out.append(Paragraph(
        f"The mini-sled tests of the study's Figures 1-2 run {necks} (the RID neck after Svensson "
        f"{{cite:svensson}}) against the {modes} headrests on a stiff "
        "seat (its set-up is an assumption, {sec:assumptions}). The separation of the three headrests, (max − min) / mean of the peak averaged "
        "over occipital Fx, −My, head acceleration and head extension, is "
        + ", ".join(f"{fmt(v['mean'], '2')[0]} for the {glossary.neck(n)}" for n, v in sep.items())
        + ": the study's finding that the RID neck separates them better is "
        + ("reproduced" if mini.get("finding_reproduced") else "not reproduced") + refs + "."))
    alts = mini.get("alternatives") or {}
    if alts:
        out.append(Paragraph(
            "How far this rests on the assumed seat: the same tests "
            + "; ".join(f"{ALTERNATIVE_SEATS.get(k, k.replace('_', ' '))} separate "
                        "the headrests by "
                        + ", ".join(f"{fmt(v['mean'], '2')[0]} for the {glossary.neck(n)}"
                                    for n, v in a["separation"].items())
                        + ", so the finding is " + ("reproduced" if a["finding_reproduced"] else "not reproduced")
                        + " there" for k, a in alts.items()) + "."))
    out += figs
    return out


@section("neck", "Neck validation against human and dummy data", stage="pipeline.validate_neck",
         about="how the three neck variants meet the neck corridors (Mertz, Tarriere, the Hybrid III pendulum "
               "certification) and the study's mini-sled headrest tests")
def neck_section(ctx: Context) -> list:
    metrics, table = ctx.json("neck", "details.json"), ctx.csv("neck", "table.csv")
    variants = [v for v in dict.fromkeys(table["variant"]) if v in metrics.get("summary", {}) and " vs " not in v]
    tests = [t for t in dict.fromkeys(table["test"]) if t != "minisled"]
    rows = []
    for v in variants:
        t = table[table["variant"] == v]
        row = {"variant": glossary.neck(v) + (" (the matrix's)" if v == ctx.neck else "")}
        for k in tests:
            tt = t[t["test"] == k]
            row[k] = (int(tt["pass"].astype(str).eq("True").sum()), len(tt)) if len(tt) else None
        s = metrics["summary"][v]
        row["total"] = (int(s["passed"]), int(s["checks"]))
        rows.append(row)
    summary = pd.DataFrame(rows)
    s = metrics["summary"].get(ctx.neck) or next(iter(metrics["summary"].values()))
    groups = {v: neck_check_groups(table[table["variant"] == v]) for v in variants}
    own = groups.get(ctx.neck) or {}
    words = {"biofidelity": "of the biofidelity checks (Mertz, Tarriere)",
             "certification": "of the Hybrid III pendulum certification (that neck's own requirement)"}

    def _groups(g):
        return " and ".join(f"{p} of {n} {words[k]}" for k, (p, n) in g.items())

    mini = metrics.get("minisled") or {}
    mini_txt = ""
    if mini:
        mini_txt = ("; the mini-sled finding that the RID neck separates the headrests better is "
                    f"{'reproduced' if mini.get('finding_reproduced') else 'not reproduced'}")
    mertz = mertz_sentence(table, ctx.neck)
    ctx.status["neck"] = (f"Validation against human data ({{sec:neck}}): the matrix's {ctx.neck} neck passes "
                          f"{_groups(own) or str(s['passed']) + ' of ' + str(s['checks']) + ' checks'}"
                          f"{'; it ' + mertz if mertz else ''}{mini_txt}.")
    cols = {"variant": Col("Neck variant", width=26)}
    cols.update({k: Col(test_name(k), "count") for k in tests})
    cols["total"] = Col("All checks", "count")
    out = [Paragraph(f"The {glossary.neck(ctx.neck)}, which the matrix runs, passes {s['passed']} of its "
                     f"{s['checks']} corridor checks ({{tab:neck_summary}}; every check with its value and margin in "
                     "{tab:neck_checks}): " + (_groups(own) + ". " if own else "")
                     + (f"Plainly, it {mertz}. " if mertz else "") + "The biofidelity checks are the "
                     "human corridors (Mertz and Patrick's volunteers {cite:mertz}, Tarriere's {cite:tarriere}; the RID "
                     "neck was designed to volunteers' low-speed response {cite:svensson}); the pendulum is the Hybrid III neck's own "
                     "certification, a requirement of that neck only, run on the others for comparison. The Mertz "
                     "corridor is an approximate reconstruction, not the published points ({sec:assumptions}), so its "
                     "checks are as good as that reconstruction."),
           Table("neck_summary", "Corridor checks passed, of those run, per neck variant and rig.", summary, cols)]
    out += _rig_figures(ctx)
    if mini:
        out += _minisled(ctx, mini)
    return out


    return out
