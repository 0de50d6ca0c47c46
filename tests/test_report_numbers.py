"""How the report writes a number: every output in its own unit, rounded as that unit is shown elsewhere in the
report (deg to 0.1, N to 1, s as ms, m/s^2 as g), and configured values to three significant digits, without
exponent notation or trailing zeros."""
import math

import pandas as pd

import pytest

from pipeline.sections.common import in_unit, output_unit, plain, with_unit


@pytest.mark.parametrize("name, unit", [("head_angle", "deg"), ("my_inf", "N m"), ("fx_sup", "N"),
                                        ("nic", "m^2/s^2"), ("nic_time", "s"), ("y", "")])
def test_an_output_has_the_unit_of_its_definition(name, unit):
    assert output_unit(name) == unit


@pytest.mark.parametrize("value, unit, shown", [
    (3.14159, "deg", ("3.1", "deg")), (-12.34, "N m", ("−12.3", "N m")), (186.6, "N", ("187", "N")),
    (0.0123, "s", ("12.3", "ms")), (98.1, "m/s^2", ("10.0", "g")), (12.345, "m^2/s^2", ("12.3", "m²/s²")),
    (0.51817, "", ("0.518", "–")), (math.nan, "N", ("–", "N")),
])
def test_a_value_is_shown_in_its_unit(value, unit, shown):
    assert in_unit(value, unit) == shown


def test_a_sentence_drops_the_dash_of_a_value_without_unit():
    assert with_unit(2.49, "") == "2.49" and with_unit(6.57, "N m") == "6.6 N m"


@pytest.mark.parametrize("value, text", [(195028.4, "195\u2009000"), (20000, "20\u2009000"), (0.005, "0.005"),
                                         (8, "8"), (0.12, "0.12"), (-0.25, "-0.25"), (2500, "2\u2009500")])
def test_a_configured_value_is_written_to_three_digits(value, text):
    assert plain(value) == text


def test_the_neck_checks_are_counted_apart_by_what_they_stand_for():
    """The human corridors and the Hybrid III neck's own certification are two kinds of check: a biofidelic neck
    that fails the Hybrid III pendulum is not a worse neck for it, so the report counts them apart."""
    import pandas as pd

    from pipeline.sections.neck import neck_check_groups

    t = pd.DataFrame({"test": ["mertz_3.2g", "mertz_5.0g", "tarriere", "tarriere", "pendulum_extension",
                               "pendulum_flexion", "pendulum_flexion"],
                      "pass": [False, True, True, True, True, False, False]})
    assert neck_check_groups(t) == {"biofidelity": (3, 4), "certification": (1, 3)}
    assert neck_check_groups(t[t["test"] == "tarriere"]) == {"biofidelity": (2, 2)}  # a group not run is left out


def test_the_report_and_the_score_judge_the_four_conclusions_from_one_table():
    """One table of the study's four conclusions (pipeline.study.score.CONCLUSIONS): the report's section judges
    them from it, and the score's judgement on the study's own tables finds all four, in the table's words."""
    from pipeline.sections import conclusions as section
    from pipeline.study import score
    from pipeline.study.design import FACTORS, reference

    assert section.CONCLUSIONS is score.CONCLUSIONS
    table1, table2 = reference()
    judged = score.conclusions(table1.astype({f: str for f in FACTORS}), table2)
    assert [c["conclusion"] for c in judged] == [c["text"] for c in score.CONCLUSIONS]
    assert [c["reproduced"] for c in judged] == [True, True, True, True]
    flipped = table1.assign(k_upper=table1["k_upper"].map({"soft": "stiff", "stiff": "soft"}))
    assert not score.conclusions(flipped.astype({f: str for f in FACTORS}), table2)[0]["reproduced"]


def test_the_glossary_reads_each_name_from_the_home_of_what_it_names(tmp_path, monkeypatch):
    """A neck's or seatback's name is the `label:` of its YAML, a criterion's the registry's name (a rated
    criterion's: the registry's name of the output it rates); without a label a name is shown as it is."""
    from omegaconf import OmegaConf

    from models.criteria import NAMES
    from models.ratings import load_limits
    from pipeline.document import glossary

    for group, name in (("neck", "rid3"), ("neck", "biofidelic"), ("seatback", "advanced")):
        assert glossary.variant(group, name) == OmegaConf.load(glossary.CONF / group / f"{name}.yaml").label
    (tmp_path / "neck").mkdir()
    (tmp_path / "neck" / "stiff.yaml").write_text('label: "a stiffer neck"\n')
    (tmp_path / "neck" / "plain.yaml").write_text("name: plain\n")
    monkeypatch.setattr(glossary, "CONF", tmp_path)
    glossary.variant.cache_clear()
    try:
        assert glossary.neck("stiff") == "a stiffer neck" and glossary.neck("plain") == "plain"
    finally:
        glossary.variant.cache_clear()
    limits = load_limits("medium")
    assert glossary.rated("upper_neck_fx", limits) == NAMES["oc_fx_max"]
    assert glossary.criterion("nic") == NAMES["nic"] and glossary.criterion("not_registered") == "not registered"


