"""The plain numpy step: the controllers of one step with the vectorised functions of models/planar.py,
contact.py and laws.py. The compiled kernel (models/kernel.py `step`) is held to it in the tests; it has the
kernel's call signature, so `Scene.run(step=ReferenceStep(scene))` runs a whole simulation on it."""
from __future__ import annotations

import math

import numpy as np

from . import contact as ct
from . import layout as lay
from .laws import Hysteresis, rotational_springs


class ReferenceStep:
    def __init__(self, scene):
        self.sc = scene
        T = scene.tree
        self.AT = T.A.T.copy()
        p = scene.pairs
        self.on_seat = (~p.fixed).astype(float)
        # contact forces act on the occupant link and, opposite, on the seat link: one ancestry matrix
        self.ALT = (T.A[p.occ_link] - T.A[p.seat_idx] * self.on_seat[:, None]).T.copy()
        self.hyst = Hysteresis(scene.laws, scene.law_loss, scene.law_ku)
        self.n_nk, self.n_sl = scene.neck_bank.n, scene.slide_bank.n

    def __call__(self, i, k, a, h, event, record, prev_row, row, q, qd, F, I, S, W, tau, REC):
        sc, T, p = self.sc, self.sc.tree, self.sc.pairs
        ss = lay.view(S, I, "sscal")
        g = {nm: j for j, nm in enumerate(lay.SS)}
        iyy = lay.view(F, I, "iyy")  # the settling's inertias while settling (models/pump.py)
        fr = T.frames(q)
        vel = T.velocities(fr, qd)
        cgx, cgz = T.to_world(fr, T.all, T.com[:, 0], T.com[:, 1])
        vgx, vgz = T.point_velocity(fr, vel, T.all, cgx, cgz)
        Mx = T.mass @ cgx
        if not (math.isfinite(Mx) and math.isfinite(qd.sum())):
            return lay.E_NAN
        R = {name: lay.rview(REC, I, name) for name in lay.R_BLOCKS}
        self._works(q, Mx, event, prev_row, vgx, vgz, ss, g, S, I, R)

        enabled = lay.view(F, I, "p_enabled") > 0.5
        cx, cz = T.to_world(fr, p.occ_link, p.cx, p.cz)
        sw = ct.surfaces_world(p, fr)
        hr_face = (sw[0][sc.i_hr0], sw[1][sc.i_hr0])
        delta, px, pz, active, sw = ct.geometry(p, cx, cz, sw, enabled)
        x_max = lay.view(S, I, "x_max")
        x = np.concatenate([q[sc.occ.neck_joints], q[sc.j_terms], delta])
        load, x_max[:] = self.hyst.load(x, x_max)
        m_rec, qp = self._joint_torques(q, qd, tau, load, ss, g)
        if record:
            R["r_tau"][row] = tau
        relax = float(sc.cfg.solver.settle_damping)
        if k < 0 and relax > 0:
            tau += T.generalized(fr, self.AT, cgx, cgz, -relax * T.mass * vgx, -relax * T.mass * vgz,
                                 -relax * iyy * vel[0])
        vox, voz = T.point_velocity(fr, vel, p.occ_link, px, pz)
        vsx, vsz = T.point_velocity(fr, vel, p.seat_idx, px, pz)
        u_t = lay.view(S, I, "u_t")
        on = self.on_seat
        fx, fz, u_t[:], fn = ct.forces(p, delta, active, vox - on * vsx, voz - on * vsz, sw, u_t, h,
                                       load[self.n_nk + self.n_sl:])
        if (delta > p.delta_max).any():
            j = int(np.argmax(delta - p.delta_max))
            ss[g["err_i"]], ss[g["err_a"]], ss[g["err_b"]] = j, delta[j], p.delta_max[j]
            return lay.E_PENETRATION
        tau += T.generalized(fr, self.ALT, px, pz, fx, fz)
        if not math.isfinite(tau.sum()):
            return lay.E_TAU
        if k >= 0 and ss[g["first_contact"]] < 0 and fn[sc.i_headrest].any():
            ss[g["first_contact"]] = k * sc.dt

        status = lay.OK
        if i % sc.energy_every == 0:
            status = self._energy(q, x, x_max, qp, (vgx, vgz, cgz, vel[0], iyy), u_t, ss, g)
        if record:
            for name, v in (("r_q", q), ("r_vgx0", vgx), ("r_vgz0", vgz), ("r_cgx", cgx), ("r_cgz", cgz),
                            ("r_th", fr[0]), ("r_fx", fx), ("r_fz", fz), ("r_fn", fn), ("r_px", px), ("r_pz", pz)):
                R[name][row] = v
            R["r_x"][row] = (qp, m_rec, a, ss[g["dv"]])
            R["r_en"][row] = ss[g["en_k"]:g["en_b"] + 1]
            R["r_hr"][row] = hr_face
        lay.view(S, I, "q_prev")[:], lay.view(S, I, "tau_prev")[:] = q, tau
        ss[g["a_prev"]], ss[g["mx_prev"]], ss[g["has_prev"]] = a, Mx, 1.0
        ss[g["dv"]] += a * sc.dt
        return status

    @staticmethod
    def _works(q, Mx, event, prev_row, vgx, vgz, ss, g, S, I, R) -> None:
        """The works of the step that just ended, the close of its sample, the works' restart at the pulse."""
        q_prev, tau_prev = lay.view(S, I, "q_prev"), lay.view(S, I, "tau_prev")
        if ss[g["has_prev"]] > 0.5:
            ss[g["wp"]] -= ss[g["a_prev"]] * (Mx - ss[g["mx_prev"]])
            ss[g["wc"]] += tau_prev @ (q - q_prev)
        if prev_row >= 0:
            R["r_vgx1"][prev_row], R["r_vgz1"][prev_row] = vgx, vgz
        if event == 1:
            ss[g["wp"]], ss[g["wc"]], ss[g["has_e0"]] = 0.0, 0.0, 0.0

    def _joint_torques(self, q, qd, tau, load, ss, g):
        """tau of the joints' own controllers (neck, limbs, recliner, slides); (recliner moment, its set)."""
        from .laws import recliner

        sc, occ, cfg, n_nk = self.sc, self.sc.occ, self.sc.cfg, self.n_nk
        tau[:] = 0.0
        nj = occ.neck_joints
        tau[nj] = rotational_springs(q[nj], qd[nj], load[:n_nk], float(cfg.neck.damping),
                                     float(cfg.neck.stop_damping), sc.neck_lo, sc.neck_hi)
        lj = occ.limb_joints
        tau[lj] = -occ.limb_k * (q[lj] - sc.limb_q0) - occ.limb_c * qd[lj]
        seat = sc.seat
        ss[g["m_rec_reach"]] = max(ss[g["m_rec_reach"]], abs(seat.recliner_k * (q[sc.j_rec] - ss[g["qp"]])))
        tau[sc.j_rec], m_rec, qp = recliner(q[sc.j_rec], qd[sc.j_rec], ss[g["qp"]], seat.recliner_k,
                                            seat.recliner_m, seat.recliner_c)
        ss[g["qp"]], ss[g["m_rec"]] = qp, m_rec
        np.add.at(tau, sc.j_terms, -load[n_nk:n_nk + self.n_sl])  # a slide's law terms add up
        js = sc.j_slides
        tau[js] -= sc.slide_c * qd[js]
        return m_rec, qp

    def _energy(self, q, x, x_max, qp, motion, u_t, ss, g) -> int:
        """The energy account and its guards (models/kernel.py `_energy`); `motion`: (vgx, vgz, cgz, w, iyy)."""
        sc, T, occ, seat, p = self.sc, self.sc.tree, self.sc.occ, self.sc.seat, self.sc.pairs
        vgx, vgz, cgz, w, iyy = motion
        lj = occ.limb_joints
        ke = 0.5 * np.sum(T.mass * (vgx * vgx + vgz * vgz) + iyy * w * w)
        vg = sc.g * (T.mass @ cgz)
        m_el = seat.recliner_k * (q[sc.j_rec] - qp)
        el = (self.hyst.stored(x, x_max).sum() + 0.5 * np.sum(occ.limb_k * (q[lj] - sc.limb_q0) ** 2)
              + 0.5 * m_el * m_el / seat.recliner_k + 0.5 * np.sum(p.k_t * u_t * u_t))
        if ss[g["has_e0"]] < 0.5:
            ss[g["e0_k"]], ss[g["e0_g"]], ss[g["e0_e"]], ss[g["has_e0"]] = ke, vg, el, 1.0
        dk, dg, de = ke - ss[g["e0_k"]], vg - ss[g["e0_g"]], el - ss[g["e0_e"]]
        wp, wc = ss[g["wp"]], ss[g["wc"]]
        ss[g["en_k"]], ss[g["en_g"]], ss[g["en_e"]], ss[g["en_w"]] = ke, dg, de, wp
        ss[g["en_d"]] = -wc - de
        ss[g["en_b"]] = dk + dg - wp - wc
        tol = float(sc.cfg.solver.energy_tolerance) * (abs(wp) + abs(wc) + abs(dg)) + 1.0
        if ss[g["en_d"]] < -tol:
            return lay.E_CREATED
        if abs(ss[g["en_b"]]) > tol:
            return lay.E_BALANCE
        return lay.OK
