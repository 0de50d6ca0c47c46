"""Section: the matrix's cells, beside the study's Table 1 where the matrix is its design; the
head's extension split at its first headrest contact."""
from __future__ import annotations

import numpy as np
import pandas as pd

from models.indicators import STUDY_KEYS as CRITERIA
from pipeline.document.model import Col, Figure, Paragraph, Table, fmt
from pipeline.sections import section
from pipeline.sections.common import CRIT, CRIT_SHORT, FACTOR_SHORT, crit_col, joined
from pipeline.sections.context import Context
from pipeline.study.design import FACTORS
from pipeline.study.score import main_effect


def side_by_side(ctx: Context) -> pd.DataFrame:
    study = ctx.study[0]
    return ctx.matrix.table.merge(study, on=list(FACTORS), suffixes=("", "_study")).sort_values("test")


SPLIT = ("head_angle_at_contact", "head_angle_after_contact")  # models/indicators.py contact_split


def _span(v, digits: int = 1) -> str:
    lo, hi = float(np.min(v)), float(np.max(v))
    return f"{lo:.{digits}f}" if round(lo, digits) == round(hi, digits) else f"{lo:.{digits}f} to {hi:.{digits}f}"


def split_summary(side: pd.DataFrame) -> str:
    """One paragraph's sentences: how much of the peak extension the head gains after it meets the headrest, over
    the cells and in those where the study's peak is 0 deg ('' when the matrix predates the split)."""
    if not all(c in side.columns for c in SPLIT):
        return ""
    hit = side.dropna(subset=list(SPLIT))
    if hit.empty:
        return " The head meets the headrest in none of the cells."
    share = 100.0 * hit["head_angle_after_contact"].sum() / max(hit["head_angle"].sum(), 1e-9)
    text = (f" Of the extension, the head gains {_span(hit['head_angle_after_contact'])} deg after it meets the "
            f"headrest ({share:.0f} % of the peaks summed over the {len(hit)} cells with contact; "
            "{tab:extension_split}).")
    if "head_angle_study" in hit.columns:
        zero = hit[hit["head_angle_study"] <= 0.0]
        if len(zero):
            which = ("test " if len(zero) == 1 else "tests ") + joined([str(int(t)) for t in zero["test"]])
            text += (f" Where the study's peak is 0 deg ({which}), the head meets the "
                     f"headrest here with {_span(zero['head_angle_at_contact'])} deg and gains "
                     f"{_span(zero['head_angle_after_contact'])} deg after it")
            # what the head does on the headrest decides those cells when it arrives unextended and peaks while
            # still in contact (a peak after the head has left the headrest is the rebound's)
            on_it = float(zero["head_angle_at_contact"].max()) <= 1.0 and (
                "headrest_contact_end" not in zero.columns or "head_angle_time" not in zero.columns
                or bool((zero["head_angle_time"] <= zero["headrest_contact_end"]).all()))
            text += (": it arrives without extension and peaks on the headrest, so what separates those cells from the "
                     "study is what the head does on the headrest, not its travel to it." if on_it else ".")
    return text


def split_table(table: pd.DataFrame, factors) -> Table | None:
    """Every cell's extension at the head's first headrest contact and after it (None before the split)."""
    if not all(c in table.columns for c in SPLIT):
        return None
    cols = {"test": Col("Test", "int", width=4), **{f: Col(FACTOR_SHORT.get(f, f), width=6) for f in factors},
            **({"headrest_contact_time": Col("First contact (ms)", "ms")} if "headrest_contact_time" in table.columns
               else {}),
            "head_angle_at_contact": Col("At contact (deg)", "deg", signed=True),
            "head_angle_after_contact": Col("Gained after (deg)", "deg"), "head_angle": Col("Peak (deg)", "deg")}
    if "head_angle_study" in table.columns:
        cols["head_angle_study"] = Col("Study's peak (deg)", "deg")
    return Table("extension_split", "The head-to-torso extension of every cell split at the head's first contact "
                 "with the headrest: its value then (negative: the head arrives flexed) and what it gains after "
                 "it, which add up to the peak; a dash: no contact.", table[list(cols)], cols, small=True)


@section("matrix", lambda ctx: "The matrix against the study's Table 1" if ctx.study else "The matrix",
         stage="pipeline.matrix",
         about="the five criteria of every cell of the matrix, beside the study's Table 1 where the matrix is the "
               "study's design")
def matrix_section(ctx: Context) -> list:
    from pipeline.document import figures as rf  # matplotlib only when the report draws
    m = ctx.matrix
    fcols = {f: Col(FACTOR_SHORT.get(f, f), width=6) for f in m.factors}
    if not (m.is_study and ctx.study):
        cols = {"test": Col("Cell", "int", width=3.5), **fcols, **{c: crit_col(c) for c in CRITERIA}}
        cols = {k: Col(v.header.replace(" (occipital condyle)", "").replace(" (C7/T1)", ""), v.format, width=v.width)
                for k, v in cols.items()}
        why = ctx.study_note or "this matrix is not the study's 2⁴ design: " + m.why_not
        return [Paragraph(f"There is no study to compare with, as {why}. {{tab:matrix}} lists the matrix's cells."),
                Table("matrix", f"The {len(m.table)} cells of the matrix and their criteria.", m.table, cols,
                      small=len(cols) > 10)]
    side = side_by_side(ctx)
    cols = {"test": Col("Test", "int", width=3.5), **fcols}
    groups = [("", 1 + len(m.factors))]
    for c in CRITERIA:
        name, unit, f = CRIT[c]
        cols[c] = Col("model", f)
        cols[f"{c}_study"] = Col("study", f)
        groups.append((f"{CRIT_SHORT[c]} ({unit})", 2))
    rho = {c: side[c].rank().corr(side[f"{c}_study"].rank()) for c in CRITERIA}
    rho = {c: (None if np.isnan(v) else float(v)) for c, v in rho.items()}
    crit_labels = {c: f"{CRIT_SHORT[c]} ({CRIT[c][1]})" for c in CRITERIA}
    fig = rf.comparison(side, crit_labels, rho, ctx.figdir / "comparison.svg", units={c: CRIT[c][1] for c in CRITERIA},
                        short=CRIT_SHORT)
    n_agree = sum(1 for c in CRITERIA for f in FACTORS
                  if np.sign(main_effect(side, c, f)) == np.sign(main_effect(side.assign(**{c: side[f"{c}_study"]}),
                                                                                c, f)))
    return [Paragraph("{tab:matrix} sets this model's criteria beside the study's cell by cell and "
                      "{fig:comparison} plots them against each other. Over all sixteen cells, the eight the "
                      "identification fitted included ({sec:identify} scores the half it never saw apart), the model "
                      "ranks the cells as the study does to a rank correlation of "
                      + ", ".join(f"{fmt(v, '2')[0]} ({CRIT_SHORT[c]})" for c, v in rho.items() if v is not None)
                      + f"; {n_agree} of the {len(CRITERIA) * len(FACTORS)} main effects have the study's sign "
                      "({sec:effects}). Absolute values differ: eight inputs were identified on half of the cells, the rest "
                      "of the model is not fitted to the study."
                      + split_summary(side)),
            Table("matrix", "The 2⁴ matrix: this model beside the study's Table 1, cell by cell.", side, cols,
                  header_groups=groups, small=True),
            Figure("comparison", "This model against the study's Table 1, cell by cell (numbers: the test), one "
                   f"panel per unit, each criterion with its rank correlation over the {len(side)} cells; dotted: "
                   "equal values.",
                   fig)]
