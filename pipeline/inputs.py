"""The digest of a DVC stage's dependencies: `python -m pipeline.inputs STAGE OUT` writes OUT, a JSON list of
every file under STAGE's deps in dvc.yaml with its SHA-256 (Python caches left out; pipeline/frame/digest.py).

dvc.yaml cannot splice one list of dependencies into several stages (its templating interpolates strings only,
YAML has no list concatenation), so the sled model's inputs, shared by the stages that run it, are the deps of
one stage, `sled_inputs`, which writes their digest; the stages depend on that file. It changes exactly when one
of the files does, so DVC reruns them exactly as if each listed every file.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from pipeline.frame.digest import digest


def main(argv: list[str]) -> None:
    if len(argv) != 2:
        print("usage: python -m pipeline.inputs STAGE OUT", file=sys.stderr)
        sys.exit(2)
    stage, out = argv
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.partial")
    tmp.write_text(json.dumps(digest(stage), indent=0) + "\n")
    tmp.replace(out)


if __name__ == "__main__":
    main(sys.argv[1:])
