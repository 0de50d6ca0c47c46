"""The report's figures of the study's cells, drawn for print: each a function from data to a matplotlib Figure at its
printed size (the A4 body width, `WIDTH_IN`; at most four panels), its text at least `MIN_PT` at that size, saved
as vector graphics with the text kept as text (`save`: SVG for the HTML, PDF for ReportLab).

- `side_view`: the model from the side (occupant bodies and contact circles, seatback planes and beams, the
  recliner pivot, the headrest face, the backset) at t = 0, at the head's first headrest contact and at its peak
  extension, one panel a cell (the matrix's poses.json, pipeline/runs/poses.py);
- `pulse`: the sled pulse, its acceleration (g) and its velocity change (km/h) against time (ms);
- `histories`: head angle, My-sup and My-inf against time for a few cells (the matrix's neck_histories.csv);
- `interaction`: the mean of each criterion at the four level pairs of two factors (the matrix's table1.csv);
- `sensitivity_indices`: a sensitivity study's ranking index of every parameter for every output, relative to the
  output's largest, signed by the mean effect (the sensitivity stage's indices.csv).

Units: the data are SI (models/units.py, models/channels.py, the outputs' UNITS); the figures show the report's
units (g, km/h, ms, deg, N m, cm: `shown_unit`). Labels: the reader's names (`names`, key -> label) of the
indicators and factors, over the criteria registry's (models.criteria.NAMES); by default `NAMES`, the names the
report gives the study's indicators and factors today (the report's glossary is to pass its own); the factors'
levels with their stated values from conf/ (`level_label`). Colours: a factor's levels orange then blue (soft,
stiff) in every figure; the side view's instants grey, purple, green.

Demo: `python -m pipeline.document.study_figures OUTDIR MATRIX_DIR` draws all four from a matrix run's outputs.
"""
from __future__ import annotations

import json
import sys
from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from models.units import G  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WIDTH_IN = 6.7   # the A4 body width the figures are drawn at, inches
MIN_PT = 7.0     # the smallest text on a figure at its printed size, pt
MAX_PANELS = 4
MAX_HEIGHT_IN = 6.3  # the tallest figure the report's PDF prints at its drawn size (62 % of the A4 text height)
STYLE = {
    "font.family": "DejaVu Sans", "font.size": 8, "axes.titlesize": 8, "axes.labelsize": 8,
    "xtick.labelsize": 7.5, "ytick.labelsize": 7.5, "legend.fontsize": 7.5, "figure.titlesize": 8,
    "axes.linewidth": 0.6, "xtick.major.width": 0.6, "ytick.major.width": 0.6, "lines.linewidth": 1.1,
    "axes.spines.top": False, "axes.spines.right": False, "figure.dpi": 100,
    "svg.fonttype": "none", "svg.hashsalt": "report", "pdf.fonttype": 42, "ps.fonttype": 42,
}
LEVEL_COLOURS = ("#d9822b", "#1f5fa8", "#2e8b57", "#8e44ad")  # a factor's first level orange, its second blue ...
LEVEL_STYLES = ("-", "--", ":", "-.")


def cell_styles(cells: list[dict], factors) -> list[tuple[str, str]]:
    """(colour, line style) of each cell: the colour by its level of factors[0], the style by its level of
    factors[1] (in the order the cells first list them), so a pair that differs in the first factor shares a style."""
    first = list(dict.fromkeys(str(c[factors[0]]) for c in cells))
    second = list(dict.fromkeys(str(c[factors[1]]) for c in cells)) if len(factors) > 1 else [None]
    return [(LEVEL_COLOURS[first.index(str(c[factors[0]]))],
             LEVEL_STYLES[second.index(str(c[factors[1]])) if len(factors) > 1 else 0]) for c in cells]


# the side view's instants (not the levels' orange and blue of the other figures)
INSTANT_STYLE = {"t0": ("#b0b0b0", "-", "t = 0"), "first_head_contact": ("#8e44ad", "--", "first head contact"),
                 "peak_head_extension": ("#1b7f4b", "-", "peak head extension")}

