"""The sled-fixed seat: seatback on its recliner with sprung parts; cushion and floor.

Global seatback model (the study's Figure 10): a rigid seatback on a pin joint (the recliner) to the
sled-fixed seat frame; an upper plane (thorax) and a lower plane (pelvis), each on a slide perpendicular to the
seatback with a spring. Factor mapping: each plane spring is the part's whole load-penetration law: the seatback foam,
and once the occupant has pressed it `frame_depth` deep, the frame stiffness of its design factor
(design.k_upper, design.k_lower) in parallel: f(x) = foam(x) + frame(x - frame_depth).

Advanced global seatback model (the study's Figure 11): the plane springs carry only the foam; an upper cross
member and a lower transversal beam, rigid, on their own slides, carry the frame: their springs are the design
factors. Each beam sits `frame_depth` behind its plane's face, so the thorax (pelvis) meets it once it has
pressed the foam that far; the two extra contacts are thorax/upper cross member and pelvis/lower beam. With the
same foam, frame and depth both models have the same quasi-static part law (the advanced one adds the beam
contact's small compliance and spreads the load over two bodies).

In both models the occupant/part contacts are stiff penalty contacts (the dummy's own flesh). Every sprung part
is a slide of the seat tree (`Seat.slides`) loaded by one or more tabulated law terms of its deflection
(`Seat.terms`), each with its unloading (models/laws.py Hysteresis): the foam loses `foam_loss` of the energy it
takes (polyurethane foam returns only part of it); the frame unloads along a line `frame_unloading` times as
steep as its steepest loading slope and keeps the rest as a set (a bent steel frame); a part pressed through its
travel meets the seatback structure, an elastic stop. The headrest (models/headrest.py) adds its own slide.
The parts are the rows of models/seat_parts.py: `build` places the seatback on its recliner, then builds each part
of the model by its kind (`KINDS`: plane, beam, surface), in the table's order.
Joint signs: recliner rotation is positive about +y, so a rearward rotation of the seatback is negative; slide
deflection is positive into the seatback (rearward).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .curves import Curve, engaged_after
from .errors import ConfigError
from .laws import two_sided
from .planar import PRI, REV, Link
from .seat_parts import BY_NAME, PARTS, Model
from .seat_parts import of as parts


def load_curve(c) -> Curve:
    """A configured load curve (deflection_m, load_N), its loads times its `scale`."""
    scale = float(c.get("scale", 1.0)) if hasattr(c, "get") else float(getattr(c, "scale", 1.0))
    return Curve.from_points(list(c.deflection_m), [scale * v for v in c.load_N])


@dataclass
class Seat:
    links: list  # seat tree links, the seatback first; slides follow in the order of `slides`
    pivot: np.ndarray
    recliner_k: float
    recliner_m: float
    recliner_c: float
    pairs: list  # contact pair specs (dicts), see models/contact.py
    slides: list = field(default_factory=list)  # (name, damping N s/m), one per slide link
    terms: list = field(default_factory=list)  # law terms: dict(slide=name, table, loss, ku), see module doc
    laws: dict = field(default_factory=dict)  # name -> Curve: the configured law of each part (for the rigs)
    us: np.ndarray = None  # along the seatback, up (reference posture)
    ns: np.ndarray = None  # seatback normal, towards the occupant
    tree: object = None  # the planar Tree of `links`, once the headrest is attached (models/scene.py)
    mass: float = 0.0  # the whole seatback's configured mass (seatback.mass), its parts included
    iyy: float = 0.0  # and its configured pitch inertia about its centre of mass (seatback.iyy)

    def add_slide(self, name, offset, mass, axis, damping):
        """A sprung part on the seatback: its mass is carved out of the seatback's (`carve`)."""
        self.carve(mass, offset, name)
        self.links.append(Link(name, 0, PRI, tuple(offset), mass, axis=tuple(axis)))
        self.slides.append((name, damping))
        return len(self.links) - 1

    def carve(self, m, p, part) -> None:
        """Take a part the seatback carries (m at p, seatback link frame) out of the seatback's rigid body, so that
        the configured mass, centre of mass and pitch inertia are the whole assembly's, its parts included, in
        every model (the global model's planes, the advanced model's beams, the headrest)."""
        sb = self.links[0]
        lump(sb, -float(m), p)
        if sb.mass <= 0.0:
            raise ConfigError(f"seatback.mass = {self.mass:g}: no more than the parts it carries (up to the {part}); "
                              "give the whole seatback's mass, its planes, beams and headrest included")

    def check_inertia(self) -> None:
        """Once every part is carved out: the rigid rest must keep a positive pitch inertia."""
        sb = self.links[0]
        if sb.iyy <= 0.0:  # the rest is linear in the configured inertia: this much more makes it zero
            raise ConfigError(f"seatback.iyy = {self.iyy:g}: too small for the parts the seatback carries at their "
                              f"places: more than {self.iyy - sb.iyy:.3g} kg m^2; give the whole seatback's pitch "
                              "inertia about its centre of mass, its parts included")

    def add_term(self, slide, table, loss=0.0, ku=0.0):
        """A law term of a slide's deflection: its table (models/laws two_sided), foam loss or plastic unloading
        slope (N/m)."""
        self.terms.append(dict(slide=slide, table=table, loss=float(loss), ku=float(ku)))


