"""Result cache of sled runs (joblib.Memory under `cache.dir`).

Key: the fully resolved simulation config as plain containers (occupant, neck, seatback, headrest, pulse,
design, solver; a CSV pulse also by the digest of its file), plus a fingerprint of the model code (every
every module under `models/`, its syntax tree without docstrings and comments), so that a physics change invalidates every entry
and a comment does not. joblib writes each entry atomically (temp file
then rename), so two processes computing the same cell at once leave one valid entry; an entry that no longer
loads is recomputed by joblib, and one that loads but fails its checksum is recomputed here. Settled states are
cached beside the results and shared by runs that differ only in what the settling does not read (_simulate).

Sharing: `cache.dir` may be on a file system several machines share (the atomic writes above make concurrent
writers safe). Its entries are pickles, which joblib loads: whoever can write into the directory can run code in
the process of everyone who reads it, so a shared cache is to be trusted as shared code is. Results are shared
across people through DVC's remote instead (dvc.yaml, README "Sharing results"): plain output files, checked by
their hashes; this cache is never pushed.
"""
from __future__ import annotations

import ast
import hashlib
import os
import pickle
from functools import lru_cache
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

SIM_KEYS = ("occupant", "neck", "seatback", "headrest", "pulse", "design", "solver", "filters")
MODELS = Path(__file__).resolve().parents[2] / "models"


def _code_only(source: bytes) -> str:
    """A module's code as its syntax tree without docstrings (the parser drops comments): what runs, so that
    editing a comment or a docstring keeps the cache and any change to the code does not."""
    tree = ast.parse(source)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and body
                and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)):
            node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree, include_attributes=False)


@lru_cache(maxsize=4)
def code_fingerprint(folder: Path = MODELS) -> str:
    """The model code's fingerprint: every module under models/, its subpackages included, by path and code
    (docstrings and comments left out): the code the simulation runs.

    Parsing the modules takes a few tenths of a second, so the fingerprint of each exact set of files (by their
    bytes) is kept in the folder's __pycache__ beside Python's own compiled files; a folder that cannot be
    written is parsed every time."""
    files = [(f.relative_to(folder).as_posix(), f.read_bytes()) for f in sorted(Path(folder).rglob("*.py"))
             if "__pycache__" not in f.parts]
    raw = hashlib.sha256(b"".join(n.encode() + b"\0" + b + b"\0" for n, b in files)).hexdigest()[:32]
    memo = Path(folder) / "__pycache__" / f"code-fingerprint-{raw}.txt"
    try:
        kept = memo.read_text().strip()
        if len(kept) == 16 and all(c in "0123456789abcdef" for c in kept):
            return kept
    except OSError:
        pass
    h = hashlib.sha256()
    for name, data in files:
        h.update(name.encode())
        h.update(_code_only(data).encode())
    digest = h.hexdigest()[:16]
    try:
        memo.parent.mkdir(exist_ok=True)
        tmp = memo.with_name(f"{memo.name}.{os.getpid()}.tmp")
        tmp.write_text(digest)
        os.replace(tmp, memo)  # atomic: a process reading it sees all of it or nothing
        for old in memo.parent.glob("code-fingerprint-*.txt"):  # earlier states of the code
            if old != memo:
                old.unlink(missing_ok=True)
    except OSError:
        pass
    return digest


LABELS = ("neck", "seatback")  # groups whose `label` is the reader's name, not physics: left out of the key


def sim_config(cfg) -> dict:
    """The part of a composed config that decides the simulation, as plain containers (without the reader's
    labels: renaming a variant keeps its runs). Option values (models.schema's Enums) as their names, the plain
    strings the YAMLs give, so the key is the same whichever way the config was made."""
    plain = {k: OmegaConf.to_container(cfg[k], resolve=True, enum_to_str=True) for k in SIM_KEYS}
    for k in LABELS:
        plain[k].pop("label", None)
    if plain["pulse"]["kind"] == "csv":  # the file as the run reads it (read once: models.pulse.read_csv)
        from models.pulse import file_sha256

        plain["pulse"]["file_sha256"] = file_sha256(plain["pulse"]["path"])
    return plain


def _digest(payload: dict) -> str:
    h = hashlib.sha256()
    h.update(pickle.dumps(payload["indicators"], protocol=4))
    h.update(np.ascontiguousarray(payload["channels"].to_numpy(dtype=float)).tobytes())
    h.update(np.ascontiguousarray(payload["q_occ"]).tobytes())
    h.update(np.ascontiguousarray(payload["q_seat"]).tobytes())
    return h.hexdigest()