# The reader's names. ONE home in the report is its glossary (pipeline/document/glossary.py on the report's
# sections branch): the lead passes its names as `names`; these defaults are the names the report uses today
# for the study's indicators and factors, and the criteria registry's for today's criteria.
NAMES = {
    "head_angle": "head angle", "my_sup": "My-sup", "my_inf": "My-inf", "fx_sup": "Fx-sup", "fx_inf": "Fx-inf",
    "k_joint": "K-joint", "d_x": "D-x", "k_lower": "K-lower", "k_upper": "K-upper",
}
# SI unit -> (the report's unit, its factor): a run's outputs are SI (models.indicators.UNITS, models.criteria.UNITS)
SHOWN = {"s": ("ms", 1e3), "m/s^2": ("g", 1.0 / G), "m": ("cm", 100.0), "m/s": ("m/s", 1.0)}


def shown_unit(key: str) -> tuple[str, float]:
    """(unit shown, factor from SI) of a run's output: deg, N m and N as they are, s in ms, m/s^2 in g, m in cm."""
    from models import criteria, indicators

    si = {**criteria.UNITS, **indicators.UNITS}.get(key, "")
    return SHOWN.get(si, (si, 1.0))


def names_with_registry(names: Mapping | None = None) -> dict:
    """`names` (default NAMES) over the criteria registry's names (models.criteria.NAMES)."""
    from models.criteria import NAMES as REGISTRY

    return {**REGISTRY, **(NAMES if names is None else names)}


def level_label(factor: str, level: str) -> str:
    """A factor's level as the reader knows it, with its stated value from conf/<factor>/<level>.yaml:
    "near (5 cm)", "stiff (350 N/cm)", "soft (700 N m)"; the level alone when conf/ has no value for it."""
    from omegaconf import OmegaConf

    path = ROOT / "conf" / factor / f"{level}.yaml"
    if not path.is_file():
        return str(level)
    c = OmegaConf.load(path)
    for key, scale, unit in (("distance", 100.0, "cm"), ("stiffness", 0.01, "N/cm"), ("yield_moment", 1.0, "N m")):
        if key in c:
            return f"{level} ({float(c[key]) * scale:g} {unit})"
    return str(level)


def save(fig, path_stem: Path) -> tuple[Path, Path]:
    """The figure as SVG (text as text) and PDF (TrueType text), beside each other: (svg, pdf)."""
    path_stem = Path(path_stem)
    path_stem.parent.mkdir(parents=True, exist_ok=True)
    out = path_stem.with_suffix(".svg"), path_stem.with_suffix(".pdf")
    with plt.rc_context(STYLE):
        fig.savefig(out[0], metadata={"Date": None})
        fig.savefig(out[1], metadata={"CreationDate": None, "ModDate": None})
    plt.close(fig)
    return out


def _figure(h: float, rows: int, cols: int, **kw):
    if rows * cols > MAX_PANELS:
        raise ValueError(f"{rows * cols} panels: a printed figure has at most {MAX_PANELS}")
    with plt.rc_context(STYLE):
        return plt.subplots(rows, cols, figsize=(WIDTH_IN, h), squeeze=False, **kw)


def _cell_title(cell: Mapping, factors, names) -> str:
    return f"Test {int(cell['test'])}: " + ", ".join(f"{names.get(f, f)} {cell[f]}" for f in factors)


# ------------------------------------------------------------------------------------------------- side view
def head_outline(pose: dict) -> tuple[tuple[float, float], float]:
    """(centre, radius) of the head as drawn: a circle about the head's centre of mass through the outer edge of
    its rear contact circles (their mean distance): a schematic of the head from the model's own geometry."""
    head = next(b for b in pose["bodies"] if b["name"] == "head")
    rings = [np.hypot(c["x"] - head["cg_x"], c["z"] - head["cg_z"]) + c["r"] for c in pose["circles"]
             if c["name"].startswith("head")]
    return (head["cg_x"], head["cg_z"]), float(np.mean(rings))


