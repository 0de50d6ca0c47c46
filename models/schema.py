"""Structured configs (registered in Hydra's ConfigStore), the rules of their keys as a table, and the physical
validation of a composed config.

The dataclasses give every key its type (OmegaConf rejects a string where a float belongs, a name that is no
option of an Enum); RULES gives every numeric key and option what it accepts (models/constraints.py), checked by
one loop (`check_node`); `validate` runs it, then what keys must satisfy together, beside the physics each check
guards (models.occupant, .neck, .seatback, .pulse `check_config`). Each refusal is one line naming the key and
what is accepted, before any simulation runs.
"""
from __future__ import annotations

import re
import typing
from dataclasses import dataclass, field, fields, is_dataclass
from functools import lru_cache
from typing import Dict, List, Optional

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, ListConfig

from . import neck, occupant, pulse, seatback
from .constraints import GroupOption, Interval, OneOf, RisingCurve, WholeNumber, non_negative, positive
from .errors import ConfigError
from .filters import CFC_CLASSES
from .headrest import Mode as HeadrestMode
from .pulse import BOUND_TABLE, Ramp
from .pulse import Kind as PulseKind
from .seatback import Model as SeatbackModel
from .units import G


# ----------------------------------------------------------------------------- building blocks
@dataclass
class LoadCurve:
    deflection_m: List[float] = MISSING
    load_N: List[float] = MISSING
    scale: float = 1.0  # the loads times this (a curve's shape kept, its level varied: identification, studies)


@dataclass
class MomentCurve:
    angle_deg: List[float] = MISSING
    moment_Nm: List[float] = MISSING


@dataclass
class JointCfg:
    stiffness: float = MISSING  # N m/rad about the reference posture
    damping: float = MISSING  # N m s/rad


@dataclass
class ContactCfg:
    law: Optional[LoadCurve] = None  # load-penetration law (the headrest builds its own from foam + support)
    damping: float = MISSING  # N s/m, faded in over `ramp`
    ramp: float = 0.005  # m
    mu: float = MISSING  # Coulomb friction coefficient
    k_t: float = 2.0e4  # tangential (stick) stiffness, N/m
    c_t: float = 100.0  # tangential damping, N s/m
    delta_max: float = 0.15  # penetration (m) taken as a body passing through the surface
    loss: float = 0.0  # energy-loss ratio of the law on unloading (foam: models/laws.py Hysteresis); 0: elastic


# ----------------------------------------------------------------------------- groups
@dataclass
class HeadBackCfg:  # the back of the head's sagittal outline (models/occupant.head_profile)
    centre: List[float] = MISSING  # ellipse centre from the head CG, head frame (x forward, z up), m
    semi_axes: List[float] = MISSING  # half length (x) and half height (z), m
    arc_deg: List[float] = MISSING  # polar angles of the sampled rear arc, 0 at the rearmost point, up positive
    points: int = MISSING  # contact points along the arc
    radius: float = MISSING  # m, each point a small circle touching the outline from inside


@dataclass
class OccupantCfg:
    name: str = MISSING
    mass: Dict[str, float] = MISSING  # per segment (both sides together for limbs), kg
    iyy: Dict[str, float] = MISSING  # pitch inertia about the segment's centre of mass, kg m^2
    com: Dict[str, List[float]] = MISSING  # centre of mass in the segment frame (x fwd, z up), m
    length: Dict[str, float] = MISSING  # m
    posture_deg: Dict[str, float] = MISSING
    head_cg_from_oc: List[float] = MISSING
    head_back: HeadBackCfg = MISSING
    back_offset: float = MISSING  # torso back surface behind the torso line, m
    circles: Dict[str, List[float]] = MISSING  # name -> [s, n, radius]; back circles (thorax*, pelvis*): [s, radius]
    joints: Dict[str, JointCfg] = MISSING


@dataclass
class NeckLaw:
    extension: MomentCurve = MISSING
    flexion: MomentCurve = MISSING


@dataclass
class NeckJointCfg:
    name: str = MISSING  # joint name, from the torso up
    body: str = MISSING  # the body above the joint ("head" for the last joint)
    law: str = MISSING  # key into neck.laws
    rom_extension_deg: float = MISSING
    rom_flexion_deg: float = MISSING


