"""The digest of a DVC stage's dependencies: every file under the stage's deps in dvc.yaml with its SHA-256
(Python caches left out, as .dvcignore leaves them out of DVC's hashes).

It is what a stage's output may say about the code and config it was made from: it changes exactly when one of
those files does, so an output that holds it still depends on its inputs only (no commit, date or host: two
checkouts with the same files give the same bytes; dvc.yaml's head comment). `pipeline.inputs` writes the sled
model's as a file the sled stages depend on; the report's provenance gives the report stage's.
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
SKIP = ("__pycache__",)


def files(dep: str, root: Path = ROOT) -> list[Path]:
    p = root / dep
    if p.is_file():
        return [p]
    return sorted(f for f in p.rglob("*") if f.is_file() and not any(s in f.parts for s in SKIP)
                  and f.suffix != ".pyc")


def digest(stage: str, root: Path = ROOT, skip: tuple = ()) -> list[dict]:
    """[{path, sha256}] of every file under `stage`'s deps in dvc.yaml (those not under a folder of `skip`), in
    the order dvc.yaml lists them."""
    deps = yaml.safe_load((root / "dvc.yaml").read_text())["stages"][stage]["deps"]
    out = []
    for dep in (d for d in deps if not d.startswith(skip)):
        for f in files(dep, root):
            out.append({"path": f.relative_to(root).as_posix(), "sha256": hashlib.sha256(f.read_bytes()).hexdigest()})
    return out


def summary(stage: str, root: Path = ROOT, skip: tuple = ()) -> tuple[str, int] | None:
    """(sha256 of the digest's JSON, number of files): one value that two checkouts compare; None without a
    dvc.yaml beside the code (an installed copy)."""
    if not (root / "dvc.yaml").is_file():
        return None
    d = digest(stage, root, skip)
    return hashlib.sha256(json.dumps(d, indent=0).encode()).hexdigest(), len(d)
