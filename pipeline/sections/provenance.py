"""Appendix: what the report was built from; built after the other sections (it lists what they read)."""
from __future__ import annotations

import hashlib
import platform

import pandas as pd
from omegaconf import OmegaConf

from pipeline.document.model import Col, Paragraph, Table
from pipeline.frame.digest import summary
from pipeline.sections import section
from pipeline.sections.context import Context
from pipeline.sections.identify import fitted_values


@section("provenance", "Provenance", appendix=True, last=True, about="what this report was built from: its code and "
         "config's digest, the configuration, the packages, the input files, and the necks' calibration and tuning "
         "records")
def provenance_section(ctx: Context) -> list:
    from importlib.metadata import PackageNotFoundError, version

    cfg_yaml = OmegaConf.to_yaml(ctx.cfg, resolve=True)
    pk = []
    for p in ("pybullet", "hydra-core", "numpy", "scipy", "pandas", "statsmodels", "matplotlib", "reportlab",
              "svglib", "jinja2"):
        try:
            pk.append(f"{p} {version(p)}")
        except PackageNotFoundError:
            pass
    # what the report was made from, never when, where or from which commit: its bytes depend on its inputs
    # only (dvc.yaml's head comment), so two engineers' reports of the same inputs are the same file. The date,
    # host and commit of a run are in its run log (outputs/.runlog/report.json, pipeline/frame/runlog.py).
    code = summary("report", skip=("outputs/",))  # (the stage outputs read: their own table below)
    items = [("Code and config", f"sha256 {code[0][:16]} of the {code[1]} code and config files the report stage "
              "depends on (dvc.yaml; each file's hash is in dvc.lock)" if code else "unknown (no dvc.yaml beside "
              "the code)"),
             ("Matrix configuration", " ".join(ctx.overrides) or "the defaults"),
             ("Identified inputs", ", ".join(f"{k} = {v:.3g}" for k, v in fitted_values(ctx).items()) or "none"),
             ("Configuration hash", "sha256 " + hashlib.sha256(cfg_yaml.encode()).hexdigest()[:16]
              + " (the resolved configuration of the matrix's base run)"),
             ("Python", platform.python_version()), ("Packages", ", ".join(pk))]
    prov = pd.DataFrame(items, columns=["item", "value"])
    inputs = pd.DataFrame([{"file": str(p), "sha": h[:16]} for p, h in sorted(ctx.read.items(), key=lambda x: str(x[0]))])
    recs = pd.DataFrame([{"file": f"conf/{r.file} ({r.name})", "key": r.key, "value": r.value} for r in ctx.records])
    missing = pd.DataFrame(ctx.memo.get("not_run", []), columns=["section", "why"])
    out = [Paragraph("{tab:provenance} identifies the code and the environment, {tab:inputs} the stage outputs "
                     "read" + (", {tab:not_run} the sections not run and what they miss" if len(missing) else "")
                     + (", {tab:records} the calibration and tuning records of the necks (the parameters "
                               "the calibration and the tuning found, with their objective)." if len(recs) else ".")),
           Table("provenance", "The build of this report.", prov, {"item": Col("Item", width=14),
                                                                  "value": Col("Value", width=70)})]
    out.append(Table("inputs", "The stage outputs this report read, with the start of their sha256.", inputs,
                     {"file": Col("File", width=60), "sha": Col("sha256", width=18)}))
    if len(missing):
        out.append(Table("not_run", "The sections not run, and the stage output each misses.", missing,
                         {"section": Col("Section", width=20), "why": Col("Why", width=64)}))
    if len(recs):
        out.append(Table("records", "Calibration and tuning records (comments of the neck YAML files).", recs,
                         {"key": Col("Parameter", width=20), "value": Col("Value", width=20)}, group="file"))
    return out