# Keys the settling does not read (the headrest is placed, the pulse starts and the channels are sampled and
# filtered after it): runs that differ only in these share one settled state (tests/test_cache.py checks it).
SETTLE_FREE = {"design": ("d_x",), "pulse": None, "solver": ("duration", "sample_rate"), "filters": None}


# Keys the settling reads only where the recliner yields (models/kernel.py caps the recliner's moment at the
# yield moment and reads it nowhere else): a settling whose recliner stayed elastic, its largest trial moment (the
# kernel's state scalar m_rec_reach) within the yield, is the settling of every run that differs from it only here
# and whose yield moment is at least that moment (tests/test_cache.py checks it bit for bit).
SETTLE_ELASTIC = {"design": ("k_joint",)}


def settle_shared(elastic: bool = False) -> dict:
    """The keys a settled state is shared over, top key -> its keys (None: all of them): SETTLE_FREE, and with
    `elastic` SETTLE_ELASTIC too (the settling key drops them; the sweep groups the cells that differ only there)."""
    shared = dict(SETTLE_FREE)
    for k, v in (SETTLE_ELASTIC.items() if elastic else ()):
        shared[k] = None if k in shared and shared[k] is None else (*(shared.get(k) or ()), *v)
    return shared


def settle_key(sim: dict, elastic: bool = False) -> dict:
    """The settling's cache key: `sim` without the keys the settling does not read (SETTLE_FREE); with `elastic`,
    also without those it reads only where the recliner yields (SETTLE_ELASTIC)."""
    shared, key = settle_shared(elastic), {}
    for k, v in sim.items():
        if k in shared and shared[k] is None:
            continue
        key[k] = {kk: vv for kk, vv in v.items() if kk not in (shared.get(k) or ())}
    return key


def recliner_reach(scene, state: dict) -> float:
    """The largest trial moment of the recliner (N m) in the settling that ended in `state`."""
    from models import layout as lay

    return float(lay.view(state["S"], scene.I, "sscal")[lay.SS.index("m_rec_reach")])


def _settled(key: dict, state, code: str):
    """The settled state stored under (key, code); `state` is not part of the key (see _simulate)."""
    return state


def _simulate(sim: dict, code: str, location=None, cfg=None) -> dict:
    """Run one sled simulation from its plain config (`code` only keys the cache). With a cache `location`,
    the settling is shared with runs that differ only in SETTLE_FREE keys, and in SETTLE_ELASTIC keys while the
    recliner stays elastic (_run_settled): a stored settled state is resumed
    from (bit-identical to settling again), and a run that settles stores its state once it has succeeded, so
    a failed run leaves nothing behind. `sim` is a valid config (checked at the stage's edge); `cfg`: the composed
    config it was taken from (saves building a config from `sim` again; not part of the cache key, it holds the
    same values)."""
    from models.scene import Scene, scene_of

    scene = scene_of(OmegaConf.create(sim) if cfg is None else cfg)  # the precheck's, when it built it
    if location is None:
        result = scene.run()
    else:
        result = _run_settled(scene, sim, code, memory(location).cache(_settled, ignore=["state"]), cfg)
    payload = dict(indicators=result.indicators, channels=result.channels, q_occ=result.q_occ,
                   q_seat=result.q_seat, settled=result.settled)
    payload["sha256"] = _digest(payload)
    return payload


def _run_settled(scene, sim: dict, code: str, fn, cfg):
    """The run, resumed from a stored settled state where one holds for it: one stored by a run whose recliner
    stayed elastic within this run's yield moment (under the key without SETTLE_ELASTIC), else one of this run's
    own settle key. A run that settles stores its state under the first key if its recliner stayed elastic (the
    states of all the yields it holds for are that one, bit for bit), else under its own."""
    from models.scene import Scene

    m_yield = float(sim["design"]["k_joint"]["yield_moment"])
    own, elastic = settle_key(sim), settle_key(sim, elastic=True)
    for key in (elastic, own):
        if not fn.check_call_in_cache(key, None, code):
            continue
        state = fn(key, None, code)
        try:
            if key is elastic and not recliner_reach(scene, state) <= m_yield:
                continue  # that settling stayed elastic, but reached more than this run's yield
            return scene.run(settled=state)
        except (KeyError, ValueError, TypeError, IndexError):  # an entry that does not fit: settle again
            scene = Scene(OmegaConf.create(sim) if cfg is None else cfg)
    result = scene.run()
    # a run that settles here found no state that holds for it (or one that did not fit): an elastic settling
    # would have found the elastic key's state, which is its own bit for bit, had one been stored
    yielded = recliner_reach(scene, scene.settled_state) > m_yield  # its state is its yield moment's alone
    fn.call(own if yielded else elastic, scene.settled_state, code)
    return result


