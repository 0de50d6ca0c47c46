"""The controllers of one step as one compiled kernel (numba, nopython, cached on disk).

One call a step does all the controller work between reading the engine state and writing the joint torques:
planar kinematics and velocities of the merged tree, every tabulated law (neck joints, seat slides, contacts)
with its hysteresis, the contact geometry and forces with friction, the recliner, the generalized forces J^T F,
the settling drag, the energy account and its guards, and the recording of a sample. It is the compiled twin of
the plain numpy step in `models/reference.py` (today's vectorised functions of models/planar.py, contact.py and
laws.py), which the tests hold it to.

Data layout (models/layout.py): the scene packs its numbers into four flat arrays (floats `F`, integers `I`, state
`S`, scratch `W`) with named blocks; `layout.Layout` builds them and `blk(arr, I, B)` is a view of block B inside
the kernel (a block's start and length sit in the header of `I`; B one of the layout's constants `B_*`). Few array
arguments keep the call cheap (about 1 us).
Units SI; angles about +y (x forward, z up: positive turns x towards -z).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import layout
from .laws import HALF
from .layout import (  # the indices: compile-time constants of the compiled functions
    B_ACTIVE, B_AXIS_X, B_AXIS_Z, B_AXX, B_AXZ, B_BCUM, B_BSLOPE, B_BSTART, B_BX, B_BY, B_BZERO, B_CGX, B_CGZ,
    B_COM_X, B_COM_Z, B_CX, B_CZ, B_DELTA, B_DX, B_DZ, B_FN, B_FX, B_FZ, B_H_KU, B_H_LOSS, B_ISCAL, B_IS_REV, B_IYY,
    B_LAW_F, B_LAW_IN, B_LAW_OUT, B_LAW_X, B_LIMB_C, B_LIMB_J, B_LIMB_K, B_LIMB_Q0, B_MASS, B_NECK_HI, B_NECK_J,
    B_NECK_LO, B_OFF_X, B_OFF_Z, B_OX, B_OZ, B_PARENT, B_PULSE_A, B_PX, B_PZ, B_P_AX, B_P_AZ, B_P_CT, B_P_CX,
    B_P_CZ, B_P_DAMP, B_P_DMAX, B_P_ENABLED, B_P_HEADREST, B_P_INV_RAMP, B_P_KT, B_P_MU, B_P_NX, B_P_NZ, B_P_OCC,
    B_P_ON_SEAT, B_P_ORIENT, B_P_R, B_P_S0, B_P_S1, B_P_SEAT, B_P_TX, B_P_TZ, B_Q_PREV, B_R_CGX, B_R_CGZ, B_R_EN,
    B_R_FN, B_R_FX, B_R_FZ, B_R_HR, B_R_PX, B_R_PZ, B_R_Q, B_R_TAU, B_R_TH, B_R_VGX0, B_R_VGX1, B_R_VGZ0, B_R_VGZ1,
    B_R_X, B_SAX, B_SAZ, B_SCAL, B_SLIDE_C, B_SLIDE_J, B_SNX, B_SNZ, B_SSCAL, B_STX, B_STZ, B_TAU_PREV, B_THETA,
    B_U_T, B_VGX, B_VGZ, B_VX, B_VZ, B_W, B_X_MAX, E_BALANCE, E_CREATED, E_NAN, E_PENETRATION, E_TAU,
    IS_ENERGY_EVERY, IS_EVERY, IS_I_HR0, IS_J_REC, IS_M, IS_N, IS_NO, IS_N_LAWS, IS_N_PULSE, IS_N_SETTLE, OK, SC_DT,
    SC_E_TOL, SC_G, SC_N_DAMP, SC_N_STOP_DAMP, SC_REC_C, SC_REC_K, SC_REC_M, SC_RELAX, SC_SETTLE_DT, SS_A_PREV,
    SS_DV, SS_E0_E, SS_E0_G, SS_E0_K, SS_EN_B, SS_EN_D, SS_EN_E, SS_EN_G, SS_EN_K, SS_EN_W, SS_ERR_A, SS_ERR_B,
    SS_ERR_I, SS_FIRST_CONTACT, SS_HAS_E0, SS_HAS_PREV, SS_MX_PREV, SS_M_REC, SS_M_REC_REACH, SS_QP, SS_WC,
    SS_WP,
)

# the layout this kernel was compiled for: numba's disk cache follows this file only, so a change of
# models/layout.py must come with a change here (update the digest; the kernel then recompiles)
LAYOUT_DIGEST = "b21db229bf79bf19"
if layout.digest() != LAYOUT_DIGEST:
    raise ImportError(f"models/layout.py changed (digest {layout.digest()}): set models/kernel.py LAYOUT_DIGEST to it, "
                      "so that numba recompiles the kernel with the new layout")


# ----------------------------------------------------------------------------- compiled pieces
@njit(cache=True, inline="always")
def blk(arr, I, b):
    s = I[2 * b]
    return arr[s:s + I[2 * b + 1]]


@njit(cache=True)
def _segment(k, v, F, I):
    """(v within the span, segment j of law k holding it: bx[j] <= v < bx[j + 1])."""
    bx, bstart = blk(F, I, B_BX), blk(I, I, B_BSTART)
    x = min(max(v, -HALF), HALF)
    a, b = bstart[k], bstart[k + 1] - 1
    if x >= bx[b]:
        return x, b - 1
    while b - a > 1:
        c = (a + b) >> 1
        if bx[c] <= x:
            a = c
        else:
            b = c
    return x, a


@njit(cache=True)
def law_load(k, v, F, I):
    """Load of law k at v (models/laws.py Bank)."""
    x, j = _segment(k, v, F, I)
    return blk(F, I, B_BSLOPE)[j] * (x - blk(F, I, B_BX)[j]) + blk(F, I, B_BY)[j]


@njit(cache=True)
def law_energy(k, v, F, I):
    """Stored energy of law k's table from 0 to v (Bank.energy: the exact integral of the table)."""
    x, j = _segment(k, v, F, I)
    bx, by, bcum = blk(F, I, B_BX), blk(F, I, B_BY), blk(F, I, B_BCUM)
    f = blk(F, I, B_BSLOPE)[j] * (x - bx[j]) + by[j]
    return bcum[j] - bcum[blk(I, I, B_BZERO)[k]] + 0.5 * (by[j] + f) * (x - bx[j])