@dataclass
class NeckCfg:
    name: str = MISSING
    label: str = ""  # the reader's name of the variant (the report's); not part of the physics (nor the cache key)
    vertebra_mass: float = MISSING  # kg
    vertebra_iyy: float = MISSING  # kg m^2
    pitch: float = MISSING  # joint spacing, m
    incline_deg: float = MISSING  # neck column behind the vertical at the reference posture
    rom_extension_deg: float = MISSING
    rom_flexion_deg: float = MISSING
    rom_t1_t2_deg: float = MISSING
    laws: Dict[str, NeckLaw] = MISSING  # head_c1, c6_c7 (all other C joints), t1_t2
    stop_stiffness: float = MISSING  # N m/rad beyond the range of motion
    damping: float = MISSING  # N m s/rad
    stop_damping: float = MISSING  # N m s/rad added beyond the range
    # joint layout (models/neck.py): None -> the RID layout (T1/T2 ... Head/C1) with the rom_* keys above
    joints: Optional[List[NeckJointCfg]] = None
    upper_joint: str = "head_c1"  # the upper neck section (occipital condyle)
    lower_joint: str = "c7_t1"  # the lower neck section (C7/T1; the neck base of the Hybrid III neck)
    torso_added_mass: Optional[float] = None  # kg added to the upper torso (RID: the T2 vertebra); None -> vertebra_mass
    provenance: str = ""  # one line: where the variant's numbers come from


@dataclass
class PlaneCfg:
    s0: float = MISSING  # extent along the seatback from the H-point level, m
    s1: float = MISSING
    foam: LoadCurve = MISSING
    frame_depth: float = MISSING  # m of foam the occupant presses before the frame (cross member, beam) takes load
    travel: float = MISSING  # plane travel before it bottoms on the structure, m
    foam_loss: float = MISSING  # energy-loss ratio of the foam on unloading (0 elastic ... < 1)
    frame_unloading: float = MISSING  # frame unloading slope / its steepest loading slope (>= 1; a steel set; 0 elastic)
    contact: ContactCfg = MISSING


@dataclass
class BeamCfg:
    s0: float = MISSING  # extent along the seatback from the H-point level, m
    s1: float = MISSING
    mass: float = MISSING  # kg
    damping: float = MISSING  # N s/m
    travel: float = MISSING  # m before it bottoms on the seatback structure
    contact: ContactCfg = MISSING


@dataclass
class SurfaceCfg:
    angle_deg: float = MISSING  # surface angle above the horizontal, rising forward
    x0: float = MISSING  # extent in x from the H-point, m
    x1: float = MISSING
    contact: ContactCfg = MISSING


@dataclass
class SeatbackCfg:
    model: SeatbackModel = MISSING  # global | advanced
    label: str = ""  # the reader's name of the model (the report's); not part of the physics (nor the cache key)
    angle_deg: float = MISSING  # seatback surface behind the vertical
    pivot: List[float] = MISSING  # recliner pivot from the H-point (x, z), m
    mass: float = MISSING
    com_along: float = MISSING  # centre of mass along the seatback from the pivot, m
    iyy: float = MISSING
    plane_mass: float = MISSING
    plane_damping: float = MISSING  # N s/m
    bottoming_stiffness: float = MISSING  # N/m beyond the plane travel
    recliner_stiffness: float = MISSING  # elastic stiffness before yield, N m/rad
    recliner_damping: float = MISSING  # N m s/rad
    upper: PlaneCfg = MISSING
    lower: PlaneCfg = MISSING
    beams: Optional[Dict[str, BeamCfg]] = None  # advanced model: upper (cross member) and lower (beam)
    cushion: SurfaceCfg = MISSING
    floor: SurfaceCfg = MISSING
    gap: float = 0.001  # initial clearance of the occupant to every surface, m
    k_upper_springs: int = 1  # springs the stated K-upper stiffness belongs to: 1 the part's, n each of n springs


@dataclass
class HeadrestCfg:
    mode: HeadrestMode = MISSING  # production | locked (for translation, on the seatback) | rigid (to the sled)
    face_angle_deg: float = MISSING  # face behind the vertical
    half_height: float = MISSING  # m, about the head contact centre
    mount_height: float = MISSING  # m along the seatback from the recliner pivot to the headrest posts
    mass: float = MISSING  # kg, headrest (foam, shell, posts)
    foam: LoadCurve = MISSING  # the head contact's load-penetration law
    support_stiffness: float = MISSING  # N/m, steel support: the headrest slide's spring
    support_damping: float = MISSING  # N s/m
    contact: ContactCfg = MISSING


