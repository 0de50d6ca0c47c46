import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
CONF = str(ROOT / "conf")

import models.schema  # noqa: E402,F401  (registers the structured configs)

_runs = {}


def make_cfg(*overrides):
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        return compose("config", overrides=list(overrides))


def sled(*overrides):
    """A sled run, memoised for the test session (runs take about a second)."""
    from models.scene import Scene
    from models.schema import validate

    key = tuple(sorted(overrides))
    if key not in _runs:
        cfg = make_cfg(*overrides)
        validate(cfg)  # a scene takes its config as valid: the stage's edge checks it, here the helper
        _runs[key] = Scene(cfg).run()
    return _runs[key]


@pytest.fixture
def cfg():
    return make_cfg()


def run_app(app: str, *args, cwd=ROOT, timeout=900):
    """`python -m pipeline.<app> args...` in a fresh process, the project on its path."""
    import os
    import subprocess

    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", f"pipeline.{app}", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout)


def assert_refused(p, expect: str, out: Path) -> None:
    """A refusal: exit code 2, one line on stderr naming `expect`, and no `out` written."""
    assert p.returncode == 2, p.stderr
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and expect in lines[0], p.stderr
    assert not out.exists()