@njit(cache=True)
def hysteretic(k, x, xm, F, I):
    """(load, new largest deflection) of law k at x, xm the largest deflection reached before (the plain twin
    is models/laws.py `Hysteresis`).

    Loading (x >= xm) follows the table. Below xm a foam law (energy-loss ratio r > 0) unloads and reloads on
    f_m (x / x_m)^p, the power p making the returned energy (1 - r) of the energy taken up to x_m; a plastic
    law (unloading slope k_u > 0) on the elastic line f_m - k_u (x_m - x), not below zero (its set). An elastic
    law (r = k_u = 0) and the side x < 0 follow the table."""
    r, ku = blk(F, I, B_H_LOSS)[k], blk(F, I, B_H_KU)[k]
    if (r <= 0.0 and ku <= 0.0) or x >= xm:
        return law_load(k, x, F, I), max(x, xm)
    if x <= 0.0 or xm <= 1e-9:
        return law_load(k, x, F, I), xm
    fm = law_load(k, xm, F, I)
    if ku > 0.0:
        return max(fm - ku * (xm - x), 0.0), xm
    p = max(fm * xm / ((1.0 - r) * law_energy(k, xm, F, I)) - 1.0, 0.0)
    return fm * (x / xm) ** p, xm


@njit(cache=True)
def stored(k, x, xm, F, I):
    """Elastic energy stored in law k at x with largest deflection xm (J): what unloading gives back. On the
    table a foam law stores (1 - r) of its integral, a plastic law f^2 / (2 k_u); the rest is dissipated."""
    r, ku = blk(F, I, B_H_LOSS)[k], blk(F, I, B_H_KU)[k]
    if (r <= 0.0 and ku <= 0.0) or x <= 0.0:
        return law_energy(k, x, F, I)
    if ku > 0.0:
        f, _ = hysteretic(k, x, xm, F, I)
        return 0.5 * f * f / ku
    if x >= xm or xm <= 1e-9:
        return (1.0 - r) * law_energy(k, x, F, I)
    fm = law_load(k, xm, F, I)
    em = law_energy(k, xm, F, I)
    p = max(fm * xm / ((1.0 - r) * em) - 1.0, 0.0)
    return fm * xm / (p + 1.0) * (x / xm) ** (p + 1.0)