def _draw_pose(ax, pose: dict, colour: str, ls: str, lw: float, z: int, outline: bool = True):
    byname = {b["name"]: b for b in pose["bodies"]}
    kw = dict(color=colour, ls=ls, zorder=z, solid_capstyle="round")
    for b in pose["bodies"]:
        p = byname.get(b["parent"]) if b["parent"] else None
        if p is not None and p["name"] not in ("seatback",) and b["name"] not in ("seatback", "upper_arm"):
            arm = b["name"] == "lower_arm"
            ax.plot([p["x"], b["x"]], [p["z"], b["z"]], lw=(0.7 if arm else 1.6) * lw, alpha=0.5 if arm else 1.0,
                    gid="bone", **kw)
    for name, w, alpha in (("head", 1.6, 1.0), ("lower_arm", 0.7, 0.5)):  # the last segments: joint to CG
        b = byname[name]
        ax.plot([b["x"], b["cg_x"]], [b["z"], b["cg_z"]], lw=w * lw, alpha=alpha, gid="bone", **kw)
    centre, r = head_outline(pose)
    ax.add_patch(Circle(centre, r, fill=False, lw=lw, ec=colour, ls=ls, zorder=z, gid="head"))
    for c in pose["circles"] if outline else ():  # the torso's and legs' contact circles
        if not c["name"].startswith("head"):
            ax.add_patch(Circle((c["x"], c["z"]), c["r"], fill=False, lw=0.4 * lw, ec=colour, ls=ls, zorder=z,
                                alpha=0.6, gid=f"circle:{c['name']}"))
    for s in pose["surfaces"]:
        face = s["name"] == "head_headrest"
        ax.plot([s["x0"], s["x1"]], [s["z0"], s["z1"]], lw=(2.2 if face else 1.6) * lw,
                color="k" if s["sled_fixed"] else colour, ls=ls, zorder=z, alpha=0.85, gid=f"surface:{s['name']}")
    pv = pose["pivot"]
    a = np.radians(pv["angle"])
    top = (pv["x"] - 0.72 * np.sin(a), pv["z"] + 0.72 * np.cos(a))  # the seatback's axis from the pivot
    ax.plot([pv["x"], top[0]], [pv["z"], top[1]], color=colour, lw=3.0 * lw, alpha=0.25, ls=ls, zorder=z - 1,
            gid="seatback_axis")
    ax.plot([pv["x"]], [pv["z"]], "o", ms=3.5, color=colour, zorder=z + 1, gid="pivot")


