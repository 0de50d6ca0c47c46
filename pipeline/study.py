"""The study's design, its method and results, and how a matrix of this model compares with them.

The one home of the study's facts, which the stages (matrix, anova, identify, report) import instead of each
other: the study's 2^4 matrix (its Table 1): four factors at two levels, cells numbered with the last factor
varying fastest; the significance thresholds; the checks of a design matrix (`validate`, `MatrixError`) and its
variance analysis (`effects`, `anova_table`, `analyse`: the study's method, see pipeline/anova.py); its
significant terms (its Table 2). `score` measures a model matrix against them with the figures the
project judges its design trends by: main-effect signs (all, and those the study found significant), rank
correlation over the cells, the model's mean against the study's, the study's Table 2 rows the model's own
variance analysis finds, the study's four conclusions, and the head extension of the near-headrest cells with a
soft upper seatback. `HALF_EVEN`/`HALF_ODD` are the two half fractions of the matrix (an even or odd number of
high levels), on which identification fits and is tested (pipeline/identify.py).
"""
from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pandas as pd

from models.indicators import STUDY_KEYS as CRITERIA

ROOT = Path(__file__).resolve().parents[1]
# The study's result tables (Table 1 and 2), carried in the repository so a clone runs on its own; a test checks
# them against the project's read-only copy (../shared/reference) where that is present.
REFERENCE = ROOT / "reference"
FACTORS = {"k_joint": ("soft", "stiff"), "d_x": ("near", "far"), "k_lower": ("soft", "stiff"),
           "k_upper": ("soft", "stiff")}
PAIRS = list(itertools.combinations(FACTORS, 2))  # the six interactions, factors in the order of FACTORS
TERMS = list(FACTORS) + [f"{a}:{b}" for a, b in PAIRS]
VERY_SIGNIFICANT, SIGNIFICANT = 0.01, 0.05
CELLS = [dict(zip(FACTORS, levels)) for levels in itertools.product(*FACTORS.values())]  # test 1 .. 16
HALF_EVEN = tuple(i + 1 for i, c in enumerate(CELLS) if sum(c[f] == FACTORS[f][1] for f in FACTORS) % 2 == 0)
HALF_ODD = tuple(i for i in range(1, 17) if i not in HALF_EVEN)


class MatrixError(ValueError):
    """A design matrix the analysis cannot use; the message is one line naming what is wrong."""


# ----------------------------------------------------------------------------- input
def factor_columns(columns) -> list[str]:
    """The factor columns of a matrix table: those before its first criterion, but `test` (the matrix stage writes
    test, the factors, then the criteria; so does the study's Table 1)."""
    cols = [str(c) for c in columns]
    first = min((cols.index(c) for c in CRITERIA if c in cols), default=len(cols))
    return [c for c in cols[:first] if c != "test"]


def headrest_met(df: pd.DataFrame) -> list:
    """The tests of a matrix table in which the head met the headrest (a `headrest_contact_time`); none when the
    table has no such column. The matrix without the headrest (out_of_reach.csv) must have none."""
    return df.loc[df["headrest_contact_time"].notna(), "test"].tolist() if "headrest_contact_time" in df else []


def design_of(df: pd.DataFrame) -> dict[str, tuple]:
    """factor -> levels of a matrix table. The study's four factors in its order at its levels (a level it does not
    have is refused by `validate`); any other factor (pulse.scale, a config key, a group the study does not vary)
    at the levels the table lists, in the order it first lists them (the matrix writes its cells in the design's
    order); a categorical column (a table `validate` returned) at its categories."""
    names = factor_columns(df.columns)
    if set(names) == set(FACTORS):
        names = list(FACTORS)
    out = {}
    for f in names:
        col = df[f]
        if f in FACTORS:
            out[f] = FACTORS[f]
        elif isinstance(col.dtype, pd.CategoricalDtype):
            out[f] = tuple(str(v) for v in col.cat.categories)
        else:
            out[f] = tuple(dict.fromkeys(str(v) for v in col if not pd.isna(v)))
    return out


def terms(factors) -> list[str]:
    """The main effects and every two-factor interaction of these factors, in their order (A, B, ..., A:B, ...)."""
    return list(factors) + [f"{a}:{b}" for a, b in itertools.combinations(factors, 2)]