def lump(link, m, p) -> None:
    """Lump a point mass m at p (link frame) into a rigid link, or with m < 0 take one out of it: the link's
    mass, centre of mass and pitch inertia change so that the link and the point together have the old ones."""
    c = np.asarray(link.com, float)
    M = link.mass + m
    cn = (link.mass * c + m * np.asarray(p, float)) / M
    link.iyy = link.iyy + link.mass * float((c - cn) @ (c - cn)) + m * float((p - cn) @ (p - cn))
    link.mass, link.com = M, (float(cn[0]), float(cn[1]))


def steepest(c: Curve) -> float:
    """The steepest slope of a load curve (N/m)."""
    return float(np.max(np.diff(c.y) / np.diff(c.x)))


def shifted(c: Curve, gap: float) -> Curve:
    """c engaging once the deflection passes `gap`: zero up to it, c(x - gap) beyond."""
    return Curve(np.concatenate([[0.0], gap + c.x]), np.concatenate([[0.0], c.y]))


def stop(travel: float, k: float) -> Curve:
    """An elastic stop: nothing up to `travel`, then stiffness k."""
    return Curve(np.array([0.0, travel, travel + 1.0]), np.array([0.0, 0.0, k]))


def _place_line(circles, names, normal, gap):
    """Offset c of the line {x . normal = c} that clears the named circles by `gap`."""
    return min(float(circles[nm][1] @ normal) - circles[nm][2] for nm in names) - gap


def frame_laws(design, k_upper_springs: int = 1) -> dict:
    """The frame stiffness of the design factors: k_upper linear, k_lower its curve. `k_upper_springs`
    (seatback.k_upper_springs) is the count of springs the stated K-upper stiffness belongs to: 1, the stiffness
    is the whole part's; n, each of the part's n springs has it, so the part's frame is n times as stiff."""
    return {"upper": Curve.linear(k_upper_springs * design.k_upper.stiffness, 0.5),
            "lower": load_curve(design.k_lower.curve)}


def node(b, key):
    """The config of a part (models/seat_parts.py `key`, a dotted path under `seatback`), None when it is absent."""
    for k in key.split("."):
        if b is None or k not in b:
            return None
        b = b[k]
    return b


def _pairs(seat, part, circles, link, cfg, **segment) -> None:
    """A contact pair of the part's interface for each occupant circle that meets it."""
    for nm in circles:
        seat.pairs.append(dict(name=part.contact, circle=nm, seat_link=link, **segment, cfg=cfg,
                               law=load_curve(cfg.law)))


def _plane(seat, b, part, c, ctx) -> None:
    """A plane on a slide perpendicular to the seatback, placed `gap` clear of the occupant's circles; its law
    the foam and, in the global model, the frame of its design factor once the foam is pressed `frame_depth`."""
    us, ns = seat.us, seat.ns
    names = ctx["circles"](part)
    off = _place_line(ctx["circles_w"], names, ns, b.gap)
    ctx["face"][part.name] = off
    smid = 0.5 * (c.s0 + c.s1)
    origin = off * ns + smid * us  # point of the plane face, H-point at the sled origin
    foam = load_curve(c.foam)
    frame = ctx["frame"][part.frame] if part.frame else None
    whole = b.model == "global" and frame is not None  # the plane spring is the whole part: its frame too
    seat.laws[part.name] = engaged_after(foam, frame, c.frame_depth) if whole else foam
    j = seat.add_slide(part.name, origin - seat.pivot, b.plane_mass, -ns, b.plane_damping)
    seat.add_term(part.name, two_sided(foam, None), loss=c.foam_loss)
    seat.add_term(part.name, two_sided(stop(c.travel, b.bottoming_stiffness), None))
    if whole:
        ku = c.frame_unloading * steepest(frame)  # the frame's unloading slope
        seat.add_term(part.name, two_sided(shifted(frame, c.frame_depth), None), ku=ku)
    _pairs(seat, part, names, j, c.contact, a=np.zeros(2), t=us, n=ns, s0=c.s0 - smid, s1=c.s1 - smid)


