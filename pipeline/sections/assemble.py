"""The assembler: the report's configuration -> its content model (a `Document`), every section of this package
built in `ORDER` (pipeline/sections/__init__.py)."""
from __future__ import annotations

import hashlib
import importlib
import pkgutil
import subprocess
from pathlib import Path

import pandas as pd
from hydra import compose
from omegaconf import DictConfig, OmegaConf

from pipeline.document.assumptions import ConventionError, collect
from pipeline.document.model import Document, Paragraph, Section
import pipeline.sections as package
from pipeline.sections.common import ROOT
from pipeline.sections.context import Context, NotRun, ReportError, load_matrix
from pipeline.study.design import FACTORS
from pipeline.study.design import REFERENCE as STUDY_TABLES

def specs() -> list:
    """Every section's spec in `ORDER`, after importing every module of the package; a module's section that
    `ORDER` does not name, or an `ORDER` entry that no module registers, is an error."""
    for m in pkgutil.iter_modules(package.__path__):  # (a module that registers no section adds nothing)
        importlib.import_module(f"{package.__name__}.{m.name}")
    order, registered = list(package.ORDER), package.SECTIONS
    loose = [k for k in registered if k not in order]
    if loose:
        raise ValueError(f"section {', '.join(loose)} is not in pipeline.sections.ORDER: add it where it belongs")
    missing = [k for k in order if k not in registered]
    if missing:
        raise ValueError(f"pipeline.sections.ORDER names {', '.join(missing)}, which no module registers")
    return [registered[k] for k in order]


def git_state() -> tuple[str, bool]:
    def git(*a):
        try:
            return subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True, timeout=20).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    commit = git("rev-parse", "HEAD") or "unknown (not a git checkout)"
    return commit, bool(git("status", "--porcelain", "--untracked-files=no"))


def context(rc: DictConfig, figdir: Path) -> Context:
    """What the sections read: the matrix, the study's tables when it is the study's design, the matrix's
    configuration, the assumptions."""
    inputs = rc.get("inputs") or {}
    if "matrix" not in inputs or not inputs["matrix"]:
        raise ReportError("inputs.matrix is not set in conf/report.yaml")
    matrix = load_matrix(Path(inputs["matrix"]) / "table1.csv")
    ref_dir = Path(rc.reference) if rc.get("reference") else STUDY_TABLES
    study, note = None, ""
    if matrix.is_study:
        t1, t2 = ref_dir / "paper_table1.csv", ref_dir / "paper_table2.csv"
        if t1.is_file() and t2.is_file():
            study = (pd.read_csv(t1, dtype={f: str for f in FACTORS}), pd.read_csv(t2, keep_default_na=False))
        else:
            note = f"the study's tables are not at {ref_dir} (reference in conf/report.yaml)"
    mo = rc.get("matrix_overrides")
    if mo is None:  # the matrix stage's own fixed overrides
        mo = [o for o in OmegaConf.load(ROOT / "conf" / "matrix.yaml").fixed if not str(o).startswith("cache.")]
    cfg = compose("config", overrides=list(mo))
    try:
        assumptions, records = collect(ROOT / "conf")
    except ConventionError as e:
        raise ReportError(f"assumptions: {e}") from None
    ctx = Context(rc, cfg, list(mo), matrix, study, note, assumptions, records, figdir, git=git_state())
    ctx.read[matrix.path] = hashlib.sha256(matrix.path.read_bytes()).hexdigest()
    return ctx


def _built(spec, ctx: Context) -> Section:
    """One section: its lead line ("This section shows ...") and its blocks, or why it is not run."""
    title = spec.title(ctx) if callable(spec.title) else spec.title
    if spec.front:
        return Section(spec.id, title, spec.build(ctx))
    lead = Paragraph(f"This section shows {spec.about}.", "lead")
    try:
        blocks = spec.build(ctx)
        if blocks is None:  # a section that applies only when its inputs exist (e.g. a correlated test)
            return None
        return Section(spec.id, title, [lead, *blocks], appendix=spec.appendix)
    except NotRun as e:
        how = f" (`python -m {spec.stage}` writes it)" if spec.stage and "absent" in str(e) else ""
        ctx.memo.setdefault("not_run", []).append((title, f"{e}{how}"))  # the provenance appendix lists them
        # the body names no file or module: its note points to the provenance appendix, which does
        why = f"{e}{how}." if spec.appendix else ("the stage outputs it reads are absent or not of this matrix; "
                                                  "{sec:provenance} names which")
        return Section(spec.id, title, [lead, Paragraph(f"Not run: {why}.".replace("..", "."), "note")],
                       appendix=spec.appendix, not_run=str(e))


def build(rc: DictConfig, figdir: Path) -> Document:
    """The content model of the report (figures drawn into figdir)."""
    ctx = context(rc, figdir)
    order = specs()
    # the sections, those that list what the others read after them, the first page (it reads their status) last
    built = {s.id: _built(s, ctx) for s in sorted(order, key=lambda s: (s.front, s.last))}
    front = next((built[s.id] for s in order if s.front), None)
    sections = [built[s.id] for s in order if not s.front and built[s.id] is not None]
    appendix = next((f"Appendix {chr(65 + i)}" for i, s in enumerate(x for x in sections if x.appendix)
                     if s.id == "assumptions"), "an appendix")
    prov = next((f"Appendix {chr(65 + i)}" for i, s in enumerate(x for x in sections if x.appendix)
                 if s.id == "provenance"), "the provenance appendix")
    # no date, commit or host: the report's bytes depend on its inputs only (dvc.yaml's head comment); the code's
    # digest is in the provenance appendix, a run's date and commit in its run log (pipeline/frame/runlog.py)
    doc = Document("Rear-impact seat study: neck loads against seat design",
                   f"Generated from the stage outputs (what it was built from: {prov}). Values marked as "
                   f"assumptions are this project's choices, not the study's data ({appendix}).",
                   "Rear-impact seat study", front, sections)
    return doc.finish()