def load_matrix(path) -> pd.DataFrame:
    path = Path(path)
    if not path.is_file():
        raise MatrixError(f"matrix file not found: {path}")
    try:
        header = pd.read_csv(path, nrows=0).columns
        factors = set(factor_columns(header)) | set(FACTORS)
        df = pd.read_csv(path, dtype={f: str for f in factors}, keep_default_na=False, na_values=[""])
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as e:
        raise MatrixError(f"cannot read {path} as CSV: {str(e).strip().splitlines()[0]}") from None
    return validate(df)


def _row(df, i) -> str:
    return f"test {df.at[i, 'test']}" if "test" in df.columns else f"row {i + 1}"


def _size(factors: dict) -> str:
    n = [len(v) for v in factors.values()]
    return f"2^{len(n)}" if set(n) == {2} else "x".join(map(str, n))


def validate(df: pd.DataFrame) -> pd.DataFrame:
    """The matrix reduced to the factor and criterion columns, factors categorical, criteria float. The factors
    are the table's own (`design_of`): the study's 2^4, or any full factorial design with one run per cell."""
    missing = [c for c in CRITERIA if c not in df.columns]
    if missing:
        raise MatrixError(f"missing column(s): {', '.join(missing)}")
    factors = design_of(df)
    if not factors:
        raise MatrixError(f"no factor columns: a matrix lists test, its factors, then {', '.join(CRITERIA)}")
    out = pd.DataFrame(index=df.index)
    for f, levels in factors.items():
        col = df[f] if f in FACTORS else df[f].map(lambda v: v if pd.isna(v) else str(v))
        bad = ~col.isin(levels)
        if bad.any():
            i = bad.idxmax()
            raise MatrixError(f"unknown level {df.at[i, f]!r} in column {f} ({_row(df, i)}); "
                              f"accepted levels: {', '.join(levels)}")
        out[f] = pd.Categorical(col, categories=levels)
    for c in CRITERIA:
        values = pd.to_numeric(df[c], errors="coerce")
        bad = ~np.isfinite(values.astype(float))
        if bad.any():
            i = bad.idxmax()
            raise MatrixError(f"criterion {c} is not a finite number ({_row(df, i)}): {df.at[i, c]!r}")
        out[c] = values.astype(float)
    counts = out.groupby(list(factors), observed=False).size()
    keys = [k if isinstance(k, tuple) else (k,) for k in counts.index]
    dup = [(k, n) for k, n in zip(keys, counts) if n > 1]
    if dup:
        raise MatrixError(f"duplicated cell ({dup[0][1]} runs): {_cell(factors, dup[0][0])}; the design has one run "
                          "per cell")
    gap = [k for k, n in zip(keys, counts) if n == 0]
    if gap:
        raise MatrixError(f"missing cell of the {_size(factors)} design: {_cell(factors, gap[0])}"
                          + (f" (and {len(gap) - 1} more)" if len(gap) > 1 else ""))
    return out.reset_index(drop=True)


def _cell(factors, key) -> str:
    return ", ".join(f"{f}={v}" for f, v in zip(factors, key))


# ----------------------------------------------------------------------------- analysis
def _factors(df: pd.DataFrame) -> dict[str, tuple]:
    """factor -> levels of a table `validate` returned (its categorical columns)."""
    return {c: tuple(df[c].cat.categories) for c in df.columns if isinstance(df[c].dtype, pd.CategoricalDtype)}


def effects(df: pd.DataFrame) -> pd.DataFrame:
    """Average influence of every factor mode and every two-factor interaction effect (see pipeline/anova.py) of
    a validated table, for its own factors."""
    factors = _factors(df)
    rows = []
    for c in CRITERIA:
        y, grand = df[c], df[c].mean()
        main = {f: df.groupby(f, observed=False)[c].mean() - grand for f in factors}
        for f, levels in factors.items():
            rows += [(c, f, lv, main[f][lv]) for lv in levels]
        for a, b in itertools.combinations(factors, 2):
            cell = y.groupby([df[a], df[b]], observed=False).mean()
            rows += [(c, f"{a}:{b}", f"{la}:{lb}", cell[(la, lb)] - main[a][la] - main[b][lb] - grand)
                     for la in factors[a] for lb in factors[b]]
    return pd.DataFrame(rows, columns=["criterion", "term", "level", "effect"])


