"""The model against a physical sled test as a Hydra app: `python -m pipeline.correlate test=PATH`.

Reads an ISO-MME test set (ISO/TS 13499: a folder with its .mme, or a .zip archive of one), maps its channels onto
the model's through the channel catalogue (conf/correlate.yaml `channels`), runs the model with the test's own
sled pulse and the seat's configuration (seat.yaml beside the test set, or seat=FILE: ISO-MME holds no seat
stiffness or yield), filters both signals of each channel with the same CFC and rates it by ISO/TS 18571
(objective_rating_metrics; pipeline/study/correlation.py and pipeline/study/iso18571.py say how).

Outputs in output_dir: ratings.csv (per channel the four sub-ratings, the overall rating, its grade, the time shift
and the interval of evaluation), overlay.png (test and model with the standard's inner and outer corridors),
metrics.json (the headline numbers) and details.json (the mapping, the seat, the pulse). A test set that cannot be
read or mapped (a missing file or channel, a truncated channel file, a pulse of the wrong sign, a unit that does not
convert) is refused with one line and exit code 2 before anything is run or written.
"""
from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

from omegaconf import DictConfig

import models.schema  # noqa: F401  (registers the structured configs the run composes)
from pipeline.frame.app import stage
from pipeline.frame.messages import Refusal
from pipeline.frame.output import atomic_output


def _load(cfg, ctx=None):
    """The test set read and mapped, at the filter classes of the run's config."""
    from pipeline.study import correlation as corr

    from hydra import compose

    base = ctx.compose("config", list(cfg.extra), where="extra: ") if ctx is not None else \
        compose("config", overrides=list(cfg.extra))
    return corr.load(cfg.test, cfg, corr.filters_of(base))


def check(cfg, ctx) -> None:
    """The precheck: the test set reads and maps (every refusal of pipeline.study.correlation), its pulse passes
    the pulse file checks, and the model's run of it composes and validates (with a pulse file of the test's
    pulse in a temporary folder: nothing is written)."""
    from pipeline.frame import configs
    from pipeline.frame.checks import check_overrides, check_sim
    from pipeline.study import correlation as corr

    if not cfg.test:
        raise Refusal("test: empty; give test=PATH, an ISO-MME test set (a folder with its .mme, or a .zip "
                      "archive of one)")
    check_overrides("extra", cfg.extra, ctx)
    configs.check("correlate", cfg)  # unclassed_cfc, end_fraction, time_zero (pipeline/frame/configs.py)
    test = _load(cfg, ctx)
    with tempfile.TemporaryDirectory() as tmp:
        ov = corr.run_overrides(test, corr.pulse_csv(test.pulse, tmp), cfg.extra)
        where = f"the model's run of {test.name} (seat {test.seat_file}): "
        check_sim(ctx.compose("config", ov, where=where), where=where)


@stage("correlate", check=check)
def main(cfg: DictConfig) -> None:
    from hydra import compose

    from models.errors import InstabilityError
    from models.schema import validate
    from pipeline.runs.cache import configured_run
    from pipeline.study import correlation as corr

    t0 = time.time()
    out = Path(cfg.output_dir)
    test = _load(cfg)
    base = compose("config", overrides=list(cfg.extra))
    run_cfg = compose("config", overrides=corr.run_overrides(test, corr.pulse_csv(test.pulse, Path(
        base.cache.dir) / "pulses"), cfg.extra))
    validate(run_cfg)
    try:
        payload = configured_run(run_cfg)
    except InstabilityError as e:
        raise Refusal(str(e), "simulation") from None
    ratings = corr.rate_run(test, payload["channels"])
    metrics = headline(ratings)
    details = {"test": str(test.path), "name": test.name, "title": test.header.get("Title"),
               "seat_file": test.seat_file, "seat": test.seat, "pulse_warnings": test.pulse_warnings,
               "delta_v_kmh": test.pulse.delta_v * 3.6, "duration": test.duration,
               "time_zero": float(cfg.time_zero), "edition": corr.iso18571.EDITION,
               "sample_rate": corr.iso18571.SAMPLE_RATE, "end_fraction": float(cfg.end_fraction),
               "channels": {n: {"code": m.code, "unit": m.unit, "sign": int(m.sign), "cfc": m.cfc,
                                "window": list(m.window)} for n, m in test.channels.items()},
               "indicators": payload["indicators"], "metrics": metrics}
    with atomic_output(out) as tmp:
        ratings.to_csv(tmp / "ratings.csv", index=False, float_format="%.6g")
        corr.overlay(test, payload["channels"], ratings, tmp / "overlay.png")
        (tmp / "details.json").write_text(json.dumps(details, indent=1, default=float))
        (tmp / "metrics.json").write_text(json.dumps(metrics, indent=1))
    for _, r in ratings.iterrows():
        print(f"  {r['channel']:14s} {r['rating']:.3f} {r['grade']:9s} corridor {r['corridor']:.3f} phase "
              f"{r['phase']:.3f} magnitude {r['magnitude']:.3f} slope {r['slope']:.3f}")
    print(f"correlate: {test.name}: mean ISO/TS 18571 rating {metrics['mean_rating']:.3f} ({metrics['grade']}) over "
          f"{len(ratings)} channels -> {out} ({time.time() - t0:.0f} s)")


def headline(ratings) -> dict:
    """The few numbers dvc metrics shows: the mean and lowest rating, its grade, each channel's rating."""
    from pipeline.study.iso18571 import grade

    mean = float(ratings["rating"].mean())
    return {"mean_rating": mean, "grade": grade(mean), "min_rating": float(ratings["rating"].min()),
            "channels": len(ratings), **{f"rating_{c}": float(r) for c, r in zip(ratings["channel"], ratings["rating"])}}


if __name__ == "__main__":
    main()
