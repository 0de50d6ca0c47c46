"""What every benchmark script does with its figures (print them as a table, keep them as JSON), and the one warm
sled cell the single-run benchmarks time."""
from __future__ import annotations

import json
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "outputs" / "benchmarks"


def show(res: dict, digits: int = 4) -> None:
    width = max(len(k) for k in res)
    for k, v in res.items():
        print(f"{k:<{width}}  {v:.{digits}g}" if isinstance(v, float) else f"{k:<{width}}  {v}")


def write(name: str, res: dict) -> Path:
    """outputs/benchmarks/<name>.json"""
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / f"{name}.json"
    path.write_text(json.dumps(res, indent=1))
    return path


def warm_cell(argv: list[str], repeat: int) -> tuple[int, object]:
    """(repetitions, config) of a single-run benchmark's `[--repeat N] [overrides]`: the sled config composed with
    the overrides and validated, run once so that the kernel is loaded from numba's cache (or compiled) before the
    timing. The caller has the project root on sys.path."""
    from hydra import compose, initialize_config_dir

    import models.schema  # noqa: F401  (registers the structured configs)
    from models.scene import Scene
    from models.schema import validate

    if argv[:1] == ["--repeat"]:
        repeat, argv = int(argv[1]), argv[2:]
    with initialize_config_dir(config_dir=str(OUT.parents[1] / "conf"), version_base="1.3"):
        cfg = compose("config", overrides=argv)
    validate(cfg)
    Scene(cfg).run()
    return repeat, cfg