@dataclass
class PulseCfg:
    @dataclass
    class Table:  # a corridor bound: acceleration (g, forward +) against time from pulse start (s)
        time_s: List[float] = MISSING
        accel_g: List[float] = MISSING

    @dataclass
    class Corridor:  # the acceptance corridor of a standard sled pulse (models.pulse.corridor_check)
        delta_v_kmh: List[float] = MISSING  # [min, max] of the pulse's velocity change
        upper: Optional[PulseCfg.Table] = None  # upper acceleration bound over its time span
        lower: Optional[PulseCfg.Table] = None  # lower acceleration bound over its time span

    kind: PulseKind = MISSING  # half_sine | csv | trapezoid
    delta_v_kmh: float = 15.0
    duration: float = 0.1  # s
    path: str = ""
    scale: float = 1.0
    peak_g: Optional[float] = None  # trapezoid: plateau acceleration, g (9.81 m/s^2)
    rise: Optional[float] = None  # trapezoid: rise time, s; None: symmetric (fall = rise)
    ramp: Ramp = Ramp.cosine  # trapezoid edges: cosine (smooth) | linear
    severity: str = ""  # standard pulses: low | medium | high (selects the rating limits)
    verified: bool = True  # false: shape and corridor are placeholders, not the protocol's (every run warns)
    corridor: Optional[PulseCfg.Corridor] = None


@dataclass
class KJoint:
    level: str = MISSING
    yield_moment: float = MISSING  # N m


@dataclass
class Dx:
    level: str = MISSING
    distance: float = MISSING  # m, horizontal, back of the head to the headrest face


@dataclass
class KLower:
    level: str = MISSING
    curve: LoadCurve = MISSING


@dataclass
class KUpper:
    level: str = MISSING
    stiffness: float = MISSING  # N/m


@dataclass
class DesignCfg:
    k_joint: KJoint = MISSING
    d_x: Dx = MISSING
    k_lower: KLower = MISSING
    k_upper: KUpper = MISSING


@dataclass
class SolverCfg:
    dt: float = 5.0e-5
    duration: float = 0.25  # simulated time after the pulse starts, s
    settle_time: float = 0.8  # s under gravity alone before the pulse
    settle_dt: float = 2.5e-4  # s, time step while settling (the rest state it reaches does not depend on it)
    sample_rate: float = 10000.0  # Hz
    gravity: float = G  # m/s^2 (models/units.py)
    settle_damping: float = 10.0  # 1/s, mass-proportional drag while settling only (dynamic relaxation)
    settle_speed: float = 0.01  # m/s: fastest body point allowed at the end of settling
    energy_tolerance: float = 0.05  # fraction of the pulse work (plus 1 J) the energy may gain


@dataclass
class CacheCfg:
    enabled: bool = True
    dir: str = "outputs/cache"


@dataclass
class OutputCfg:
    figures: bool = True  # summary.png and kinematics.png
    channels: bool = True  # channels.csv and channels.json
    isomme: bool = True  # isomme/: the channels as an ISO-MME 1.6 data set


@dataclass
class FiltersCfg:  # SAE J211 / ISO 6487 CFC of each channel class (models/channels.py FILTER_CLASSES)
    head_acceleration: int = MISSING
    t1_acceleration: int = MISSING
    neck_force: int = MISSING
    neck_moment: int = MISSING
    sled_acceleration: int = MISSING


@dataclass
class Config:
    occupant: OccupantCfg = MISSING
    neck: NeckCfg = MISSING
    seatback: SeatbackCfg = MISSING
    headrest: HeadrestCfg = MISSING
    pulse: PulseCfg = MISSING
    design: DesignCfg = field(default_factory=DesignCfg)
    solver: SolverCfg = field(default_factory=SolverCfg)
    cache: CacheCfg = field(default_factory=CacheCfg)
    output: OutputCfg = field(default_factory=OutputCfg)
    filters: FiltersCfg = field(default_factory=FiltersCfg)


def register():
    cs = ConfigStore.instance()
    cs.store(name="base_config", node=Config)


register()