@njit(cache=True)
def kinematics(q, qd, F, I, W):
    """Frames (theta, origins, slide axes, joint offsets) and velocities (w, origin velocities) of every link,
    then the centres of mass and their velocities, into W. Parents come before children."""
    parent = blk(I, I, B_PARENT)
    is_rev, offx, offz = blk(F, I, B_IS_REV), blk(F, I, B_OFF_X), blk(F, I, B_OFF_Z)
    axx0, axz0, comx, comz = blk(F, I, B_AXIS_X), blk(F, I, B_AXIS_Z), blk(F, I, B_COM_X), blk(F, I, B_COM_Z)
    th, ox, oz = blk(W, I, B_THETA), blk(W, I, B_OX), blk(W, I, B_OZ)
    axx, axz, dx, dz = blk(W, I, B_AXX), blk(W, I, B_AXZ), blk(W, I, B_DX), blk(W, I, B_DZ)
    w, vx, vz = blk(W, I, B_W), blk(W, I, B_VX), blk(W, I, B_VZ)
    cgx, cgz, vgx, vgz = blk(W, I, B_CGX), blk(W, I, B_CGZ), blk(W, I, B_VGX), blk(W, I, B_VGZ)
    n = q.size
    for i in range(n):
        p = parent[i]
        pri = 1.0 - is_rev[i]
        if p >= 0:
            thp, oxp, ozp, wp, vxp, vzp = th[p], ox[p], oz[p], w[p], vx[p], vz[p]
        else:
            thp, oxp, ozp, wp, vxp, vzp = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        th[i] = thp + is_rev[i] * q[i]
        c, s = math.cos(thp), math.sin(thp)
        lx = offx[i] + pri * q[i] * axx0[i]
        lz = offz[i] + pri * q[i] * axz0[i]
        dx[i] = c * lx + s * lz
        dz[i] = c * lz - s * lx
        ox[i] = oxp + dx[i]
        oz[i] = ozp + dz[i]
        axx[i] = c * axx0[i] + s * axz0[i]
        axz[i] = c * axz0[i] - s * axx0[i]
        w[i] = wp + is_rev[i] * qd[i]
        pq = pri * qd[i]
        vx[i] = vxp + (wp * dz[i] + pq * axx[i])
        vz[i] = vzp + (pq * axz[i] - wp * dx[i])
    for i in range(n):
        c, s = math.cos(th[i]), math.sin(th[i])
        cgx[i] = ox[i] + c * comx[i] + s * comz[i]
        cgz[i] = oz[i] + c * comz[i] - s * comx[i]
        vgx[i] = vx[i] + w[i] * (cgz[i] - oz[i])
        vgz[i] = vz[i] - w[i] * (cgx[i] - ox[i])


@njit(cache=True)
def add_point_force(tau, link, px, pz, fx, fz, mom, sign, F, I, W):
    """tau += sign * J^T (fx, fz) of a point force at (px, pz) on `link` (plus a pure moment `mom`)."""
    parent, is_rev = blk(I, I, B_PARENT), blk(F, I, B_IS_REV)
    ox, oz, axx, axz = blk(W, I, B_OX), blk(W, I, B_OZ), blk(W, I, B_AXX), blk(W, I, B_AXZ)
    j = link
    while j >= 0:
        if is_rev[j] > 0.5:
            tau[j] += sign * ((pz - oz[j]) * fx - (px - ox[j]) * fz + mom)
        else:
            tau[j] += sign * (axx[j] * fx + axz[j] * fz)
        j = parent[j]