def side_view(cells: list[dict], factors=("k_joint", "d_x"), names: Mapping | None = None,
              xlim=(-0.62, 0.3), ylim=(-0.12, 0.86)):
    """One panel a cell (at most four, in a 2 x 2 grid), the cell's poses (poses.json's cells: test, the levels,
    backset, instants) overlaid: grey t = 0, then first head contact and peak head extension; the backset
    dimensioned at t = 0. Panel titles name the cell by `factors` (the levels that differ)."""
    names = names_with_registry(names)
    n = len(cells)
    cols = 2 if n > 1 else 1
    rows = int(np.ceil(n / cols))
    ph = (WIDTH_IN / cols - 0.25) * (ylim[1] - ylim[0]) / (xlim[1] - xlim[0])
    height = min(rows * ph + 0.9, MAX_HEIGHT_IN)  # taller, the PDF would shrink it and its text below MIN_PT
    fig, axes = _figure(height, rows, cols, sharex=True, sharey=True)
    with plt.rc_context(STYLE):
        fig.subplots_adjust(left=0.075, right=0.985, bottom=0.76 / height, top=1 - 0.22 / height, wspace=0.04,
                            hspace=0.2)
        for ax, cell in zip(axes.flat, cells):
            times = []
            for k, ins in enumerate(cell["instants"]):
                colour, ls, _ = INSTANT_STYLE[ins["instant"]]
                _draw_pose(ax, ins, colour, ls, 1.0 if k else 0.8, 3 + k,
                           outline=ins["instant"] != "first_head_contact")
                times.append(f"{ins['t'] * 1e3:.0f}")
            h = cell["instants"][0]["headrest"]
            y = max(ylim[1] - 0.1, h["face_z"] + 0.07)
            ax.annotate("", (h["face_x"], y), (h["head_back_x"], y), gid="backset",
                        arrowprops=dict(arrowstyle="<->", lw=0.6, color="k", shrinkA=0, shrinkB=0))
            for x in (h["face_x"], h["head_back_x"]):
                ax.plot([x, x], [h["face_z"], y + 0.01], color="k", lw=0.4)
            ax.text((h["face_x"] + h["head_back_x"]) / 2, y + 0.015, f"backset {cell['backset'] * 100:.0f} cm",
                    ha="center", va="bottom", fontsize=7.5)
            ax.set_title(_cell_title(cell, factors, names) + f"; t = {', '.join(times)} ms", pad=3)
            ax.set_xlim(*xlim)
            if ax is axes.flat[0]:
                _name_parts(ax, cell["instants"][0])
            ax.set_aspect("equal")
            ax.set_xlim(*xlim)
            ax.set_ylim(*ylim)
            ax.grid(alpha=0.2, lw=0.4)
        for ax in axes.flat[n:]:
            ax.axis("off")
        for ax in axes[-1]:
            ax.set_xlabel("x forward, sled frame (m)")
        for ax in axes[:, 0]:
            ax.set_ylabel("z up (m)")
        handles = [plt.Line2D([], [], color=c, ls=ls, lw=1.2) for c, ls, _ in INSTANT_STYLE.values()]
        handles += [plt.Line2D([], [], color=INSTANT_STYLE["peak_head_extension"][0], lw=3.5, alpha=0.25),
                    plt.Line2D([], [], color="k", lw=1.6)]
        labels = [lab for *_, lab in INSTANT_STYLE.values()] + ["seatback axis from the pivot",
                                                                 "cushion and floor (sled-fixed)"]
        fig.legend(handles, labels, loc="lower center", ncol=3, frameon=False, borderaxespad=0.1,
                   handlelength=1.6, columnspacing=1.2)
    return fig


def _name_parts(ax, pose: dict):
    """The parts named once, at their t = 0 place: headrest, seatback planes, pivot, cushion."""
    surf = {s["name"]: s for s in pose["surfaces"]}
    pv = pose["pivot"]
    x0 = ax.get_xlim()[0] + 0.01
    spots = [("headrest", surf.get("head_headrest"), 0.45), ("upper seatback", surf.get("thorax_upper_plane"), 0.2),
             ("lower seatback", surf.get("pelvis_lower_plane"), 0.04)]
    for text, s, z in spots:
        if s is not None:
            ax.annotate(text, ((s["x0"] + s["x1"]) / 2, (s["z0"] + s["z1"]) / 2), xytext=(x0, z), fontsize=7.5,
                        color="#333", va="center", arrowprops=dict(arrowstyle="-", lw=0.4, color="#333"))
    ax.annotate("recliner pivot", (pv["x"], pv["z"]), xytext=(x0, -0.08), fontsize=7.5, color="#333",
                va="center", arrowprops=dict(arrowstyle="-", lw=0.4, color="#333"))