# ----------------------------------------------------------------------------- the rules of each key
# Every numeric key has its rule here (tests/test_schema_rules.py holds the table to that), so NaN, the
# infinities and absurd magnitudes are refused before any run. A rule of a list or a table (Dict) holds for
# each of its values; a RisingCurve takes the pair of lists it names. The bounds are physical limits, not the
# values of a study: past them the number cannot describe a seated occupant, a car seat or a sled test. What
# several keys must satisfy together is checked beside the physics it guards (`check_config` of models.neck,
# .occupant, .seatback, .pulse) and, for the solver and the filters, here (`_solver_and_filters`).
M_SEAT = Interval(-1.5, 1.5, unit="m", note="a car seat spans about a metre from the H-point")
RULES: dict = {
    LoadCurve: {("deflection_m", "load_N"): RisingCurve(
                    ("deflection_m", "load_N"),
                    non_negative(0.5, "m", "no seat or headrest part is compressed half a metre"),
                    non_negative(1.0e6, "N", "1 MN, a hundred times an occupant's peak contact load")),
                "scale": Interval(0.05, 20.0)},
    MomentCurve: {("angle_deg", "moment_Nm"): RisingCurve(
                      ("angle_deg", "moment_Nm"), non_negative(90.0, "deg", "no neck joint turns past a right angle"),
                      non_negative(1.0e4, "N m", "ten times the stiffest dummy neck's moment at its stops"))},
    JointCfg: {"stiffness": positive(1.0e6, "N m/rad", "a joint a thousand times the lumbar column's is rigid"),
               "damping": non_negative(1.0e4, "N m s/rad")},
    ContactCfg: {"damping": non_negative(1.0e6, "N s/m", "a hundred times a head contact's critical damping"),
                 "ramp": positive(0.1, "m", "the damping fades in over a fraction of a body's size"),
                 "mu": non_negative(2.0), "loss": non_negative(0.95, note="a foam gives back some energy"),
                 "k_t": positive(1.0e8, "N/m"), "c_t": positive(1.0e6, "N s/m"),
                 "delta_max": positive(0.5, "m", "a penetration past half a metre is through any body")},
    HeadBackCfg: {"centre": Interval(-0.2, 0.2, unit="m", note="within the head, some 0.2 m long"),
                  "semi_axes": Interval(0.03, 0.2, unit="m"), "arc_deg": Interval(-90.0, 90.0, unit="deg"),
                  "points": WholeNumber(2, 40), "radius": positive(0.02, "m")},
    OccupantCfg: {"mass": positive(200.0, "kg", "twice the heaviest dummy, per segment"),
                  "iyy": positive(50.0, "kg m^2", "thirty times a torso's"),
                  "com": Interval(-1.0, 1.0, unit="m", note="within its segment, none a metre long"),
                  "length": positive(1.5, "m", "no segment of a seated adult is longer"),
                  "posture_deg": Interval(-90.0, 90.0, unit="deg", note="beyond, the segment points the other way"),
                  "head_cg_from_oc": Interval(-0.2, 0.2, unit="m", note="within the head"),
                  "back_offset": positive(0.5, "m", "a torso is some 0.25 m deep"),
                  "circles": Interval(-1.0, 1.0, unit="m", note="on its segment")},
    NeckJointCfg: {"rom_extension_deg": positive(90.0, "deg"), "rom_flexion_deg": positive(90.0, "deg")},
    NeckCfg: {"vertebra_mass": positive(5.0, "kg", "a whole neck weighs some 1.5 kg"),
              "vertebra_iyy": positive(0.1, "kg m^2", "a head's is 0.02"),
              "pitch": positive(0.2, "m", "a few-pivot neck has long segments, no neck is longer"),
              "incline_deg": Interval(-90.0, 90.0, unit="deg", note="beyond, the column hangs below the torso"),
              "rom_extension_deg": positive(90.0, "deg"), "rom_flexion_deg": positive(90.0, "deg"),
              "rom_t1_t2_deg": positive(45.0, "deg"),
              "stop_stiffness": positive(1.0e6, "N m/rad", "solver.dt sets the stiffest stop a run integrates"),
              "damping": non_negative(100.0, "N m s/rad"), "stop_damping": non_negative(100.0, "N m s/rad"),
              "torso_added_mass": non_negative(5.0, "kg", "a vertebra or a neck bracket")},
    PlaneCfg: {"s0": M_SEAT, "s1": M_SEAT, "frame_depth": positive(0.3, "m", "seat foam is some 0.1 m thick"),
               "travel": positive(0.5, "m"), "foam_loss": non_negative(0.95),
               "frame_unloading": Interval(1.0, 100.0, also=(0.0,), note="or 0: an elastic frame")},
    BeamCfg: {"s0": M_SEAT, "s1": M_SEAT, "mass": positive(20.0, "kg", "a whole seatback weighs 8 to 14 kg"),
              "damping": non_negative(1.0e5, "N s/m"), "travel": positive(0.5, "m")},
    SurfaceCfg: {"angle_deg": Interval(-45.0, 45.0, unit="deg"), "x0": M_SEAT, "x1": M_SEAT},
    SeatbackCfg: {"model": GroupOption(SeatbackModel),
                  "angle_deg": Interval(-10.0, 60.0, unit="deg"),
                  "pivot": Interval(-0.5, 0.5, unit="m", note="the recliner sits near the H-point"),
                  "mass": positive(100.0, "kg", "a seatback weighs 8 to 14 kg"),
                  "com_along": positive(1.0, "m", "a seatback is about 0.8 m tall"),
                  "iyy": positive(20.0, "kg m^2", "ten times a seatback's"),
                  "plane_mass": positive(20.0, "kg"), "plane_damping": non_negative(1.0e5, "N s/m"),
                  "bottoming_stiffness": positive(1.0e9, "N/m"),
                  "recliner_stiffness": positive(1.0e7, "N m/rad", "a thousand times a recliner's"),
                  "recliner_damping": non_negative(1.0e4, "N m s/rad"),
                  "gap": Interval(-0.05, 0.05, unit="m",
                                  note="a negative gap is refused by the scene, with its depth"),
                  "k_upper_springs": WholeNumber(1, 16, "springs (1: the stated K-upper stiffness is the whole "
                                                        "part's)")},
    HeadrestCfg: {"mode": GroupOption(HeadrestMode), "face_angle_deg": Interval(-45.0, 45.0, unit="deg"),
                  "half_height": positive(0.3, "m", "headrests are 0.1 to 0.25 m tall"),
                  "mount_height": positive(1.5, "m"), "mass": positive(10.0, "kg", "a headrest weighs 1 to 2 kg"),
                  "support_stiffness": positive(1.0e8, "N/m"), "support_damping": non_negative(1.0e5, "N s/m")},
    PulseCfg.Table: {("time_s", "accel_g"): BOUND_TABLE},
    PulseCfg.Corridor: {"delta_v_kmh": positive(100.0, "km/h")},
    PulseCfg: {"kind": GroupOption(PulseKind), "ramp": GroupOption(Ramp),
               "severity": OneOf(("", "low", "medium", "high"), "the rating limits of a standard pulse"),
               "delta_v_kmh": positive(100.0, "km/h", "a rear impact of 100 km/h is no sled test"),
               "duration": positive(1.0, "s", "sled pulses last 0.03 to 0.3 s"), "scale": non_negative(5.0),
               "peak_g": positive(50.0, "g"), "rise": non_negative(1.0, "s")},
    KJoint: {"yield_moment": positive(1.0e5, "N m")},
    Dx: {"distance": positive(0.3, "m", "beyond, the head misses the headrest")},
    KUpper: {"stiffness": positive(1.0e7, "N/m")},
    SolverCfg: {"dt": positive(5.0e-4, "s"), "duration": positive(2.0, "s"), "settle_time": non_negative(5.0, "s"),
                "settle_dt": positive(5.0e-4, "s"),
                "sample_rate": Interval(1.0, 1.0e6, unit="Hz", note="at most 1/solver.dt"),
                "gravity": non_negative(20.0, "m/s^2"), "settle_damping": non_negative(1000.0, "1/s"),
                "settle_speed": positive(1000.0, "m/s", "larger only switches the check off"),
                "energy_tolerance": positive(100.0, note="a fraction of the pulse work")},
    FiltersCfg: {k: OneOf(CFC_CLASSES, "SAE J211 CFC") for k in ("head_acceleration", "t1_acceleration",
                                                                 "neck_force", "neck_moment", "sled_acceleration")},
}


