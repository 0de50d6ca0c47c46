"""Section: the main effects (the study's Figure 16) and the significant terms (its Table 2)."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from models.indicators import STUDY_KEYS as CRITERIA
from pipeline.document.model import Col, Figure, Paragraph, Table, fmt
from pipeline.sections import section
from pipeline.sections.common import CRIT, CRIT_SHORT, FACTOR_SHORT
from pipeline.sections.context import Context, NotRun
from pipeline.study.design import terms as study_terms
from pipeline.study.score import main_effect
from pipeline.study.variance import SIGNIFICANT, VERY_SIGNIFICANT


def significance(ctx: Context) -> pd.DataFrame:
    """The variance analysis of this matrix (pipeline.anova, on the matrix's own factors), checked against the
    matrix's own effects."""
    eff = ctx.csv("anova", "effects.csv", keep_default_na=False, dtype={"level": str})
    t, m = ctx.matrix.table, ctx.matrix
    analysed = [x for x in dict.fromkeys(eff["term"]) if ":" not in x]
    if set(analysed) != set(m.factors):
        raise NotRun(f"{ctx.path('anova', 'effects.csv').parent} is not the analysis of {m.path} (its factors are "
                     f"{', '.join(analysed) or 'none'}, the matrix's {', '.join(m.factors)}): rerun pipeline.anova on it")
    for c in CRITERIA:
        for f in m.factors:
            for lv in m.levels[f][1:]:
                got = eff[(eff["criterion"] == c) & (eff["term"] == f) & (eff["level"] == lv)]["effect"]
                want = t.loc[t[f] == lv, c].mean() - t[c].mean()
                if got.empty or not math.isclose(float(got.iloc[0]), want, rel_tol=1e-6, abs_tol=1e-6):
                    raise NotRun(f"{ctx.path('anova', 'effects.csv').parent} is not the analysis of "
                                 f"{m.path} (its {c} effect of {f} differs): rerun pipeline.anova on it")
    sig = ctx.csv("anova", "significance.csv", keep_default_na=False)
    return sig


def headline_figure(ctx: Context) -> Figure:
    """Main effects of every factor change, the study beside the model when there is a study to compare."""
    from pipeline.document import figures as rf  # matplotlib only when the report draws
    m = ctx.matrix
    rows = []
    for c in CRITERIA:
        for f, a, b, e in m.effects(c):
            row = {"criterion": c, "change": f"{FACTOR_SHORT.get(f, f)}: {a} → {b}", "effect": e}
            if ctx.study:
                s = ctx.study[0]
                row["effect_study"] = main_effect(s, c, f)  # the study's design: its two levels, a -> b
            rows.append(row)
    eff = pd.DataFrame(rows)
    labels = {c: f"{CRIT_SHORT[c]} ({CRIT[c][1]})" for c in CRITERIA}
    path = rf.main_effects(eff, labels, {}, ctx.figdir / "main_effects.svg", study=ctx.study is not None,
                           units={c: CRIT[c][1] for c in CRITERIA}, short=CRIT_SHORT)
    if ctx.study:
        cap = ("Main effects, the study beside this model: the change of each criterion's mean over the "
               f"{len(m.table)} cells when a factor goes from its soft (near) to its stiff (far) level; a panel per unit, "
               "the study's Table 1 in the lighter shade beside this model.")
    else:
        cap = ("Main effects of this matrix: the change of each criterion's mean over the cells when a factor "
               "goes from its first to its later level (no study to compare with: see the text).")
    return Figure("headline", cap, path)


@section("effects", "Effects and significance", stage="pipeline.anova",
         about="the main effects of the design factors (the study's Figure 16) and which effects the variance "
               "analysis finds significant (the study's Table 2)")
def effects_section(ctx: Context) -> list:
    m = ctx.matrix
    rows = []
    for c in CRITERIA:
        name, unit, f_ = CRIT[c]
        for f, a, b, e in m.effects(c):
            row = {"criterion": f"{name} ({unit})", "change": f"{FACTOR_SHORT.get(f, f)}: {a} → {b}",
                   "effect": fmt(e, f_, True)[0]}
            if ctx.study:
                s = ctx.study[0]
                es = main_effect(s, c, f)  # the study's design: its two levels, a -> b
                row.update(study=fmt(es, f_, True)[0], same=bool(np.sign(e) == np.sign(es)))
            rows.append(row)
    eff = pd.DataFrame(rows)
    lead = Paragraph("{fig:headline} shows the main effects; {tab:effects} gives their values"
                     + (", the study's beside them (red: the sign differs from the study's)." if ctx.study else ".")
                     + " An effect is the change of the criterion's mean over all cells when the factor goes from "
                     "one level to the other, the other factors averaged out.")
    # one row per criterion; per factor change this model (and the study beside it)
    wide, cols, groups = [], {"criterion": Col("Criterion", width=16)}, [("", 1)]
    changes = list(dict.fromkeys(eff["change"]))
    for crit, g in eff.groupby("criterion", sort=False):
        row = {"criterion": crit}
        for i, r in enumerate(g.itertuples()):
            row[f"m{i}"] = (r.effect, r.same) if ctx.study else r.effect
            if ctx.study:
                row[f"s{i}"] = r.study
        wide.append(row)
    for i, ch in enumerate(changes):
        if ctx.study:
            cols[f"m{i}"], cols[f"s{i}"] = Col("model", "flag", width=5.5), Col("study", width=5.5, align="right")
            groups.append((ch, 2))
        else:
            cols[f"m{i}"] = Col(ch, width=6, align="right")
    if ctx.study:
        n_same = int(eff["same"].sum())
        table = Table("effects", f"Main effects: the mean at the stiff (far) level minus the mean at the soft (near) "
                      f"level, this model beside the study; {n_same} of {len(eff)} have the study's sign.",
                      pd.DataFrame(wide), cols, header_groups=groups)
    else:
        table = Table("effects", "Main effects: the mean at the later level minus the mean at the first, the "
                      "other factors averaged out.", pd.DataFrame(wide), cols)
    out = [lead, headline_figure(ctx), table]
    try:
        sig = significance(ctx)
    except NotRun as e:
        out.append(Paragraph(f"The variance analysis is not shown: {e}.", "note"))
        return out
    order = {c: i for i, c in enumerate(CRITERIA)}
    terms = study_terms(ctx.matrix.factors)
    if not ctx.study:
        return out + _significance_alone(ctx, sig, order, terms)
    t2 = ctx.study[1]
    lv2 = {(r.criterion, r.term): r.level for r in t2.itertuples()}
    sig["study"] = [lv2.get((c, t), "") for c, t in zip(sig["criterion"], sig["term"])]
    shown = sig[(sig["level"] != "") | (sig["study"] != "")].copy()
    shown["crit"] = [f"{CRIT[c][0]}" for c in shown["criterion"]]
    shown["term_txt"] = [" × ".join(FACTOR_SHORT.get(p, p) for p in t.split(":")) for t in shown["term"]]
    shown["agree"] = (shown["level"] != "") == (shown["study"] != "")
    shown = shown.sort_values(by=["criterion", "term"], key=lambda s: s.map(order) if s.name == "criterion"
                              else s.map({t: i for i, t in enumerate(terms)}))
    n_agree = int(shown["agree"].sum())
    out += [Paragraph(f"Of the {len(shown)} terms significant in this model or in the study (p < {SIGNIFICANT:g}; "
                      f"p < {VERY_SIGNIFICANT:g}: very significant), {n_agree} are so in both ({{tab:significance}}). The analysis "
                      "is the study's: the four main effects and six two-factor interactions, the higher "
                      "interactions pooled as error."),
            Table("significance", "Significant terms of the variance analysis, this model against the study's "
                  "Table 2 (terms significant in neither are left out).", shown,
                  {"term_txt": Col("Term", width=14), "p_value": Col("p, this model", "p", width=9),
                   "level": Col("This model", "level", width=12), "study": Col("Study (Table 2)", "level", width=12),
                   "agree": Col("Agree", "same", width=7)}, group="crit")]
    return out


def _significance_alone(ctx: Context, sig: pd.DataFrame, order: dict, terms: list) -> list:
    """The significant terms of a matrix that has no study to compare with (not the study's design)."""
    k = len(ctx.matrix.factors)
    shown = sig[sig["level"] != ""].copy()
    shown["crit"] = [f"{CRIT[c][0]}" for c in shown["criterion"]]
    shown["term_txt"] = [" × ".join(FACTOR_SHORT.get(p, p) for p in t.split(":")) for t in shown["term"]]
    shown = shown.sort_values(by=["criterion", "term"], key=lambda s: s.map(order) if s.name == "criterion"
                              else s.map({t: i for i, t in enumerate(terms)}))
    why = ctx.study_note or f"this matrix is not the study's 2⁴ design: {ctx.matrix.why_not}"
    text = (f"The variance analysis of this matrix takes its {k} factors: {k} main effects and "
            f"{k * (k - 1) // 2} two-factor interactions, the higher interactions pooled as error. Over the "
            f"{len(CRITERIA)} criteria {len(shown)} of its {len(terms) * len(CRITERIA)} terms are significant "
            f"(p < {SIGNIFICANT:g}; p < {VERY_SIGNIFICANT:g}: very significant)")
    text += " ({tab:significance})." if len(shown) else "."
    out = [Paragraph(text + f" There is no comparison with the study's Table 2: {why}.")]
    if len(shown):
        out.append(Table("significance", "Significant terms of the variance analysis of this matrix (terms "
                         "significant for no criterion are left out).", shown,
                         {"term_txt": Col("Term", width=20), "p_value": Col("p, this model", "p", width=9),
                          "level": Col("This model", "level", width=12)}, group="crit"))
    return out
