"""The neck validation stage's figures (pipeline/validate_neck.py), drawn for print in the report's figure style
(pipeline.document.study_figures) and saved as PNG (the DVC plot) beside SVG and PDF (the report's):
- `figures`: the Mertz rig against its corridor, the Tarriere rig against the volunteers' peaks, the Hybrid III
  pendulum against its certification corridors (mertz, tarriere, pendulum);
- `minisled_figures`: the mini-sled's four measures against time and each neck's separation of the three
  headrests (minisled, minisled_separation).
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from models import minisled as ms
from models.filters import column
from pipeline.document import glossary
from pipeline.document import study_figures as sf
from pipeline.frame.app import pyplot


def _print_axes(rows: int, cols: int, h: float):
    """A figure at its printed size (the report's body width) in the report's figure style."""
    plt = pyplot()
    return plt.subplots(rows, cols, figsize=(sf.WIDTH_IN, h), squeeze=False)


def _style():
    return pyplot().rc_context(sf.STYLE)


def _peak_title(k: str) -> str:
    """A mini-sled measure's reader's title: its PEAKS label without the filter and peak notes."""
    return ms.PEAKS[k][3].split(" (")[0].replace(" -My", "")


def minisled_figures(out: Path, ch: dict, sep: dict) -> None:
    """The mini-sled's four measures against time (a panel each; colour the headrest, line style the neck) and
    each neck's separation of the three headrests, drawn for print."""
    plt = pyplot()
    cols = {"production": "tab:blue", "locked": "tab:orange", "rigid": "tab:green"}
    styles = dict(zip(ch, ("-", "--", ":", "-.")))
    with _style():
        fig, axs = _print_axes(1, len(ms.PEAKS), 2.3)
        for ax, (k, (col, sign, unit, _)) in zip(axs[0], ms.PEAKS.items()):
            scale, shown = (1 / 9.80665, "g") if unit == "m/s^2" else (1.0, unit)
            for n in ch:
                for m, df in ch[n].items():
                    c = column(df, col) if col in ms.CLASS_OF else col
                    y = df[c] if k in ("oc_fx", "head_ax") else sign * df[c]
                    ax.plot(df["t"] * 1e3, y * scale, color=cols.get(m), ls=styles[n], lw=0.9)
            ax.set_title("\n".join(textwrap.wrap(_peak_title(k), 18)), pad=3)
            ax.set_ylabel(shown)
            ax.grid(alpha=0.3, lw=0.5)
        fig.supxlabel("time (ms)", y=0.13, fontsize=8)
        hs = [plt.Line2D([], [], color=c) for c in cols.values()] + \
            [plt.Line2D([], [], color="k", ls=styles[n]) for n in ch]
        fig.legend(hs, [f"headrest {glossary.variant('headrest', m)}" for m in cols] + [glossary.neck(n) for n in ch],
                   loc="lower center", ncol=len(hs), frameon=False, borderaxespad=0.1, fontsize=7)
        fig.subplots_adjust(left=0.07, right=0.99, bottom=0.3, top=0.86, wspace=0.45)
    _save(fig, out / "minisled", tight=False)
    keys = [*ms.PEAKS, "mean"]
    with _style():
        fig, axs = _print_axes(1, 1, 2.0)
        ax = axs[0, 0]
        w = 0.8 / max(1, len(sep))
        for i, (n, s_) in enumerate(sep.items()):
            ax.bar(np.arange(len(keys)) + i * w, [s_[k] for k in keys], w, label=glossary.neck(n))
        ax.set_xticks(np.arange(len(keys)) + 0.4 - w / 2, [_peak_title(k) if k in ms.PEAKS else "mean of the four"
                                                           for k in keys])
        ax.set_ylabel("(max − min) / mean")
        ax.set_title("How strongly each neck separates the three headrests", pad=3)
        ax.grid(alpha=0.3, axis="y", lw=0.5)
        ax.legend(frameon=False)
    _save(fig, out / "minisled_separation")


def figures(out: Path, curves: dict, vc) -> None:
    """The rigs' figures drawn for print: the Mertz rig against its corridor, the Tarriere rig against the
    volunteers' peaks, the Hybrid III pendulum against its certification corridors (time in ms, the necks by
    their labels)."""
    plt = pyplot()
    cols = {"rid3": "tab:blue", "biofidelic": "tab:green", "hybrid3": "tab:red"}
    m = vc.mertz
    with _style():
        fig, axs = _print_axes(1, len(m.severities_g), 2.5)
        for ax, g in zip(axs[0], m.severities_g):
            ca = m.corridor.angle_deg
            ax.fill_between(ca, m.corridor.lower_Nm, m.corridor.upper_Nm, color="0.85",
                            label="Mertz corridor (reconstructed)")
            for v, cv in curves.items():
                df = _until_return(cv[f"mertz_{g}"])
                ax.plot(df["ext_deg"], -df["my_oc"], color=cols.get(v), label=glossary.neck(v))
            ax.set_title(f"Mertz rig, {g:g} g mean over {m.pulse_duration * 1000:.0f} ms", pad=3)
            ax.set_xlabel("head-to-thorax extension (deg)")
            ax.set_ylabel("extension moment (N m)")
            ax.grid(alpha=0.3, lw=0.5)
        axs[0, 0].legend(frameon=False, fontsize=7)
    _save(fig, out / "mertz")
    t = vc.tarriere
    with _style():
        fig, axs = _print_axes(1, 1, 2.3)
        ax = axs[0, 0]
        ax.add_patch(plt.Rectangle((t.time_range_s[0] * 1e3, min(t.volunteers_deg)),
                                   (t.time_range_s[1] - t.time_range_s[0]) * 1e3,
                                   max(t.volunteers_deg) - min(t.volunteers_deg), color="0.85",
                                   label=f"volunteers' peaks ({min(t.volunteers_deg):g}-{max(t.volunteers_deg):g} "
                                         f"deg, {t.time_range_s[0] * 1e3:.0f}-{t.time_range_s[1] * 1e3:.0f} ms)"))
        for a in t.volunteers_deg:
            ax.plot(np.asarray(t.time_range_s) * 1e3, [a, a], color="0.6", lw=0.8)
        ax.plot([t.study_model.time_s * 1e3], [t.study_model.peak_deg], "k*", ms=8, label="the study's model")
        for v, cv in curves.items():
            df = cv["tarriere"]
            ax.plot(df["t"] * 1e3, df["ext_deg"], color=cols.get(v), label=glossary.neck(v))
        ax.set_xlabel("time (ms)")
        ax.set_ylabel("head-to-torso extension (deg)")
        ax.set_title(f"Tarriere rig, {t.mean_g:g} g mean over {t.pulse_duration * 1000:.0f} ms", pad=3)
        ax.grid(alpha=0.3, lw=0.5)
        ax.legend(frameon=False, fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
        fig.subplots_adjust(right=0.62)
    _save(fig, out / "tarriere")
    hc = vc.hybrid3_certification
    with _style():
        fig, axs = _print_axes(2, 2, 4.2)
        for j, (mode, sign) in enumerate((("extension", -1.0), ("flexion", 1.0))):
            cc = hc[mode]
            ax_r, ax_m = axs[0, j], axs[1, j]
            ax_r.add_patch(plt.Rectangle((cc.rotation_time_s[0] * 1e3, cc.rotation_deg[0]),
                                         (cc.rotation_time_s[1] - cc.rotation_time_s[0]) * 1e3,
                                         cc.rotation_deg[1] - cc.rotation_deg[0], color="0.8", label="corridor"))
            ax_m.add_patch(plt.Rectangle((cc.moment_time_s[0] * 1e3, cc.moment_Nm[0]),
                                         (cc.moment_time_s[1] - cc.moment_time_s[0]) * 1e3,
                                         cc.moment_Nm[1] - cc.moment_Nm[0], color="0.8", label="corridor"))
            if cc.get("zero_time_s") is not None:
                ax_m.plot(np.asarray(cc.zero_time_s) * 1e3, [0, 0], color="0.4", lw=4, label="back to zero")
            for v, cv in curves.items():
                df = cv[f"pendulum_{mode}"]
                ax_r.plot(df["t"] * 1e3, -sign * df["ext_deg"], color=cols.get(v), label=glossary.neck(v))
                ax_m.plot(df["t"] * 1e3, df["my_oc"], color=cols.get(v), label=glossary.neck(v))
            ax_r.set_title(f"Part 572.33 pendulum, {mode} ({cc.delta_v} m/s)", pad=3)
            ax_r.set_ylabel(f"head {mode} (deg)")
            ax_m.set_ylabel("upper neck My (N m)")
            ax_m.set_xlabel("time (ms)")
            for ax in (ax_r, ax_m):
                ax.grid(alpha=0.3, lw=0.5)
        h, lb = axs[1, 0].get_legend_handles_labels()
        fig.legend(h, lb, loc="lower center", ncol=len(lb), frameon=False, borderaxespad=0.1, fontsize=7)
        fig.tight_layout(rect=(0, 0.06, 1, 1))
    _save(fig, out / "pendulum", tight=False)


def _until_return(df):
    """Loading and unloading, up to the head's return to its settled angle (the flexion rebound left off)."""
    x = df["ext_deg"].to_numpy()
    i = int(x.argmax())
    back = np.flatnonzero(x[i:] <= 0.0)
    return df.iloc[: i + back[0] + 1] if len(back) else df


def _save(fig, stem: Path, tight: bool = True):
    """The figure as PNG (the DVC plot) and, drawn for print, SVG and PDF with the text as text (the report's)."""
    with _style():
        if tight:
            fig.tight_layout()
        fig.savefig(stem.with_suffix(".png"), dpi=110)
    sf.save(fig, stem)
