"""A five-factor matrix end to end, as the README promises: the design of conf/matrix.yaml with the pulse scale
added (`+design.pulse.scale=[0.8,1.0]`) runs through pipeline.matrix, pipeline.anova and pipeline.report. The
variance analysis takes the matrix's own five factors (their main effects and ten two-factor interactions, the
higher interactions pooled as error); the report renders it without the study's comparison and says so.
The runs are short (solver.duration=0.02: the cells barely see the pulse; settled for 0.1 s), enough for the
structure."""
import html
import itertools
import os
import re
import subprocess
import sys

import pandas as pd
import pytest

from conftest import ROOT

STUDY = ["k_joint", "d_x", "k_lower", "k_upper"]
FIVE = STUDY + ["pulse.scale"]
CRITERIA = ["head_angle", "my_inf", "fx_inf", "my_sup", "fx_sup"]


def _run(*args):
    p = subprocess.run([sys.executable, "-m", *args], cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)),
                       capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-3000:]
    return p


@pytest.fixture(scope="module")
def stages(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("five")
    short = "'solver.duration=0.02','solver.settle_time=0.1','solver.settle_speed=100'"
    _run("pipeline.matrix", "+design.pulse.scale=[0.8,1.0]", f"extra=[{short},'cache.dir={tmp / 'cache'}']",
         f"output_dir={tmp / 'matrix'}", "figures=false", "n_jobs=2", f"hydra.run.dir={tmp / 'hydra' / 'matrix'}")
    _run("pipeline.anova", f"matrix={tmp / 'matrix' / 'table1.csv'}", f"output_dir={tmp / 'anova'}",
         f"hydra.run.dir={tmp / 'hydra' / 'anova'}")
    absent = tmp / "absent"  # the validation and sensitivity stages did not run for this matrix
    _run("pipeline.report", f"inputs.matrix={tmp / 'matrix'}", f"inputs.anova={tmp / 'anova'}",
         f"inputs.neck={absent}", f"inputs.sled={absent}", f"inputs.sensitivity={absent}",
         f"output_dir={tmp / 'report'}", f"hydra.run.dir={tmp / 'hydra' / 'report'}")
    return tmp


def test_the_matrix_runs_the_32_cells_of_five_factors(stages):
    t = pd.read_csv(stages / "matrix" / "table1.csv", dtype={"pulse.scale": str})
    assert list(t.columns[:6]) == ["test", *FIVE] and len(t) == 32
    assert t.groupby(FIVE).size().eq(1).all() and set(t["pulse.scale"]) == {"0.8", "1.0"}


def test_the_analysis_has_every_main_effect_and_two_factor_interaction_of_the_five(stages):
    tables = pd.read_csv(stages / "anova" / "anova_tables.csv")
    terms = FIVE + [f"{a}:{b}" for a, b in itertools.combinations(FIVE, 2)]
    assert len(terms) == 15
    for c in CRITERIA:
        rows = tables[tables["criterion"] == c].set_index("term")
        assert list(rows.index) == terms + ["Residual"], c
        assert (rows.loc[terms, "df"] == 1).all()
        assert rows.loc["Residual", "df"] == 32 - 1 - 15  # the three- to five-factor interactions, pooled
    sig = pd.read_csv(stages / "anova" / "significance.csv", keep_default_na=False)
    assert len(sig) == len(CRITERIA) * 15 and set(sig["term"]) == set(terms)
    # the fifth factor's average influence is the matrix's own: the mean at a level minus the grand mean
    t = pd.read_csv(stages / "matrix" / "table1.csv", dtype={"pulse.scale": str})
    eff = pd.read_csv(stages / "anova" / "effects.csv", keep_default_na=False, dtype={"level": str})
    e = eff.set_index(["criterion", "term", "level"])["effect"]
    for c in CRITERIA:
        for lv in ("0.8", "1.0"):
            want = t.loc[t["pulse.scale"] == lv, c].mean() - t[c].mean()
            assert e[(c, "pulse.scale", lv)] == pytest.approx(want, abs=1e-9)
        assert len(eff[(eff["criterion"] == c) & (eff["term"] == "k_upper:pulse.scale")]) == 4
    # the pulse scale changes the neck loads even in these short runs: the analysis sees it
    assert (tables.set_index(["criterion", "term"]).loc[("fx_sup", "pulse.scale"), "sum_sq"]) > 0


def test_the_report_renders_the_five_factor_analysis_without_the_comparison(stages):
    out = stages / "report"
    assert (out / "report.pdf").read_bytes()[:5] == b"%PDF-"
    page = (out / "report.html").read_text()
    text = re.sub(r"\s+", " ", html.unescape(re.sub(r"<[^>]+>", " ", page)))
    assert "No comparison with the study" in text and "it adds pulse.scale to the study's four factors" in text
    assert "reproduced" not in text  # the study's conclusions are not judged on another design
    assert "takes its 5 factors: 5 main effects and 10 two-factor interactions" in text
    assert "There is no comparison with the study's Table 2" in text
    sig = page[page.index('id="tab-significance"'):]
    sig = sig[: sig.index("</table>")]
    assert "pulse.scale" in sig and "The variance analysis is not shown" not in text