def _beam(seat, b, part, c, ctx) -> None:
    """A rigid beam on its own slide `frame_depth` behind the face of the plane it backs; its law the frame of its
    design factor, unloading as that plane's `frame_unloading` says."""
    us, ns = seat.us, seat.ns
    pl = node(b, BY_NAME[part.behind].key)
    frame = ctx["frame"][part.frame]
    bmid = 0.5 * (c.s0 + c.s1)
    origin = (ctx["face"][part.behind] - pl.frame_depth) * ns + bmid * us
    seat.laws[part.name] = frame
    j = seat.add_slide(part.name, origin - seat.pivot, c.mass, -ns, c.damping)
    seat.add_term(part.name, two_sided(frame, None), ku=pl.frame_unloading * steepest(frame))
    seat.add_term(part.name, two_sided(stop(c.travel, b.bottoming_stiffness), None))
    _pairs(seat, part, ctx["circles"](part), j, c.contact, a=np.zeros(2), t=us, n=ns, s0=c.s0 - bmid,
           s1=c.s1 - bmid)


def _surface(seat, b, part, c, ctx) -> None:
    """A sled-fixed surface rising `angle_deg` forward, placed `gap` clear of the occupant's circles."""
    ca = math.radians(c.angle_deg)
    t = np.array([math.cos(ca), math.sin(ca)])
    nn = np.array([-t[1], t[0]])
    names = ctx["circles"](part)
    off = _place_line(ctx["circles_w"], names, nn, b.gap)
    a = off * nn + (off * math.sin(ca) / math.cos(ca)) * t  # the line's point at x = 0
    _pairs(seat, part, names, -1, c.contact, a=a, t=t, n=nn, s0=c.x0 / math.cos(ca), s1=c.x1 / math.cos(ca))


class Kind(NamedTuple):
    build: object  # (seat, seatback config, part row, the part's config, context) -> None
    along: str  # the coordinate of its extent: s along the seatback, x along the sled
    mass: object  # (seatback config, the part's config) -> the mass it takes out of the seatback (kg)


KINDS = {"plane": Kind(_plane, "s", lambda b, c: float(b.plane_mass)),
         "beam": Kind(_beam, "s", lambda b, c: float(c.mass)),
         "surface": Kind(_surface, "x", lambda b, c: 0.0)}
assert {p.kind for p in PARTS} <= set(KINDS)


def build(b, design, circles_w) -> Seat:
    """circles_w: name -> (link, world centre at the reference posture, radius). The seatback on its recliner,
    then each part of the model (models/seat_parts.py), in the table's order."""
    sa = math.radians(b.angle_deg)
    us = np.array([-math.sin(sa), math.cos(sa)])  # along the seatback, up
    ns = np.array([us[1], -us[0]])  # towards the occupant (forward)
    P = np.asarray(b.pivot, float)
    seat = Seat(links=[Link("seatback", -1, REV, tuple(P), b.mass, tuple(b.com_along * us), b.iyy)], pivot=P,
                recliner_k=b.recliner_stiffness, recliner_m=design.k_joint.yield_moment,
                recliner_c=b.recliner_damping, pairs=[], us=us, ns=ns, mass=float(b.mass),
                iyy=float(b.iyy))
    ctx = dict(circles_w=circles_w, frame=frame_laws(design, int(b.k_upper_springs)), face={},
               circles=lambda part: [k for k in circles_w if k.startswith(part.occupant)])
    for part in parts(b.model):
        KINDS[part.kind].build(seat, b, part, node(b, part.key), ctx)
    return seat


# ----------------------------------------------------------------------------- the checks across its keys
def check_config(b, h) -> None:
    """What the seat's keys must satisfy together (each value's own range: models.schema's table): the model has
    each of its parts (models/seat_parts.py), a table of parts (`beams`) no other, every part spans a positive
    extent, and the seatback's mass, the whole assembly's, exceeds that of the parts modelled on their own (`h`:
    the headrest, carried unless locked in)."""
    mine = parts(b.model)
    tables = {}  # a table of parts (beams) -> the keys the model needs in it
    for p in mine:
        where, _, k = p.key.rpartition(".")
        tables.setdefault(where or p.key, []).append(k if where else None)
    for where, need in tables.items():
        got = node(b, where)
        if got is None or (need != [None] and set(got.keys()) != set(need)):
            listed = " and ".join(f"{where}.{k}" if k else where for k in need)
            raise ConfigError(f"seatback.{where}: the {b.model} model needs {listed}")
    for p in mine:
        key, c, a = f"seatback.{p.key}", node(b, p.key), KINDS[p.kind].along
        if not c[f"{a}1"] > c[f"{a}0"]:
            raise ConfigError(f"{key}.{a}1 = {c[f'{a}1']}: must be > {key}.{a}0 = {c[f'{a}0']}")
    carried = [p for p in mine if KINDS[p.kind].mass(b, node(b, p.key)) > 0.0]
    total = sum(KINDS[p.kind].mass(b, node(b, p.key)) for p in carried) + (
        float(h.mass) if h.mode != "locked" else 0.0)
    if float(b.mass) <= total:
        kinds = ", ".join(dict.fromkeys(f"{p.kind}s" for p in carried))
        raise ConfigError(f"seatback.mass = {b.mass:g}: must exceed the {total:g} kg of the parts it carries ({kinds}"
                          " and headrest); give the whole seatback's mass, its parts included")
