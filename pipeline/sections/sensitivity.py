"""Section: global sensitivity, the response surface, the design maps and the optimum."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from pipeline.document import glossary
from pipeline.document import study_figures as sf
from pipeline.document.model import Col, Figure, Paragraph, Table
from pipeline.sections import optimum_compare, section
from pipeline.sections.common import in_unit, output_unit, plain, shown, with_unit
from pipeline.sections.context import Context, NotRun


INDEX_NAMES = {"mu_star": "μ*", "sigma": "σ"}  # the indices' symbols (Morris's; Sobol's S1, ST stay as they are)


@section("sensitivity", "Global sensitivity, response surface and optimum", stage="pipeline.sensitivity",
         about="which seat parameters matter over their whole ranges (Morris or Sobol indices with their "
         "confidence intervals), the response surface and its cross-validated error, the design maps against the "
         "rating limits, and the surface's optimum beside its sled run")
def sensitivity_section(ctx: Context) -> list:
    m = ctx.json("sensitivity", "details.json")
    rank = ctx.csv("sensitivity", "rankings.csv")
    key = "mu_star" if m["method"] == "morris" else "ST"
    what = ("Morris screening (mu*: the mean magnitude of a parameter's elementary effects over its range, in the "
            "output's unit per full range; sigma: their spread, from nonlinearity and interactions)"
            if m["method"] == "morris" else "Sobol indices from Saltelli's sample (S1: the share of the output's "
            "variance a parameter causes alone; ST: with all its interactions)")
    bounds = m.get("bounds") or {}
    par = pd.DataFrame([{"parameter": glossary.parameter(k),
                         "range": f"{shown(bounds[k][0], bounds[k][2])} to {shown(bounds[k][1], bounds[k][2])}"
                         if k in bounds else "–"} for k in m["parameters"]], columns=["parameter", "range"])
    top = pd.DataFrame([{"output": glossary.output(o),
                         **{f"{r.rank}_{k}": v for r in g[g["rank"] <= 3].itertuples()
                            for k, v in (("p", glossary.parameter(r.parameter)),
                                         ("v", f"{plain(getattr(r, key))} ± {plain(getattr(r, key + '_conf'))}"))}}
                        for o, g in rank.groupby("output", sort=False)])
    cols = {"output": Col("Output", width=14)}
    for r in (1, 2, 3):
        if f"{r}_p" in top.columns:
            cols[f"{r}_p"] = Col(f"{r}.", width=12)
            cols[f"{r}_v"] = Col(f"{INDEX_NAMES.get(key, key)} ± CI", width=10)
    blocks = [
        Paragraph(f"A {what}: {m['points']} sled runs ({m['method'].capitalize()}, N = {m['n']}) over the parameters of {{tab:sens_params}}, the "
                  f"other inputs as the matrix's; {m['failed']} failed. {{tab:sens_rank}} ranks the three most "
                  "influential parameters of every output with the half-width of the bootstrap confidence interval "
                  f"({{fig:sens_indices}}).", "lead"),
        Table("sens_params", "The parameters of the sensitivity study and their ranges.", par,
              {"parameter": Col("Parameter", width=14), "range": Col("Range", width=20)}, small=True),
        Table("sens_rank", f"The most influential parameters of every output ({INDEX_NAMES.get(key, key)}, with the 95 % confidence "
              "interval's half-width).", top, cols, small=True),
        _indices_figure(ctx, m),
        Paragraph(f"A response surface ({m['surface']['kind']}) is fitted on the runs for every output; what a "
                  "prediction of it is worth is its k-fold cross-validated error ({tab:sens_cv}, {fig:sens_cv}): Q2 "
                  "(1 - prediction error / variance; 1 is exact), the RMSE and err95, the 95th percentile of the "
                  "absolute errors of points the fit did not see; {fig:sens_cv}, both in the appendix, draws every "
                  "prediction against its run. The maps and the optimum are read on this surface."),
    ]
    if m.get("maps"):
        refs = ", ".join(f"{{fig:sens_map{i}}}" for i in range(len(m["maps"])))
        lim = m.get("limits") or {}
        blocks.append(Paragraph(f"The design maps ({refs}) read the surface over two parameters at a time, the others "
                                f"held ({m.get('maps_held_at', '')}): the region where every criterion meets its "
                                f"{lim.get('kind', '')} limit of the '{lim.get('severity', '')}' rating is the design "
                                f"space; {lim.get('points_meeting_all', '–')} of the {m['points']} runs lie in it."))
    for i, mp in enumerate(m.get("maps", [])[:1]):  # the first map here, the others in the appendix
        blocks.append(sens_map(ctx, m, i, mp))
    o = m.get("optimum")
    if o:
        blocks += _optimum(ctx, o, bounds) + optimum_compare.blocks(ctx)
    else:
        blocks.append(Paragraph("The optimum was not computed (python -m pipeline.sensitivity optimise=true).", "note"))
    return blocks


def _indices_figure(ctx: Context, m: dict) -> Figure:
    """The indices drawn for print from the stage's indices.csv (one panel, text as text, the reader's names)."""
    idx = ctx.csv("sensitivity", "indices.csv")
    outs = list(dict.fromkeys(idx["output"]))
    names = {**{o: glossary.output(o) for o in outs}, **{p: glossary.parameter(p) for p in m["parameters"]}}
    svg, _ = sf.save(sf.sensitivity_indices(idx, m["method"], m["parameters"], outs, names), ctx.figdir /
                     "sens_indices")
    what = ("Morris μ* of every parameter for every output over the output's largest (1: its most influential "
            "parameter), signed by the mean effect μ (−: raising the parameter lowers the output on average); the "
            "values with their confidence intervals are in the table above" if m["method"] == "morris" else
            "Sobol total index ST of every parameter for every output over the output's largest (1: its most "
            "influential parameter)")
    return Figure("sens_indices", what + ".", svg)


def _optimum(ctx: Context, o: dict, bounds: dict) -> list:
    """The surface's optimum within the bounds beside its sled run (pipeline.sensitivity optimise=true)."""
    unit = {k: b[2] for k, b in bounds.items() if b[2] not in ("", "-")}
    vals = ", ".join(f"{glossary.parameter(k)} {shown(v, unit.get(k, ''))}" for k, v in o["values"].items())
    held = ", ".join(f"{glossary.parameter(k)} {shown(v, unit.get(k, '-'))}" for k, v in (o.get("held") or {}).items())
    ou = output_unit(o["objective"])
    sim = "–" if o["simulated"] is None else with_unit(o["simulated"], ou)
    return [Paragraph(f"The optimum of the {glossary.output(o['objective'])} on the surface within the bounds"
                      + (f" (held: {held})" if held else "")
                      + f" is at {vals}: predicted {in_unit(o['predicted'], ou)[0]} ± "
                      f"{with_unit(o['error95'], ou)} (err95), its sled run {sim}; "
                      f"{o['outputs_within_error']} of "
                      f"{o['outputs']} outputs of the run lie within the surface's err95 of their prediction "
                      "({tab:sens_opt}, in the appendix)."
                      + ("" if o["feasible_on_surface"] else " No point of the box meets every limit on the "
                         "surface: this is the point of least violation.")),
            ]


