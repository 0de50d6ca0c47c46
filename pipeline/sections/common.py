"""What several sections share: the reader's labels of criteria, factors and variants, and how a value and its
unit are written in a sentence (rounded as the report's tables round them, pipeline/document/model.py).
"""
from __future__ import annotations

from pathlib import Path

from pipeline.document import glossary
from pipeline.document.model import UNIT_FORMATS, Col, Figure, fmt, quantity
from pipeline.study.design import FACTORS

ROOT = Path(__file__).resolve().parents[2]

# names the reader knows (labels, not numbers), from their one home through the glossary
def _crit() -> dict:
    from models.indicators import STUDY_KEYS, UNITS

    shown = {"deg": "deg", "N m": "Nm", "N": "N"}
    return {k: (glossary.indicator(k), UNITS[k], shown[UNITS[k]]) for k in STUDY_KEYS}


CRIT = _crit()
CRIT_SHORT = {k: glossary.indicator(k, "sentence") for k in CRIT}
FACTOR_NAMES = {f: glossary.factor(f, "header") for f in FACTORS}
QUESTION_NAMES = {f: glossary.factor(f, "question") for f in FACTORS}
FACTOR_SHORT = {f: glossary.factor(f) for f in FACTORS}


def output_unit(name: str) -> str:
    """The SI unit of a run's output (models.indicators and the registered criteria of models.criteria); "" when
    the output is not one of them (e.g. a test function's)."""
    from models import criteria
    from models.indicators import UNITS

    return {**criteria.UNITS, **UNITS}.get(name, "")


def in_unit(value, unit: str) -> tuple[str, str]:
    """(text, unit shown) of a value in SI `unit`, rounded as the report shows that unit (deg to 0.1, N to 1, s in
    ms ...); a unit the report has no rounding for keeps three significant digits."""
    if unit in UNIT_FORMATS and unit not in ("", "-"):
        return quantity(value, unit)
    return fmt(value, "sig3")[0], unit.replace("^2", "²") or "–"


def plain(v: float) -> str:
    """A configured value as an engineer writes it, to three significant digits: 20 000, 195 000, 0.05, 8."""
    v = float(f"{float(v):.3g}")
    return f"{v:,.0f}".replace(",", "\u2009") if abs(v) >= 1000 else f"{v:.3g}"


# a seat parameter's SI unit -> (the unit the report writes it in, the factor to it): stiffness per cm, lengths in cm
PARAMETER_UNITS = {"N/m": ("N/cm", 0.01), "m": ("cm", 100.0)}


def shown(v: float, unit: str) -> str:
    """A seat parameter's value (conf/space) as the report writes it, three significant digits as `plain`: N/m as
    N/cm, m as cm (PARAMETER_UNITS), a scale ("-" or no unit) bare, any other unit after the value: "470 N/cm",
    "0.5 cm", "1.09", "1 670 N m"."""
    unit, factor = PARAMETER_UNITS.get(unit, (unit, 1.0))
    return plain(v * factor) + ("" if unit in ("", "-") else f" {unit}")


def with_unit(value, unit: str) -> str:
    """A value and its unit as a sentence shows them ("13.3 deg"; a value without a unit alone)."""
    text, shown = in_unit(value, unit)
    return text if shown in ("", "–") or text == "–" else f"{text} {shown}"


def in_ms(x) -> str:
    """A time (s) in whole ms for a sentence, "never" for None."""
    return f"{x * 1e3:.0f} ms" if x is not None else "never"


def joined(items) -> str:
    """Items as a sentence lists them: "a, b and c"."""
    items = list(items)
    return ", ".join(items[:-1]) + f" and {items[-1]}" if len(items) > 1 else "".join(items)


def refs_to(blocks) -> str:
    """References to the given figures/tables, "Figure 2, Figure 3 and Figure 4", for the text."""
    return joined(f"{{{'fig' if isinstance(b, Figure) else 'tab'}:{b.id}}}" for b in blocks)


def crit_col(c: str, prefix: str = "") -> Col:
    """A table column of criterion `c`, headed by its name and unit."""
    name, unit, f = CRIT[c]
    return Col(f"{prefix}{name} ({unit})", f)