def anova_table(df: pd.DataFrame, criterion: str) -> pd.DataFrame:
    """Classical ANOVA table of one criterion of a validated table: the main effects and two-factor interactions
    of its factors, the higher interactions as error."""
    import keyword

    import statsmodels.formula.api as smf
    from statsmodels.stats.anova import anova_lm

    factors = list(_factors(df))
    # a factor named by a config key (pulse.scale) is no name in a formula: it enters under an alias
    alias = {f: f if f.isidentifier() and not keyword.iskeyword(f) else f"_factor{i}" for i, f in enumerate(factors)}
    data = df.rename(columns={f: a for f, a in alias.items() if a != f})
    coded = {f: f"C({alias[f]}, Sum)" for f in factors}
    pairs = list(itertools.combinations(factors, 2))
    rhs = [coded[f] for f in factors] + [f"{coded[a]}:{coded[b]}" for a, b in pairs]
    names = terms(factors)
    fit = smf.ols(f"{criterion} ~ " + " + ".join(rhs), data=data).fit()
    table = anova_lm(fit, typ=1)
    table = table.rename(index=dict(zip(rhs, names), Residual="Residual"), columns={"PR(>F)": "p_value"})
    if list(table.index) != names + ["Residual"]:
        raise RuntimeError(f"unexpected ANOVA terms: {list(table.index)}")
    table.insert(0, "criterion", criterion)
    return table.rename_axis("term").reset_index()[["criterion", "term", "df", "sum_sq", "mean_sq", "F", "p_value"]]


def level(p: float) -> str:
    if p < VERY_SIGNIFICANT:
        return "very significant"
    return "significant" if p < SIGNIFICANT else ""  # NaN (no residual variance) compares False: empty


def analyse(df: pd.DataFrame):
    """(effects_df, significance_df, tables_df) of a design matrix (validated here if not already), for the
    factors of its own table."""
    df = validate(df)
    tables = pd.concat([anova_table(df, c) for c in CRITERIA], ignore_index=True)
    sig = tables.loc[tables["term"] != "Residual", ["criterion", "term", "p_value"]].reset_index(drop=True)
    sig["level"] = sig["p_value"].map(level)
    return effects(df), sig, tables


# ----------------------------------------------------------------------------- the study's results


