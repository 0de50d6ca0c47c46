"""The one glossary of the reader's names, each read from the home of the thing it names: a neck's or a seatback
model's from the `label:` of its YAML (conf/neck/<name>.yaml, conf/seatback/<name>.yaml), a criterion's from the
criteria registry (models.criteria.NAMES, its @criterion's `name`), a rated criterion's from the registry entry
of the output it rates (conf/ratings/euroncap.yaml `key`), the study's five indicators' from models.indicators
(LABELS), its four factors' from pipeline.study.design (FACTOR_LABELS), a sensitivity parameter's from the
`label:` of its entry in conf/space/<space>.yaml. A name without a label is shown as it is.
"""
from __future__ import annotations

import functools
from pathlib import Path

from omegaconf import OmegaConf

CONF = Path(__file__).resolve().parents[2] / "conf"
RATINGS = CONF / "ratings" / "euroncap.yaml"  # the rating criteria's names (an unnamed output's fallback)


@functools.cache
def variant(group: str, name: str) -> str:
    """The reader's name of a config group's option (neck rid3 -> "RID3 replica"): the `label:` of its YAML."""
    path = CONF / group / f"{name}.yaml"
    label = OmegaConf.load(path).get("label") if path.is_file() else None
    return str(label) if label else name


def neck(name: str) -> str:
    return variant("neck", name)


def seatback(name: str) -> str:
    return variant("seatback", name)


AXES = {"fx": "Fx", "fz": "Fz", "my": "My", "pos": "(+)", "neg": "(−)"}  # how a rating's criterion name writes them


def criterion(key: str) -> str:
    """The reader's name of a registered criterion's output (oc_fx_max -> "upper neck Fx+"); an output the registry
    does not name, by the name of the rating criterion that reads it (c7t1_my_max -> lower_neck_my_flexion ->
    "lower neck My flexion"), else the key with spaces."""
    from models.criteria import NAMES

    if key in NAMES:
        return NAMES[key]
    name = _rated_names().get(key)
    return " ".join(AXES.get(w, w) for w in name.split("_")) if name else key.replace("_", " ")


@functools.cache
def _rated_names() -> dict:
    """output key -> the name of the rating criterion that reads it (conf/ratings/euroncap.yaml)."""
    cfg = OmegaConf.to_container(OmegaConf.load(RATINGS))
    return {c["key"]: n for sev in cfg["severities"].values() for n, c in sev["criteria"].items()}


def parameter(name: str) -> str:
    """The reader's name of a sensitivity parameter: the `label:` of its entry in a parameter space of conf/space/
    (a parameter named as one of the study's factors, e.g. space=study's k_upper, without one: the factor's name),
    else the name with spaces."""
    from pipeline.study.design import FACTOR_LABELS

    for path in sorted((CONF / "space").glob("*.yaml")):
        entry = _space(path).get(name)
        if isinstance(entry, dict) and entry.get("label"):
            return str(entry["label"])
    return factor(name) if name in FACTOR_LABELS else name.replace("_", " ")


@functools.cache
def _space(path: Path) -> dict:
    return OmegaConf.to_container(OmegaConf.load(path)) or {}


def output(key: str) -> str:
    """The reader's name of a run's output: a study criterion's short name (head angle, My-inf, ...), else the
    criteria registry's."""
    from models.indicators import LABELS

    return indicator(key, "sentence") if key in LABELS else criterion(key)


def rated(name: str, limits: dict) -> str:
    """The reader's name of a rated criterion (a key of a severity's `criteria`, models.ratings.load_limits): the
    registry's name of the output it rates."""
    spec = (limits.get("criteria") or {}).get(name) or {}
    return criterion(spec["key"]) if "key" in spec else name.replace("_", " ")


FORMS = ("short", "header", "question")


def factor(name: str, form: str = "short") -> str:
    """The reader's name of a design factor (k_joint -> "K-joint", header "K-joint (recliner yield)", question
    "the recliner yield (K-joint)")."""
    from pipeline.study.design import FACTOR_LABELS

    labels = FACTOR_LABELS.get(name)
    return labels[FORMS.index(form)] if labels else name


def indicator(key: str, form: str = "header") -> str:
    """The reader's name of one of the study's indicators (my_inf -> header "My-inf (C7/T1)", sentence
    "My-inf")."""
    from models.indicators import LABELS

    labels = LABELS.get(key)
    return labels[("header", "sentence").index(form)] if labels else key.replace("_", " ")