@njit(cache=True)
def contact_geometry(F, I, W):
    """Penetration, contact point and frame of every pair (models/contact.py `geometry`), into W."""
    m = blk(I, I, B_ISCAL)[IS_M]
    occ, seat = blk(I, I, B_P_OCC), blk(I, I, B_P_SEAT)
    on_seat, enabled = blk(F, I, B_P_ON_SEAT), blk(F, I, B_P_ENABLED)
    pcx, pcz, pr = blk(F, I, B_P_CX), blk(F, I, B_P_CZ), blk(F, I, B_P_R)
    pax, paz, ptx, ptz = blk(F, I, B_P_AX), blk(F, I, B_P_AZ), blk(F, I, B_P_TX), blk(F, I, B_P_TZ)
    pnx, pnz, ps0, ps1, orient = (blk(F, I, B_P_NX), blk(F, I, B_P_NZ), blk(F, I, B_P_S0), blk(F, I, B_P_S1),
                                  blk(F, I, B_P_ORIENT))
    th, ox, oz = blk(W, I, B_THETA), blk(W, I, B_OX), blk(W, I, B_OZ)
    cx, cz = blk(W, I, B_CX), blk(W, I, B_CZ)
    sax, saz, stx, stz, snx, snz = (blk(W, I, B_SAX), blk(W, I, B_SAZ), blk(W, I, B_STX), blk(W, I, B_STZ),
                                    blk(W, I, B_SNX), blk(W, I, B_SNZ))
    delta, px, pz, active = blk(W, I, B_DELTA), blk(W, I, B_PX), blk(W, I, B_PZ), blk(W, I, B_ACTIVE)
    for j in range(m):
        lo = occ[j]
        c, s = math.cos(th[lo]), math.sin(th[lo])
        cx[j] = ox[lo] + c * pcx[j] + s * pcz[j]
        cz[j] = oz[lo] + c * pcz[j] - s * pcx[j]
        if on_seat[j] > 0.5:
            ls = seat[j]
            t0, o0x, o0z = th[ls], ox[ls], oz[ls]
        else:
            t0, o0x, o0z = 0.0, 0.0, 0.0
        c, s = math.cos(t0), math.sin(t0)
        ax_ = o0x + c * pax[j] + s * paz[j]
        az_ = o0z + c * paz[j] - s * pax[j]
        tx = c * ptx[j] + s * ptz[j]
        tz = c * ptz[j] - s * ptx[j]
        nx = c * pnx[j] + s * pnz[j]
        nz = c * pnz[j] - s * pnx[j]
        sax[j], saz[j] = ax_, az_  # the segment origin (the headrest face point of its pairs)
        rx, rz = cx[j] - ax_, cz[j] - az_
        sp = rx * tx + rz * tz
        inside = (sp >= ps0[j]) and (sp <= ps1[j])
        sc = min(max(sp, ps0[j]), ps1[j])
        ddx, ddz = cx[j] - (ax_ + sc * tx), cz[j] - (az_ + sc * tz)
        dist = math.hypot(ddx, ddz)
        safe = dist if dist > 1e-12 else 1.0
        if inside:
            enx, enz = nx, nz
            d = pr[j] - (rx * nx + rz * nz)
        else:
            enx, enz = ddx / safe, ddz / safe
            d = pr[j] - dist
        etx, etz = orient[j] * enz, -orient[j] * enx
        back = pr[j] - 0.5 * d
        px[j], pz[j] = cx[j] - back * enx, cz[j] - back * enz
        act = (enabled[j] > 0.5) and (d > 0.0) and (inside or (dist > 1e-12))
        active[j] = 1.0 if act else 0.0
        delta[j] = d if act else 0.0
        stx[j], stz[j], snx[j], snz[j] = etx, etz, enx, enz


@njit(cache=True, inline="always")
def _works(q, Mx, event, prev_row, F, I, S, W, REC):
    """The works of the step that just ended (the pulse's inertial field on the centre of mass, the controllers'
    torques on the joints), the close of the sample it recorded (this step's velocities), and the works' restart
    when the pulse starts here (`event` 1)."""
    ss = blk(S, I, B_SSCAL)
    q_prev, tau_prev = blk(S, I, B_Q_PREV), blk(S, I, B_TAU_PREV)
    if ss[SS_HAS_PREV] > 0.5:
        ss[SS_WP] -= ss[SS_A_PREV] * (Mx - ss[SS_MX_PREV])
        wc = 0.0
        for j in range(q.size):
            wc += tau_prev[j] * (q[j] - q_prev[j])
        ss[SS_WC] += wc
    if prev_row >= 0:
        _put(REC, prev_row, I[2 * B_R_VGX1], blk(W, I, B_VGX))
        _put(REC, prev_row, I[2 * B_R_VGZ1], blk(W, I, B_VGZ))
    if event == 1:
        ss[SS_WP], ss[SS_WC], ss[SS_HAS_E0] = 0.0, 0.0, 0.0


