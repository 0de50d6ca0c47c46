"""One sled run as a Hydra app: `python -m pipeline.simulate [overrides]`.

Writes into the Hydra run directory: indicators.json, channels.csv (one row per output sample, SI units),
channels.json (unit and sign convention of every channel), config.yaml (the resolved configuration),
summary.png and kinematics.png. A bad configuration or an unstable simulation exits non-zero with one line on
stderr and leaves no output directory behind.
"""
from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

from omegaconf import DictConfig

import models.schema  # noqa: F401  (registers the structured configs)
from pipeline.frame.app import stage
from pipeline.frame.checks import check_sim
from pipeline.frame.messages import Refusal
from pipeline.runs.writers import run_and_write

# The physics (numba, pybullet, pandas, scipy) is imported when a run starts, not for a refusal, --help or the
# multirun's master process: models.scene, models.indicators and the writers below are imported inside the task.


def _clean(out: Path, keep_dir: bool):
    if keep_dir:  # a multirun job: remove its outputs, keep its .hydra record for the failure report
        for f in out.iterdir():
            if f.name != ".hydra":
                shutil.rmtree(f) if f.is_dir() else f.unlink()
    else:
        shutil.rmtree(out, ignore_errors=True)


def check(cfg, ctx) -> None:
    """The precheck of a run (every composed value of a multirun): the physics validation and the pulse's
    warnings, before Hydra makes a run directory. A stage's sweep (the cells sweeper: its cells come from a file,
    checked by the stage, each validated and built in its chunk) has only the arguments' config validated here,
    so that its master process does not load the physics (models.scene) it never runs."""
    if ctx.multirun and "hydra/sweeper=cells" in ctx.overrides:
        from models.errors import ConfigError
        from models.schema import validate

        try:
            validate(cfg)
        except ConfigError as e:
            raise Refusal(str(e)) from None
        return
    check_sim(cfg, ctx=ctx)


@stage("config", app="simulate", check=check, output_key=None)
def main(cfg: DictConfig) -> dict:
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    from models.errors import ConfigError, InstabilityError
    from models.indicators import STUDY_KEYS

    hc = HydraConfig.get()
    out = Path(hc.runtime.output_dir)
    multirun = hc.mode == RunMode.MULTIRUN
    try:
        if multirun:  # a job's edge: the precheck composed each swept value, not this combination of them
            from models.schema import validate

            validate(cfg)
        ind = run_and_write(cfg, out)
    except (ConfigError, InstabilityError, OSError, Refusal) as e:
        kind = {ConfigError: "config error", InstabilityError: "simulation error"}.get(type(e), "output error")
        if isinstance(e, OSError):
            e = f"cannot write {e.filename or out}: {e.strerror or e}"
        overrides = list(hc.overrides.task)
        _clean(out, keep_dir=multirun)
        print(f"{kind}: {e}" + (f" [cell: {' '.join(overrides)}]" if multirun else ""), file=sys.stderr)
        if multirun:  # the other cells go on; the failure is reported by its overrides
            (out / "failed.json").write_text(json.dumps({"error": f"{kind}: {e}", "overrides": overrides}))
            return {"failed": str(e)}
        sys.exit(2)
    except BaseException:
        if not (out / "indicators.json").is_file():  # Ctrl-C after the result file went in: the run is whole
            _clean(out, keep_dir=False)  # never leave partial outputs
        raise
    print("  ".join(f"{k}={ind[k]:.1f}" for k in STUDY_KEYS) + ("  (cached)" if ind["cached"] else "") + f"  -> {out}")
    return ind


if __name__ == "__main__":
    main()
