"""The checks the apps share for their own keys: a choice, a list, joblib's worker count, an input file, a list of
overrides, and a sled config as every app that runs one checks it.
"""
from __future__ import annotations

import difflib
from pathlib import Path

from pipeline.frame.messages import Refusal, _parse_overrides, warn
from pipeline.frame.precheck import Context


# ----------------------------------------------------------------------------------------- shared checks
def check_choice(key: str, value, accepted) -> None:
    if str(value) not in [str(a) for a in accepted]:
        close = difflib.get_close_matches(str(value), [str(a) for a in accepted], n=1)
        raise Refusal(f"{key} = {value}: unknown" + (f" (did you mean {close[0]}?)" if close else "")
                      + f"; accepted: {', '.join(map(str, accepted))}")


def check_option(key: str, value, ctx, group: str) -> str:
    """An option of a config group (a `neck=...` choice, a design level, a variant to run): refused with the closest
    option and the accepted ones."""
    options = ctx.group_options(group)
    if str(value) not in options:
        close = difflib.get_close_matches(str(value), options, n=1)
        raise Refusal(f"{key} = {value}: not a {group} option" + (f" (did you mean {close[0]}?)" if close else "")
                      + f"; accepted: {', '.join(options)}")
    return str(value)


def check_options(key: str, values, ctx, group: str, allow_empty=False) -> list[str]:
    """A list of options of a config group, each checked by `check_option` (key[i])."""
    return [check_option(f"{key}[{i}]", v, ctx, group)
            for i, v in enumerate(check_list(key, values, f"{group} options", allow_empty=allow_empty))]


def check_list(key: str, value, what: str = "values", allow_empty=False) -> list:
    from omegaconf import ListConfig

    if not isinstance(value, (list, tuple, ListConfig)):
        raise Refusal(f"{key} = {value}: a list of {what} is expected, e.g. {key}=[{value}]")
    if not allow_empty and len(value) == 0:
        raise Refusal(f"{key}: empty; give a list of {what}")
    return list(value)


def check_n_jobs(value, key: str = "n_jobs", null: str = "") -> None:
    """joblib's worker count: a whole number other than 0 (-1 every core); None too where `null` says what it means."""
    if null and value is None:
        return
    if isinstance(value, bool) or not isinstance(value, int) or value == 0:
        raise Refusal(f"{key} = {value}: a whole number of joblib workers is expected (-1: every core, 2: two ...)"
                      + (f", or null ({null})" if null else ""))


def check_search(key: str, s) -> None:
    """A search's budget (identify's `search`, its target=test's `test_search`): `initial` points of its design
    and `local` evaluations of its local search, at least one evaluation in all. What a rule of one key cannot
    say: each count's type and range are its rule's (pipeline/frame/configs.py, `Search`), checked before."""
    if s.initial + s.local < 1:
        raise Refusal(f"{key}: initial + local = 0; accepted: at least one evaluation")


def check_file(key: str, path, what: str = "file") -> Path:
    p = Path(str(path))
    if not p.is_file():
        raise Refusal(f"{key} = {path}: no such {what}" + ("" if p.parent.is_dir() else f" (no directory {p.parent})"),
                      "input")
    return p


def check_overrides(key: str, overrides, ctx) -> list[str]:
    """A list of config overrides (fixed, extra ...): each must parse."""
    items = [str(o) for o in check_list(key, overrides, "overrides (key=value)", allow_empty=True)]
    for i, o in enumerate(items):
        _parse_overrides([o], f"{key}[{i}]: ")
    return items


def check_sim(cfg, where: str = "", ctx: Context | None = None) -> None:
    """A sled config as every app that runs one checks it: the physical validation (models.schema.validate) and
    the scene's construction (the checks that need its geometry), then the pulse's warnings (models.pulse.warnings; `ctx`, the context that composed cfg, names the pulse)."""
    from models import pulse
    from models.errors import ConfigError
    from models.schema import validate

    try:
        validate(cfg)
        from models.scene import scene_of

        scene_of(cfg)  # what needs the geometry (the seatback's parts, the contacts' gaps, the steps' stability);
        # the run and its figure are handed this scene (models.scene.scene_of)
    except ConfigError as e:
        raise Refusal(f"{where}{e}") from None
    name = ctx.choices.get("pulse") if ctx is not None else None
    for w in pulse.warnings(cfg.pulse, float(cfg.solver.duration), name=name):
        warn(w)
