"""The study's factorial matrix as a Hydra app: `python -m pipeline.matrix [design.k_upper=[soft,stiff] ...]`.

The design in conf/matrix.yaml is data: factor -> levels. The cells the result cache does not hold run as one
Hydra multirun of `pipeline.simulate` (the cells sweeper, hydra_plugins/cells_sweeper) through the configured
launcher (joblib on this machine's cores by default, submitit locally
or on SLURM), each job writing its result file (indicators.json, or failed.json) into its own job directory;
this stage watches them arrive (progress on stderr), reads them back, and writes into output_dir:

- table1.csv: one row per cell, the columns of the study's Table 1 (test, the factors, head_angle, my_inf,
  fx_inf, my_sup, fx_sup) then every further indicator;
- comparison.csv, main_effects.csv, comparison.png, metrics.json: the matrix against the study's Table 1 (values
  side by side, the sign of every main effect in both, Spearman rank correlation over the cells), when the
  design holds the study's four factors at its levels;
- histories.csv: a few channels of every cell at 1 ms (`HISTORY`: the head-torso angle, the recliner's moment and
  its shares, the head on the headrest and the headrest's travel), read from the result cache, for the report's
  figure of how the seatback joint acts; its header only when a cell's run is not in the cache (cache.enabled=false)
  or a cell failed;
- out_of_reach.csv: the same cells, columns and order with the headrest `out_of_reach` metres behind the head,
  where the head never meets it (its `headrest_distance` column), for the report's account of what the seatback
  joint does through the torso alone; its header only with out_of_reach=null;
- neck_histories.csv: the head-torso angle and the neck loads (`NECK_FILTERED`, at their filtered columns
  `<channel>_cfc<N>`) of every cell at 1 ms, for the report's time histories; its header only (the loads
  by their channel names) where histories.csv has its header only;
- poses.json: every cell's model geometry (bodies, seatback parts, headrest face, backset) at t = 0, at the
  head's first headrest contact and at its peak extension (pipeline/runs/poses.py), read from the result cache,
  for the report's side view; no cells in it when a cell's run is not in the cache or a cell failed;
- failed.csv: cells that failed, by their overrides (the stage then exits 1, after writing the rest).

Every cell goes through the result cache (pipeline/runs/cache.py): when all cells are cached no job is launched and
the table is read from the cache directly.
"""
from __future__ import annotations

import difflib
import hashlib
import json
import shutil
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import DictConfig, ListConfig, OmegaConf

import models.schema  # noqa: F401  (registers the structured configs the cells compose)
from models.indicators import STUDY_KEYS as CRITERIA
from pipeline.frame import configs
from pipeline.frame.app import fail, pyplot, stage
from pipeline.frame.checks import check_file, check_n_jobs, check_option, check_overrides, check_sim
from pipeline.frame.messages import Refusal, warn
from pipeline.frame.output import atomic_output
from pipeline.runs.cells import Cell, cells, flat_design
from pipeline.runs.poses import write as write_poses
from pipeline.runs.sweep import Interrupted, Progress, conf_digest, from_cache, gather, run_cells
from pipeline.study.design import FACTORS, REFERENCE, headrest_met
from pipeline.study.score import main_effect

ROOT = Path(__file__).resolve().parents[1]
STUDY = {k: list(v) for k, v in FACTORS.items()}  # the study's four factors at its levels


def table(design: dict, results: dict) -> pd.DataFrame:
    rows = []
    for i, cell in enumerate(cells(design), start=1):
        if cell in results:
            rows.append({"test": i, **cell, **results[cell]})
    first = ["test", *design, *CRITERIA]  # the study's Table 1 columns first
    if not rows:  # every cell failed
        return pd.DataFrame(columns=first)
    df = pd.DataFrame(rows)
    return df[first + [c for c in df.columns if c not in first and c != "cached"]]


