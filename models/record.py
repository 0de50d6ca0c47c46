"""The channels of a run from its recorded samples (models/kernel.py writes them), vectorised over samples.

Section loads come from the free body above each section: the head (occipital condyle) and everything above
the lower neck section (C7/T1), their accelerations over the step that follows the sample, gravity, the inertial
field and the contact forces on them; moments are the joint loads at the two neck sections. Channel names, units
and signs: models/channels.py.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import filters
from . import layout as lay


@dataclass
class Result:
    """A run: its channels, indicators, joint values and settled state (what Scene.run returns)."""

    channels: object  # pandas DataFrame, one row per sample
    indicators: dict
    q_occ: np.ndarray  # joint values at every sample (for drawings)
    q_seat: np.ndarray
    settled: dict
    scene: object = None  # the Scene that ran (None for a run read from the result cache)


def _local(vx, vz, ang):
    """SAE J211 local x (forward), z (down) of a vector in the frame at angle ang."""
    c, s = np.cos(ang), np.sin(ang)
    return vx * c - vz * s, -(vx * s + vz * c)


# the recliner's moment by what loads it: the occupant's contacts on the parts the seatback carries, grouped
RECLINER_SHARES = {"recliner_moment_thorax": "thorax_", "recliner_moment_pelvis": "pelvis_",
                   "recliner_moment_head": "head_"}


def recliner_budget(scene, R, m_rec) -> dict:
    """The recliner's moment split by its loads: the moment about the pivot (rearward positive) of the
    occupant's contact forces on the seat parts the seatback carries, by the body that presses them (thorax on the
    upper plane and cross member, pelvis on the lower plane and beam, head on the headrest while it rides on the
    seatback), and the rest: the seatback's own inertia and weight (with its parts') and the damping of its
    slides, so that the shares add up to `recliner_moment`."""
    p = scene.pairs
    px, pz = np.asarray(scene.seat.pivot, float)
    # force of the occupant on the seat part: minus the recorded force on the occupant; its moment about the
    # pivot about -y (a force pushing the part rearward above the pivot turns the seatback rearward: positive)
    m_pair = (R["r_pz"] - pz) * R["r_fx"] - (R["r_px"] - px) * R["r_fz"]
    m_pair = np.where(p.fixed[None, :], 0.0, m_pair)
    out, total = {}, 0.0
    for key, prefix in RECLINER_SHARES.items():
        sel = np.array([n.startswith(prefix) for n in p.names])
        out[key] = m_pair[:, sel].sum(axis=1)
        total = total + out[key]
    out["recliner_moment_seatback"] = -m_rec - total
    return out


def channels(scene, REC, ref) -> pd.DataFrame:
    occ, dt, g, no, I = scene.occ, scene.dt, scene.g, scene.no, scene.I
    to = occ.tree
    R = {name: lay.rview(REC, I, name) for name in lay.R_BLOCKS}
    i_head, i_ut = to.index("head"), to.index("upper_torso")
    i_t1 = occ.i_lower_body  # the body below the lower neck section (RID: T1)
    qp, m_rec, a, dv = (R["r_x"][:, j] for j in range(4))
    ax = (R["r_vgx1"][:, :no] - R["r_vgx0"][:, :no]) / dt  # occupant links only
    az = (R["r_vgz1"][:, :no] - R["r_vgz0"][:, :no]) / dt
    gx, gz = -a, -g
    m = to.mass
    fx, fz = R["r_fx"], R["r_fz"]
    sub = scene._sub_c7
    in_head = scene.pairs.occ_link == i_head
    in_sub = sub[scene.pairs.occ_link]
    f_oc = (m[i_head] * (ax[:, i_head] - gx) - fx[:, in_head].sum(axis=1),
            m[i_head] * (az[:, i_head] - gz) - fz[:, in_head].sum(axis=1))
    Ms = m[sub].sum()
    f_c7 = (ax[:, sub] @ m[sub] - Ms * gx - fx[:, in_sub].sum(axis=1),
            az[:, sub] @ m[sub] - Ms * gz - fz[:, in_sub].sum(axis=1))
    th = R["r_th"]
    th_h = th[:, i_head]
    th_t1 = th[:, i_t1] + occ.t1_frame_angle
    head_a = _local(ax[:, i_head] + a, az[:, i_head], th_h)
    t1_a = _local(ax[:, i_t1] + a, az[:, i_t1], th_t1)
    oc = _local(*f_oc, th_h)
    c7 = _local(*f_c7, th_t1)
    r0, q0, qp0 = ref["theta"], ref["q"], ref["qp"]
    deg = np.degrees
    qs = R["r_q"][:, no:]
    fn_i = R["r_fn"] @ scene.iface.T
    budget = recliner_budget(scene, R, m_rec)
    cols = {
        "t": np.arange(len(a)) * scene.every * dt,
        "sled_ax": a,
        "sled_dv": dv,
        "head_ax": head_a[0], "head_az": head_a[1],
        "t1_ax": t1_a[0], "t1_az": t1_a[1],
        "head_x": R["r_cgx"][:, i_head], "head_z": R["r_cgz"][:, i_head],
        "t1_x": R["r_cgx"][:, i_t1], "t1_z": R["r_cgz"][:, i_t1],
        "head_angle": -deg(th_h - r0[i_head]),
        "t1_angle": -deg(th[:, i_t1] - r0[i_t1]),
        "torso_angle": -deg(th[:, i_ut] - r0[i_ut]),
        "head_torso_angle": -deg((th_h - th[:, i_ut]) - (r0[i_head] - r0[i_ut])),
        "oc_fx": oc[0], "oc_fz": oc[1], "oc_my": -R["r_tau"][:, occ.j_upper],
        "c7t1_fx": c7[0], "c7t1_fz": c7[1], "c7t1_my": -R["r_tau"][:, occ.j_lower],
        **{f"f_{name}": fn_i[:, j] for j, name in enumerate(scene.interfaces)},
        **{f"{name}_defl": qs[:, 1 + j] for j, name in enumerate(scene.slide_names)},
        "headrest_x": R["r_hr"][:, 0], "headrest_z": R["r_hr"][:, 1],
        "recliner_rot": -deg(qs[:, 0] - q0[no]),
        "recliner_plastic": -deg(qp - qp0),
        "recliner_elastic": -deg((qs[:, 0] - qp) - (q0[no] - qp0)),
        "recliner_moment": -m_rec,  # resisting a rearward (negative) rotation: positive
        **budget,
        **{key: R["r_en"][:, j] for j, key in enumerate(lay.EN_KEYS)},
        "occ_vx": (R["r_vgx0"][:, :no] @ m) / scene._m_occ,
        "seat_fx": fx.sum(axis=1),
    }
    return pd.DataFrame(cols)


def finish(scene, REC, S, ref):
    from .indicators import compute

    df = channels(scene, REC, ref)
    filters.apply(df, scene.sample_rate, scene.cfg.filters)  # raw channels kept; <channel>_cfc<N> by class
    fc = float(lay.view(S, scene.I, "sscal")[lay.SS.index("first_contact")])
    scene.first_contact = fc if fc >= 0 else None
    ind = compute(df, first_contact=scene.first_contact)
    settled = dict(head_back=np.asarray(ref["head_back"]).tolist(), headrest_face=np.asarray(ref["headrest_face"]).tolist())
    q = lay.rview(REC, scene.I, "r_q")
    return Result(channels=df, indicators=ind, q_occ=q[:, :scene.no].copy(), q_seat=q[:, scene.no:].copy(),
                  settled=settled, scene=scene)
