"""Neck test rigs: the head and neck of the sled occupant on a driven base, each a small scene of the same parts.

The rig tree is the occupant's own neck chain and head (models/occupant.build with the `neck` config: the same
bodies, masses, inertias, joint positions and the same joint-law bank and controller, models/laws
rotational_springs) on a fixed base standing for T1/the torso (the RID neck's T2, the Hybrid III neck bracket).
The base is the rig frame; its motion is applied as the uniform inertial field -a(t) of the frame, as in the
sled scene, with gravity. Each rig first settles under gravity alone (dynamic relaxation), then the pulse runs.

- Mertz rig (Mertz & Patrick 1971 sled tests, the study's Figures 7-8): the torso in the seated posture, driven
  forward with a mean of 3.2 g (and 5 g) over 130 ms; occipital moment against head-to-thorax extension.
- Tarriere rig (Tarriere et al. 1969 volunteers): shoulder level (T1) driven forward with a mean 2.5 g (the
  study's 2-3 g) over 120 ms, about 10 km/h; peak head-to-torso extension and its time.
- Hybrid III certification pendulum (49 CFR 572.33): the head-neck hanging below a pendulum that is stopped
  from 6.07 m/s (extension) or 7.01 m/s (flexion); head rotation relative to the pendulum and the moment about
  the occipital condyle against the corridors.

Signs: moments SAE J211 (My flexion positive, extension negative); `ext_deg` is the head-to-base rotation from
the settled posture, extension positive.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd
from models.engine import pb

from . import neck as neckmod
from . import occupant as occmod
from .laws import rotational_springs
from .planar import Tree
from .pulse import Pulse, half_sine
from .units import G
from .neck import stable_step


@dataclass
class NeckRig:
    tree: Tree
    bank: object
    lo: np.ndarray
    hi: np.ndarray
    damping: float
    stop_damping: float
    k_upper: int  # index (in the rig tree) of the upper neck joint (the head's joint)
    k_lower: int
    v: np.ndarray  # neck axis (up) in the rig frame
    names: tuple


def build(occupant_cfg, neck_cfg) -> NeckRig:
    """The occupant's neck chain and head on a fixed base at the neck base (the seated posture's geometry)."""
    occ = occmod.build(occupant_cfg, neck_cfg)
    t = occ.tree
    idx = [int(i) for i in occ.neck_joints]
    first = idx[0]
    if idx != list(range(first, first + len(idx))):
        raise ValueError("the neck links must be consecutive in the occupant tree")
    n0 = occ.points["N0"]
    links = []
    for k, i in enumerate(idx):
        l = t.links[i]
        if k == 0:
            links.append(replace(l, parent=-1, offset=(float(n0[0]), float(n0[1]))))
        else:
            links.append(replace(l, parent=l.parent - first))
    bank, lo, hi = neckmod.joint_laws(neck_cfg)
    k_up, k_lo = neckmod.roles(neck_cfg)
    return NeckRig(Tree(links), bank, lo, hi, float(neck_cfg.damping), float(neck_cfg.stop_damping), k_up, k_lo,
                   np.asarray(occ.points["v"], float), occ.neck_names)


def mean_g_pulse(mean_g: float, duration: float) -> Pulse:
    """A half-sine of the given mean acceleration over `duration` (ASSUMPTION: the shape; the mean is the
    source's number)."""
    return half_sine(mean_g * G * duration, duration)


def run(rig: NeckRig, field, duration: float, dt: float = 5.0e-5, settle_time: float = 0.3,
        settle_dt: float = 2.5e-4, gravity=(0.0, -G), sample_every: float = 5.0e-4,
        settle_damping: float = 20.0) -> pd.DataFrame:
    """Settle under `gravity` (x, z of the rig frame, m/s^2), then add the inertial field `field(t) -> (fx, fz)`
    (m/s^2, the frame's -a(t)); dt 5e-5 s: the RID stops on 0.11 kg vertebrae need it at 5 g (1e-4 diverges,
    2.5e-5 gives the same peaks to 0.01 %). Returns samples: t, ext_deg (head to base, extension +), my_oc /
    my_lower (N m, J211), and the joint angles (deg)."""
    T = rig.tree
    n = T.n
    cid = pb.connect(pb.DIRECT)
    try:
        pb.setPhysicsEngineParameter(fixedTimeStep=settle_dt, numSubSteps=0, physicsClientId=cid)
        body = T.build(pb, cid)
        idx = list(range(n))
        gx, gz = gravity
        mass, iyy, AT = T.mass, T.iyy, T.A.T.copy()
        comx, comz = T.com[:, 0], T.com[:, 1]
        n_settle = int(round(settle_time / settle_dt))
        n_run = int(round(duration / dt))
        every = max(1, int(round(sample_every / dt)))
        rows, th0 = [], None
        for i in range(n_settle + n_run + 1):
            k = i - n_settle
            js = pb.getJointStates(body, idx, physicsClientId=cid)
            q = np.array([x[0] for x in js])
            qd = np.array([x[1] for x in js])
            if not np.isfinite(q).all():
                raise RuntimeError(f"neck rig unstable at t = {k * dt:.4f} s")
            tau = rotational_springs(q, qd, rig.bank(q), rig.damping, rig.stop_damping, rig.lo, rig.hi)
            if k < 0:
                fr = T.frames(q)
                vel = T.velocities(fr, qd)
                cgx, cgz = T.to_world(fr, T.all, comx, comz)
                vgx, vgz = T.point_velocity(fr, vel, T.all, cgx, cgz)
                tau_d = tau + T.generalized(fr, AT, cgx, cgz, -settle_damping * mass * vgx,
                                            -settle_damping * mass * vgz, -settle_damping * iyy * vel[0])
                fx, fz = 0.0, 0.0
            else:
                if k == 0:
                    th0 = q.sum()
                    pb.setPhysicsEngineParameter(fixedTimeStep=dt, physicsClientId=cid)
                tau_d = tau
                fx, fz = field(k * dt)
                if k % every == 0:
                    rows.append({"t": k * dt, "ext_deg": -math.degrees(q.sum() - th0),
                                 "my_oc": -tau[rig.k_upper], "my_lower": -tau[rig.k_lower],
                                 **{f"q_{nm}": math.degrees(q[j]) for j, nm in enumerate(rig.names)}})
            pb.setJointMotorControlArray(body, idx, pb.TORQUE_CONTROL, forces=tau_d.tolist(), physicsClientId=cid)
            pb.setGravity(gx + fx, 0.0, gz + fz, physicsClientId=cid)
            pb.stepSimulation(physicsClientId=cid)
    finally:
        pb.disconnect(cid)
    return pd.DataFrame(rows)


# ---------------------------------------------------------------------------------------------- the rigs
def sled_field(pulse: Pulse):
    """Inertial field of a frame accelerating forward with `pulse` (rear impact: the head is thrown back)."""
    return lambda t: (-float(pulse(t)), 0.0)


def mertz(rig: NeckRig, mean_g: float = 3.2, pulse_duration: float = 0.13, duration: float = 0.25,
          **kw) -> pd.DataFrame:
    """Mertz rig: the torso (T1) driven forward with `mean_g` over `pulse_duration`, gravity as in the sled."""
    return run(rig, sled_field(mean_g_pulse(mean_g, pulse_duration)), duration, **kw)


def tarriere(rig: NeckRig, mean_g: float = 2.5, pulse_duration: float = 0.12, duration: float = 0.2,
             **kw) -> pd.DataFrame:
    """Tarriere rig: shoulder level (T1) driven forward with `mean_g` over `pulse_duration`."""
    return run(rig, sled_field(mean_g_pulse(mean_g, pulse_duration)), duration, **kw)


def pendulum(rig: NeckRig, mode: str, delta_v: float | None = None, pulse_duration: float | None = None,
             duration: float = 0.2, g: float = G, **kw) -> pd.DataFrame:
    """Part 572.33 pendulum: the head-neck hangs below the pendulum (gravity along the neck, towards the
    head); the pendulum is stopped from `delta_v` with a half-sine deceleration of `pulse_duration`.
    Extension: the head is thrown rearward; flexion: forward."""
    dv = {"extension": 6.07, "flexion": 7.01}[mode] if delta_v is None else delta_v
    # ASSUMPTION: the honeycomb stop as a half-sine; durations chosen so that the pendulum's velocity change is
    # about complete by 30-40 ms (the regulation gives the velocity-time corridor, not reproduced here)
    dur = {"extension": 0.040, "flexion": 0.035}[mode] if pulse_duration is None else pulse_duration
    p = half_sine(dv, dur)
    v = rig.v
    ant = np.array([v[1], -v[0]])  # anterior normal of the neck axis
    sgn = -1.0 if mode == "extension" else 1.0

    def field(t):
        a = float(p(t))
        return sgn * a * ant[0], sgn * a * ant[1]

    return run(rig, field, duration, gravity=(g * v[0], g * v[1]), **kw)


# ---------------------------------------------------------------------------------------------- measures
def loading(df: pd.DataFrame) -> pd.DataFrame:
    """The loading branch: samples up to the peak extension."""
    i = int(df["ext_deg"].to_numpy().argmax())
    return df.iloc[: i + 1]


def corridor_distance(df: pd.DataFrame, corridor) -> dict:
    """Occipital extension moment (-My, N m) against the head-to-thorax extension (deg) on the loading branch,
    against a corridor {angle_deg, lower_Nm, upper_Nm}. margin: the smallest signed distance of a sample to the
    corridor (N m, > 0 inside); rms_out: RMS of the distance outside (0 when inside); beyond the corridor's
    angle range the peak angle's excess (deg) is reported as angle_over. The same margin and RMS over the
    extension branch only (margin_extension, rms_out_extension), and the largest upper-neck flexion moment of
    the retraction before it (retraction_flexion, N m)."""
    ld = loading(df)
    a = ld["ext_deg"].to_numpy()
    m = -ld["my_oc"].to_numpy()
    ca = np.asarray(corridor["angle_deg"], float)
    lo = np.interp(a, ca, corridor["lower_Nm"])
    hi = np.interp(a, ca, corridor["upper_Nm"])
    sel = (a >= 5.0) & (a <= ca[-1])  # the corridor's angle range (the first few degrees are noise)
    d = np.minimum(m - lo, hi - m)
    out = np.maximum(0.0, -d)
    over = max(0.0, float(a.max()) - float(ca[-1]))
    # the extension branch: from the first sample past 5 deg that carries an extension moment. Before it the
    # head retracts (translates rearward relative to T1) and the upper neck is in flexion, a phase the
    # corridor (extension moment against extension angle) does not describe.
    turn = np.flatnonzero((m > 0.0) & (a >= 5.0))
    ext = sel & (np.arange(len(a)) >= (turn[0] if len(turn) else len(a)))
    return {"margin_Nm": float(d[sel].min()) if sel.any() else float("nan"),
            "rms_out_Nm": float(np.sqrt(np.mean(out[sel] ** 2))) if sel.any() else float("nan"),
            "margin_extension_Nm": float(d[ext].min()) if ext.any() else float("nan"),
            "rms_out_extension_Nm": float(np.sqrt(np.mean(out[ext] ** 2))) if ext.any() else float("nan"),
            "retraction_flexion_Nm": float(max(0.0, -m[: turn[0]].min())) if len(turn) and turn[0] else 0.0,
            "angle_over_deg": over, "peak_ext_deg": float(a.max()), "peak_moment_Nm": float(m.max())}


def peak(df: pd.DataFrame, col: str = "ext_deg", sign: float = 1.0) -> tuple[float, float]:
    """(peak of sign * col, its time)."""
    x = sign * df[col].to_numpy()
    i = int(x.argmax())
    return float(x[i]), float(df["t"].iloc[i])


def return_to_zero(df: pd.DataFrame, col: str, sign: float) -> float:
    """First time after the peak of sign * col at which it falls back to zero (nan if it does not)."""
    x = sign * df[col].to_numpy()
    i = int(x.argmax())
    after = np.flatnonzero(x[i:] <= 0.0)
    return float(df["t"].iloc[i + after[0]]) if len(after) else float("nan")


# ---------------------------------------------------------------------------------------------- biofidelic neck
CAL_PARAMS = ("c_scale", "h_scale", "rom_ext_deg")


def biofidelic_neck(rid3_cfg, c_scale: float, h_scale: float, rom_ext_deg: float):
    """The biofidelic neck of the study: the RID geometry with changed joint laws. From the RID3 laws: the
    extension law of every C joint (C6/C7 law) scaled in moment by `c_scale`, that of Head/C1 by `h_scale`, and
    both stretched in angle to an extension range of motion of `rom_ext_deg` (the stop moves with it); flexion
    and T1/T2 laws unchanged."""
    from omegaconf import OmegaConf

    c_scale, h_scale, rom_ext_deg = float(c_scale), float(h_scale), float(rom_ext_deg)
    c = OmegaConf.to_container(rid3_cfg, resolve=True)
    r0 = float(c["rom_extension_deg"])
    stretch = rom_ext_deg / r0
    for law, s in (("c6_c7", c_scale), ("head_c1", h_scale)):
        ext = c["laws"][law]["extension"]
        ext["angle_deg"] = [round(a * stretch, 4) for a in ext["angle_deg"]]
        ext["moment_Nm"] = [round(m * s, 4) for m in ext["moment_Nm"]]
    c["rom_extension_deg"] = round(rom_ext_deg, 4)
    for j in c.get("joints") or []:
        if j["name"] != "t1_t2":
            j["rom_extension_deg"] = round(rom_ext_deg, 4)
    c["name"] = "biofidelic"
    return OmegaConf.create(c)


def calibration_objective(occupant_cfg, rid3_cfg, vc, x, **kw) -> tuple[float, dict]:
    """Objective of the biofidelic calibration, x = (c_scale, h_scale, rom_ext_deg):

        J = sum over the Mertz severities (3.2 g, 5 g) of (rms_out_ext / 5 N m)^2 + (angle_over / 5 deg)^2
            + w_T * ((peak_T - 39.75 deg) / 5 deg)^2 + w_T * (time outside 100-130 ms / 10 ms)^2

    rms_out_ext: RMS distance (N m) outside the Mertz corridor of the extension branch of the loading (after
    the retraction, see corridor_distance: the corridor describes extension only); angle_over: peak extension
    beyond the corridor's last angle; peak_T: the Tarriere rig's peak head-to-torso extension, against the mean
    of the four volunteers (26, 49, 49, 35 deg); w_T = calibration.tarriere_weight. Candidates outside the
    bounds, or too stiff for the step `dt` (models.neck.stable_step), get J = 1e6. Returns (J, parts)."""
    c_scale, h_scale, rom = (float(v) for v in x)
    r_lo, r_hi = vc.calibration.rom_bounds_deg
    if min(c_scale, h_scale) <= 0.05 or not r_lo <= rom <= r_hi:
        return 1.0e6, {}
    neck = biofidelic_neck(rid3_cfg, c_scale, h_scale, rom)
    if stable_step(neck) < float(kw.get("dt", 5.0e-5)):  # a neck the sled's step cannot integrate
        return 1.0e6, {}
    rig = build(occupant_cfg, neck)
    m, tc = vc.mertz, vc.tarriere
    parts, J = {}, 0.0
    for g in m.severities_g:
        d = corridor_distance(mertz(rig, g, m.pulse_duration, m.duration, **kw), m.corridor)
        parts[f"mertz_{g}g"] = d
        J += (d["rms_out_extension_Nm"] / 5.0) ** 2 + (d["angle_over_deg"] / 5.0) ** 2
    pk, tp = peak(tarriere(rig, tc.mean_g, tc.pulse_duration, tc.duration, **kw))
    target = float(np.mean(tc.volunteers_deg))
    t_lo, t_hi = tc.time_range_s
    late = max(0.0, t_lo - tp, tp - t_hi)
    w = float(vc.calibration.tarriere_weight)
    J += w * ((pk - target) / 5.0) ** 2 + w * (late / 0.010) ** 2
    parts["tarriere"] = {"peak_deg": pk, "time_s": tp}
    return float(J), parts


def calibrate(occupant_cfg, rid3_cfg, vc, **kw):
    """scipy Nelder-Mead on calibration_objective from vc.calibration.start. Returns (x, J, J_start, history)."""
    from scipy.optimize import minimize

    st = vc.calibration.start
    x0 = np.array([st.c_scale, st.h_scale, st.rom_ext_deg], float)
    hist = []

    def f(x):
        J, _ = calibration_objective(occupant_cfg, rid3_cfg, vc, x, **kw)
        hist.append((list(map(float, x)), J))
        return J

    J0 = f(x0)
    res = minimize(f, x0, method="Nelder-Mead",
                   options={"maxiter": int(vc.calibration.maxiter), "xatol": 1e-3, "fatol": 1e-3,
                            "initial_simplex": [x0, x0 * [1.5, 1, 1], x0 * [1, 1.5, 1], x0 * [1, 1, 1.5]]})
    return res.x, float(res.fun), J0, hist


# ---------------------------------------------------------------------------------------------- Hybrid III neck
H3_PARAMS = ("k1_ext", "k3_ext", "k1_flex", "k3_flex", "damping", "oc_scale")
H3_ANGLES_DEG = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0]  # table nodes of each pivot's law