# the channels of histories.csv (names, units and signs: models/channels.py), sampled every HISTORY_STEP
HISTORY = ("head_torso_angle", "torso_angle", "recliner_rot", "recliner_moment", "recliner_moment_thorax",
           "recliner_moment_pelvis", "recliner_moment_head", "recliner_moment_seatback", "f_head_headrest",
           "headrest_x", "head_x", "t1_x")
HISTORY_STEP = 1e-3  # s


# the channels of neck_histories.csv: the head-torso angle and the neck loads at their filtered columns
# (`<channel>_cfc<N>`, the SAE J211 class of the run's `filters`), for the report's time histories of the cells
NECK_HISTORY, NECK_FILTERED = ("head_torso_angle",), ("oc_my", "c7t1_my", "oc_fx", "c7t1_fx")


def histories(design: dict, fixed, index: dict, channels=HISTORY, filtered=()) -> pd.DataFrame | None:
    """`channels` (default HISTORY) and the filtered columns of `filtered` of every cell at HISTORY_STEP
    (columns: test, the factors, t, the channels), read from the result cache; None when a cell's run is not
    there (run without the cache) or its channels lack one of them."""
    import joblib

    from models.filters import column
    from pipeline.runs.cache import entry_unchanged

    parts = []
    for i, cell in enumerate(cells(design), start=1):
        rec = index.get(cell.index_key(fixed), {})
        if not entry_unchanged(rec.get("entry")):
            return None
        ch = joblib.load(rec["entry"]["file"])["channels"]
        try:
            names = list(channels) + [column(ch, c) for c in filtered]
        except KeyError:
            return None
        if any(c not in ch.columns for c in names):
            return None
        t = ch["t"].to_numpy()
        grid = np.arange(0.0, t[-1] + 1e-9, HISTORY_STEP)
        part = pd.DataFrame({"t": grid, **{c: np.interp(grid, t, ch[c].to_numpy()) for c in names}})
        for k in reversed(list(design)):
            part.insert(0, k, cell[k])
        part.insert(0, "test", i)
        parts.append(part)
    return pd.concat(parts, ignore_index=True) if parts else None


def compare(df: pd.DataFrame, design: dict, reference: Path, out: Path, tmp: Path) -> dict | None:
    """The matrix against the study's Table 1, where the design holds its four factors at its levels; written
    into `tmp` (moved into `out` with the other outputs)."""
    if not reference.is_file():
        return _no_comparison(tmp, f"no reference table at {reference}")
    study = {k: [str(v) for v in design.get(k, [])] for k in STUDY}
    others = [k for k in design if k not in STUDY]
    if study != STUDY or any(len(design[k]) != 1 for k in others) or len(df) != 16:
        return _no_comparison(tmp, "the design is not the study's 2^4 matrix" if len(df) == len(cells(design))
                              else "cells failed")
    ref = pd.read_csv(reference)
    m = df.merge(ref, on=list(STUDY), suffixes=("", "_study"))
    side = m[["test", *STUDY] + [c for k in CRITERIA for c in (k, f"{k}_study")]]
    side.to_csv(tmp / "comparison.csv", index=False)
    eff, metrics = [], {"spearman": {}, "main_effect_signs_agree": 0}  # (of 4 factors x 5 criteria)
    for crit in CRITERIA:
        rho = m[crit].rank().corr(m[f"{crit}_study"].rank())  # Spearman: Pearson of the (average) ranks
        metrics["spearman"][crit] = None if np.isnan(rho) else float(rho)
        for f, (lo, hi) in STUDY.items():
            e_sim, e_ref = main_effect(m, crit, f), main_effect(m, f"{crit}_study", f)
            agree = bool(np.sign(e_sim) == np.sign(e_ref))
            eff.append({"criterion": crit, "factor": f, "change": f"{lo} -> {hi}", "effect": e_sim,
                        "effect_study": e_ref, "same_sign": agree})
            metrics["main_effect_signs_agree"] += int(agree)
    eff = pd.DataFrame(eff)
    eff.to_csv(tmp / "main_effects.csv", index=False)
    stamp = out / ".comparison_of"  # the figure is redrawn only when the compared numbers change
    sig = hashlib.sha256(side.to_csv(index=False).encode()).hexdigest()
    if not (out / "comparison.png").is_file() or not stamp.is_file() or stamp.read_text() != sig:
        _figure(m, eff, metrics, tmp / "comparison.png")
        (tmp / ".comparison_of").write_text(sig)
    return metrics


