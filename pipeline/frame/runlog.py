"""A stage's run log: what one run took and where it ran (elapsed seconds, sled runs computed and found in the
result cache, the date, the host, the commit), written to `<output_dir>/../.runlog/<stage>.json`
(outputs/.runlog/trends.json by default), beside the terminal line that says the same.

These facts are kept out of the stage's tracked outputs, whose bytes then depend on their inputs only, so that
dvc.lock's hashes mean "made from these inputs" and a pulled result equals a recomputed one (dvc.yaml's head
comment, issue 39). No stage reads a run log and dvc.yaml does not track it: it is the one place they go.
"""
from __future__ import annotations

import datetime
import json
import platform
from pathlib import Path


def path(stage: str, output_dir) -> Path:
    return Path(output_dir).absolute().parent / ".runlog" / f"{stage}.json"


def write(stage: str, output_dir, **facts) -> Path:
    """Write the run log of `stage` (its date and host, then `facts`), replacing the last run's."""
    p = path(stage, output_dir)
    rec = {"stage": stage, "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
           "host": platform.node(), **facts}
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(f".{p.name}.partial")
    tmp.write_text(json.dumps(rec, indent=1, default=str) + "\n")
    tmp.replace(p)
    return p


def read(stage: str, output_dir) -> dict:
    """The last run log of `stage` ({} when none)."""
    p = path(stage, output_dir)
    return json.loads(p.read_text()) if p.is_file() else {}