@njit(cache=True, inline="always")
def _laws(q, F, I, S, W):
    """Every tabulated law of the step at its input (its joint's value, or its pair's penetration), with its
    hysteresis: inputs and loads into W, the largest deflections into S."""
    n, n_laws = blk(I, I, B_ISCAL)[IS_N], blk(I, I, B_ISCAL)[IS_N_LAWS]
    delta, law_in = blk(W, I, B_DELTA), blk(I, I, B_LAW_IN)
    law_x, law_f, x_max = blk(W, I, B_LAW_X), blk(W, I, B_LAW_F), blk(S, I, B_X_MAX)
    for kk in range(n_laws):
        src = law_in[kk]
        x = q[src] if src < n else delta[src - n]
        law_x[kk] = x
        f, xm = hysteretic(kk, x, x_max[kk], F, I)
        x_max[kk] = xm
        law_f[kk] = f


@njit(cache=True, inline="always")
def _joint_torques(q, qd, tau, F, I, S, W):
    """tau of the joints' own controllers: the laws' loads on their joints, the neck's damping (more beyond its
    range of motion), the limbs' springs, the recliner (elastic, perfectly plastic, elastic unloading) and the
    slides' damping."""
    isc, sc, ss = blk(I, I, B_ISCAL), blk(F, I, B_SCAL), blk(S, I, B_SSCAL)
    n, j_rec, n_laws = isc[IS_N], isc[IS_J_REC], isc[IS_N_LAWS]
    law_out, law_f = blk(I, I, B_LAW_OUT), blk(W, I, B_LAW_F)
    for j in range(n):
        tau[j] = 0.0
    # neck joints: rotational springs with stops
    neck_j, lo, hi = blk(I, I, B_NECK_J), blk(F, I, B_NECK_LO), blk(F, I, B_NECK_HI)
    n_damp, n_stop = sc[SC_N_DAMP], sc[SC_N_STOP_DAMP]
    for kk in range(n_laws):
        dst = law_out[kk]
        if dst < n:
            tau[dst] -= law_f[kk]
    for kk in range(neck_j.size):
        j = neck_j[kk]
        stop = (q[j] > hi[kk]) or (q[j] < lo[kk])
        tau[j] -= (n_damp + (n_stop if stop else 0.0)) * qd[j]
    limb_j, lk, lc, lq0 = blk(I, I, B_LIMB_J), blk(F, I, B_LIMB_K), blk(F, I, B_LIMB_C), blk(F, I, B_LIMB_Q0)
    for kk in range(limb_j.size):
        j = limb_j[kk]
        tau[j] = -lk[kk] * (q[j] - lq0[kk]) - lc[kk] * qd[j]
    # recliner: elastic, perfectly plastic, elastic unloading
    rk, rm = sc[SC_REC_K], sc[SC_REC_M]
    qp = ss[SS_QP]
    m_el = rk * (q[j_rec] - qp)
    if abs(m_el) > ss[SS_M_REC_REACH]:  # the largest trial moment: the yields this run never read (layout.SS)
        ss[SS_M_REC_REACH] = abs(m_el)
    if abs(m_el) > rm:
        m_el = math.copysign(rm, m_el)
        qp = q[j_rec] - m_el / rk
    ss[SS_QP] = qp
    ss[SS_M_REC] = m_el
    tau[j_rec] = -m_el - sc[SC_REC_C] * qd[j_rec]
    slide_j, slide_c = blk(I, I, B_SLIDE_J), blk(F, I, B_SLIDE_C)
    for kk in range(slide_j.size):
        j = slide_j[kk]
        tau[j] -= slide_c[kk] * qd[j]


