"""The typed stage configs (pipeline/frame/configs.py): each stage YAML names its schema and keeps its values
(DVC's params), every number of a schema has its rule, and a value off its rule is refused in one line naming the
key (generated from the rules, in-process)."""
import math

import pytest
import yaml
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf, open_dict
from omegaconf.errors import ValidationError

from conftest import CONF, ROOT
from models.schema import unruled
from pipeline.frame import configs
from pipeline.frame.messages import Refusal


def _compose(name, *overrides):
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose(name, overrides=list(overrides))
    with open_dict(cfg):
        cfg.pop("hydra", None)
    return cfg


@pytest.mark.parametrize("name", sorted(configs.SCHEMAS))
def test_the_yaml_names_its_schema_and_holds_its_values(name):
    text = yaml.safe_load((ROOT / "conf" / f"{name}.yaml").read_text())
    assert text["defaults"][0] == f"{name}_schema"
    fields = set(configs.SCHEMAS[name].__dataclass_fields__)
    assert set(text) - {"defaults"} == fields  # every value in the YAML (dvc exp run -S conf/<name>.yaml:key=v)
    cfg = _compose(name)
    assert OmegaConf.get_type(cfg) is configs.SCHEMAS[name]
    configs.check(name, cfg)  # the shipped values keep their rules


def _keys(d, at=""):
    return {f"{at}{k}" for k in d} | {x for k, v in d.items() if isinstance(v, dict) for x in _keys(v, f"{at}{k}.")}


@pytest.mark.parametrize("name", sorted(configs.SCHEMAS))
def test_the_schema_adds_only_unset_options(name):
    """A key the YAML does not give comes in as None (an unset option), which the stage reads as absent."""
    text = yaml.safe_load((ROOT / "conf" / f"{name}.yaml").read_text())
    text.pop("defaults")
    cfg = OmegaConf.to_container(_compose(name))
    added = _keys(cfg) - _keys(text)
    assert _keys(text) <= _keys(cfg) and all(OmegaConf.select(OmegaConf.create(cfg), k) is None for k in added)


@pytest.mark.parametrize("name", sorted(configs.SCHEMAS))
def test_every_number_has_its_rule(name):
    assert unruled(configs.SCHEMAS[name], rules=configs.RULES) == []


def _cases():
    for cls, rules in configs.RULES.items():
        name, path = next((n, p) for n, c in configs.SCHEMAS.items() for p in _paths(c, cls))
        for key in rules:
            yield name, ".".join([*path, key])


def _paths(root, cls, path=()):
    if root is cls:
        yield list(path)
    for f in root.__dataclass_fields__.values():
        if isinstance(f.type, str) and f.type in {c.__name__ for c in configs.RULES}:
            sub = next(c for c in configs.RULES if c.__name__ == f.type)
            yield from _paths(sub, cls, (*path, f.name))


@pytest.mark.parametrize("name, key", list(_cases()))
@pytest.mark.parametrize("bad", [math.nan, math.inf, -1e12])
def test_a_number_off_its_rule_is_refused_in_one_line(name, key, bad):
    cfg = _compose(name)
    value = OmegaConf.select(cfg, key)
    try:
        OmegaConf.update(cfg, key, [bad] if isinstance(value, (list, type(OmegaConf.create([])))) else bad)
    except ValidationError:  # a whole number's type refuses it already (the precheck's line: "must be ...")
        assert isinstance(value, int)
        return
    with pytest.raises(Refusal) as e:
        configs.check(name, cfg)
    line = str(e.value)
    assert "\n" not in line and line.startswith(key) and "accepted" in line, line
