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
from models.constraints import WholeNumber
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
    fields = set(configs.SCHEMAS[name].__dataclass_fields__) - set(configs.FROM_GROUPS.get(name, ()))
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
    for k in configs.FROM_GROUPS.get(name, ()):  # a config group's keys (conf/space/), not the YAML's
        cfg.pop(k)
    added = _keys(cfg) - _keys(text)
    assert _keys(text) <= _keys(cfg) and all(OmegaConf.select(OmegaConf.create(cfg), k) is None for k in added)


@pytest.mark.parametrize("name", sorted(configs.SCHEMAS))
def test_every_number_has_its_rule(name):
    assert unruled(configs.SCHEMAS[name], rules=configs.RULES) == []


def _cases():
    for cls, rules in configs.RULES.items():
        name, path = next((n, p) for n, c in configs.SCHEMAS.items() for p in _paths(c, cls))
        for key, rule in rules.items():
            RULE_OF[name, ".".join([*path, key])] = rule
            yield name, ".".join([*path, key])


RULE_OF: dict = {}  # (stage, key) -> its rule, as _cases found it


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
        assert isinstance(value, int) or isinstance(RULE_OF[name, key], WholeNumber)  # (an unset count: None)
        return
    with pytest.raises(Refusal) as e:
        configs.check(name, cfg)
    line = str(e.value)
    assert "\n" not in line and line.startswith(key) and "accepted" in line, line


# What a stage's precheck refuses now that its schema types its keys and its rules range its numbers: the line
# names the key (in-process, through the stage's own precheck: the type's line or the rule's, before any run).
STAGE_BAD = [
    ("matrix", ["chunk_size=0"], "chunk_size = 0: accepted range [1, "),
    ("matrix", ["figures=maybe"], "figures = maybe: must be true or false"),
    ("matrix", ["out_of_reach=0.5"], "out_of_reach = 0.5: accepted range (0, 0.3] m"),
    ("matrix", ["n_jobs=1.5"], "n_jobs = 1.5: must be a whole number"),
    ("trends", ["points=1"], "points = 1: accepted range [2, 4096]"),
    ("trends", ["robust=0.4"], "robust = 0.4: accepted range (0.5, 1]"),
    ("trends", ["seed=-1"], "seed = -1: accepted range [0, "),
    ("identify", ["fit=half"], "fit = half: accepted: even, odd"),
    ("identify", ["rigs.speed=-1"], "rigs.speed = -1: accepted range (0, 10] m/s"),
    ("identify", ["search.local=-2"], "search.local = -2: accepted range [0, "),
    ("identify", ["write=perhaps"], "write = perhaps: must be true or false"),
    ("identify", ["sensitivity.step=0.6", "target=test"], "sensitivity.step = 0.6: accepted range (0, 0.5]"),
    ("identify", ["sensitivity.step=0", "target=test"], "sensitivity.step = 0: accepted range (0, 0.5]"),
    ("sensitivity", ["method.n=1"], "method.n = 1: accepted range [2, "),
    ("sensitivity", ["method.levels=3"], "method.levels = 3: an even whole number"),
    ("sensitivity", ["method.confidence=1.0"], "method.confidence = 1: accepted range [0.5, 1)"),
    ("sensitivity", ["method.bootstrap=5"], "method.bootstrap = 5: accepted range [10, "),
    ("sensitivity", ["optimise=maybe"], "optimise = maybe: must be true or false"),
    ("sensitivity", ["surface.folds=1"], "surface.folds = 1: accepted range [2, "),
    ("sensitivity", ["maps.grid=4"], "maps.grid = 4: accepted range [5, 400]"),
    ("sensitivity", ["n_jobs=0"], "n_jobs = 0: a whole number of joblib workers"),
]


@pytest.mark.parametrize("name, args, line", STAGE_BAD, ids=[f"{n}:{a[0]}" for n, a, _ in STAGE_BAD])
def test_a_stage_refuses_a_bad_key_in_one_line_naming_it(name, args, line, capsys, tmp_path, monkeypatch):
    import importlib

    from pipeline.frame import precheck

    mod = importlib.import_module(f"pipeline.{name}")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as e:
        precheck.precheck(name, mod.check, open_keys=getattr(mod, "OPEN_KEYS", ()),
                          argv=args + [f"output_dir={tmp_path / 'out'}"])
    assert e.value.code == 2
    err = [ln for ln in capsys.readouterr().err.splitlines() if ln.strip() and not ln.startswith("warning:")]
    assert len(err) == 1 and line in err[0], err
    assert not (tmp_path / "out").exists()


def test_a_stage_config_that_does_not_name_its_schema_is_typed_and_ruled_too():
    """A matrix config of the user's own (`--config-name`, or the `matrix` another stage runs on) without the
    schema in its defaults: its keys are typed and ruled as the YAML's are, each refusal one line naming the key."""
    own = {"design": {"k_joint": ["soft"]}, "fixed": [], "launcher": "joblib", "n_jobs": 2, "output_dir": "x",
           "reference": "", "figures": False, "extra_key": "kept as before"}
    configs.check("matrix", OmegaConf.create(own))  # absent keys take the schema's defaults
    for bad, line in (({"chunk_size": 0}, "chunk_size = 0: accepted range [1, "),
                      ({"chunk_size": "many"}, "chunk_size = many: "), ({"figures": "maybe"}, "figures = maybe: ")):
        with pytest.raises(Refusal) as e:
            configs.check("matrix", OmegaConf.create({**own, **bad}))
        assert "\n" not in str(e.value) and str(e.value).startswith(line), str(e.value)
    with pytest.raises(Refusal, match=r"^points: missing"):
        configs.check("trends", OmegaConf.create({"seed": 1, "robust": 0.9}))