@njit(cache=True, inline="always")
def _contact_forces(h, F, I, S, W):
    """Every pair's force (its normal law with damping faded in over `ramp`, stick-slip friction), into W; the
    tangential springs' stretch into S. Returns E_PENETRATION when a pair has passed through its surface (the
    deepest: details in S), else OK."""
    m, n_laws = blk(I, I, B_ISCAL)[IS_M], blk(I, I, B_ISCAL)[IS_N_LAWS]
    ss = blk(S, I, B_SSCAL)
    ox, oz, w = blk(W, I, B_OX), blk(W, I, B_OZ), blk(W, I, B_W)
    vx, vz = blk(W, I, B_VX), blk(W, I, B_VZ)
    delta, law_f = blk(W, I, B_DELTA), blk(W, I, B_LAW_F)
    occ, seat = blk(I, I, B_P_OCC), blk(I, I, B_P_SEAT)
    on_seat = blk(F, I, B_P_ON_SEAT)
    px, pz, active = blk(W, I, B_PX), blk(W, I, B_PZ), blk(W, I, B_ACTIVE)
    stx, stz, snx, snz = blk(W, I, B_STX), blk(W, I, B_STZ), blk(W, I, B_SNX), blk(W, I, B_SNZ)
    fxa, fza, fna = blk(W, I, B_FX), blk(W, I, B_FZ), blk(W, I, B_FN)
    damp, inv_ramp, mu = blk(F, I, B_P_DAMP), blk(F, I, B_P_INV_RAMP), blk(F, I, B_P_MU)
    kt, ct, dmax = blk(F, I, B_P_KT), blk(F, I, B_P_CT), blk(F, I, B_P_DMAX)
    u_t = blk(S, I, B_U_T)
    contact_law = n_laws - m  # the contact laws are the bank's last m, in pair order
    worst, worst_j = 0.0, -1
    for j in range(m):
        lo_, ls = occ[j], seat[j]
        vox = vx[lo_] + w[lo_] * (pz[j] - oz[lo_])
        voz = vz[lo_] - w[lo_] * (px[j] - ox[lo_])
        vsx = vx[ls] + w[ls] * (pz[j] - oz[ls])
        vsz = vz[ls] - w[ls] * (px[j] - ox[ls])
        vrx = vox - on_seat[j] * vsx
        vrz = voz - on_seat[j] * vsz
        nx, nz, tx, tz = snx[j], snz[j], stx[j], stz[j]
        dd = -(vrx * nx + vrz * nz)
        vt = vrx * tx + vrz * tz
        ramp = min(delta[j] * inv_ramp[j], 1.0)
        fn = law_f[contact_law + j] + damp[j] * ramp * dd
        act = active[j] > 0.5
        if act:
            fn = max(fn, 0.0)
            u = u_t[j] + vt * h
        else:
            fn = 0.0
            u = 0.0
        ft = -kt[j] * u - ct[j] * vt
        cap = mu[j] * fn
        if abs(ft) > cap:
            ft = math.copysign(cap, ft)
            lim = cap / kt[j]
            u = min(max(u, -lim), lim)
        if not act:
            ft = 0.0
        u_t[j] = u
        fxj = fn * nx + ft * tx
        fzj = fn * nz + ft * tz
        fxa[j], fza[j], fna[j] = fxj, fzj, fn
        over = delta[j] - dmax[j]
        if over > 0.0 and (worst_j < 0 or over > worst):
            worst, worst_j = over, j
    if worst_j >= 0:
        ss[SS_ERR_I] = worst_j
        ss[SS_ERR_A] = delta[worst_j]
        ss[SS_ERR_B] = dmax[worst_j]
        return E_PENETRATION
    return OK


@njit(cache=True, inline="always")
def _first_contact(k, F, I, S, W):
    """The time of the head's first contact with the headrest, once the pulse has started."""
    ss, m = blk(S, I, B_SSCAL), blk(I, I, B_ISCAL)[IS_M]
    if k >= 0 and ss[SS_FIRST_CONTACT] < 0.0:
        is_hr, fna = blk(F, I, B_P_HEADREST), blk(W, I, B_FN)
        for j in range(m):
            if is_hr[j] > 0.5 and fna[j] > 0.0:
                ss[SS_FIRST_CONTACT] = k * blk(F, I, B_SCAL)[SC_DT]
                break