# ------------------------------------------------------------------------------------------------- the pulse
def pulse(t, a, t_max: float | None = None):
    """The sled pulse: acceleration (g) and velocity change (km/h) against time (ms). t (s), a (m/s^2, forward +);
    the velocity change is the acceleration's integral from t[0]."""
    from scipy.integrate import cumulative_trapezoid

    t, a = np.asarray(t, float), np.asarray(a, float)
    dv = cumulative_trapezoid(a, t, initial=0.0)
    fig, axes = _figure(2.1, 1, 2)
    with plt.rc_context(STYLE):
        fig.subplots_adjust(left=0.08, right=0.975, bottom=0.2, top=0.9, wspace=0.28)
        ms = t * 1e3
        axes[0, 0].plot(ms, a / G, color="k")
        axes[0, 0].set_ylabel("sled acceleration (g)")
        axes[0, 0].set_title(f"Acceleration, peak {a.max() / G:.1f} g", pad=3)
        axes[0, 1].plot(ms, dv * 3.6, color="k")
        axes[0, 1].set_ylabel("sled velocity change (km/h)")
        axes[0, 1].set_title(f"Velocity change, {dv[-1] * 3.6:.1f} km/h in {(t[-1] - t[0]) * 1e3:.0f} ms", pad=3)
        for ax in axes.flat:
            ax.set_xlabel("time from the pulse start (ms)")
            ax.grid(alpha=0.3, lw=0.5)
            ax.set_xlim(ms[0], (t_max if t_max is not None else t[-1]) * 1e3)
            ax.set_ylim(bottom=0)
    return fig


# ------------------------------------------------------------------------------------------------- histories
def histories(hist: pd.DataFrame, cells: list[dict], factors=("k_joint", "d_x"), names: Mapping | None = None,
              t_max: float = 0.2):
    """Head angle, My-sup and My-inf against time for `cells` (test and levels), one panel each, one line a cell.
    hist: the matrix's neck_histories.csv (SI; head_torso_angle in deg, extension +; the moments SAE J211,
    extension -, at their filtered columns), drawn as the study's indicators: extension positive."""
    from models.filters import column

    names = names_with_registry(names)
    rows = [("head_torso_angle", 1.0, "deg", "head_angle"), ("oc_my", -1.0, "N m", "my_sup"),
            ("c7t1_my", -1.0, "N m", "my_inf")]
    fig, axes = _figure(2.4, 1, 3, sharex=True)
    with plt.rc_context(STYLE):
        fig.subplots_adjust(left=0.085, right=0.99, bottom=0.34, top=0.9, wspace=0.32)
        for ax, (ch, sign, unit, key) in zip(axes.flat, rows):
            col = ch if ch in hist.columns else column(hist, ch)
            for (colour, ls), cell in zip(cell_styles(cells, factors), cells):
                h = hist[(hist["test"] == cell["test"]) & (hist["t"] <= t_max)]
                ax.plot(h["t"] * 1e3, sign * h[col], color=colour, ls=ls, lw=1.0, gid=f"test:{int(cell['test'])}")
            ax.axhline(0, color="k", lw=0.4)
            ax.set_title(names[key], pad=3)
            ax.set_ylabel(f"extension + ({unit})")
            ax.grid(alpha=0.3, lw=0.5)
        axes[0, 1].set_xlabel("time from the pulse start (ms)")  # one label for the three: they share the axis
        handles = [plt.Line2D([], [], color=c, ls=ls, lw=1.2) for c, ls in cell_styles(cells, factors)]
        fig.legend(handles, [_cell_title(c, factors, names) for c in cells], loc="lower center", ncol=2,
                   frameon=False, borderaxespad=0.1)
    return fig