def test_a_conclusion_is_counted_pair_by_pair_beside_its_mean_effect():
    """The study states conclusion 2 "for all test configurations": its mean effect can have the stated sign while
    a pair of cells that differ in K-lower alone does not. Flipping one pair of the study's Table 1 changes the
    count of that pair and of no other, while the mean keeps its sign."""
    from pipeline.study import score
    from pipeline.study.design import FACTORS, reference

    table1 = reference()[0].astype({f: str for f in FACTORS})
    c2 = score.CONCLUSIONS[1]
    before = score.pairs_as_stated(table1, c2)
    assert all(n <= of == 8 for n, of in before.values())
    c3 = score.CONCLUSIONS[2]
    assert all(of == 4 for _, of in score.pairs_as_stated(table1, c3).values())  # K-upper stiff: half the pairs
    # one pair whose My-inf moves as stated: make its stiff cell's My-inf far above its soft cell's
    diff = score.pair_differences(table1, ["my_inf"], "k_lower")
    key = diff.index[(diff["my_inf"] < 0).to_numpy()][0]
    others = [f for f in FACTORS if f != "k_lower"]
    row = (table1[others] == pd.Series(dict(zip(others, key)))).all(axis=1) & (table1["k_lower"] == "stiff")
    changed = table1.copy()
    changed.loc[row, "my_inf"] += 3 * abs(diff.loc[key, "my_inf"])
    after = score.pairs_as_stated(changed, c2)
    assert after["my_inf"] == (before["my_inf"][0] - 1, 8) and after["head_angle"] == before["head_angle"]
    assert score.holds(c2, score.main_effect(changed, "my_inf", "k_lower"))  # the mean still has the stated sign


def test_a_neck_s_mertz_failures_are_stated_plainly_with_their_margins():
    """The moment checks a neck fails against the Mertz corridor, with the margins of the failed ones, and the
    angle checks whose wide bounds can hardly fail; a neck that meets them is said to."""
    from pipeline.sections.neck import mertz_sentence

    rows = [("biofidelic", "mertz_3.2g", "N m", -3.97, False, None, None),
            ("biofidelic", "mertz_3.2g", "N m", -2.78, False, None, None),
            ("biofidelic", "mertz_5.0g", "N m", -6.20, False, None, None),
            ("biofidelic", "mertz_5.0g", "deg", 27.9, True, 0.0, 100.0),
            ("biofidelic", "tarriere", "deg", 7.9, True, 26.0, 49.0),
            ("hybrid3", "mertz_3.2g", "N m", 0.5, True, None, None)]
    t = pd.DataFrame(rows, columns=["variant", "test", "unit", "margin", "pass", "lower", "upper"])
    assert mertz_sentence(t, "biofidelic") == ("fails 3 of its 3 Mertz moment checks, by 2.8 to 6.2 N m; its 1 Mertz "
                                               "angle checks (the peak extension between 0 and 100 deg) can hardly "
                                               "fail")
    assert mertz_sentence(t, "hybrid3") == "meets its 1 Mertz moment checks"
    assert mertz_sentence(t, "rid3") == ""


def _lever_row(factor, robust_share, points, robust):
    return {"factor": factor, "effects": {c: 1.0 for c in ("head_angle", "my_inf", "fx_inf", "my_sup", "fx_sup")},
            "size": 0.2, "as_study": (5, 5), "robust": robust, "least_share": 0.5, "robust_share": robust_share,
            "points": points}


def test_the_levers_table_caption_follows_the_trends_points():
    """The caption's robustness level and count of points come from the trends' outputs: change them, the
    caption changes; without trends it says they were not run."""
    from pipeline.sections.advice import levers_table

    a = levers_table(None, [_lever_row("d_x", 0.9, 32, (5, 5))]).caption
    b = levers_table(None, [_lever_row("d_x", 0.75, 20, (4, 5))]).caption
    c = levers_table(None, [_lever_row("d_x", None, 0, None)]).caption
    assert "at 90% or more of the 32 points" in a and "at 75% or more of the 20 points" in b
    assert "over the unpublished inputs (not run)" in c and len({a, b, c}) == 3


def test_a_conclusion_s_state_follows_its_verdict():
    """reproduced, not reproduced or not judged from the verdict (conclusion 3's 'unresolved' needs the
    out-of-reach cells: tests/test_report.py)."""
    from pipeline.sections.advice import conclusion_state

    assert conclusion_state(None, 0, {"verdict": True}) == "reproduced"
    assert conclusion_state(None, 1, {"verdict": False}) == "not reproduced"
    assert conclusion_state(None, 3, {"verdict": None}) == "not judged"
