"""validate's rules loop reads an OmegaConf config's values as plain containers (models/schema.py
_first_broken_rule, for speed): it finds the same first broken rule with the same line as the loop over the config's
own nodes, for every ruled number of the configs test_schema_rules builds and every bad value it tries there, and a
config whose values cannot be read plainly (a missing value) meets the same error as through its nodes."""
import math

import pytest
from omegaconf import OmegaConf
from omegaconf.errors import ValidationError

from models import schema
from test_schema_rules import CFGS, LEAVES, _outside


def test_the_plain_read_finds_the_first_broken_rule_of_the_nodes_read():
    assert schema._first_broken_rule(CFGS["full"]) is None is schema.check_node(schema.Config, CFGS["full"])
    tried = 0
    for key, (name, path, rule) in sorted(LEAVES.items()):
        cfg = CFGS[name]
        parent = cfg
        for p in path[:-1]:
            parent = parent[p]
        old = parent[path[-1]]
        try:
            for bad in (math.nan, -math.inf, _outside(rule)):
                try:
                    parent[path[-1]] = bad
                except ValidationError:  # a whole-number key refuses a float
                    continue
                line = schema.check_node(schema.Config, cfg)
                assert line and schema._first_broken_rule(cfg) == line, key
                tried += 1
        finally:
            parent[path[-1]] = old
    assert tried > 2 * len(LEAVES)


def test_a_value_the_plain_read_cannot_have_meets_the_nodes_error():
    cfg = OmegaConf.create(OmegaConf.to_container(CFGS["default"]))  # untyped: takes a missing value
    cfg.solver.dt = "???"
    with pytest.raises(Exception) as nodes:
        schema.check_node(schema.Config, cfg)
    with pytest.raises(type(nodes.value)) as plain:
        schema._first_broken_rule(cfg)
    assert str(plain.value) == str(nodes.value)
