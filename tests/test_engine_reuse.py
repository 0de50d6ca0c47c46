"""The process's one physics client (models/engine.world), reset between sled runs, gives every run the results
of a run in a new physics server, bit for bit, whatever ran in it before; a run that fails leaves no client
behind (the next one starts a new server)."""

import numpy as np
import pytest

from conftest import make_cfg
from models import engine
from models.engine import pb
from models.scene import Scene
from models.schema import validate

A = ("k_joint=stiff", "d_x=near")  # two cells of the matrix that differ in every part the build reads
B = ("neck=hybrid3", "seatback=advanced", "k_upper=soft", "headrest=rigid", "pulse=euroncap_high")


def _run(*overrides):
    cfg = make_cfg(*overrides)
    validate(cfg)
    return Scene(cfg).run()


def _same(r1, r2):
    c1, c2 = r1.channels, r2.channels
    assert list(c1.columns) == list(c2.columns)
    assert np.array_equal(c1.to_numpy(), c2.to_numpy(), equal_nan=True)  # bit for bit, not to a tolerance
    assert r1.indicators == r2.indicators
    assert np.array_equal(r1.q_occ, r2.q_occ) and np.array_equal(r1.q_seat, r2.q_seat)


def test_a_reused_client_gives_the_channels_of_a_fresh_one():
    engine.drop()
    fresh = _run(*A)  # in a new physics server
    cid = engine._CLIENT.get(engine._slot())
    assert cid is not None and pb.isConnected(cid)
    _run(*B)  # another cell in between: other bodies, step, gravity and pulse
    again = _run(*A)
    assert engine._CLIENT.get(engine._slot()) == cid  # the same client, reset
    _same(fresh, again)


def test_a_failed_run_drops_the_client_and_the_next_starts_clean():
    cfg = make_cfg(*A)
    validate(cfg)
    ref = Scene(cfg).run()

    def broken(*args):
        raise RuntimeError("controller failed")

    with pytest.raises(RuntimeError, match="controller failed"):
        Scene(cfg).run(step=broken)
    assert engine._slot() not in engine._CLIENT  # dropped: not left connected with a half-run world
    _same(ref, Scene(cfg).run())


def test_runs_in_threads_side_by_side_each_have_their_own_world():
    from concurrent.futures import ThreadPoolExecutor

    cfgs = [make_cfg(*o) for o in (A, B)]
    ref = [Scene(c).run() for c in cfgs]
    with ThreadPoolExecutor(2) as ex:  # at once: a shared world would mix the two multibodies
        got = list(ex.map(lambda c: Scene(c).run(), cfgs))
    for r1, r2 in zip(ref, got):
        _same(r1, r2)
