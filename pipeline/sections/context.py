"""What every section reads: the `Context` (the report's configuration, the matrix, the study's tables, the
assumptions, the stage outputs read so far) and the matrix as the report describes it (`Matrix`: the study's
design or why not, from the one matrix reader, pipeline.study.design.load_matrix).
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd
from omegaconf import DictConfig

from pipeline.document.model import Figure
from pipeline.frame.messages import Refusal
from pipeline.sections.common import joined
from pipeline.study.design import FACTORS, MatrixError
from pipeline.study.design import load_matrix as load_design_matrix


class ReportError(Refusal):
    """Bad input for the report as a whole; the message is one line naming the key or file ("report error: ...",
    exit code 2, as every stage's refusal)."""

    def __init__(self, message: str):
        super().__init__(message, "report")


class NotRun(Exception):
    """A section's input is absent (or not from this matrix); the message says which and why."""


@dataclass
class Matrix:
    path: Path
    table: pd.DataFrame              # table1.csv, factors as text, criteria as numbers
    factors: list[str]
    levels: dict[str, list[str]]
    is_study: bool
    why_not: str = ""                # why it is not the study's design

    def effects(self, crit: str) -> list[tuple[str, str, str, float]]:
        """(factor, from level, to level, mean at `to` minus mean at `from`) for every later level."""
        out = []
        for f in self.factors:
            lv = self.levels[f]
            m = self.table.groupby(f)[crit].mean()
            out += [(f, lv[0], b, float(m[b] - m[lv[0]])) for b in lv[1:]]
        return out


def load_matrix(path: Path) -> Matrix:
    """The matrix table the report describes (pipeline.study.design.load_matrix, every column kept), its factors
    as text, and whether it is the study's 2^4 design (and why not)."""
    if not path.is_file():
        raise ReportError(f"inputs.matrix: {path} is missing: run python -m pipeline.matrix first")
    try:
        df = load_design_matrix(path, every_column=True)
    except MatrixError as e:
        raise ReportError(f"inputs.matrix: {path}: {e}") from None
    if "test" not in df.columns or not pd.api.types.is_numeric_dtype(df["test"]) or df["test"].isna().any():
        raise ReportError(f"inputs.matrix: {path}: its column test must number every cell (1, 2, ...) as the "
                          "matrix stage writes it")
    factors = [c for c in df.columns if isinstance(df[c].dtype, pd.CategoricalDtype)]
    levels = {f: [str(v) for v in df[f].cat.categories] for f in factors}
    df = df.astype({f: str for f in factors})
    study = factors == list(FACTORS)
    why = ""
    if not study:
        extra, lacks = [f for f in factors if f not in FACTORS], [f for f in FACTORS if f not in factors]
        why = "; ".join(([f"it adds {joined(extra)} to the study's four factors"] if extra else [])
                        + ([f"it lacks {joined(lacks)}"] if lacks else []))
    return Matrix(path, df, factors, levels, study, why)


# ----------------------------------------------------------------------------- the context and the sections
@dataclass
class Context:
    rc: DictConfig
    cfg: DictConfig                  # the matrix's base configuration (conf/matrix.yaml fixed overrides)
    overrides: list[str]
    matrix: Matrix
    study: tuple | None              # (the study's Table 1, its Table 2) when the matrix is its design
    study_note: str
    assumptions: list
    records: list
    figdir: Path
    git: tuple = ("", False)                      # (commit, uncommitted changes)
    status: dict = field(default_factory=dict)    # one line per validation, for the first page
    read: dict = field(default_factory=dict)      # input file -> its sha256
    memo: dict = field(default_factory=dict)      # results computed once for several sections

    def path(self, key: str, name: str) -> Path:
        inputs = self.rc.get("inputs") or {}
        if key not in inputs or not inputs[key]:
            raise NotRun(f"inputs.{key} is not set in conf/report.yaml")
        p = Path(inputs[key]) / name
        if not p.is_file():
            raise NotRun(f"{p} is absent")
        if p not in self.read:
            self.read[p] = hashlib.sha256(p.read_bytes()).hexdigest()
        return p

    def csv(self, key: str, name: str, **kw) -> pd.DataFrame:
        p = self.path(key, name)
        try:
            return pd.read_csv(p, **kw)
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as e:
            raise ReportError(f"inputs.{key}: cannot read {p} as CSV: {str(e).strip().splitlines()[0]}") from None

    def json(self, key: str, name: str) -> dict:
        p = self.path(key, name)
        try:
            return json.loads(p.read_text())
        except (ValueError, UnicodeDecodeError) as e:
            raise ReportError(f"inputs.{key}: cannot read {p} as JSON: {e}") from None

    def figure(self, id: str, caption: str, key: str, stem: str, width: float = 1.0) -> Figure:
        """A stage's figure: its SVG (vector) when it wrote one, with its PNG beside it, else its PNG; a figure the
        stage drew for print (its PDF beside the SVG, text as text) is vector in the PDF too."""
        try:
            png = self.path(key, f"{stem}.png")
        except NotRun:
            png = None
        try:
            svg = self.path(key, f"{stem}.svg")
            try:
                self.path(key, f"{stem}.pdf")
                return Figure(id, caption, svg, width)
            except NotRun:
                return Figure(id, caption, svg, width, raster=png)
        except NotRun:
            if png is None:
                raise
            return Figure(id, caption, png, width)

    @property
    def neck(self) -> str:
        return str(self.cfg.neck.name)

    @property
    def severity(self) -> str:
        return str(self.rc.get("rating_severity") or "medium")