def memory(location):
    """joblib.Memory under `location` (joblib imported here: a run without the cache does not need it)."""
    import joblib

    return joblib.Memory(location=str(location), verbose=0)


def cached_run(sim: dict, location, cfg=None) -> dict:
    """The run of a valid plain simulation config (as `sim_config` gives it), through the cache: the caller has
    validated it, or knows the entry exists (an entry is only ever stored for a valid config). `cfg`: the
    composed config `sim` was taken from (then used to build the scene when the run is computed)."""
    fn = memory(location).cache(_simulate, ignore=["location", "cfg"])
    code = code_fingerprint()
    ref = fn.call_and_shelve(sim, code, location=str(location), cfg=cfg)  # computed and stored if missing
    try:
        payload = ref.get()
    except Exception:  # noqa: BLE001  (an entry that no longer loads: computed again, as joblib's call does)
        payload, _ = fn.call(sim, code, location=str(location), cfg=cfg)
    if payload.get("sha256") != _digest(payload):  # garbled on disk but still loadable: recompute
        payload, _ = fn.call(sim, code, location=str(location), cfg=cfg)
        payload = dict(payload, recomputed=True)
    return dict(payload, entry=_entry(Path(ref.store_backend.location) / ref.func_id / ref.args_id, code))


def _entry(folder: Path, code: str) -> dict | None:
    """Where a run is stored and as what (file, size, modification time, model code): a reader that kept this
    record beside the run's indicators can take them as long as `entry_unchanged` holds."""
    f = folder / "output.pkl"
    try:
        st = f.stat()
    except OSError:
        return None
    return {"file": str(f), "size": st.st_size, "mtime_ns": st.st_mtime_ns, "code": code}


def entry_unchanged(entry) -> bool:
    """The stored run an `_entry` record names is still there, unchanged, and of the current model code."""
    if not isinstance(entry, dict) or entry.get("code") != code_fingerprint():
        return False
    try:
        st = Path(entry["file"]).stat()
    except (OSError, KeyError, TypeError):
        return False
    return st.st_size == entry.get("size") and st.st_mtime_ns == entry.get("mtime_ns")


def runs_folder(location) -> Path:
    """Where joblib keeps the runs of the cache at `location`: one folder a run (by this module's name)."""
    return Path(location, "joblib", *__name__.split("."), "_simulate")


def has_entries(location) -> bool:
    """Whether the cache at `location` holds any run at all (of any config or model code)."""
    d = runs_folder(location)
    return d.is_dir() and any((e / "output.pkl").is_file() for e in d.iterdir() if e.is_dir())


def is_cached_sim(sim: dict, location) -> bool:
    return memory(location).cache(_simulate, ignore=["location", "cfg"]).check_call_in_cache(
        sim, code_fingerprint(), None, None)


def cached_simulation(cfg, location, enabled=True, sim=None) -> tuple[dict, bool]:
    """(payload, hit) of an unchecked config: validated here (the edge of a matrix job, a stage's own runs, the
    tests), then `simulation`. A bad config raises before anything is computed or stored."""
    from models.schema import validate

    validate(cfg)
    return simulation(cfg, location, enabled=enabled, sim=sim)


def configured_run(cfg) -> dict:
    """The payload of a valid config's run, through the cache its own config names (cache.dir, cache.enabled):
    a stage's joblib job."""
    return simulation(cfg, cfg.cache.dir, enabled=cfg.cache.enabled)[0]


def simulation(cfg, location, enabled=True, sim=None) -> tuple[dict, bool]:
    """(payload, hit): the run of a valid config (validated at the stage's edge), from the cache when it holds
    a valid entry; a failed run stores nothing. `sim`: `sim_config(cfg)` when the caller has it."""
    sim = sim_config(cfg) if sim is None else sim
    if not enabled:
        return _simulate(sim, code_fingerprint(), cfg=cfg), False
    hit = is_cached_sim(sim, location)
    payload = cached_run(sim, location, cfg=cfg)
    return payload, hit and not payload.get("recomputed", False)
