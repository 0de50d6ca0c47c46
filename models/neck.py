"""Neck models: a chain of pin joints between the torso and the head, any number of pivots.

The layout comes from the `neck` config group: `neck.joints` lists the joints from the torso up, each with the
body above it (the last one is the head), its moment-angle law (a key of `neck.laws`) and its range of motion;
`neck.upper_joint` names the upper neck section (occipital condyle) and `neck.lower_joint` the lower one (C7/T1
of the RID necks, the neck base of the Hybrid III neck). Without `neck.joints` the RID layout is used:

    T1/T2, C7/T1, C6/C7, C5/C6, C4/C5, C3/C4, C2/C3, C1/C2, Head/C1 (bodies T1, C7 ... C1, head)

with the Head/C1, C6/C7 (every other cervical joint, as in the study) and T1/T2 laws and the rom_* keys.

A positive joint rotation is flexion (the upper body turns nose-down relative to the lower one), negative is
extension. Past the range of motion a stiff stop takes over.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .curves import Curve
from .errors import ConfigError
from .laws import Bank, two_sided

JOINTS = ["t1_t2", "c7_t1", "c6_c7", "c5_c6", "c4_c5", "c3_c4", "c2_c3", "c1_c2", "head_c1"]
BODIES = ["T1", "C7", "C6", "C5", "C4", "C3", "C2", "C1"]  # the body above each joint but the last (head)


@dataclass(frozen=True)
class Joint:
    name: str
    body: str  # the body above the joint
    law: str  # key of neck.laws
    ext: float  # range of motion in extension, rad (positive)
    flex: float  # range of motion in flexion, rad (positive)


def law_of(joint: str) -> str:
    return joint if joint in ("head_c1", "t1_t2") else "c6_c7"


def rom(cfg, joint: str):
    """(extension, flexion) range of motion of a RID-layout joint, rad (both positive)."""
    if joint == "t1_t2":
        r = math.radians(cfg.rom_t1_t2_deg)
        return r, r
    return math.radians(cfg.rom_extension_deg), math.radians(cfg.rom_flexion_deg)


def layout(cfg) -> list[Joint]:
    """The neck's joints from the torso up."""
    js = cfg.get("joints", None) if hasattr(cfg, "get") else getattr(cfg, "joints", None)
    if js is None:
        return [Joint(j, b, law_of(j), *rom(cfg, j)) for j, b in zip(JOINTS, BODIES + ["head"])]
    return [Joint(j.name, j.body, j.law, math.radians(j.rom_extension_deg), math.radians(j.rom_flexion_deg))
            for j in js]


def roles(cfg) -> tuple[int, int]:
    """Positions (in the layout) of the upper (occipital condyle) and lower neck joints."""
    names = [j.name for j in layout(cfg)]
    return names.index(cfg.upper_joint), names.index(cfg.lower_joint)


def moment_curve(c) -> Curve:
    return _moment(c.angle_deg, c.moment_Nm)


def _moment(angle_deg, moment_Nm) -> Curve:
    return Curve.from_points(np.radians(list(angle_deg)), list(moment_Nm))


_LAWS: dict = {}  # joint_laws' results in this process, by the values they are built from (the newest 32)


def joint_laws(cfg):
    """Bank of the joint laws (restoring moment as a function of joint angle, in layout order) and the stops.
    Built once a process for each distinct neck (the cells of a sweep share theirs): arrays read-only, so that no
    scene changes another's."""
    joints = layout(cfg)
    used = dict.fromkeys(j.law for j in joints)
    k_stop = cfg.stop_stiffness
    laws = {name: tuple((tuple(cfg.laws[name][side].angle_deg), tuple(cfg.laws[name][side].moment_Nm))
                        for side in ("flexion", "extension")) for name in used}
    key = (tuple(joints), k_stop, tuple(laws.items()))
    out = _LAWS.get(key)
    if out is None:
        out = _joint_laws(joints, laws, k_stop)
        bank = out[0]
        for a in [out[1], out[2], *(v for v in vars(bank).values() if isinstance(v, np.ndarray)),
                  *(a for t in bank.tables for a in t)]:
            a.setflags(write=False)
        while len(_LAWS) >= 32:
            _LAWS.pop(next(iter(_LAWS)), None)
        _LAWS[key] = out
    return out