def _no_comparison(tmp: Path, why: str) -> None:
    """Say why the comparison with Table 1 is skipped; its outputs are written empty (DVC's outs of the stage,
    and no stale comparison of an earlier design is left beside the new table)."""
    plt = pyplot()

    print(f"matrix: {why}; comparison with Table 1 skipped", file=sys.stderr)
    pd.DataFrame(columns=["test", *STUDY] + [c for k in CRITERIA for c in (k, f"{k}_study")]).to_csv(
        tmp / "comparison.csv", index=False)
    pd.DataFrame(columns=["criterion", "factor", "change", "effect", "effect_study", "same_sign"]).to_csv(
        tmp / "main_effects.csv", index=False)
    fig = plt.figure(figsize=(6, 1.5))
    fig.text(0.5, 0.5, f"No comparison with the study's Table 1: {why}.", ha="center", va="center")
    fig.savefig(tmp / "comparison.png", dpi=80)
    plt.close(fig)
    (tmp / ".comparison_of").write_text("")
    return None


def _figure(m, eff, metrics, path):
    plt = pyplot()

    fig, ax = plt.subplots(2, 5, figsize=(20, 8))
    for j, crit in enumerate(CRITERIA):
        a = ax[0, j]
        a.scatter(m[f"{crit}_study"], m[crit])
        for _, r in m.iterrows():
            a.annotate(str(int(r["test"])), (r[f"{crit}_study"], r[crit]), fontsize=7)
        lim = [0, max(m[crit].max(), m[f"{crit}_study"].max()) * 1.1 + 1e-9]
        a.plot(lim, lim, "k:", lw=0.8)
        rho = metrics["spearman"][crit]
        a.set_title(f"{crit}: rank correlation {rho:.2f}" if rho is not None else crit)
        a.set_xlabel("study (Table 1)")
        a.set_ylabel("this model")
        a = ax[1, j]
        e = eff[eff.criterion == crit]
        x = np.arange(len(e))
        a.bar(x - 0.2, e["effect_study"], 0.4, label="study")
        a.bar(x + 0.2, e["effect"], 0.4, label="this model")
        a.set_xticks(x, [f"{f}\n{c}" for f, c in zip(e["factor"], e["change"])], fontsize=7)
        a.axhline(0, color="k", lw=0.5)
        a.set_title(f"{crit}: main effects")
        a.legend(fontsize=7)
    fig.subplots_adjust(left=0.04, right=0.99, bottom=0.1, top=0.96, wspace=0.25, hspace=0.3)  # set margins:
    fig.savefig(path, dpi=80, pil_kwargs={"compress_level": 1})  # tight_layout measured every label twice
    plt.close(fig)