def h3_law(k1: float, k3: float) -> dict:
    """A pivot's moment-angle table M = k1 th + k3 th^3 (th in rad) at H3_ANGLES_DEG."""
    th = np.radians(H3_ANGLES_DEG)
    return {"angle_deg": list(H3_ANGLES_DEG), "moment_Nm": [round(float(v), 3) for v in k1 * th + k3 * th ** 3]}


def hybrid3_neck(base_cfg, k1_ext, k3_ext, k1_flex, k3_flex, damping, oc_scale):
    """The Hybrid III neck config (conf/neck/hybrid3.yaml) with the pivot laws and damping of the parameters:
    the two column pivots share one law, the nodding joint (occipital condyle) has it times `oc_scale`."""
    from omegaconf import OmegaConf

    c = OmegaConf.to_container(base_cfg, resolve=True)
    c["laws"]["column"] = {"extension": h3_law(k1_ext, k3_ext), "flexion": h3_law(k1_flex, k3_flex)}
    c["laws"]["nodding"] = {"extension": h3_law(oc_scale * k1_ext, oc_scale * k3_ext),
                            "flexion": h3_law(oc_scale * k1_flex, oc_scale * k3_flex)}
    c["damping"] = round(float(damping), 4)
    return OmegaConf.create(c)


def certification(rig: NeckRig, hc, **kw) -> dict:
    """Both pendulum tests: measured peaks and times, each with its corridor, margin (> 0 inside) and pass."""
    out = {}
    for mode, sign in (("extension", -1.0), ("flexion", 1.0)):
        cc = hc[mode]
        df = pendulum(rig, mode, delta_v=cc.delta_v, duration=hc.duration, **kw)
        rot, t_rot = peak(df, "ext_deg", -sign)  # extension: ext_deg > 0; flexion: ext_deg < 0
        mom, t_mom = peak(df, "my_oc", sign)
        mom *= sign
        meas = {"rotation_deg": rot, "rotation_time_s": t_rot, "moment_Nm": mom, "moment_time_s": t_mom}
        if cc.get("zero_time_s") is not None:  # a corridor of the return to zero (the extension test's)
            meas["zero_time_s"] = return_to_zero(df, "my_oc", sign)
        checks = {}
        for k, v in meas.items():
            lo, hi = (float(x) for x in cc[k])
            m = min(v - lo, hi - v) if math.isfinite(v) else float("-inf")
            checks[k] = {"value": v, "lower": lo, "upper": hi, "margin": m, "pass": bool(m >= 0)}
        out[mode] = {"checks": checks, "df": df}
    return out


