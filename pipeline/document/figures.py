"""The figures the report draws itself from the stage outputs, sized for the page (16.5 cm wide) and saved as
SVG with their text as text, so the PDF keeps them as vector graphics and the HTML embeds them as they are.
Their margins are set, not computed by a layout engine (which costs about a second per run)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

WIDTH_IN = 6.5  # the PDF's text width
STUDY_COLOUR, MODEL_COLOUR = "#9e9e9e", "#1f5fa8"

plt.rcParams.update({
    "font.family": "DejaVu Sans", "font.size": 7.5, "axes.titlesize": 7.5, "axes.labelsize": 7.5,
    "xtick.labelsize": 7, "ytick.labelsize": 7, "legend.fontsize": 7, "axes.linewidth": 0.6,
    "xtick.major.width": 0.6, "ytick.major.width": 0.6, "svg.fonttype": "none", "svg.hashsalt": "report",
    "axes.spines.top": False, "axes.spines.right": False, "figure.dpi": 100,
})


def _save(fig, path: Path) -> Path:
    fig.savefig(path, metadata={"Date": None})
    plt.close(fig)
    return path


SECOND_COLOUR = "#c8611d"  # the second criterion of a panel (this model); its study bar is a lighter shade
GROUP_TITLES = {"deg": "head angle (deg)", "N m": "neck moments (N m)", "N": "neck shear forces (N)"}


def by_unit(criteria: dict, units: dict | None) -> list[tuple[str, list[str]]]:
    """The panels of a figure: one per unit, its criteria in their order ((title, [criteria])), so that a figure
    of the five criteria has three panels on paper (head angle; the two moments; the two shears); without
    `units`, one panel per criterion."""
    if not units:
        return [(criteria[c], [c]) for c in criteria]
    groups: dict = {}
    for c in criteria:
        groups.setdefault(units[c], []).append(c)
    return [(GROUP_TITLES.get(u, u) if len(cs) > 1 else criteria[cs[0]], cs) for u, cs in groups.items()]


def _colours(k: int) -> tuple[str, str]:
    """(this model's, the study's) colour of a panel's k-th criterion."""
    return ((MODEL_COLOUR, STUDY_COLOUR), (SECOND_COLOUR, "#e7b48f"))[k % 2]


def main_effects(eff: pd.DataFrame, criteria: dict, factors: dict, path: Path, study: bool,
                 units: dict | None = None, short: dict | None = None) -> Path:
    """One panel per unit (`by_unit`): the effect of each factor change (horizontal bars), per criterion of the
    panel, the study's beside the model's when `study`. eff: columns criterion, change (a label), effect[,
    effect_study]; `short`: the criteria's names in a panel's legend."""
    crits = {c: criteria[c] for c in criteria if c in set(eff["criterion"])}
    panels = by_unit(crits, units)
    changes = list(dict.fromkeys(eff["change"]))
    labels = [factors.get(ch, ch) for ch in changes]
    most = max(len(cs) for _, cs in panels)
    per = most * (2 if study else 1)  # bars per change
    legend_in = 0.32 + 0.13 * per if study or most > 1 else 0.25  # the tick labels and a panel's legend below
    height = 0.2 + legend_in + (0.14 * per + 0.12) * len(changes)
    fig, axes = plt.subplots(1, len(panels), figsize=(WIDTH_IN, height), sharey=True)
    left = (0.15 + 0.052 * max(len(s) for s in labels)) / WIDTH_IN
    fig.subplots_adjust(left=left, right=0.985, top=1 - 0.2 / height, bottom=legend_in / height, wspace=0.12)
    axes = np.atleast_1d(axes)
    y = np.arange(len(changes))[::-1]
    h = 0.8 / per
    for ax, (title, cs) in zip(axes, panels):
        k = 0
        for n, c in enumerate(cs):
            e = eff[eff["criterion"] == c].set_index("change").reindex(changes)
            model, light = _colours(n)
            name = (short or {}).get(c, criteria[c]) if len(cs) > 1 else ""
            sep = ": " if name else ""
            if study:
                ax.barh(y + 0.4 - h * (k + 0.5), e["effect_study"], h, color=light, label=f"{name}{sep}study")
                k += 1
            ax.barh(y + 0.4 - h * (k + 0.5), e["effect"], h, color=model, label=f"{name}{sep}this model")
            k += 1
        ax.axvline(0, color="k", lw=0.6)
        ax.set_title(title, pad=3)
        ax.grid(axis="x", alpha=0.3, lw=0.5)
        ax.tick_params(axis="y", length=0)
        if len(cs) > 1 or study:  # under the panel, below its tick labels, one entry a line
            pos = ax.get_position()
            fig.legend(*ax.get_legend_handles_labels(), loc="upper center", frameon=False, handlelength=1.0,
                       fontsize=7, borderaxespad=0.0, labelspacing=0.25,
                       bbox_to_anchor=((pos.x0 + pos.x1) / 2, pos.y0 - 0.22 / height))
    axes[0].set_yticks(y, labels)
    return _save(fig, path)


