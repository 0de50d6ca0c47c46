"""The channel catalogue: every output channel of a sled run, with every fact about it in one entry.

A `Channel` holds the column's name, its SI unit (the unit of channels.csv), its sign convention (channels.json),
its ISO-MME 1.6 code, name and sign text where the channel is written to an ISO-MME data set (models/isomme.py;
the ISO unit follows from the SI unit, `ISO_UNIT`), and its filter class where SAE J211 filters it
(models/filters.py adds `<name>_cfc<N>` at the class's CFC). `CHANNELS` (name -> (unit, convention)), the
ISO-MME table, the filter classes and channels.json are derived from `CATALOGUE`: a new channel is one entry; the
seat parts' contact forces and deflections are generated from their table (models/seat_parts.py).

Loads are SAE J211: load on the part above the section by the part below, in that part's local axes (x forward,
y right, z down): Fx+ pushes the head forward (rear-impact shear), Fz+ tension, My+ flexion, My- extension.
Angles about SAE +y (right): positive is a rearward (nose-up) rotation.
"""
from __future__ import annotations

from typing import NamedTuple

from . import seat_parts


class Channel(NamedTuple):
    name: str
    unit: str  # SI, the unit of the run's table
    convention: str  # sign convention (channels.json)
    iso: tuple[str, str, str] | None = None  # ISO-MME (code of the raw channel, channel name, sign text)
    cfc: str | None = None  # filter class (a key of FILTER_CLASSES)


# filter class -> its CFC as recommended by SAE J211-1 (its appendix table of recommended classes, as reproduced
# in vendor documentation such as dadisp.com/cfc1.htm "SAE J211, ISO 6487 Filter Classes and Application"):
# sled accelerations CFC 60, head accelerations 1000, neck forces 1000, neck moments 600, thoracic spine
# accelerations 180. The order is the order in which a run adds the filtered columns.
FILTER_CLASSES = {"head_acceleration": 1000, "t1_acceleration": 180, "neck_force": 1000, "neck_moment": 600,
                  "sled_acceleration": 60}

# SI unit of the table -> the default unit of its physical dimension in ISO-MME RED B, in its spelling
ISO_UNIT = {"m/s^2": "m/(s*s)", "m/s": "m/s", "m": "m", "deg": "rad", "N": "N", "N m": "Nm", "J": "J"}

def _seat_forces() -> list:
    """The contact force of each seat part (models/seat_parts.py), in the catalogue's order of the parts."""
    return [Channel(f"f_{p.contact}", "N", "normal contact force, >= 0" + _only(p), iso=(*p.force_iso, ">= 0"))
            for p in seat_parts.listed()]


def _seat_deflections() -> list:
    """The deflection of each sprung seat part along its slide (models/seat_parts.py)."""
    return [Channel(f"{p.name}_defl", "m", p.deflection[0], iso=tuple(p.deflection[1:]))
            for p in seat_parts.listed() if p.deflection is not None]


def _only(p) -> str:
    """The note of a part that only some seatback models have."""
    return "" if set(p.models) == set(seat_parts.ALL) else f" ({' and '.join(p.models)} seatback)"


