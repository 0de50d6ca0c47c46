"""The scene build's shortcuts change no number: a scene built from the config's plain view (models/plain.py) and
from laws solved earlier in the process (the headrest's Winkler law, the neck's joint laws) packs exactly the
arrays of one built from the config node by node with every law solved afresh, and the laws kept for later
scenes cannot be changed by one."""
import numpy as np
import pytest
from omegaconf import OmegaConf

from conftest import make_cfg
from models import curves
from models import neck as neckmod
from models import plain as plainmod
from models.scene import Scene
from models.schema import validate

CELL = ("k_joint=stiff", "d_x=near", "k_lower=soft")
OTHER = ("neck=hybrid3", "seatback=advanced", "headrest=rigid")


def _cfg(*overrides):
    cfg = make_cfg(*overrides)
    validate(cfg)
    return cfg


def _arrays(s):
    return [s.F, s.I, s.S, s.W, np.asarray(s.rec_shape), s.settle_iyy, s.pulse_a]


def _fresh(cfg, monkeypatch):
    """The build as before: the config read node by node, nothing remembered."""
    with monkeypatch.context() as m:
        m.setattr(plainmod, "view", lambda c, keys, plain=None: c)
        m.setattr(curves, "_SHARES", {})
        m.setattr(neckmod, "_LAWS", {})
        return Scene(cfg)


def test_a_remembered_plain_build_packs_the_arrays_of_a_fresh_one(monkeypatch):
    cfg = _cfg(*CELL)
    ref = _fresh(cfg, monkeypatch)
    Scene(_cfg(*OTHER))  # other laws remembered in between
    Scene(cfg)  # this cell's laws remembered
    for s in (Scene(cfg), Scene(cfg, plain=OmegaConf.to_container(cfg, resolve=True))):
        for a, b in zip(_arrays(ref), _arrays(s)):
            assert a.dtype == b.dtype and np.array_equal(a, b)  # bit for bit
        assert s.pairs.names == ref.pairs.names and s.cfg is cfg


def test_remembered_laws_are_read_only():
    s = Scene(_cfg(*CELL))
    bank, lo, _ = neckmod.joint_laws(s.cfg.neck)
    assert bank is s.neck_bank  # the one the scene has
    for a in (bank.tables[0][0], bank.y, lo, *(c for c in curves._SHARES.values() for c in (c.x, c.y))):
        with pytest.raises(ValueError):
            a[0] = 1.0


def test_the_plain_view_reads_like_the_config():
    cfg = _cfg()
    v = plainmod.view(cfg, ("neck", "headrest"))
    assert v.neck.stop_stiffness == cfg.neck.stop_stiffness and v.headrest.mode == cfg.headrest.mode
    assert list(v.neck.laws.c6_c7.extension.moment_Nm) == list(cfg.neck.laws.c6_c7.extension.moment_Nm)
    assert getattr(v.neck, "no_such_key", None) is None  # a missing key: AttributeError, as a struct config's
    with pytest.raises(AttributeError):
        v.neck.damping = 1.0