def h3_objective(rig_of, hc, x, oc_min: float = 0.0, **kw) -> float:
    """Sum over every certification check of ((value - corridor middle) / corridor half-width)^2; the nodding
    joint's law scale is kept above oc_min."""
    k1e, k3e, k1f, k3f, c, s_oc = x
    if min(k1e, k1f, c) <= 0 or s_oc <= oc_min or min(k3e, k3f) < 0:
        return 1.0e6
    res = certification(rig_of(x), hc, **kw)
    J = 0.0
    for mode in res.values():
        for c in mode["checks"].values():
            mid, half = 0.5 * (c["lower"] + c["upper"]), 0.5 * (c["upper"] - c["lower"])
            v = c["value"] if math.isfinite(c["value"]) else c["upper"] + 3 * half
            J += ((v - mid) / half) ** 2
    return float(J)


def tune_hybrid3(occupant_cfg, base_cfg, hc, x0, maxiter=150, oc_min=0.0, **kw):
    """scipy Nelder-Mead of h3_objective from x0 (H3_PARAMS order). Returns (x, J, J0)."""
    from scipy.optimize import minimize

    def rig_of(x):
        return build(occupant_cfg, hybrid3_neck(base_cfg, *x))

    f = lambda x: h3_objective(rig_of, hc, x, oc_min=oc_min, **kw)  # noqa: E731
    x0 = np.asarray(x0, float)
    J0 = f(x0)
    res = minimize(f, x0, method="Nelder-Mead", options={"maxiter": maxiter, "xatol": 1e-3, "fatol": 1e-3})
    return res.x, float(res.fun), J0