# ------------------------------------------------------------------------------------------------- interaction
def interaction(table: pd.DataFrame, criteria=("head_angle", "my_sup", "my_inf"), by: str = "d_x",
                across: str = "k_upper", names: Mapping | None = None, study: pd.DataFrame | None = None):
    """The mean of each criterion at the four level pairs of `by` (the x axis) and `across` (one line a level),
    one panel a criterion (at most four), from a matrix table (table1.csv); the study's Table 1 means dashed
    beside them when `study` is given. Levels in the order the table first lists them."""
    names = names_with_registry(names)
    if len(criteria) > MAX_PANELS:
        raise ValueError(f"{len(criteria)} criteria: a printed figure has at most {MAX_PANELS} panels")
    fig, axes = _figure(2.15, 1, len(criteria))
    xl = list(dict.fromkeys(table[by].astype(str)))
    ll = list(dict.fromkeys(table[across].astype(str)))
    x = np.arange(len(xl))
    colours = dict(zip(ll, LEVEL_COLOURS))
    with plt.rc_context(STYLE):
        fig.subplots_adjust(left=0.075, right=0.99, bottom=0.31, top=0.89, wspace=0.38)
        for ax, c in zip(axes.flat, criteria):
            unit, factor = shown_unit(c)
            for data, ls, mk, who in ((table, "-", "o", "model"), (study, "--", "s", "study")):
                if data is None:
                    continue
                m = data.assign(**{by: data[by].astype(str), across: data[across].astype(str)}).groupby(
                    [across, by])[c].mean() * factor
                for lv in ll:
                    ax.plot(x, [m.get((lv, xv), np.nan) for xv in xl], ls=ls, marker=mk, ms=3.5,
                            color=colours[lv], lw=1.0, gid=f"{who}:{across}={lv}")
            ax.set_xticks(x, [level_label(by, v) for v in xl])
            ax.set_xlim(-0.3, len(xl) - 0.7)
            ax.set_xlabel(names.get(by, by))
            n = table.groupby([across, by]).size()
            each = f", mean of {int(n.iloc[0])} tests" if n.nunique() == 1 and n.iloc[0] > 1 else ""
            ax.set_title(f"{names.get(c, c)}{each}", pad=3)
            ax.set_ylabel(f"{names.get(c, c)} ({unit})" if unit not in ("", "1") else names.get(c, c))
            ax.grid(alpha=0.3, lw=0.5)
        handles = [plt.Line2D([], [], color=colours[lv], marker="o", ms=3.5, lw=1.0) for lv in ll]
        labels = [f"{names.get(across, across)} {level_label(across, lv)}" for lv in ll]
        if study is not None:
            handles += [plt.Line2D([], [], color="k", ls="-", lw=1.0), plt.Line2D([], [], color="k", ls="--", lw=1.0)]
            labels += ["this model", "study (Table 1)"]
        fig.legend(handles, labels, loc="lower center", ncol=len(labels), frameon=False, borderaxespad=0.1)
    return fig


# ------------------------------------------------------------------------------------------------- sensitivity
def sensitivity_indices(idx: pd.DataFrame, method: str, parameters, outputs, names: Mapping | None = None):
    """One panel of a sensitivity study's indices (the sensitivity stage's indices.csv): a row an output, a column
    a parameter, the cell's shade and number the parameter's ranking index (Morris mu*, Sobol ST) over the output's
    largest (1: the most influential parameter of that output); with Morris, the number's sign is that of the
    mean effect mu (raising the parameter raises (+) or lowers (-) the output on average). `names`: key ->
    label of the parameters and outputs."""
    import textwrap

    names = names_with_registry(names)
    key = "mu_star" if method == "morris" else "ST"
    outs = [o for o in outputs if o in set(idx["output"])]
    g = idx.set_index(["output", "parameter", "index"])["value"]
    rel = np.full((len(outs), len(parameters)), np.nan)
    sign = np.ones_like(rel)
    for i, o in enumerate(outs):
        v = np.array([g.get((o, p, key), np.nan) for p in parameters], float)
        top = np.nanmax(np.abs(v)) if np.isfinite(v).any() else np.nan
        rel[i] = np.abs(v) / top if top and np.isfinite(top) else np.nan
        if method == "morris":
            sign[i] = [np.sign(g.get((o, p, "mu"), 1.0)) or 1.0 for p in parameters]
    h = 0.6 + 0.19 * len(outs)
    fig, axes = _figure(h, 1, 1)
    ax = axes[0, 0]
    with plt.rc_context(STYLE):
        ax.pcolormesh(np.arange(rel.shape[1] + 1) - 0.5, np.arange(rel.shape[0] + 1) - 0.5,
                      np.ma.masked_invalid(rel), cmap="Blues", vmin=0.0, vmax=1.0, edgecolors="white", linewidth=0.8)
        ax.invert_yaxis()  # vector cells (an image would embed a raster)
        for i in range(rel.shape[0]):
            for j in range(rel.shape[1]):
                if np.isfinite(rel[i, j]):
                    t = f"{sign[i, j] * rel[i, j]:+.2f}".replace("-", "−") if method == "morris" else \
                        f"{rel[i, j]:.2f}"
                    ax.text(j, i, t, ha="center", va="center", fontsize=7,
                            color="white" if rel[i, j] > 0.6 else "black")
        ax.set_xticks(range(len(parameters)), ["\n".join(textwrap.wrap(names.get(p, p), 14)) for p in parameters])
        ax.xaxis.tick_top()
        ax.set_yticks(range(len(outs)), [names.get(o, o) for o in outs])
        ax.tick_params(length=0)
        for sp in ax.spines.values():
            sp.set_visible(False)
        fig.subplots_adjust(left=0.2, right=0.995, top=1 - 0.5 / h, bottom=0.03 / h)
    return fig