CATALOGUE = (
    Channel("t", "s", "time from pulse start"),
    Channel("sled_ax", "m/s^2", "sled acceleration, forward positive",
        iso=("10SLED000000ACX0", "Sled acceleration X", "forward positive"),
        cfc="sled_acceleration"),
    Channel("sled_dv", "m/s", "sled velocity change so far, forward positive",
        iso=("10SLED000000VAX0", "Sled velocity change X, integrated from acceleration", "forward positive")),
    Channel("head_ax", "m/s^2", "head CG absolute acceleration, head frame, SAE J211 x forward",
        iso=("11HEAD0000H3ACX0", "Head CG acceleration X", "head frame, SAE J211 x forward"),
        cfc="head_acceleration"),
    Channel("head_az", "m/s^2", "head CG absolute acceleration, head frame, SAE J211 z down",
        iso=("11HEAD0000H3ACZ0", "Head CG acceleration Z", "head frame, SAE J211 z down"),
        cfc="head_acceleration"),
    Channel("t1_ax", "m/s^2", "T1 CG absolute acceleration, T1 frame, SAE J211 x forward",
        iso=("11THSP0100H3ACX0", "T1 acceleration X", "T1 frame, SAE J211 x forward"),
        cfc="t1_acceleration"),
    Channel("t1_az", "m/s^2", "T1 CG absolute acceleration, T1 frame, SAE J211 z down",
        iso=("11THSP0100H3ACZ0", "T1 acceleration Z", "T1 frame, SAE J211 z down"),
        cfc="t1_acceleration"),
    Channel("head_x", "m", "head CG position in the sled frame, x forward",
        iso=("11HEAD0000H3DSX0", "Head CG position X in the sled frame", "sled frame, x forward")),
    Channel("head_z", "m", "head CG position in the sled frame, z up",
        iso=("11HEAD0000H3DS30", "Head CG position Z in the sled frame",
             "sled frame, z UP (direction 3: opposite to SAE J211)")),
    Channel("t1_x", "m", "T1 CG position in the sled frame, x forward",
        iso=("11THSP0100H3DSX0", "T1 position X in the sled frame", "sled frame, x forward")),
    Channel("t1_z", "m", "T1 CG position in the sled frame, z up",
        iso=("11THSP0100H3DS30", "T1 position Z in the sled frame",
             "sled frame, z UP (direction 3: opposite to SAE J211)")),
    Channel("head_angle", "deg", "head rotation from settled, SAE +y: rearward positive",
        iso=("11HEAD0000H3ANY0", "Head rotation Y from settled", "SAE J211 +y (right): rearward (nose-up) positive")),
    Channel("t1_angle", "deg", "T1 rotation from settled, SAE +y: rearward positive",
        iso=("11THSP0100H3ANY0", "T1 rotation Y from settled", "SAE J211 +y (right): rearward positive")),
    Channel("torso_angle", "deg", "upper torso rotation from settled, SAE +y: rearward positive",
        iso=("11CHST0000H3ANY0", "Upper torso rotation Y from settled", "SAE J211 +y (right): rearward positive")),
    Channel("head_torso_angle", "deg", "head relative to upper torso from settled, extension positive",
        iso=("11NECK0000H3ANY0", "Head relative to upper torso, rotation Y", "extension (head rearward) positive")),
    Channel("oc_fx", "N", "occipital condyle shear, SAE J211 head frame, + pushes the head forward",
        iso=("11NECKUP00H3FOX0", "Upper neck (occipital condyle) force X",
             "SAE J211 head frame, on the head by the neck: + pushes the head forward"),
        cfc="neck_force"),
    Channel("oc_fz", "N", "occipital condyle axial force, SAE J211 head frame, + tension",
        iso=("11NECKUP00H3FOZ0", "Upper neck (occipital condyle) force Z", "SAE J211: + tension"),
        cfc="neck_force"),
    Channel("oc_my", "N m", "occipital condyle moment, SAE J211, + flexion, - extension",
        iso=("11NECKUP00H3MOY0", "Upper neck (occipital condyle) moment Y", "SAE J211: + flexion, - extension"),
        cfc="neck_moment"),
    Channel("c7t1_fx", "N", "C7/T1 shear, SAE J211 T1 frame, + pushes the neck forward",
        iso=("11NECKLO00H3FOX0", "Lower neck (C7/T1) force X",
             "SAE J211 T1 frame, on the neck by T1: + pushes the neck forward"),
        cfc="neck_force"),
    Channel("c7t1_fz", "N", "C7/T1 axial force, SAE J211 T1 frame, + tension",
        iso=("11NECKLO00H3FOZ0", "Lower neck (C7/T1) force Z", "SAE J211: + tension"),
        cfc="neck_force"),
    Channel("c7t1_my", "N m", "C7/T1 moment, SAE J211, + flexion, - extension",
        iso=("11NECKLO00H3MOY0", "Lower neck (C7/T1) moment Y", "SAE J211: + flexion, - extension"),
        cfc="neck_moment"),
    Channel("f_head_headrest", "N", "normal contact force, >= 0",
        iso=("11HERE000000FO00", "Head to head restraint normal contact force", ">= 0")),
    *_seat_forces(),
    *_seat_deflections(),
    Channel("headrest_defl", "m", "headrest support deflection, positive rearward (production headrest only)",
        iso=("11HERE000000DS00", "Head restraint support deflection", "rearward positive")),
    Channel("headrest_x", "m", "headrest face reference point (level with the settled head's rearmost point) in the "
                               "sled frame, x forward",
        iso=("11HERE000100DSX0", "Head restraint face point, sled frame", "x forward")),
    Channel("headrest_z", "m", "headrest face reference point in the sled frame, z up",
        iso=("11HERE000100DSZ0", "Head restraint face point, sled frame", "z up (opposite to SAE J211)")),
    Channel("recliner_rot", "deg", "seatback rotation from settled, rearward positive",
        iso=("11SBAD000000ANY0", "Recliner (seat back) rotation from settled", "rearward positive")),
    Channel("recliner_plastic", "deg", "recliner plastic set from settled, rearward positive",
        iso=("11SBAD000100ANY0", "Recliner plastic set from settled", "rearward positive")),
    Channel("recliner_elastic", "deg", "recliner elastic rotation from settled, rearward positive",
        iso=("11SBAD000200ANY0", "Recliner elastic rotation from settled", "rearward positive")),
    Channel("recliner_moment", "N m", "recliner elastic-plastic moment resisting rearward rotation, positive (its "
                                      "damping excluded)",
        iso=("11SBAD000000MO20", "Recliner elastic-plastic moment",
             "resisting rearward rotation positive (direction 2: opposite to SAE J211 +y); "
             "damping excluded")),
    Channel("recliner_moment_thorax", "N m", "moment about the recliner pivot of the thorax on the upper seatback "
                                             "(plane and cross member), rearward positive",
        iso=("11SBAD000300MO20", "Recliner moment share of the thorax on the upper seat back",
             "rearward positive (direction 2: opposite to SAE J211 +y)")),
    Channel("recliner_moment_pelvis", "N m", "moment about the recliner pivot of the pelvis on the lower seatback "
                                             "(plane and beam), rearward positive",
        iso=("11SBAD000400MO20", "Recliner moment share of the pelvis on the lower seat back",
             "rearward positive (direction 2: opposite to SAE J211 +y)")),
    Channel("recliner_moment_head", "N m", "moment about the recliner pivot of the head on the headrest while it "
                                           "rides on the seatback (0 for a sled-fixed one), rearward positive",
        iso=("11SBAD000500MO20", "Recliner moment share of the head on the head restraint",
             "rearward positive (direction 2: opposite to SAE J211 +y)")),
    Channel("recliner_moment_seatback", "N m", "the rest of recliner_moment: the seatback's own inertia and weight "
                                               "(with the parts it carries) and its slides' damping, rearward "
                                               "positive",
        iso=("11SBAD000600MO20", "Recliner moment share of the seat back's own inertia and weight",
             "rearward positive (direction 2: opposite to SAE J211 +y)")),
    Channel("energy_kinetic", "J", "kinetic energy of occupant and seat parts (sled frame), updated every 1 ms",
        iso=("102EKI000000EN00", "Kinetic energy of the model (sled frame)", "none")),
    Channel("energy_gravity", "J", "gravity potential from the pulse start, updated every 1 ms",
        iso=("102EGR000000EN00", "Gravity potential from the pulse start", "none")),
    Channel("energy_elastic", "J", "elastic energy of springs, stops, recliner, contacts from the pulse start, every "
                                   "1 ms",
        iso=("102EEL000000EN00", "Elastic energy from the pulse start", "none")),
    Channel("work_pulse", "J", "work of the inertial field -m a(t) from the pulse start",
        iso=("102EPU000000EN00", "Work of the sled pulse inertial field", "none")),
    Channel("energy_dissipated", "J", "dissipated by damping, friction, recliner plasticity: -W_controllers - "
                                      "dE_elastic, >= 0",
        iso=("102EDI000000EN00", "Energy dissipated by damping, friction, plasticity", ">= 0")),
    Channel("energy_balance", "J", "integration error: dE_kinetic + dE_gravity - W_pulse - W_controllers, about 0",
        iso=("102EBL000000EN00", "Energy balance error of the integration",
             "about 0; growth is a numerical instability")),
    Channel("occ_vx", "m/s", "occupant mass-weighted mean x velocity relative to the sled, forward positive",
        iso=("11OCCU0000H3VEX0", "Occupant mass-weighted mean velocity X relative to the sled", "forward positive")),
    Channel("seat_fx", "N", "sum of the x contact forces of seat, headrest, cushion and floor on the occupant",
        iso=("11SEAT000000FOX0", "Seat, headrest, cushion and floor contact force X on the occupant",
             "forward positive")),
)

CHANNELS = {c.name: (c.unit, c.convention) for c in CATALOGUE}
BY_NAME = {c.name: c for c in CATALOGUE}
assert len(BY_NAME) == len(CATALOGUE), "channel names must be unique"
assert all(c.cfc is None or c.cfc in FILTER_CLASSES for c in CATALOGUE)
assert all(c.iso is None or c.unit in ISO_UNIT for c in CATALOGUE)


def classes(catalogue=CATALOGUE) -> dict:
    """filter class -> its channels, in catalogue order (models.filters.CLASSES)."""
    return {k: tuple(c.name for c in catalogue if c.cfc == k) for k in FILTER_CLASSES}


CLASSES = classes()


def units(columns) -> dict:
    """channels.json of a table's columns: unit and sign convention of every catalogue channel, then of each
    filtered column `<channel>_cfc<N>` among `columns`."""
    out = {k: {"unit": u, "convention": c} for k, (u, c) in CHANNELS.items()}
    for col in columns:
        base, _, n = col.rpartition("_cfc")
        if base in CHANNELS and n.isdigit():
            out[col] = {"unit": CHANNELS[base][0], "convention": CHANNELS[base][1] + f"; SAE J211 CFC {n}"}
    return out