def comparison(side: pd.DataFrame, criteria: dict, rho: dict, path: Path, units: dict | None = None,
               short: dict | None = None) -> Path:
    """This model against the study, cell by cell, one panel per unit (`by_unit`; a marker and colour per
    criterion of the panel, its rank correlation in the legend), the cells numbered."""
    panels = by_unit(dict(criteria), units)
    fig, axes = plt.subplots(1, len(panels), figsize=(WIDTH_IN, 2.75), squeeze=False)
    axes = axes[0]
    fig.subplots_adjust(left=0.075, right=0.985, bottom=0.3, top=0.92, wspace=0.32)
    for ax, (title, cs) in zip(axes, panels):
        xs = pd.concat([side[f"{c}_study"].astype(float) for c in cs])
        ys = pd.concat([side[c].astype(float) for c in cs])
        hi = max(float(xs.max()), float(ys.max())) * 1.08 + 1e-9
        lo = min(0.0, float(xs.min()), float(ys.min()))
        for n, c in enumerate(cs):
            r = rho.get(c)
            name = (short or {}).get(c, criteria[c]) if len(cs) > 1 else "cells"
            ax.scatter(side[f"{c}_study"].astype(float), side[c].astype(float), s=10, color=_colours(n)[0],
                       marker="os"[n % 2], zorder=3,
                       label=name + (f", rank correlation {r:.2f}" if r is not None else ""))
        ax.plot([lo, hi], [lo, hi], color="k", lw=0.6, ls=":")
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
        ax.set_title(title, pad=3)
        ax.set_xlabel("study (Table 1)")
        ax.set_ylabel("this model")
        ax.grid(alpha=0.3, lw=0.5)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False, handletextpad=0.2, fontsize=7)
    for ax, (_, cs) in zip(axes, panels):  # the layout is final: the labels are placed in it
        _label_points(fig, ax, [(int(t), float(a), float(b)) for c in cs for t, a, b in
                                zip(side["test"], side[f"{c}_study"], side[c])])
    return _save(fig, path)


def _label_points(fig, ax, points, size=7.0):
    """Number the points without letting two labels overlap: points at one place share a label ("3, 9"),
    each label takes the first free place of four around its point, and a label with no free place is left
    out (the table beside the figure lists every cell). The figure's layout must be final."""
    to_pt = 72.0 / fig.dpi
    groups, where = {}, {}
    for n, a, b in points:
        px, py = (v * to_pt for v in ax.transData.transform((a, b)))
        key = next((k for k in groups if abs(k[0] - px) < 2.5 and abs(k[1] - py) < 2.5), (px, py))
        groups.setdefault(key, []).append(n)
        where.setdefault(key, (a, b))
    taken = [(px - 2.5, py - 2.5, px + 2.5, py + 2.5) for px, py in groups]  # the markers themselves
    frame = [v * to_pt for v in ax.bbox.extents]
    for (px, py), ns in groups.items():
        text = ", ".join(str(n) for n in sorted(ns))
        w, h = 0.62 * size * len(text), size
        for dx, dy in ((3, 1.5), (3, -1.5 - h), (-3 - w, 1.5), (-3 - w, -1.5 - h)):
            box = (px + dx, py + dy, px + dx + w, py + dy + h)
            inside = frame[0] <= box[0] and box[2] <= frame[2] and frame[1] <= box[1] and box[3] <= frame[3]
            if inside and not any(box[0] < o[2] and o[0] < box[2] and box[1] < o[3] and o[1] < box[3] for o in taken):
                taken.append(box)
                ax.annotate(text, where[(px, py)], xytext=(dx, dy), textcoords="offset points", fontsize=size,
                            color="#444", va="bottom", ha="left", annotation_clip=False)
                break


