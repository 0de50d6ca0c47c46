"""The study report as a stage: `python -m pipeline.report` -> outputs/report/report.html and report.pdf.

The report is an engineering document built in three steps:

1. Content (pipeline/sections/: one module per section, `ORDER` their order, `assemble` the assembler): the first
   page (the answer: the question, the model, the study's four conclusions against this model with their deciding
   numbers, the headline figure, the validation status, the assumptions that matter most), the body's sections,
   then the appendices (assumptions, generated from the YAML comments by pipeline/document/assumptions.py;
   provenance; detailed tables). Every number comes from the stage outputs the sections read (conf/report.yaml
   `inputs`) or from the YAML; the comparison with the study is derived from the matrix's table1.csv and the
   study's tables (reference/), so a stale comparison file cannot slip in.
2. Rendering: pipeline/document/html.py (Jinja2 templates in pipeline/document/templates/, one self-contained file)
   and pipeline/document/pdf.py (ReportLab platypus: flowing text, tables split across pages with their header
   repeated, figures scaled to the text width, contents, page numbers, running header).
3. Output: both files are written into a temporary directory beside output_dir and moved in together
   (pipeline.frame.output.atomic_output).

Adding a section: one module in pipeline/sections/ and its id in `pipeline.sections.ORDER` (see that package).

The required input is the matrix table (inputs.matrix/table1.csv, read by pipeline.study.design.load_matrix):
without it, or with a table that is not a full factorial design, with an input file that is there but unreadable,
or with an unwritable output_dir, the stage prints one line naming the file or key and exits with code 2, leaving
no output. A matrix other than the study's 2^4 design (a user's conf/matrix.yaml, a five-factor design) is
reported without the study's comparison, and the report says so.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

import models.schema  # noqa: F401  (registers the structured configs the composition needs)
from pipeline.document.model import Document
from pipeline.frame import runlog
from pipeline.frame.app import stage
from pipeline.frame.output import atomic_output
from pipeline.sections.assemble import build, git_state
from pipeline.sections.context import ReportError, load_matrix
from pipeline.study.design import REFERENCE as STUDY_TABLES


def make(rc: DictConfig, out: Path) -> Document:
    """Build the report and write report.html and report.pdf into `out`, both or neither."""
    from pipeline.document.html import render_html
    from pipeline.document.pdf import render_pdf

    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ReportError(f"output_dir = {out}: exists and is not a directory")
    with tempfile.TemporaryDirectory(prefix="report-figures-") as figdir:
        doc = build(rc, Path(figdir))
        with atomic_output(out) as tmp:
            (tmp / "report.html").write_text(render_html(doc), encoding="utf-8")
            render_pdf(doc, tmp / "report.pdf", vector_stage_figures=bool(rc.get("vector_stage_figures")))
    return doc


def check(cfg, ctx) -> None:
    """pipeline.report: the matrix table it needs is there and readable (the one matrix reader); the other
    inputs are optional (a section whose input is absent renders as not run, an unreadable one is refused when
    the report reads it); the reference tables exist, the severity and the matrix's overrides are known."""
    from models.ratings import DEFAULT_PATH
    from pipeline.frame.checks import check_choice, check_overrides
    from pipeline.frame.messages import Refusal

    inputs = cfg.inputs
    if "matrix" not in inputs or not inputs.matrix:
        raise Refusal("inputs.matrix: missing; give the output folder of pipeline.matrix", "report")
    load_matrix(Path(str(inputs.matrix)) / "table1.csv")  # a ReportError is the one line of a refusal
    ref = Path(str(cfg.reference)) if cfg.reference else STUDY_TABLES
    if not (ref / "paper_table1.csv").is_file():
        raise Refusal(f"reference = {cfg.reference or ref}: no paper_table1.csv there; give the folder of the "
                      "study's tables (default reference/)", "report")
    sev = str(cfg.get("rating_severity") or "medium")
    known = list((OmegaConf.load(DEFAULT_PATH).get("severities") or {}).keys())
    check_choice("rating_severity", sev, known)
    mo = cfg.matrix_overrides
    if mo is not None:
        ctx.compose("config", check_overrides("matrix_overrides", mo, ctx), where="matrix_overrides: ")


@stage("report", check=check)
def main(rc: DictConfig) -> None:
    t0 = time.time()
    out = Path(rc.output_dir)
    make(rc, out)
    commit, dirty = git_state()  # when and from which commit: the run log, not the report (its bytes: its inputs)
    runlog.write("report", out, seconds=round(time.time() - t0, 1), commit=commit, uncommitted_changes=dirty)
    print(f"-> {out / 'report.html'}, {out / 'report.pdf'}")


command = main  # the seat-report command (pyproject.toml)


if __name__ == "__main__":
    main()
