"""The seat's parts as a table: one row a part, read by the seat builder (models/seatback.py `build` and
`check_config`), the channel catalogue (models/channels.py: each part's contact force and, for a sprung part, its
deflection) and the indicators' units (models/indicators.py: the peak deflection of each sprung part).

A row names the part (its slide, for a sprung part, and the stem of its deflection channel), its kind (how it is
built, models/seatback.py KINDS: a `plane` on a slide perpendicular to the seatback, its law the foam and, in the
global model, the frame behind it; a `beam` on its own slide `frame_depth` behind the face of the plane it backs,
its law the frame; a sled-fixed `surface`), where its keys sit under `seatback` (the dataclass field that holds
them, models/schema.py), the occupant's contact circles it meets (name prefixes, models/occupant.py), its contact
interface (the force channel `f_<contact>`), the design factor whose frame stiffness it carries (`upper`: K-upper,
`lower`: K-lower), the seatback models that have it, and the ISO-MME facts of its channels.

Adding a seat part is its YAML (conf/seatback), its dataclass field (models/schema.py SeatbackCfg) and one row
here (tests/test_extending.py runs that on a copy of the tree). The table's order is the build order (links,
slides, contact pairs, hence the columns of a run's table); the catalogue lists the parts' channels by kind
(`CATALOGUE_ORDER`), the order of the ISO-MME data sets written so far.
"""
from __future__ import annotations

from enum import StrEnum
from typing import NamedTuple

# seatback.model (conf/seatback): the global model (the study's Figure 10) or the advanced one (its Figure 11);
# a config holds it as its name ("global" is a Python keyword: the functional form)
Model = StrEnum("Model", ["global", "advanced"])
ALL = tuple(Model)


class Part(NamedTuple):
    name: str  # the part: its slide (sprung parts) and its deflection channel `<name>_defl`
    kind: str  # plane | beam | surface (models/seatback.py KINDS)
    key: str  # its config under `seatback` (a dotted path: "upper", "beams.upper", "cushion")
    occupant: tuple  # prefixes of the occupant's contact circles that meet it
    contact: str  # its contact interface: the force channel `f_<contact>`
    force_iso: tuple  # ISO-MME (code, channel name) of that force
    frame: str | None = None  # the design factor whose frame stiffness it carries: upper (K-upper), lower (K-lower)
    behind: str | None = None  # a beam: the plane whose face it sits `frame_depth` behind
    models: tuple = ALL  # the seatback models that have it
    deflection: tuple | None = None  # sprung parts: (sign convention, ISO-MME code, channel name, sign text)


ADVANCED = (Model.advanced,)
PARTS = (
    Part("upper_plane", "plane", "upper", ("thorax",), "thorax_upper_plane",
         ("11SEBAUP0000FO00", "Thorax to upper seat-back plane normal force"), frame="upper",
         deflection=("upper plane deflection into the seatback, positive rearward", "11SEBAUP0000DS00",
                     "Upper seat-back plane deflection", "into the seat back, rearward positive")),
    Part("upper_beam", "beam", "beams.upper", ("thorax",), "thorax_upper_cross_member",
         ("11SECMUP0000FO00", "Thorax to upper seat-back cross member normal force (advanced seat back)"),
         frame="upper", behind="upper_plane", models=ADVANCED,
         deflection=("upper cross member deflection, positive rearward (advanced seatback)", "11SECMUP0000DS00",
                     "Upper seat-back cross member deflection (advanced seat back)", "rearward positive")),
    Part("lower_plane", "plane", "lower", ("pelvis",), "pelvis_lower_plane",
         ("11SEBALO0000FO00", "Pelvis to lower seat-back plane normal force"), frame="lower",
         deflection=("lower plane deflection into the seatback, positive rearward", "11SEBALO0000DS00",
                     "Lower seat-back plane deflection", "into the seat back, rearward positive")),
    Part("lower_beam", "beam", "beams.lower", ("pelvis",), "pelvis_lower_beam",
         ("11SEFRLO0000FO00", "Pelvis to lower seat-back beam normal force (advanced seat back)"),
         frame="lower", behind="lower_plane", models=ADVANCED,
         deflection=("lower beam deflection, positive rearward (advanced seatback)", "11SEFRLO0000DS00",
                     "Lower seat-back beam deflection (advanced seat back)", "rearward positive")),
    Part("cushion", "surface", "cushion", ("buttock", "thigh"), "cushion",
         ("11SEPN000000FO00", "Occupant to seat cushion normal force")),
    Part("floor", "surface", "floor", ("heel", "toe"), "floor", ("11FOWE000000FO00", "Feet to floor normal force")),
)
BY_NAME = {p.name: p for p in PARTS}
assert len(BY_NAME) == len(PARTS), "seat part names must be unique"
assert all((p.kind == "beam") == (p.behind is not None) for p in PARTS), "a beam, and only a beam, backs a plane"
assert all(BY_NAME[p.behind].kind == "plane" for p in PARTS if p.behind), "a beam backs a plane"
assert all((p.kind == "surface") == (p.deflection is None) for p in PARTS), "a sprung part has its deflection"

# the catalogue's order of the parts' channels: by kind, then in table order
CATALOGUE_ORDER = ("plane", "surface", "beam")


def of(model) -> list[Part]:
    """The parts of a seatback model, in build order."""
    return [p for p in PARTS if model in p.models]


def listed() -> list[Part]:
    """The parts in the catalogue's order."""
    return sorted(PARTS, key=lambda p: CATALOGUE_ORDER.index(p.kind))


def sprung() -> list[str]:
    """The names of the parts on a slide (each has a deflection channel), in the catalogue's order."""
    return [p.name for p in listed() if p.deflection is not None]