def check(mcfg, ctx) -> None:
    """The matrix's precheck, before anything runs: the design (factors, levels), fixed and extra, the launcher
    and n_jobs; then the cells are composed and validated (the first cell and each further level once), so a
    cell that cannot run is refused with the override that makes it so."""
    for o in ctx.parsed:  # Hydra merges design={} into the default design: it would run the 16 cells
        if o.key_or_group == "design" and not o.is_delete() and o.value() in (None, {}, []):
            raise Refusal(f"{o.input_line}: an empty design has no cells; give factor: [levels], e.g. "
                          "design.k_joint=[soft,stiff] (the default design: conf/matrix.yaml)")
    if not isinstance(mcfg.get("design"), DictConfig) or not flat_design(mcfg.design):
        raise Refusal(f"design = {mcfg.get('design')}: no factors; give factor: [levels], e.g. "
                      "design.k_joint=[soft,stiff] (the default design: conf/matrix.yaml)")
    configs.check("matrix", mcfg)  # the types and the numbers' ranges (pipeline/frame/configs.py)
    design = flat_design(mcfg.design)
    fixed = check_overrides("fixed", mcfg.fixed, ctx) + check_overrides("extra", mcfg.get("extra") or [], ctx)
    check_option("launcher", mcfg.launcher, ctx, "hydra/launcher")
    check_n_jobs(mcfg.n_jobs)
    if mcfg.reference:
        check_file("reference", mcfg.reference, "reference table")
    # composing and validating the cells is the slow part (some 0.15 s a composition): its outcome is a
    # function of conf/, the code and these overrides, kept beside the compose index once it passed
    reach = mcfg.get("out_of_reach")
    key = _checked_key(design, [*fixed, f"out_of_reach={reach}"])
    seen = _stored(Path(str(mcfg.output_dir))).get("checked", {})
    if key in seen:
        for w in seen[key]:
            warn(w)
        _CHECKED[key] = seen[key]
        return
    ws = []

    def sim_ok(cfg, where):
        check_sim(cfg, where=where, ctx=ctx)
        from models import pulse

        ws.extend(pulse.warnings(cfg.pulse, float(cfg.solver.duration), name=ctx.choices.get("pulse")))
        return cfg.pulse.kind != "csv"  # a pulse file can change without conf/ changing: checked every time

    base = ctx.compose("config", fixed, where="fixed/extra: ")
    keep = sim_ok(base, "fixed/extra: ")
    groups = [g for g in ("occupant", "neck", "seatback", "headrest", "pulse", "k_joint", "d_x", "k_lower",
                          "k_upper") if ctx.is_group(g)]
    for k, levels in design.items():
        if not isinstance(levels, (list, ListConfig)):
            raise Refusal(f"design.{k} = {levels}: a factor lists its levels; accepted: a list, e.g. "
                          f"design.{k}=[{levels}]")
        dup = sorted({str(v) for v in levels if [str(x) for x in levels].count(str(v)) > 1})
        if dup or not levels:
            raise Refusal(f"design.{k}: " + (f"level {', '.join(dup)} listed twice: a cell must appear once"
                          if dup else "no levels; give at least one"), "matrix")
        if ctx.is_group(k):
            for v in levels:
                check_option(f"design.{k}", v, ctx, k)
        elif OmegaConf.select(base, k, default="__absent__") == "__absent__" or \
                isinstance(OmegaConf.select(base, k), (DictConfig, ListConfig)):
            close = difflib.get_close_matches(k, groups, n=1)
            raise Refusal(f"design.{k}: not a config group nor a value key of the sled config"
                          + (f" (did you mean {close[0]}?)" if close else "")
                          + f"; accepted: a group ({', '.join(groups)}) or a key such as pulse.scale")
    all_levels = {k: [str(v) for v in levels] for k, levels in design.items()}
    first = Cell.of({k: v[0] for k, v in all_levels.items()})
    trials = [first] + [first.with_({k: v}) for k, vs in all_levels.items() for v in vs[1:]]
    for cell in trials:
        where = f"cell [{cell}]: "
        keep = sim_ok(ctx.compose("config", cell.overrides + fixed, where=where), where) and keep
    if reach is not None:  # the distance's own check (models.schema): "design.d_x.distance = ...: accepted range"
        where = f"out_of_reach = {reach}: "
        keep = sim_ok(ctx.compose("config", first.overrides + fixed + [f"design.d_x.distance={reach}"],
                                  where=where), where) and keep
    if keep:
        _CHECKED[key] = list(dict.fromkeys(ws))


_CHECKED: dict = {}  # the precheck's passed compositions (key -> warnings), saved with the compose index