def reference(folder=None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(Table 1, Table 2) of the study, from `folder` (default reference/ in the repository)."""
    d = Path(folder) if folder else REFERENCE
    return pd.read_csv(d / "paper_table1.csv"), pd.read_csv(d / "paper_table2.csv").fillna("")


def main_effects(df: pd.DataFrame, criteria=CRITERIA) -> dict:
    """(criterion, factor) -> mean at the high level minus mean at the low level (stiff/far minus soft/near)."""
    out = {}
    for c in criteria:
        for f, (lo, hi) in FACTORS.items():
            out[(c, f)] = float(df.loc[df[f] == hi, c].mean() - df.loc[df[f] == lo, c].mean())
    return out


def _sign_agreement(model: pd.DataFrame, study: pd.DataFrame, only=None) -> tuple[int, int]:
    em, es = main_effects(model), main_effects(study)
    keys = [k for k in em if only is None or k in only]
    return sum(int(np.sign(em[k]) == np.sign(es[k])) for k in keys), len(keys)


def significant_rows(sig: pd.DataFrame) -> set:
    """{(criterion, term)} significant at p < 0.05 in a significance table (pipeline.anova.analyse)."""
    return {(r.criterion, r.term) for r in sig.itertuples() if r.level}


def conclusions(model: pd.DataFrame, sig: pd.DataFrame) -> list[dict]:
    """The study's four conclusions judged on a model matrix: [{conclusion, reproduced, numbers}]."""
    def eff(c, f, where=None):
        d = model if where is None else model[(model[list(where)] == pd.Series(where)).all(axis=1)]
        lo, hi = FACTORS[f]
        return float(d.loc[d[f] == hi, c].mean() - d.loc[d[f] == lo, c].mean())

    out = []
    e = {c: eff(c, "k_upper") for c in CRITERIA}
    out.append({"conclusion": "Softening the upper seatback reduces all neck injury risk indicators.",
                "reproduced": all(v > 0 for v in e.values()), "effects": e,
                "numbers": "; ".join(f"{c}: stiff - soft = {v:+.1f}" for c, v in e.items())})
    e = {c: eff(c, "k_lower") for c in ("head_angle", "my_inf")}
    out.append({"conclusion": "Softening the lower seatback increases the head-torso extension and the C7/T1 moment.",
                "reproduced": all(v < 0 for v in e.values()), "effects": e,
                "numbers": "; ".join(f"{c}: stiff - soft = {v:+.1f}" for c, v in e.items())})
    e = {c: eff(c, "k_joint", {"k_upper": "stiff"}) for c in ("my_sup", "my_inf", "head_angle")}
    out.append({"conclusion": "With a stiff (classical) upper seatback, stiffening the seatback joint aggravates the "
                              "neck moments and the head-torso extension.",
                "reproduced": all(v > 0 for v in e.values()), "effects": e,
                "numbers": "; ".join(f"{c}: stiff - soft joint (k_upper stiff) = {v:+.1f}" for c, v in e.items())})
    mains = sig[sig["term"].isin(list(FACTORS)) & (sig["level"] != "")]
    all_four = sorted(c for c, g in mains.groupby("criterion") if len(g) == len(FACTORS))
    out.append({"conclusion": "Only the C7/T1 moment (my_inf) is significantly affected by all parameter changes.",
                "reproduced": all_four == ["my_inf"], "effects": {},
                "numbers": "criteria with all four main effects significant (p < 0.05): "
                           + (", ".join(all_four) if all_four else "none")})
    return out


def score(model: pd.DataFrame, table1: pd.DataFrame, table2: pd.DataFrame, cells=None) -> dict:
    """The figures of a model matrix (columns: test, the four factors, the five criteria) against the study.

    `cells`: restrict the cell-wise figures (signs, ranks, means) to these test numbers (a half fraction);
    the variance analysis and the conclusions need, and use, all sixteen."""
    m = model.merge(table1, on=["test", *FACTORS], suffixes=("", "_study"))
    if cells is not None:
        m = m[m["test"].isin(cells)]
    study = m[["test", *FACTORS] + [f"{c}_study" for c in CRITERIA]].rename(
        columns={f"{c}_study": c for c in CRITERIA})
    es = main_effects(study)
    sig_study = {(r.criterion, r.term) for r in table2.itertuples()}
    sig_main = {k for k in es if k in sig_study}
    agree, total = _sign_agreement(m, study)
    agree_sig, total_sig = _sign_agreement(m, study, only=sig_main)
    out = {
        "cells": sorted(int(t) for t in m["test"]),
        "main_effect_signs_agree": agree, "main_effects": total,
        "significant_signs_agree": agree_sig, "significant_main_effects": total_sig,
        "spearman": {c: float(m[c].rank().corr(m[f"{c}_study"].rank())) for c in CRITERIA},
        "mean_ratio": {c: float(m[c].mean() / m[f"{c}_study"].mean()) for c in CRITERIA},
        "effects": {f"{c}:{f}": {"model": v, "study": es[(c, f)]} for (c, f), v in main_effects(m).items()},
    }
    near_soft = m[(m["d_x"] == "near") & (m["k_upper"] == "soft")]
    out["near_soft_upper_head_angle_max"] = float(near_soft["head_angle"].max()) if len(near_soft) else None
    if cells is None and len(m) == 16:
        _, sig, _ = analyse(model[["test", *FACTORS, *CRITERIA]])
        ours = significant_rows(sig)
        out["table2_found"] = len(ours & sig_study)
        out["table2_rows"] = len(sig_study)
        out["table2_extra"] = len(ours - sig_study)
        concl = conclusions(model, sig)
        out["conclusions_reproduced"] = sum(int(c["reproduced"]) for c in concl)
        out["conclusions"] = [{k: c[k] for k in ("conclusion", "reproduced", "numbers")} for c in concl]
    return out


def summary_line(s: dict) -> str:
    """One line of the headline figures of `score`."""
    rho = " ".join(f"{c}={v:.2f}" for c, v in s["spearman"].items())
    ratio = " ".join(f"{c}={v:.2f}" for c, v in s["mean_ratio"].items())
    line = (f"signs {s['main_effect_signs_agree']}/{s['main_effects']} (significant {s['significant_signs_agree']}/"
            f"{s['significant_main_effects']}); rho {rho}; mean ratio {ratio}")
    if "table2_found" in s:
        line += (f"; Table 2 {s['table2_found']}/{s['table2_rows']} (+{s['table2_extra']}); conclusions "
                 f"{s['conclusions_reproduced']}/4")
    if s.get("near_soft_upper_head_angle_max") is not None:
        line += f"; near/soft-upper head angle max {s['near_soft_upper_head_angle_max']:.1f} deg"
    return line
