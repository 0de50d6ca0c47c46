"""models.schema.validate reads a config through its plain view (models/plain.py): every verdict and message is
the one reading the config node by node gives, and a config with a missing value falls back to the nodes."""
import pytest
from omegaconf import MISSING

from conftest import make_cfg
from models import schema
from models.errors import ConfigError

BAD = [
    ["design.k_upper.stiffness=-350"], ["occupant.mass.head=0"], ["headrest.support_stiffness=0"],
    ["design.k_lower.curve.load_N=[0,2000,1500,9000]"], ["design.k_joint.yield_moment=-700"],
    ["solver.dt=1.5e-4", "solver.sample_rate=5000"], ["neck.laws.c6_c7.extension.moment_Nm=[0,12,36,75]"],
    ["solver.sample_rate=100000"], ["pulse.delta_v_kmh=-3"], ["neck=hybrid3", "neck.upper_joint=c1_c2"],
]


def _verdict(cfg):
    try:
        schema.validate(cfg)
    except Exception as e:  # noqa: BLE001
        return type(e), str(e)
    return None


@pytest.mark.parametrize("overrides", [[]] + BAD, ids=lambda o: " ".join(o) or "default")
def test_the_plain_view_gives_the_nodes_verdict(overrides, monkeypatch):
    cfg = make_cfg(*overrides)
    got = _verdict(cfg)
    monkeypatch.setattr(schema, "_values", lambda c: c)  # node by node, as before
    assert got == _verdict(cfg)
    if overrides:
        assert got is not None and got[0] is ConfigError


def test_a_missing_value_is_read_from_the_nodes():
    cfg = make_cfg()
    cfg.neck.damping = MISSING
    assert schema._values(cfg) is cfg