def interaction(cells: pd.DataFrame, criteria: dict, by: str, across: str, labels: dict, path: Path) -> Path:
    """The effect of `by` (its second level minus its first) at each level of `across`, model and study.
    cells: columns criterion, level (of `across`), effect, effect_study."""
    crits = [c for c in criteria if c in set(cells["criterion"])]
    fig, axes = plt.subplots(1, len(crits), figsize=(WIDTH_IN, 1.75))
    fig.subplots_adjust(left=0.085, right=0.8, bottom=0.22, top=0.87, wspace=0.32)
    axes = np.atleast_1d(axes)
    levels = list(dict.fromkeys(cells["level"]))
    x = np.arange(len(levels))
    for ax, c in zip(axes, crits):
        e = cells[cells["criterion"] == c].set_index("level").reindex(levels)
        ax.bar(x - 0.19, e["effect_study"], 0.38, color=STUDY_COLOUR, label="study (Table 1)")
        ax.bar(x + 0.19, e["effect"], 0.38, color=MODEL_COLOUR, label="this model")
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xticks(x, [f"{labels.get(across, across)}\n{lv}" for lv in levels])
        ax.set_title(criteria[c], pad=3)
        ax.grid(axis="y", alpha=0.3, lw=0.5)
    axes[0].set_ylabel(f"effect of {labels.get(by, by)}")
    handles, labs = axes[0].get_legend_handles_labels()
    fig.legend(handles, labs, loc="center right", frameon=False, borderaxespad=0.2)
    return _save(fig, path)


def joint_mechanism(hist: pd.DataFrame, pairs: list[tuple[str, int, int]], yields: dict, path: Path,
                    t_max: float = 0.16) -> Path:
    """How the seatback joint acts: one column per pair of cells that differ only in the joint (title, soft
    test, stiff test); rows: head-torso extension, the recliner's moment (total; dashed: the part from the head
    on the headrest) with each joint's yield moment, and the headrest face's rearward travel. hist: the matrix's
    histories.csv (SI units; angles in deg)."""
    fig, axes = plt.subplots(3, len(pairs), figsize=(WIDTH_IN, 4.6), sharex=True, squeeze=False)
    fig.subplots_adjust(left=0.1, right=0.985, bottom=0.14, top=0.94, wspace=0.28, hspace=0.18)
    colours = {"soft": "#d9822b", "stiff": MODEL_COLOUR}
    for j, (title, *tests) in enumerate(pairs):
        for test, level in zip(tests, ("soft", "stiff")):
            h = hist[(hist["test"] == test) & (hist["t"] <= t_max)]
            t = h["t"].to_numpy() * 1e3
            kw = dict(color=colours[level], lw=1.0)
            axes[0, j].plot(t, h["head_torso_angle"], label=f"K-joint {level}", **kw)
            axes[1, j].plot(t, h["recliner_moment"], **kw)
            axes[1, j].plot(t, h["recliner_moment_head"], ls="--", **kw)
            axes[1, j].axhline(yields[level], color=colours[level], lw=0.5, ls=":")
            axes[2, j].plot(t, -(h["headrest_x"] - h["headrest_x"].iloc[0]) * 100, **kw)
        axes[0, j].set_title(title, pad=3)
        axes[2, j].set_xlabel("time from the pulse start (ms)")
        for ax in axes[:, j]:
            ax.grid(alpha=0.3, lw=0.5)
    axes[0, 0].set_ylabel("head-torso\nextension (deg)")
    axes[1, 0].set_ylabel("recliner moment\n(N m)")
    axes[2, 0].set_ylabel("headrest travel\nrearward (cm)")
    handles, labs = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labs, loc="lower center", ncol=2, frameon=False, borderaxespad=0.1)
    return _save(fig, path)
