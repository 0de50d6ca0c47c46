"""Section: the model in motion: the pulse the cells ran, the side view and the neck's time histories of the four
cells that decide the study's conclusion 3 (stiff upper, soft lower seatback; the joint soft then stiff, the
headrest near then far), and the D-x x K-upper interaction. The figures are drawn for print here
(pipeline/document/study_figures.py) from the matrix stage's poses and neck histories."""
from __future__ import annotations

import json

from models.indicators import STUDY_KEYS
from pipeline.document import glossary
from pipeline.document import study_figures as sf
from pipeline.document.model import Figure, Paragraph
from pipeline.sections import section
from pipeline.sections.context import Context, NotRun
from pipeline.study.design import FACTORS


def _names() -> dict:
    return {**{k: glossary.indicator(k, "sentence") for k in STUDY_KEYS}, **{f: glossary.factor(f) for f in FACTORS}}


def _figure(ctx: Context, fig, id: str, caption: str) -> Figure:
    svg, _ = sf.save(fig, ctx.figdir / id)
    return Figure(id, caption, svg)


def drawn(ctx: Context) -> set:
    """The ids of the figures this section draws from the stage outputs (empty when the matrix wrote no poses, and
    the section is not run): the pulse and the interaction always, the side view and the histories when the
    poses hold the cells of conclusion 3."""
    try:
        poses = json.loads(ctx.path("matrix", "poses.json").read_text())
    except NotRun:
        return set()
    have = {c["test"] for c in poses.get("cells", [])}
    return {"pulse", "dx_kupper"} | ({"side_view", "histories"} if set(sf.conclusion_3_tests()) <= have else set())


@section("motion", "The model in motion", stage="pipeline.matrix",
         about="the crash pulse, the occupant and seat at three instants and the neck's time histories of the four "
               "cells that decide whether stiffening the seatback joint lowers the neck loads, and how the head "
               "restraint distance and the upper seatback stiffness act together")
def motion_section(ctx: Context) -> list:
    from models import pulse as pulses

    names = _names()
    poses = json.loads(ctx.path("matrix", "poses.json").read_text())
    by_test = {c["test"]: c for c in poses.get("cells", [])}
    tests = sf.conclusion_3_tests()
    out = [_figure(ctx, sf.pulse(*(lambda p: (p.t, p.a))(pulses.make(ctx.cfg.pulse))), "pulse",
                   "The crash pulse every cell ran: the sled's acceleration (g) and its velocity change (km/h) "
                   "against time.")]
    chosen = [by_test[t] for t in tests if t in by_test]
    if len(chosen) == len(tests):
        hist = ctx.csv("matrix", "neck_histories.csv")
        out += [Paragraph(f"Tests {', '.join(map(str, tests))} have a stiff upper and a soft lower seatback: the "
                          "study's conclusion 3 says that there a stiffer seatback joint lowers the neck loads. "
                          "{fig:side_view} shows the occupant and seat of each at the start, at first head contact "
                          "and at peak head extension; {fig:histories} their head angle and neck moments against "
                          "time."),
                _figure(ctx, sf.side_view(chosen, names=names), "side_view",
                        f"Tests {', '.join(map(str, tests))}: occupant, seatback planes and beams, recliner pivot and "
                        "headrest at t = 0, at first head contact and at peak head extension; the backset is "
                        "dimensioned."),
                _figure(ctx, sf.histories(hist, chosen, names=names), "histories",
                        f"Tests {', '.join(map(str, tests))}: head angle, upper-neck moment (My-sup) and lower-neck "
                        "moment (My-inf) against time; colour the joint's level, line style the headrest distance.")]
    else:
        out.append(Paragraph("The matrix holds no poses of the cells that decide conclusion 3 (a matrix other than "
                             "the study's, or run without the result cache): their side view is not drawn.", "note"))
    study = ctx.study[0] if ctx.study else None
    out.append(_figure(ctx, sf.interaction(ctx.matrix.table, study=study, names=names),
                       "dx_kupper", "The head-to-headrest distance (D-x) and the upper seatback stiffness (K-upper) "
                       "together: the mean of each criterion at the four level pairs, this model (solid) and the "
                       "study's Table 1 (dashed)."))
    return out
