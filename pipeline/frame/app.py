"""The entry point of every app: `@stage("matrix", check=check_matrix)` turns a task function `fn(cfg)` into the
app's `main()`: the precheck (pipeline/frame/precheck.py), then Hydra runs the task with the help text of
conf/hydra/help/<app>.yaml. Inside the task a `Refusal` or a `models.errors.ConfigError` ends the run with the same
one line and exit code 2, and Hydra's run directory is removed (`fail`); Ctrl-C ends an app with one line and exit
code 130. `pyplot()` is matplotlib's pyplot on the Agg backend, imported by the drawing function that calls it, so
that `--help`, a refusal and a stage that draws nothing never load matplotlib.
"""
from __future__ import annotations

import functools
import shutil
import sys

from pipeline.frame.messages import Refusal
from pipeline.frame.precheck import CONF, _compose_once, precheck


# ----------------------------------------------------------------------------------------- inside the run
def fail(message: str, code: int = 2):
    """Print one error line, remove the Hydra run directory of this (failed) run, and exit."""
    from hydra.core.hydra_config import HydraConfig

    print(message, file=sys.stderr, flush=True)
    try:
        shutil.rmtree(HydraConfig.get().runtime.output_dir, ignore_errors=True)
    except ValueError:  # not inside a Hydra app
        pass
    sys.exit(code)


def stage(config_name: str, *, check=None, app: str | None = None, output_key: str | None = "output_dir",
          open_keys=()):
    """Decorator: the app's entry point around its task function `fn(cfg)` (see the module docstring). The
    entry point keeps the task as `.task`; `python -m pipeline.<app>` and the console scripts call it."""
    import hydra

    if config_name != "config":
        # a stage's config: the stages' schemas are registered before any composition (a stage may compose
        # another's); the sled config's schema is models.schema's, so the simulate app and its sweep jobs, the
        # commands started most often, do not build the stages' (about 0.1 s)
        import pipeline.frame.configs  # noqa: F401

    def deco(fn):
        name = app or config_name

        @functools.wraps(fn)  # Hydra unwraps it: the task's own module names the job (hydra.job.name)
        def task(cfg):
            from models.errors import ConfigError

            try:
                return fn(cfg)
            except Refusal as e:
                fail(e.line())
            except ConfigError as e:
                fail(f"config error: {e}")

        hydra_main = hydra.main(config_path=CONF, config_name=config_name, version_base="1.3")(task)

        def main():
            try:
                _compose_once()
                precheck(config_name, check, app=name, output_key=output_key, open_keys=open_keys)
                return hydra_main()
            except KeyboardInterrupt:
                print(f"{name}: interrupted; its outputs are written only once complete, so none were changed",
                      file=sys.stderr)
                sys.exit(130)

        main.task = fn
        return main

    return deco


def pyplot():
    """matplotlib's pyplot on the Agg backend, imported when a figure is drawn (not for --help or a refusal)."""
    import logging

    import matplotlib

    matplotlib.use("Agg")
    # matplotlib's PDF and SVG writers subset fonts with fontTools, which logs every table it prunes at INFO:
    # under Hydra's logging (INFO) that filled each stage's log; its warnings still show
    logging.getLogger("fontTools").setLevel(logging.WARNING)
    import matplotlib.pyplot as plt

    return plt
