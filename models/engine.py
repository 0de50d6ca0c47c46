"""The PyBullet module, imported once with its build-time banner kept off stderr (where a user's error line
must stand alone)."""
import os


def _quiet_import():
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        import pybullet
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)
    return pybullet


pb = _quiet_import()

_CLIENT: dict = {}  # (process id, thread id) -> that thread's physics client for sled runs (models/pump.py)


def _slot():
    import threading

    return os.getpid(), threading.get_ident()


def world() -> int:
    """This thread's physics client (DIRECT) with an empty world, for one sled run: connected once a process (and
    thread: runs in threads side by side never share a world) and reset for each further run (a new physics
    server cost a run 7-50 ms here). `resetSimulation` keeps the engine parameters, so a run sets every one it
    uses; each run's results are bit-identical to those in a fresh client (tests/test_engine_reuse.py). A run
    that fails calls `drop()`: the next one starts a new server."""
    slot = _slot()
    cid = _CLIENT.get(slot)
    if cid is not None and pb.isConnected(cid):
        pb.resetSimulation(physicsClientId=cid)
        return cid
    for k in [k for k in _CLIENT if k[0] != slot[0]]:  # clients inherited from a parent process are not ours
        del _CLIENT[k]
    cid = pb.connect(pb.DIRECT)
    _CLIENT[slot] = cid
    return cid


def drop() -> None:
    """Disconnect this thread's sled-run client (after a failed run, or to free it)."""
    cid = _CLIENT.pop(_slot(), None)
    if cid is not None and pb.isConnected(cid):
        pb.disconnect(cid)
