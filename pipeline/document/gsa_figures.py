"""The figures of a sensitivity study: every output's indices (Morris mu*, sigma or Sobol S1, ST), Sobol's
second-order indices, the response surface's cross-validated predictions, and the design maps over two parameters
with every limited criterion's contours and the region meeting all the rating limits."""
from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd

import models.schema  # noqa: F401  (registers the structured configs the points compose)
from pipeline.frame.app import pyplot
from pipeline.study import gsa
from pipeline.study.space import Space


# ----------------------------------------------------------------------------- figures
def fig_indices(idx: pd.DataFrame, method: str, names, outputs, path: Path) -> None:
    plt = pyplot()
    outs = [o for o in outputs if o in set(idx["output"])]
    n = max(len(outs), 1)
    cols = min(5, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.4 * cols, 2.9 * rows), squeeze=False)
    x = np.arange(len(names))
    for k, o in enumerate(outs):
        ax = axes[k // cols, k % cols]
        g = idx[idx["output"] == o].set_index(["parameter", "index"])
        if method == "morris":
            ms = [g.loc[(p, "mu_star"), "value"] for p in names]
            mc = [g.loc[(p, "mu_star"), "conf"] for p in names]
            sg = [g.loc[(p, "sigma"), "value"] for p in names]
            ax.bar(x - 0.2, ms, 0.4, yerr=mc, capsize=2, label="mu*")
            ax.bar(x + 0.2, sg, 0.4, label="sigma", color="tab:gray")
        else:
            for j, (key, c) in enumerate((("S1", "tab:blue"), ("ST", "tab:orange"))):
                ax.bar(x + (j - 0.5) * 0.4, [g.loc[(p, key), "value"] for p in names], 0.4,
                       yerr=[g.loc[(p, key), "conf"] for p in names], capsize=2, label=key, color=c)
            ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
        ax.set_xticks(x, names, rotation=35, ha="right", fontsize=7)
        ax.set_title(o, fontsize=9)
        ax.axhline(0, color="k", lw=0.5)
        if k == 0:
            ax.legend(fontsize=7)
    for k in range(len(outs), rows * cols):
        axes[k // cols, k % cols].axis("off")
    what = "Morris mu* (bars: confidence interval) and sigma" if method == "morris" else \
        "Sobol first-order S1 and total ST indices (bars: confidence intervals)"
    fig.suptitle(what, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def fig_interactions(idx: pd.DataFrame, names, outputs, path: Path) -> None:
    """Sobol second-order indices S2 of every output as a matrix over the parameter pairs."""
    plt = pyplot()
    s2 = idx[idx["index"] == "S2"]
    outs = [o for o in outputs if o in set(s2["output"])]
    n = max(len(outs), 1)
    cols = min(5, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.0 * rows), squeeze=False)
    for k, o in enumerate(outs):
        ax = axes[k // cols, k % cols]
        mat = np.full((len(names), len(names)), np.nan)
        for r in s2[s2["output"] == o].itertuples():
            a, b = r.parameter.split(":")
            mat[names.index(a), names.index(b)] = mat[names.index(b), names.index(a)] = r.value
        im = ax.imshow(mat, vmin=0.0, vmax=max(0.05, float(np.nanmax(mat)) if np.isfinite(mat).any() else 0.05),
                       cmap="magma_r")
        ax.set_xticks(range(len(names)), names, rotation=45, ha="right", fontsize=6)
        ax.set_yticks(range(len(names)), names, fontsize=6)
        ax.set_title(o, fontsize=8)
        fig.colorbar(im, ax=ax, shrink=0.7).ax.tick_params(labelsize=6)
    for k in range(len(outs), rows * cols):
        axes[k // cols, k % cols].axis("off")
    fig.suptitle("Sobol second-order indices S2 (the share of the variance two parameters cause together)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


# an output's SI unit -> (factor, the unit the report shows); "1" and "" are shown without a unit
SHOWN_UNITS = {"s": (1e3, "ms"), "m/s^2": (1 / 9.80665, "g"), "m^2/s^2": (1.0, "m²/s²"), "1": (1.0, "")}


def fig_surface(surface: gsa.Surface, outputs, path: Path) -> None:
    """Each output's cross-validated prediction against its sled run, four panels a row at the report's print
    width (the reader's names, SI units as the runs give them): PNG (the stage's overview) and SVG and PDF beside
    it (text as text)."""
    from models import criteria
    from models.indicators import UNITS
    from pipeline.document import glossary
    from pipeline.document import study_figures as sf

    plt = pyplot()
    outs = [o for o in outputs if o in surface.cv_points]
    n = max(len(outs), 1)
    cols = min(4, n)
    rows = math.ceil(n / cols)
    cv = surface.cv.set_index("output")
    with plt.rc_context(sf.STYLE):
        h = 1.9 * rows + 0.2
        fig, axes = plt.subplots(rows, cols, figsize=(sf.WIDTH_IN, h), squeeze=False)
        fig.subplots_adjust(left=0.095, right=0.985, bottom=0.4 / h, top=1 - 0.38 / h, wspace=0.42, hspace=0.75)
        for k, o in enumerate(outs):
            ax = axes[k // cols, k % cols]
            unit = {**criteria.UNITS, **UNITS}.get(o, "")
            f, unit = SHOWN_UNITS.get(unit, (1.0, unit))  # the report's units (ms, g)
            v, p = (np.asarray(a, float) * f for a in surface.cv_points[o])
            ax.scatter(v, p, s=5, alpha=0.7, color="#1f5fa8", linewidths=0)
            lim = [min(v.min(), p.min()), max(v.max(), p.max())]
            ax.plot(lim, lim, "k:", lw=0.6)
            ax.set_title(f"{glossary.output(o)}\nQ2 {cv.loc[o, 'q2']:.2f}" + (f", {unit}" if unit else ""), pad=3)
            ax.grid(alpha=0.3, lw=0.5)
            if k % cols == 0:
                ax.set_ylabel("cross-validated prediction")
            if k // cols == rows - 1 or k + cols >= len(outs):
                ax.set_xlabel("sled run")
        for k in range(len(outs), rows * cols):
            axes[k // cols, k % cols].axis("off")
        fig.savefig(path, dpi=110)
    sf.save(fig, path.with_suffix(""))


def design_map(res, space: Space, a: str, b: str, at_unit: np.ndarray, grid: int, path: Path,
               optimum_unit=None) -> dict:
    """Contours of every limited criterion over parameters a, b (the others at `at_unit`), the limit's line,
    the region meeting all the limits, the simulated points (their projection) drawn on each panel."""
    plt = pyplot()
    ia, ib = space.names.index(a), space.names.index(b)
    g = np.linspace(0.0, 1.0, grid)
    ua, ub = np.meshgrid(g, g)
    u = np.tile(at_unit, (grid * grid, 1))
    u[:, ia], u[:, ib] = ua.ravel(), ub.ravel()
    lims, groups, surface = res["limits"], res["groups"], res["surface"]
    keys = list(dict.fromkeys(lm.key for lm in lims)) or res["fitted"][:5]
    pred = surface.predict(u, keys)
    va, vb = space.values(u)[:, ia].reshape(grid, grid), space.values(u)[:, ib].reshape(grid, grid)
    ok = gsa.feasible(gsa.margins(pred, lims), groups).reshape(grid, grid) if lims else np.ones((grid, grid), bool)
    panels = [lm for lm in lims] if lims else [None] * len(keys)
    n = len(panels) + 1
    cols = min(5, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols, 2.9 * rows), squeeze=False)
    xs = res["x"]
    for k, lm in enumerate(panels):
        ax = axes[k // cols, k % cols]
        key = lm.key if lm else keys[k]
        z = pred[key].to_numpy().reshape(grid, grid)
        if lm is not None:  # in the limit's unit and sign: the limit is an upper bound of what is drawn
            z = lm.sign * lm.factor * z
        ax.contourf(va, vb, z, levels=10, cmap="viridis", alpha=0.85)
        cs = ax.contour(va, vb, z, levels=5, colors="k", linewidths=0.4)
        ax.clabel(cs, fontsize=5, fmt="%.3g")
        if lm is not None:
            if z.min() < lm.limit < z.max():
                ax.contour(va, vb, z, levels=[lm.limit], colors="r", linewidths=1.2)
            ax.set_title(f"{lm.name} ({'-' if lm.sign < 0 else ''}{key}, {lm.unit}); red: {lm.kind} {lm.limit:g}",
                         fontsize=7)
        else:
            ax.set_title(key, fontsize=8)
        ax.scatter(xs[:, ia], xs[:, ib], s=6, c="w", edgecolors="k", linewidths=0.3)
        ax.tick_params(labelsize=6)
    ax = axes[(n - 1) // cols, (n - 1) % cols]
    ax.contourf(va, vb, ok.astype(float), levels=[-0.5, 0.5, 1.5], colors=["#f2d0d0", "#bfe3bf"])
    ax.scatter(xs[:, ia], xs[:, ib], s=8, c=np.where(res["samples"].get("meets_limits", pd.Series(True, index=range(len(xs)))),
                                                    "tab:green", "tab:red"), edgecolors="k", linewidths=0.3)
    if optimum_unit is not None:
        ov = space.values(optimum_unit)
        ax.plot(ov[ia], ov[ib], "k*", ms=12)
    ax.set_title(f"green: every limit met ({ok.mean():.0%} of the map)\npoints: the runs, green where they meet them",
                 fontsize=7)
    ax.tick_params(labelsize=6)
    for k in range(n, rows * cols):
        axes[k // cols, k % cols].axis("off")
    for k in range(n):
        axx = axes[k // cols, k % cols]
        axx.set_xlabel(f"{a} ({space.units[ia]})", fontsize=7)
        axx.set_ylabel(f"{b} ({space.units[ib]})", fontsize=7)
    held = ", ".join(f"{nm}={v:.4g}" for i, (nm, v) in enumerate(zip(space.names, space.values(at_unit)))
                     if i not in (ia, ib))
    fig.suptitle(f"Design map over {a} and {b} (response surface); held: {held}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    if lims:
        print_map(res, space, (ia, ib), (va, vb), pred, ok, optimum_unit, path.with_suffix(""))
    return {"pair": [a, b], "feasible_fraction": float(ok.mean()), "file": path.name}


PRINT_LIMITS = 3  # the print map's criteria: the three closest to their limits over the map, and the region


def _shown(v, unit: str):
    """A parameter's values and unit as the report shows them (N/m as N/cm, m as cm)."""
    return {"N/m": (v / 100.0, "N/cm"), "m": (v * 100.0, "cm")}.get(unit, (v, "" if unit in ("", "-") else unit))


def print_map(res, space: Space, ij, grids, pred: pd.DataFrame, ok: np.ndarray, optimum_unit, stem: Path) -> None:
    """The design map drawn for print (SVG and PDF, text as text, at most four panels at the A4 body width): the
    PRINT_LIMITS criteria that come closest to their limits over the map (their least margin), each with its limit
    in red, and the region meeting every limit with the runs and the optimum."""
    from pipeline.document import glossary
    from pipeline.document import study_figures as sf

    plt = pyplot()
    (ia, ib), (va, vb) = ij, grids
    lims = res["limits"]
    m = gsa.margins(pred, lims)
    close = sorted(lims, key=lambda lm: float(m[lm.name].min()))[:PRINT_LIMITS]
    xa, ua = _shown(va, space.units[ia])
    xb, ub = _shown(vb, space.units[ib])
    pts = res["x"]
    pa, _ = _shown(pts[:, ia], space.units[ia])
    pb, _ = _shown(pts[:, ib], space.units[ib])
    with plt.rc_context(sf.STYLE):
        fig, axes = plt.subplots(1, len(close) + 1, figsize=(sf.WIDTH_IN, 2.35), squeeze=False)
        fig.subplots_adjust(left=0.085, right=0.99, bottom=0.2, top=0.83, wspace=0.62)
        for ax, lm in zip(axes.flat, close):
            z = lm.sign * lm.factor * pred[lm.key].to_numpy().reshape(va.shape)
            cf = ax.contourf(xa, xb, z, levels=8, cmap="viridis", alpha=0.85)
            if z.min() < lm.limit < z.max():
                ax.contour(xa, xb, z, levels=[lm.limit], colors="r", linewidths=1.2)
            cb = fig.colorbar(cf, ax=ax, pad=0.02)
            cb.ax.tick_params(labelsize=7)
            unit = "" if lm.unit in ("", "1", "-") else f" ({lm.unit})"
            ax.set_title("\n".join(textwrap.wrap(f"{glossary.criterion(lm.key)}{unit}", 20)), pad=3)
        ax = axes.flat[len(close)]
        ax.contourf(xa, xb, ok.astype(float), levels=[-0.5, 0.5, 1.5], colors=["#f2d0d0", "#bfe3bf"])
        meets = res["samples"]["meets_limits"] if "meets_limits" in res["samples"] else pd.Series(True,
                                                                                                 index=range(len(pts)))
        ax.scatter(pa, pb, s=7, c=np.where(meets, "tab:green", "tab:red"), edgecolors="k", linewidths=0.3)
        if optimum_unit is not None:
            ov = space.values(optimum_unit)
            ax.plot(*(_shown(ov[i], space.units[i])[0] for i in (ia, ib)), "k*", ms=9)
        ax.set_title(f"All limits met:\n{ok.mean():.0%} of the map", pad=3)
        fig.supxlabel(f"{glossary.parameter(space.names[ia])} ({ua})" if ua else glossary.parameter(space.names[ia]),
                      y=0.01, fontsize=8)  # one label under all four panels (they share the axis)
        axes.flat[0].set_ylabel(f"{glossary.parameter(space.names[ib])} ({ub})" if ub else
                                glossary.parameter(space.names[ib]))
    sf.save(fig, stem)
