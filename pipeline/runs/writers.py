"""What a run writes into its directory: the channels as CSV, the resolved config as YAML, and a whole run's
outputs (`run_and_write`: through the result cache, atomically, the result file last).
"""
from __future__ import annotations

import json
from pathlib import Path

from omegaconf import OmegaConf

from pipeline.frame.output import atomic_output


def write_csv(df, path: Path) -> None:
    """df as CSV with 6 significant digits: the text of `df.to_csv(path, index=False, float_format="%.6g")`,
    formatted in one operation for a table of floats without gaps (pandas formats value by value)."""
    import numpy as np

    a = df.to_numpy()
    if a.dtype != np.float64 or not np.isfinite(a).all() or any("," in str(c) or '"' in str(c) for c in df.columns):
        df.to_csv(path, index=False, float_format="%.6g")
        return
    row = ",".join(["%.6g"] * a.shape[1]) + "\n"
    with open(path, "w") as f:
        f.write(",".join(map(str, df.columns)) + "\n")
        for chunk in range(0, a.shape[0], 1024):  # bounded memory for long runs
            part = a[chunk:chunk + 1024]
            f.write((row * part.shape[0]) % tuple(part.ravel().tolist()))


def write_yaml(cfg, path: Path) -> None:
    """The resolved config as YAML (OmegaConf's own text; with libyaml's emitter when PyYAML has it)."""
    import yaml

    dumper = getattr(yaml, "CSafeDumper", None)
    if dumper is None:
        path.write_text(OmegaConf.to_yaml(cfg, resolve=True))
        return
    path.write_text(yaml.dump(OmegaConf.to_container(cfg, resolve=True, enum_to_str=True), Dumper=dumper,
                              default_flow_style=False, allow_unicode=True, sort_keys=False))


def run_and_write(cfg, out: Path) -> dict:
    """Run (or read from the cache) the valid config `cfg` and write the run's outputs into `out`."""
    from models.channels import units
    from pipeline.runs.cache import sim_config, simulation

    sim = sim_config(cfg)
    payload, hit = simulation(cfg, cfg.cache.dir, enabled=cfg.cache.enabled, sim=sim)
    with atomic_output(out, last=("indicators.json",)) as tmp:  # the result file goes in last
        # the plain simulation config: the cache key of this run (the matrix stage reads it back)
        # (and where the cache stores it: a matrix rerun takes the indicators while that entry is unchanged)
        (tmp / "sim.json").write_text(json.dumps({"sim": sim, "cache_dir": cfg.cache.dir,
                                                  "entry": payload.get("entry")}))
        if cfg.output.channels:
            write_csv(payload["channels"], tmp / "channels.csv")
            (tmp / "channels.json").write_text(json.dumps(units(payload["channels"].columns), indent=1))
        write_yaml(cfg, tmp / "config.yaml")
        if cfg.output.isomme:  # the channels as an ISO-MME 1.6 data set, for crash-test post-processors
            from models.isomme import write_isomme

            write_isomme(payload["channels"], tmp / "isomme")
        if cfg.output.figures:
            from models.record import Result
            from models.scene import scene_of
            from pipeline.runs import figures

            result = Result(channels=payload["channels"], indicators=payload["indicators"], q_occ=payload["q_occ"],
                            q_seat=payload["q_seat"], settled=payload["settled"])
            figures.summary(result, tmp / "summary.png")
            figures.kinematics(scene_of(cfg), result, tmp / "kinematics.png")  # the run's scene (no client)
        # the result file: a job directory with indicators.json holds a complete run
        (tmp / "indicators.json").write_text(json.dumps(payload["indicators"], indent=1))
    return dict(payload["indicators"], cached=hit)