def _joint_laws(joints, laws, k_stop):
    tables, lo, hi = [], [], []
    for j in joints:
        (fa, fm), (ea, em) = laws[j.law]
        tables.append(two_sided(_moment(fa, fm), _moment(ea, em), k_stop_pos=k_stop, x_stop_pos=j.flex,
                                k_stop_neg=k_stop, x_stop_neg=j.ext))
        lo.append(-j.ext)
        hi.append(j.flex)
    return Bank(tables), np.array(lo), np.array(hi)


# ----------------------------------------------------------------------------- the checks across its keys
def stable_step(n) -> float:
    """Largest time step (s) for the stiffest mode of the neck: adjacent segments turning against each other on
    the stiffer of their stops and their steepest law (stiffness 4 k on the inertia m p^2 + I of one segment),
    explicit integration limit 2/omega, with a margin of 0.45 for the damping, the coupling to the rest of the
    chain and all joints striking their stops at once (measured on the RID3 neck, limit 8.0e-5 s here: stable
    through a 0.4 s run with the flexion rebound at 7.5e-5 s and 5e-5 s, unstable on the flexion stops after
    0.27 s at 1e-4 s; the calibrated biofidelic neck, limit 7.0e-5 s, runs at 5e-5 s)."""
    k = float(n.stop_stiffness)
    for law in n.laws.values():
        for side in ("extension", "flexion"):
            x, y = list(law[side].angle_deg), list(law[side].moment_Nm)
            slopes = [(y[i + 1] - y[i]) / math.radians(x[i + 1] - x[i]) for i in range(len(x) - 1)
                      if x[i + 1] > x[i]]
            k = max([k] + slopes)
    inertia = n.vertebra_mass * n.pitch ** 2 + n.vertebra_iyy
    w = math.sqrt(4.0 * k / inertia)
    c = 2.0 * (float(n.damping) + float(n.stop_damping))  # both joints of a segment damp it
    z = c / (2.0 * math.sqrt(4.0 * k * inertia))  # the damping ratio of that mode: explicit damping limits too
    return 0.45 * 2.0 / w * (math.sqrt(1.0 + z * z) - z)


def check_config(n, dt: float) -> None:
    """What the neck's keys must satisfy together (each value's own range: models.schema's table): a layout of
    known laws and unique bodies ending at the head, its two load-cell sections in it, lower below upper, and a
    chain the step `dt` (solver.dt) integrates stably."""
    dt_max = stable_step(n)
    if dt > dt_max:
        raise ConfigError(f"solver.dt = {dt:g}: above the stability limit of the {n.name} neck's stiffest law "
                          f"or stop on its {n.vertebra_mass:g} kg segments; accepted range (0, {dt_max:.3g}] s")
    if n.joints is None:
        for name in ("head_c1", "c6_c7", "t1_t2"):
            if name not in n.laws:
                raise ConfigError(f"neck.laws.{name}: missing (needs head_c1, c6_c7, t1_t2)")
        names = list(JOINTS)
    else:
        if len(n.joints) < 1:
            raise ConfigError("neck.joints: needs at least one joint")
        names = [j.name for j in n.joints]
        if len(set(names)) != len(names):
            raise ConfigError(f"neck.joints: joint names must be unique, got {names}")
        bodies = [j.body for j in n.joints]
        if bodies[-1] != "head" or "head" in bodies[:-1] or len(set(bodies)) != len(bodies):
            raise ConfigError(f"neck.joints: bodies must be unique and only the last one 'head', got {bodies}")
        for j in n.joints:
            if j.law not in n.laws:
                raise ConfigError(f"neck.joints.{j.name}.law = {j.law}: not in neck.laws ({', '.join(n.laws)})")
    if n.upper_joint not in names or n.lower_joint not in names:
        raise ConfigError(f"neck.upper_joint = {n.upper_joint}, neck.lower_joint = {n.lower_joint}: "
                          f"must be joints of the neck ({', '.join(names)})")
    if names.index(n.lower_joint) >= names.index(n.upper_joint) and len(names) > 1:
        raise ConfigError("neck.lower_joint: must lie below neck.upper_joint")