def _checked_key(design: dict, fixed) -> str:
    """What the composition and validation of a design's cells depend on: conf/ and the overrides
    (conf_digest), the levels, and the code that composes and validates (models/, this module, the cells and the
    sweep, the command-line frame)."""
    from pipeline.runs.cache import code_fingerprint

    h = hashlib.sha256(conf_digest(fixed).encode())
    h.update(json.dumps({k: [str(v) for v in vs] for k, vs in design.items()}).encode())
    h.update(code_fingerprint().encode())
    for f in (Path(__file__), ROOT / "pipeline" / "runs" / "cells.py", ROOT / "pipeline" / "runs" / "sweep.py",
              *sorted((ROOT / "pipeline" / "frame").glob("*.py"))):
        h.update(f.read_bytes())
    return h.hexdigest()


def _stored(out: Path) -> dict:
    """The compose index beside the matrix outputs ({} when there is none or it does not read)."""
    try:
        stored = json.loads((out / ".compose_index.json").read_text())
        return stored if isinstance(stored, dict) else {}
    except (OSError, ValueError):
        return {}


def _results(all_cells, parts, design, index, mcfg, out, save_index) -> list[tuple[dict, list]]:
    """For each part (its fixed overrides, its label): the cells' indicators, from the result cache or one sweep of
    the missing cells of every part (its cells' directories under out/sweep/<part>/), and its failed cells. A part's
    fixed overrides beyond the first part's go to its cells' own overrides (a part that sets a factor of the design
    runs in a sweep of its own: its cells' records would read back as other cells). Ctrl-C ends the stage (exit
    130)."""
    extra = [dict(o.split("=", 1) for o in fixed[len(parts[0][0]):]) for fixed, _ in parts]
    if any(set(e) & set(design) for e in extra):
        return [r for part in parts for r in _results(all_cells, [part], design, index, mcfg, out, save_index)]
    got, todo, dirs = [], [], []
    for p, (fixed, label) in enumerate(parts):
        results, missing = from_cache(all_cells, fixed, index)
        if not missing:
            print(f"{label}: all {len(all_cells)} cells served from the cache", file=sys.stderr)
        elif results:
            print(f"{label}: {len(all_cells)} cells, {len(results)} from the cache, {len(missing)} to run",
                  file=sys.stderr, flush=True)
        got.append((results, []))
        todo += [c.with_(extra[p]) for c in missing]
        dirs += [f"{p}/{k}" for k in range(len(missing))]
    if not todo:
        return got
    sweep_root = out / "sweep"
    shutil.rmtree(sweep_root, ignore_errors=True)
    progress = Progress(len(todo), parts[0][1])
    try:
        run_cells(todo, parts[0][0], mcfg.launcher, mcfg.n_jobs, mcfg.figures, sweep_root, progress,
                  chunk_size=mcfg.get("chunk_size"), dirs=dirs)
    except Interrupted:
        done = sum(len(gather(sweep_root / str(p), design, index, fixed, partial=True)[0])
                   for p, (fixed, _) in enumerate(parts))
        save_index()
        shutil.rmtree(sweep_root, ignore_errors=True)
        have, total = sum(len(r) for r, _ in got) + done, len(all_cells) * len(parts)
        print(f"{parts[0][1]}: interrupted with {have}/{total} cells done (kept in the result cache); rerun "
              f"the same command to resume with the {total - have} missing cells", file=sys.stderr)
        sys.exit(130)
    for p, (fixed, _) in enumerate(parts):
        res, fl = gather(sweep_root / str(p), design, index, fixed)
        got[p][0].update(res)
        got[p][1].extend(fl)
    return got