# ----------------------------------------------------------------------------- validation: one loop
def _get(node, name):
    return node[name] if isinstance(node, (dict, DictConfig)) else getattr(node, name)


def _has(node, name) -> bool:
    return name in node if isinstance(node, (dict, DictConfig)) else hasattr(node, name)


@lru_cache(maxsize=None)
def _hints(cls) -> dict:
    return typing.get_type_hints(cls)


def _nested(tp):
    """(dataclass, how) of a field's type that holds configs: how is "one", "dict" or "list"; (None, None) else."""
    if typing.get_origin(tp) is typing.Union:  # Optional[X]
        tp = next(a for a in typing.get_args(tp) if a is not type(None))
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (dict, list) and is_dataclass(args[-1]):
        return args[-1], ("dict" if origin is dict else "list")
    return (tp, "one") if is_dataclass(tp) else (None, None)


def _check_values(key: str, value, rule) -> str | None:
    """The rule of one key on its value, or on each value of its list or table (None: an unset option)."""
    if value is None:
        return None
    if isinstance(value, (dict, DictConfig)):
        return next((m for k, v in value.items() if (m := _check_values(f"{key}.{k}", v, rule))), None)
    if isinstance(value, (list, tuple, ListConfig)):
        return next((m for i, v in enumerate(value) if (m := _check_values(f"{key}[{i}]", v, rule))), None)
    return rule.check(key, value)