def optimum_table(ctx: Context) -> Table:
    """The optimum's table (in the appendix): the surface's prediction and its error beside the sled run."""
    opt = ctx.csv("sensitivity", "optimum.csv")
    return Table("sens_opt", "The optimum: the surface's prediction and its error beside the sled run.",
                  opt.assign(output=opt["output"].map(glossary.output),
                             unit=opt["output"].map(lambda n: in_unit(0.0, output_unit(n))[1]),
                             **{c: [in_unit(v, output_unit(n))[0] for v, n in zip(opt[c], opt["output"])]
                                for c in ("predicted", "error95", "simulated")}),
                  {"output": Col("Output", width=14), "unit": Col("Unit", width=6),
                   "predicted": Col("Predicted", align="right"),
                   "error95": Col("err95", align="right"), "simulated": Col("Sled run", align="right"),
                   "within_error": Col("Within", "same")}, small=True)


def cv_table(ctx: Context) -> Table:
    """The surface's cross-validated error per output (in the appendix)."""
    cv = ctx.csv("sensitivity", "surface.csv")
    units = cv["output"].map(output_unit)
    cvt = cv.assign(output=cv["output"].map(glossary.output), q2=cv["q2"].map(lambda v: f"{v:.2f}" if pd.notna(v)
                                                                              else "–"),
                    unit=units.map(lambda u: in_unit(0.0, u)[1]),
                    err95=[in_unit(v, u)[0] for v, u in zip(cv["err95"], units)],
                    rmse=[in_unit(v, u)[0] for v, u in zip(cv["rmse"], units)])
    return Table("sens_cv", "Cross-validated error of the response surface, per output (RMSE and err95 in the "
                 "output's unit).", cvt,
                 {"output": Col("Output", width=14), "points": Col("Points", "int"), "q2": Col("Q2", align="right"),
                  "unit": Col("Unit", width=6), "rmse": Col("RMSE", align="right"),
                  "err95": Col("err95", align="right")}, small=True)


def sens_map(ctx: Context, m: dict, i: int, mp: dict):
    """A design map: the stage's print drawing (SVG, vector in the PDF too: three criteria and the region) when it
    made one, else its overview of every criterion."""
    a, b = mp["pair"]
    a, b = glossary.parameter(a), glossary.parameter(b)
    stem = f"maps/{Path(mp['file']).stem}"
    try:
        svg = ctx.path("sensitivity", f"{stem}.svg")
    except NotRun:
        return ctx.figure(f"sens_map{i}", f"Design map over {a} and {b} ({m.get('maps_held_at', '')} for the "
                          f"others): every limited criterion with its limit (red) and the region meeting all of them "
                          f"({mp['feasible_fraction']:.0%} of the map); the runs drawn as points.", "sensitivity", stem)
    return Figure(f"sens_map{i}", f"Design map over {a} and {b} ({m.get('maps_held_at', '')} for the others): the "
                  "three criteria that come closest to their capping limits on the map, each limit in red where the "
                  f"map reaches it, and the region meeting every limit ({mp['feasible_fraction']:.0%} of the map, "
                  "green) with the runs (green where they meet them) and the optimum (star).", svg)