@stage("matrix", check=check, open_keys=("design",))
def main(mcfg: DictConfig) -> None:
    design = {k: list(v) for k, v in flat_design(OmegaConf.to_container(mcfg.design)).items()}
    fixed = list(mcfg.fixed) + list(mcfg.get("extra") or [])  # extra: added to fixed, e.g. a cache.dir
    out = Path(mcfg.output_dir)
    reference = Path(mcfg.reference) if mcfg.reference else REFERENCE / "paper_table1.csv"
    all_cells = cells(design)
    t0 = time.time()
    index_file = out / ".compose_index.json"
    digest = conf_digest(fixed)
    stored = _stored(out)
    index = stored.get("cells", {}) if stored.get("digest") == digest else {}
    checked = dict(list(stored.get("checked", {}).items())[-20:], **_CHECKED)  # the last designs checked

    def save_index():
        try:
            out.mkdir(parents=True, exist_ok=True)
            index_file.write_text(json.dumps({"digest": digest, "cells": index, "checked": checked}))
        except OSError as e:
            fail(f"output error: output_dir = {out}: cannot write there ({e.strerror or e})")

    reach = mcfg.get("out_of_reach")
    parts = [(fixed, "matrix")] + ([] if reach is None else [  # the same cells, the head never reaching the headrest
        ([*fixed, f"design.d_x.distance={reach}"], "matrix, headrest out of reach")])
    (results, failed), *twin = _results(all_cells, parts, design, index, mcfg, out, save_index)  # one sweep
    free = None
    if twin and not failed:  # (not the matrix without the headrest where the matrix itself has failed cells)
        fr, ffail = twin[0]
        failed += [dict(f, cell=[*f["cell"], f"design.d_x.distance={reach}"]) for f in ffail]
        free = table(design, fr).assign(headrest_distance=float(reach))  # m behind the head, as run
        touched = headrest_met(free)
        if touched:
            warn(f"out_of_reach = {reach} m: the head still reached the headrest in test(s) "
                 f"{', '.join(map(str, touched))}; out_of_reach.csv is not the matrix without the headrest")
    save_index()
    df = table(design, results)
    metrics = {"cells": len(all_cells), "done": len(df), "failed": len(failed)}
    hist = None if failed else histories(design, fixed, index)
    neck = None if failed else histories(design, fixed, index, NECK_HISTORY, NECK_FILTERED)
    if neck is None:
        neck = pd.DataFrame(columns=["test", *design, "t", *NECK_HISTORY, *NECK_FILTERED])
    if hist is None:  # its header only: the file is there (a DVC output), with no history in it
        hist = pd.DataFrame(columns=["test", *design, "t", *HISTORY])
    with atomic_output(out, remove=() if failed else ("failed.csv",)) as tmp:
        df.to_csv(tmp / "table1.csv", index=False, float_format="%.6g")
        hist.to_csv(tmp / "histories.csv", index=False, float_format="%.6g")
        neck.to_csv(tmp / "neck_histories.csv", index=False, float_format="%.6g")
        write_poses(tmp, out, design, fixed, None if failed else index)
        (free if free is not None else table(design, {})).to_csv(  # its header only when not run
            tmp / "out_of_reach.csv", index=False, float_format="%.6g")
        cmp = compare(df, design, reference, out, tmp) if len(df) else _no_comparison(tmp, "every cell failed")
        if cmp:
            metrics["comparison"] = cmp
        (tmp / "metrics.json").write_text(json.dumps(metrics, indent=1))
        if failed:
            pd.DataFrame([{"overrides": " ".join(f["cell"]), "error": f["error"],
                           "all_overrides": " ".join(f["overrides"])} for f in failed]).to_csv(tmp / "failed.csv",
                                                                                                index=False)
    wall = time.time() - t0
    if failed:
        for f in failed:
            print(f"matrix: cell failed [{' '.join(f['cell'])}]: {f['error']}", file=sys.stderr)
        print(f"matrix: {len(failed)} of {len(all_cells)} cells failed: {out / 'failed.csv'}", file=sys.stderr)
        sys.exit(1)
    print(df[["test", *design, *CRITERIA]].round(1).to_string(index=False))
    print(f"-> {out / 'table1.csv'} ({wall:.1f} s)")


if __name__ == "__main__":
    main()