def check_node(cls, node, key: str = "", rules: dict | None = None) -> str | None:
    """The first key of `node` (a config of dataclass `cls`, at `key`) and its nested configs whose value breaks
    its rule in `rules` (default RULES, the sled config's; a stage config's: pipeline/frame/configs.py): its
    one-line message, or None."""
    rules = RULES if rules is None else rules
    for names, rule in rules.get(cls, {}).items():
        if isinstance(names, tuple):
            msg = rule.check(key, tuple(_get(node, n) for n in names))
        else:
            msg = _check_values(f"{key}.{names}" if key else names, _get(node, names), rule)
        if msg:
            return msg
    for f in fields(cls):
        sub, how = _nested(_hints(cls)[f.name])
        if sub is None or not _has(node, f.name) or _get(node, f.name) is None:
            continue
        value, at = _get(node, f.name), f"{key}.{f.name}" if key else f.name
        items = (value.items() if how == "dict" else
                 ((f"[{i}]", v) for i, v in enumerate(value)) if how == "list" else [("", value)])
        for k, v in items:
            child = at + (f".{k}" if how == "dict" else k)
            if (msg := check_node(sub, v, child, rules)):
                return msg
    return None


def unruled(cls=Config, key: str = "", rules: dict | None = None) -> list[str]:
    """The numeric keys (a number, or a list or table of numbers) that have no rule in `rules` (default RULES):
    none."""
    rules = RULES if rules is None else rules
    ruled = {n for names in rules.get(cls, {}) for n in ((names,) if isinstance(names, str) else names)}
    out = []
    for f in fields(cls):
        tp, at = _hints(cls)[f.name], f"{key}.{f.name}" if key else f.name
        sub, _ = _nested(tp)
        if sub is not None:
            out += unruled(sub, at, rules)
        elif f.name not in ruled and re.search(r"\b(float|int)\b", str(tp)):
            out.append(at)
    return out


MIN_SAMPLES = 16  # the criteria's CFC filters need 16 samples (models.filters), the rebound velocity two


def check_run_length(s) -> None:
    """A run must record enough output samples after the pulse starts for the criteria (models.scene samples
    every round(1 / (sample_rate dt)) steps of round(duration / dt))."""
    every = max(1, int(round(1.0 / (s.sample_rate * s.dt))))
    n = int(round(s.duration / s.dt)) // every
    if n < MIN_SAMPLES:
        need = MIN_SAMPLES * every * s.dt
        raise ConfigError(f"solver.duration = {s.duration:g}: the run would record {n} samples after the pulse starts "
                          f"(one every {every * s.dt:g} s at solver.dt = {s.dt:g}); the criteria need "
                          f"{MIN_SAMPLES}: accepted: solver.duration >= {need:.3g} s")


def _solver_and_filters(cfg) -> None:
    """The solver's keys together (a sample at most every step, enough samples for the criteria) and each
    channel filter's class below the output's Nyquist frequency."""
    s = cfg.solver
    msg = Interval(1.0, 1.0 / s.dt, unit="Hz", note="at most 1/solver.dt").check("solver.sample_rate", s.sample_rate)
    if msg:
        raise ConfigError(msg)
    check_run_length(s)
    for k, n in cfg.filters.items():
        if 2.0775 * n >= 0.5 * s.sample_rate:
            raise ConfigError(f"filters.{k} = {n}: needs solver.sample_rate > {4.155 * n:g} Hz (is {s.sample_rate:g})")


def validate(cfg) -> None:
    """Raise ConfigError on the first non-physical value of a composed config (OmegaConf or dataclass): each
    key's rule (RULES), then what keys must satisfy together, beside the physics each check guards."""
    msg = check_node(Config, cfg)
    if msg:
        raise ConfigError(msg)
    _solver_and_filters(cfg)
    occupant.check_config(cfg.occupant)
    neck.check_config(cfg.neck, float(cfg.solver.dt))
    seatback.check_config(cfg.seatback, cfg.headrest)
    pulse.check_config(cfg.pulse)