@njit(cache=True)
def step(i, k, a, h, event, record, prev_row, row, q, qd, F, I, S, W, tau, REC):
    """The controllers of one step: joint torques `tau` of the state (q, qd) at step i (pulse step k, sled
    acceleration a, step h). `event` 1: the pulse starts here (the works restart after this step's update);
    `record`: write sample `row` (its start state and loads); `prev_row` >= 0: close that sample with this
    step's velocities. Returns a status code (OK or the instability found; details in S)."""
    isc = blk(I, I, B_ISCAL)
    sc = blk(F, I, B_SCAL)
    ss = blk(S, I, B_SSCAL)
    n, m = isc[IS_N], isc[IS_M]
    mass, iyy = blk(F, I, B_MASS), blk(F, I, B_IYY)
    kinematics(q, qd, F, I, W)
    cgx, cgz, vgx, vgz = blk(W, I, B_CGX), blk(W, I, B_CGZ), blk(W, I, B_VGX), blk(W, I, B_VGZ)
    Mx = 0.0
    for j in range(n):
        Mx += mass[j] * cgx[j]
    qsum = 0.0
    for j in range(n):
        qsum += qd[j]
    if not (math.isfinite(Mx) and math.isfinite(qsum)):
        return E_NAN
    _works(q, Mx, event, prev_row, F, I, S, W, REC)
    contact_geometry(F, I, W)  # then every law of the step, then the joints' own controllers
    _laws(q, F, I, S, W)
    _joint_torques(q, qd, tau, F, I, S, W)
    if record:
        _put(REC, row, I[2 * B_R_TAU], tau)
    relax = sc[SC_RELAX]
    if k < 0 and relax > 0.0:  # dynamic relaxation while settling: a mass-proportional drag field
        w = blk(W, I, B_W)
        for j in range(n):
            add_point_force(tau, j, cgx[j], cgz[j], -relax * mass[j] * vgx[j], -relax * mass[j] * vgz[j],
                            -relax * iyy[j] * w[j], 1.0, F, I, W)
    if _contact_forces(h, F, I, S, W) != OK:
        return E_PENETRATION
    occ, seat, on_seat = blk(I, I, B_P_OCC), blk(I, I, B_P_SEAT), blk(F, I, B_P_ON_SEAT)
    px, pz, fxa, fza = blk(W, I, B_PX), blk(W, I, B_PZ), blk(W, I, B_FX), blk(W, I, B_FZ)
    for j in range(m):  # J^T F of every contact force, on the occupant and, opposite, on the seat
        add_point_force(tau, occ[j], px[j], pz[j], fxa[j], fza[j], 0.0, 1.0, F, I, W)
        if on_seat[j] > 0.5:
            add_point_force(tau, seat[j], px[j], pz[j], fxa[j], fza[j], 0.0, -1.0, F, I, W)
    tsum = 0.0
    for j in range(n):
        tsum += tau[j]
    if not math.isfinite(tsum):
        return E_TAU
    _first_contact(k, F, I, S, W)

    status = OK
    if i % isc[IS_ENERGY_EVERY] == 0:  # the energy account and its guards
        status = _energy(q, F, I, S, W)
    if record:
        _record(row, k, a, q, F, I, S, W, REC)
    q_prev, tau_prev = blk(S, I, B_Q_PREV), blk(S, I, B_TAU_PREV)
    for j in range(n):
        q_prev[j] = q[j]
        tau_prev[j] = tau[j]
    ss[SS_A_PREV], ss[SS_MX_PREV], ss[SS_HAS_PREV] = a, Mx, 1.0
    ss[SS_DV] += a * sc[SC_DT]
    return status


@njit(cache=True)
def advance(i, q, qd, F, I, S, W, tau, REC):
    """Step i of the run's schedule (models/pump.py): n_settle settling steps (k < 0: gravity alone, at the
    settling step), then n_pulse + 2 pulse steps (k = i - n_settle: the pulse starts at k = 0, a sample is
    recorded every `every` steps up to n_pulse, the step after a sample closes it; the last step only closes
    the last sample). The same call of `step` as the plain loop makes, with fewer arguments to pass."""
    isc = blk(I, I, B_ISCAL)
    sc = blk(F, I, B_SCAL)
    k = i - isc[IS_N_SETTLE]
    if k < 0:
        return step(i, k, 0.0, sc[SC_SETTLE_DT], 0, False, -1, -1, q, qd, F, I, S, W, tau, REC)
    every, n_pulse = isc[IS_EVERY], isc[IS_N_PULSE]
    row = k // every if (k % every == 0 and k <= n_pulse) else -1
    prev = (k - 1) // every if (k > 0 and (k - 1) % every == 0) else -1
    return step(i, k, blk(F, I, B_PULSE_A)[k], sc[SC_DT], 1 if k == 0 else 0, row >= 0, prev, row, q, qd, F, I,
                S, W, tau, REC)


