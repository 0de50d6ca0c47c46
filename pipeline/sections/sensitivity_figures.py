"""Appendix: the sensitivity section's further figures."""
from __future__ import annotations

from pipeline.sections import section
from pipeline.sections.context import Context
from pipeline.sections.sensitivity import cv_table, optimum_table, sens_map


@section("sensitivity_figures", "Sensitivity: the surface's predictions and the other design maps", appendix=True,
         stage="pipeline.sensitivity", about="the tables and figures of the sensitivity section that the body of the report "
         "refers to: every cross-validated prediction of the response surface against its sled run, and the design "
         "maps after the first")
def sensitivity_figures_section(ctx: Context) -> list:
    m = ctx.json("sensitivity", "details.json")
    return [cv_table(ctx), *([optimum_table(ctx)] if m.get("optimum") else []),
            ctx.figure("sens_cv", "Cross-validated predictions of the response surface against the sled runs.",
                       "sensitivity", "surface"),
            *[sens_map(ctx, m, i, mp) for i, mp in enumerate(m.get("maps", [])) if i > 0]]