# ------------------------------------------------------------------------------------------------- demo
def conclusion_3_tests() -> tuple[int, ...]:
    """The study's tests whose joint pairs decide its conclusion 3: stiff upper, soft lower seatback, the joint soft
    then stiff, the headrest near then far (test numbers of the study's design, pipeline/study/design.py)."""
    from pipeline.study.design import CELLS, FACTORS

    picked = [(FACTORS["d_x"].index(c["d_x"]), FACTORS["k_joint"].index(c["k_joint"]), i)
              for i, c in enumerate(CELLS, start=1) if c["k_upper"] == "stiff" and c["k_lower"] == "soft"]
    return tuple(i for *_, i in sorted(picked))


def _demo(out: Path, matrix: Path) -> list[str]:
    """All four figures from a matrix run's outputs into `out` (written once all are drawn); a missing input is
    one line (SystemExit) before anything is written."""
    from omegaconf import OmegaConf

    from models import pulse as pulses
    from pipeline.frame.output import atomic_output
    from pipeline.study.design import REFERENCE

    need = ("poses.json", "neck_histories.csv", "table1.csv", ".compose_index.json")
    gone = [f for f in need if not (matrix / f).is_file()]
    if gone:
        raise SystemExit(f"study_figures: MATRIX_DIR = {matrix}: no {', '.join(gone)}; give the output_dir of a "
                         "matrix run (python -m pipeline.matrix) made with the result cache on")
    poses = json.loads((matrix / "poses.json").read_text())
    by_test = {c["test"]: c for c in poses["cells"]}
    tests = conclusion_3_tests()
    missing = [t for t in tests if t not in by_test]
    if missing:
        raise SystemExit(f"study_figures: poses.json in {matrix}: no poses of test(s) {missing}; accepted: the "
                         "study's 16-cell matrix run with the result cache on")
    chosen = [by_test[t] for t in tests]
    index = json.loads((matrix / ".compose_index.json").read_text())["cells"]
    p = pulses.make(OmegaConf.create(next(iter(index.values()))["sim"]["pulse"]))  # the pulse the cells ran
    hist = pd.read_csv(matrix / "neck_histories.csv")
    table = pd.read_csv(matrix / "table1.csv")
    study = pd.read_csv(REFERENCE / "paper_table1.csv")
    figures = {"side_view": side_view(chosen), "pulse": pulse(p.t, p.a), "histories": histories(hist, chosen),
               "interaction": interaction(table, study=study)}
    with atomic_output(out) as tmp:
        for name, fig in figures.items():
            save(fig, Path(tmp) / name)
    return [str(out / f"{name}.{ext}") for name in figures for ext in ("svg", "pdf")]


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit("usage: python -m pipeline.document.study_figures OUTDIR MATRIX_DIR")
    for f in _demo(Path(sys.argv[1]), Path(sys.argv[2])):
        print(f)