@njit(cache=True)
def _energy(q, F, I, S, W):
    isc, sc, ss = blk(I, I, B_ISCAL), blk(F, I, B_SCAL), blk(S, I, B_SSCAL)
    n, m, no, n_laws = isc[IS_N], isc[IS_M], isc[IS_NO], isc[IS_N_LAWS]
    mass, iyy = blk(F, I, B_MASS), blk(F, I, B_IYY)
    vgx, vgz, w, cgz = blk(W, I, B_VGX), blk(W, I, B_VGZ), blk(W, I, B_W), blk(W, I, B_CGZ)
    ke, vg = 0.0, 0.0
    for j in range(n):
        ke += mass[j] * (vgx[j] * vgx[j] + vgz[j] * vgz[j]) + iyy[j] * w[j] * w[j]
        vg += mass[j] * cgz[j]
    ke *= 0.5
    vg *= sc[SC_G]
    law_x, x_max = blk(W, I, B_LAW_X), blk(S, I, B_X_MAX)
    el = 0.0
    for kk in range(n_laws):
        el += stored(kk, law_x[kk], x_max[kk], F, I)
    limb_j, lk, lq0 = blk(I, I, B_LIMB_J), blk(F, I, B_LIMB_K), blk(F, I, B_LIMB_Q0)
    for kk in range(limb_j.size):
        dq = q[limb_j[kk]] - lq0[kk]
        el += 0.5 * lk[kk] * dq * dq
    rk = sc[SC_REC_K]
    m_el = rk * (q[isc[IS_J_REC]] - ss[SS_QP])
    el += 0.5 * m_el * m_el / rk
    u_t, kt = blk(S, I, B_U_T), blk(F, I, B_P_KT)
    for j in range(m):
        el += 0.5 * kt[j] * u_t[j] * u_t[j]
    if ss[SS_HAS_E0] < 0.5:
        ss[SS_E0_K], ss[SS_E0_G], ss[SS_E0_E], ss[SS_HAS_E0] = ke, vg, el, 1.0
    dk, dg, de = ke - ss[SS_E0_K], vg - ss[SS_E0_G], el - ss[SS_E0_E]
    wp, wc = ss[SS_WP], ss[SS_WC]
    ss[SS_EN_K], ss[SS_EN_G], ss[SS_EN_E], ss[SS_EN_W] = ke, dg, de, wp
    ss[SS_EN_D] = -wc - de
    ss[SS_EN_B] = dk + dg - wp - wc
    tol = sc[SC_E_TOL] * (abs(wp) + abs(wc) + abs(dg)) + 1.0  # relative to the energy flows, gravity's too
    if ss[SS_EN_D] < -tol:
        return E_CREATED
    if abs(ss[SS_EN_B]) > tol:
        return E_BALANCE
    return OK


@njit(cache=True)
def _put(REC, row, c0, src):
    for j in range(src.size):
        REC[row, c0 + j] = src[j]


@njit(cache=True)
def _record(row, k, a, q, F, I, S, W, REC):
    """Sample `row`: the state at the start of this step and the loads acting through it."""
    ss = blk(S, I, B_SSCAL)
    _put(REC, row, I[2 * B_R_Q], q)
    _put(REC, row, I[2 * B_R_VGX0], blk(W, I, B_VGX))
    _put(REC, row, I[2 * B_R_VGZ0], blk(W, I, B_VGZ))
    _put(REC, row, I[2 * B_R_CGX], blk(W, I, B_CGX))
    _put(REC, row, I[2 * B_R_CGZ], blk(W, I, B_CGZ))
    _put(REC, row, I[2 * B_R_TH], blk(W, I, B_THETA))
    _put(REC, row, I[2 * B_R_FX], blk(W, I, B_FX))
    _put(REC, row, I[2 * B_R_FZ], blk(W, I, B_FZ))
    _put(REC, row, I[2 * B_R_FN], blk(W, I, B_FN))
    _put(REC, row, I[2 * B_R_PX], blk(W, I, B_PX))
    _put(REC, row, I[2 * B_R_PZ], blk(W, I, B_PZ))
    c0 = I[2 * B_R_X]
    REC[row, c0], REC[row, c0 + 1], REC[row, c0 + 2], REC[row, c0 + 3] = ss[SS_QP], ss[SS_M_REC], a, ss[SS_DV]
    c0 = I[2 * B_R_EN]
    for j in range(6):
        REC[row, c0 + j] = ss[SS_EN_K + j]
    i_hr0 = blk(I, I, B_ISCAL)[IS_I_HR0]
    c0 = I[2 * B_R_HR]
    REC[row, c0], REC[row, c0 + 1] = blk(W, I, B_SAX)[i_hr0], blk(W, I, B_SAZ)[i_hr0]
