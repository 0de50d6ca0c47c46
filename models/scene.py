"""One sled scene: data in (a valid config, models.schema.validate checked at the stage's edge), bodies and arrays
out; `Scene.run()` steps it.

Building composes the occupant (models/occupant.py), the seat (models/seatback.py) and the headrest
(models/headrest.py) into one planar tree (links 0..no-1 the occupant, no.. the seat), the contact pairs, and one
bank of every tabulated law (neck joints, seat slides, contacts) with their hysteresis, and packs them into the
flat arrays of the compiled step (models/kernel.py). The PyBullet multibody of the tree integrates the dynamics;
nothing collides inside the engine: every contact is ours.

The sled frame is the simulation frame. The pulse acts as the uniform inertial field -a(t) added to gravity (one
`setGravity` call a step: exact for rigid bodies, and it reaches every moving body). The run (models/pump.py)
settles the occupant under gravity, places the headrest, applies the pulse and records; models/record.py turns
the recorded samples into the channels of models/channels.py.
"""
from __future__ import annotations

import numpy as np

from . import contact as ct
from . import headrest as hr
from . import layout as lay
from . import neck as neckmod
from . import occupant as occmod
from . import plain as plainmod
from . import pulse as pulsemod
from . import seatback as seatmod
from .errors import ConfigError
from .laws import Bank, one_sided
from .planar import Tree
from .record import Result


def _pairs(specs, circles) -> ct.Pairs:
    cf = [s["cfg"] for s in specs]
    share = np.array([s.get("share", 1.0) for s in specs])  # one point's share of a distributed interface
    return ct.Pairs(
        names=[s["name"] for s in specs],
        occ_link=np.array([circles[s["circle"]][0] for s in specs]),
        centre=np.array([circles[s["circle"]][1] for s in specs]),
        radius=np.array([circles[s["circle"]][2] for s in specs]),
        seat_link=np.array([s["seat_link"] for s in specs]),
        a=np.array([s["a"] for s in specs], float),
        t=np.array([s["t"] for s in specs], float),
        nrm=np.array([s["n"] for s in specs], float),
        s0=np.array([s["s0"] for s in specs], float),
        s1=np.array([s["s1"] for s in specs], float),
        law=Bank([one_sided(s["law"]) for s in specs]),
        damping=np.array([c.damping for c in cf]) * share,
        ramp=np.array([c.ramp for c in cf]),
        mu=np.array([c.mu for c in cf]),
        k_t=np.array([c.k_t for c in cf]) * share,
        c_t=np.array([c.c_t for c in cf]) * share,
        delta_max=np.array([c.delta_max for c in cf]),
    )


BUILD_READS = ("solver", "pulse", "occupant", "neck", "seatback", "design", "headrest")  # the groups the build reads

_LAST: list = []  # [(content key, Scene)]: the scene `scene_of` built last


def scene_of(cfg) -> "Scene":
    """The scene of a valid config, built once for a run: the precheck (pipeline/frame/checks.check_sim), the run
    and its kinematics figure ask for it in turn and share the one built last for a config of the same content (a
    scene runs any number of times: a run steps copies of its arrays). A run's Result carries its scene."""
    import json

    from omegaconf import DictConfig, OmegaConf

    try:  # a DictConfig's plain values directly (copying it into a new one first cost 60 ms a run)
        plain = OmegaConf.to_container(cfg if isinstance(cfg, DictConfig) else OmegaConf.create(cfg), resolve=True)
        key = json.dumps(plain, sort_keys=True, default=str)
    except Exception:  # noqa: BLE001  (a config OmegaConf cannot take as a whole: its own scene)
        return Scene(cfg)
    if not (_LAST and _LAST[0][0] == key):
        _LAST[:] = [(key, Scene(cfg, plain=plain))]
    scene = _LAST[0][1]
    scene.cfg = cfg  # the caller's config object (of the same content)
    return scene


class Scene:
    """The built scene of a valid config: `cfg` is taken as given (the stage's edge validated it once; code that
    builds a scene from an unchecked config calls models.schema.validate first)."""

    def __init__(self, cfg, plain=None):
        """`plain`: the config's `OmegaConf.to_container(resolve=True)` if the caller has it (`scene_of`)."""
        self.cfg = cfg  # the caller's config; the build reads its plain view (models/plain.py)
        cfg = plainmod.view(cfg, BUILD_READS, plain)
        s = cfg.solver
        self.dt, self.g = float(s.dt), float(s.gravity)
        self.settle_dt = float(s.settle_dt)
        self.n_settle = int(round(s.settle_time / self.settle_dt))
        self.n_pulse = int(round(s.duration / self.dt))
        self.every = max(1, int(round(1.0 / (s.sample_rate * self.dt))))
        self.sample_rate = 1.0 / (self.every * self.dt)  # the rate actually sampled (a whole number of steps)
        self.energy_every = max(1, int(round(1e-3 / self.dt)))  # in steps; settling checks as often
        self.pulse = pulsemod.make(cfg.pulse)
        self.pulse_a = self.pulse(np.arange(self.n_pulse + 2) * self.dt)

        self.occ = occmod.build(cfg.occupant, cfg.neck)
        to = self.occ.tree
        fr = to.frames(to.q0)
        circles_w = {}
        for k, (l, c, r) in self.occ.circles.items():
            x, z = to.to_world(fr, np.array([l]), np.array([c[0]]), np.array([c[1]]))
            circles_w[k] = (l, np.array([x[0], z[0]]), r)
        self.seat = seatmod.build(cfg.seatback, cfg.design, circles_w)
        self.head_circles = [c for c in self.occ.circles if c.startswith("head")]
        self.headrest_link = hr.attach(cfg.headrest, self.seat, self.head_circles, circles_w)
        self.seat.check_inertia()  # every part carved out of the seatback's assembly
        self.seat.tree = Tree(self.seat.links)
        specs = self.seat.pairs
        self.pairs = _pairs(specs, self.occ.circles)
        self.i_headrest = np.array([s["name"] == "head_headrest" for s in specs])
        self.i_hr0 = int(np.flatnonzero(self.i_headrest)[0])  # a head/headrest pair: its segment origin is the face
        self.interfaces = list(dict.fromkeys(self.pairs.names))  # contact interfaces, in pair order
        self.iface = np.array([[n == f for n in self.pairs.names] for f in self.interfaces], float)
        self.slide_names = [name for name, _ in self.seat.slides]
        self.slide_c = np.array([c for _, c in self.seat.slides])
        self.slide_bank = Bank([t["table"] for t in self.seat.terms])  # the slides' law terms
        self.neck_bank, self.neck_lo, self.neck_hi = neckmod.joint_laws(cfg.neck)
        self._sub_c7 = to.A[:, self.occ.j_lower] > 0  # everything above the lower neck section
        self._m_occ = float(to.mass.sum())
        self.limb_q0 = self._one_g_preset()
        # occupant and seat stepped as one multibody: links 0..no-1 the occupant, no.. the seat
        self.tree = Tree.merge(to, self.seat.tree)
        self.no = to.n
        self.pairs.seat_idx = self.no + self.pairs.seat_idx
        self.j_rec = self.no  # the recliner: the seatback's joint
        self.j_slides = np.arange(self.no + 1, self.no + 1 + len(self.slide_names))
        self.j_terms = np.array([self.no + 1 + self.slide_names.index(t["slide"]) for t in self.seat.terms])
        self._check_initial_contact(cfg)
        # every tabulated law of a step in one bank: neck joints, slides, contacts (their order in the kernel)
        self.laws = Bank.concat(self.neck_bank, self.slide_bank, self.pairs.law)
        n, m = self.tree.n, self.pairs.m
        self.law_in = np.concatenate([self.occ.neck_joints, self.j_terms, n + np.arange(m)]).astype(np.int64)
        nn = self.neck_bank.n  # hysteresis of each law (0: elastic): seat terms and contacts
        self.law_loss = np.concatenate([np.zeros(nn), [t["loss"] for t in self.seat.terms],
                                        [s["cfg"].loss for s in specs]])
        self.law_ku = np.concatenate([np.zeros(nn), [t["ku"] for t in self.seat.terms], np.zeros(m)])
        self.settle_iyy = self._settle_inertia()
        self._check_steps(cfg)
        self._pack(cfg)
        self.client = None

    # ------------------------------------------------------------------ arrays of the kernel
    def _pack(self, cfg):
        T, p, occ = self.tree, self.pairs, self.occ
        n, m = T.n, p.m
        L = lay.Layout()
        for name, v in (("mass", T.mass), ("iyy", T.iyy), ("off_x", T.off_x), ("off_z", T.off_z),
                        ("axis_x", T.axis_x), ("axis_z", T.axis_z), ("com_x", T.com[:, 0]), ("com_z", T.com[:, 1]),
                        ("is_rev", T.is_rev), ("parent", T.parent)):
            L.add(name, v)
        b = self.laws
        L.add("bx", b.xu)
        L.add("by", b.y)
        L.add("bslope", b.slope)
        L.add("bcum", b._cum)
        L.add("bzero", b._zero)
        L.add("bstart", b.start)
        L.add("h_loss", self.law_loss)
        L.add("h_ku", self.law_ku)
        L.add("neck_lo", self.neck_lo)
        L.add("neck_hi", self.neck_hi)
        L.add("neck_j", occ.neck_joints)
        L.add("limb_j", occ.limb_joints)
        L.add("limb_k", occ.limb_k)
        L.add("limb_c", occ.limb_c)
        L.add("limb_q0", self.limb_q0)
        L.add("slide_j", self.j_slides)
        L.add("slide_c", self.slide_c)
        L.add("law_in", self.law_in)
        L.add("law_out", self.law_in)
        L.add("p_occ", p.occ_link)
        L.add("p_seat", p.seat_idx)
        for name, v in (("p_cx", p.cx), ("p_cz", p.cz), ("p_r", p.radius), ("p_s0", p.s0), ("p_s1", p.s1),
                        ("p_damp", p.damping), ("p_inv_ramp", p.inv_ramp), ("p_mu", p.mu), ("p_kt", p.k_t),
                        ("p_ct", p.c_t), ("p_dmax", p.delta_max), ("p_orient", p.orient),
                        ("p_on_seat", (~p.fixed).astype(float)), ("p_headrest", self.i_headrest.astype(float))):
            L.add(name, v)
        self._set_surfaces(L)
        L.add("p_enabled", (~self.i_headrest).astype(float))  # the headrest takes part once it is placed
        s = cfg.solver
        sc = np.zeros(len(lay.SC))
        for k, v in (("rec_k", self.seat.recliner_k), ("rec_m", self.seat.recliner_m),
                     ("rec_c", self.seat.recliner_c), ("n_damp", float(cfg.neck.damping)),
                     ("n_stop_damp", float(cfg.neck.stop_damping)), ("relax", float(s.settle_damping)),
                     ("g", self.g), ("e_tol", float(s.energy_tolerance)), ("settle_dt", self.settle_dt),
                     ("dt", self.dt)):
            sc[lay.SC.index(k)] = v
        L.add("scal", sc)
        L.add("pulse_a", self.pulse_a)
        isc = np.zeros(len(lay.IS), np.int64)
        for k, v in (("n", n), ("m", m), ("no", self.no), ("j_rec", self.j_rec), ("n_laws", b.n),
                     ("every", self.every), ("energy_every", self.energy_every), ("n_pulse", self.n_pulse),
                     ("i_hr0", self.i_hr0), ("n_settle", self.n_settle)):
            isc[lay.IS.index(k)] = v
        L.add("iscal", isc)
        ss = np.zeros(len(lay.SS))
        ss[lay.SS.index("first_contact")] = -1.0
        L.add("sscal", ss)
        for name, size in (("q_prev", n), ("tau_prev", n), ("u_t", m), ("x_max", b.n)):
            L.add(name, np.zeros(size))
        for name in lay.W_BLOCKS:
            L.add(name, np.zeros(b.n if name.startswith("law") else (m if name in lay.W_PAIR else n)))
        cols = {name: (m if name in ("r_fx", "r_fz", "r_fn", "r_px", "r_pz") else n) for name in lay.R_BLOCKS}
        cols.update(r_x=4, r_en=6, r_hr=2)
        self.n_rows = len(range(0, self.n_pulse + 1, self.every))
        self.F, self.I, self.S, self.W, rec = L.build(self.n_rows, cols)
        self.rec_shape = rec.shape  # a run records into its own zeros of this shape (models/pump.py)

    def _set_surfaces(self, L=None, F=None):
        """The pairs' segments (origin, tangent, normal in the seat link frame) into the kernel's arrays (the
        layout being built, or the float array F of a run)."""
        p = self.pairs
        vals = (("p_ax", p.a[:, 0]), ("p_az", p.a[:, 1]), ("p_tx", p.t[:, 0]), ("p_tz", p.t[:, 1]),
                ("p_nx", p.nrm[:, 0]), ("p_nz", p.nrm[:, 1]))
        for name, v in vals:
            if L is not None:
                L.add(name, v)
            else:
                lay.view(F, self.I, name)[:] = v

    # ------------------------------------------------------------------ run
    def run(self, settled: dict | None = None, step=None) -> Result:
        """The run. `settled`: the state `settle()` returned for a config that differs from this one at most in
        what the settling does not read (pipeline/runs/cache.py SETTLE_FREE): the run starts from it, bit-identical to
        settling here. `step`: the controllers (default the compiled kernel; models.reference.ReferenceStep)."""
        from .pump import run

        return run(self, settled=settled, step=step)

    def settle(self, step=None) -> dict:
        """Settle only; the state at the end of settling, for `run(settled=...)`."""
        from .pump import run

        return run(self, settle_only=True, step=step)

    def close(self):
        from .engine import pb

        if self.client is not None and pb.isConnected(self.client):
            pb.disconnect(self.client)
        self.client = None

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    # ------------------------------------------------------------------ pieces
    def _one_g_preset(self):
        """Neutral angles of the limb joints set "to 1 g": the free arms hold their own weight in the seated
        posture (shoulder and elbow springs preloaded by the gravity moment there). Joints whose limbs rest on
        the seat (hip, knee, ankle) and the lumbar joint keep a zero neutral angle."""
        to, occ = self.occ.tree, self.occ
        fr = to.frames(to.q0)
        cgx, cgz = to.com_world(fr)
        gen = to.generalized(fr, to.A.T, cgx, cgz, np.zeros(to.n), -to.mass * self.g)
        q0 = np.zeros(len(occ.limb_joints))
        for n, j in enumerate(occ.limb_joints):
            if to.links[j].name in ("upper_arm", "lower_arm"):
                q0[n] = gen[j] / occ.limb_k[n]
        return q0

    def _check_initial_contact(self, cfg):
        """No occupant circle may start inside a seat surface (the headrest is placed later)."""
        fr = self.tree.frames(np.zeros(self.tree.n))
        p = self.pairs
        cx, cz = self.tree.to_world(fr, p.occ_link, p.cx, p.cz)
        delta, _, _, active, _ = ct.geometry(p, cx, cz, ct.surfaces_world(p, fr), ~self.i_headrest)
        if (delta > 0).any():
            j = int(np.argmax(delta))
            raise ConfigError(f"seatback.gap = {cfg.seatback.gap:g}: the occupant would start {delta[j] * 1000:.1f} mm "
                              f"inside the seat ({p.names[j]}); accepted range [0, 0.05] m")

    def _settle_inertia(self) -> np.ndarray:
        """Pitch inertias while settling: the neck vertebrae's raised so that their stiffest mode (adjacent
        segments on the steepest law or stop, stiffness 4 k) turns at most 0.2 rad a settling step. Dynamic
        relaxation reaches the same rest state whatever the inertias (rest is a static equilibrium, and weights
        do not depend on inertia); with the vertebrae's own 3.5e-5 kg m^2 the neck would ring at the edge of
        stability at the settling step, which is five times the pulse step."""
        iyy = self.tree.iyy.copy()
        n = self.cfg.neck
        k = float(n.stop_stiffness)
        for law in self.neck_bank.tables:
            x, y = law
            k = max(k, float(np.max(np.abs(np.diff(y) / np.diff(x)))))
        needed = 4.0 * k * (self.settle_dt / 0.2) ** 2
        for j in self.occ.neck_joints[:-1]:  # the vertebrae; the head is heavy enough
            iyy[j] = max(iyy[j], needed)
        return iyy

    def stable_steps(self) -> list[tuple[str, float]]:
        """(part, largest stable step in s) of every seat and contact spring: an explicit step is stable below
        2 / w (sqrt(1 + z^2) - z) for the spring's steepest slope k on the smaller mass it moves (w^2 = k / m,
        z the damping ratio); the neck has its own check (models.neck.stable_step)."""
        T, p, seat = self.tree, self.pairs, self.seat
        out = []
        slope = np.abs(self.laws.slope)

        def limit(k, m, c):
            w = np.sqrt(k / m)
            z = c / (2.0 * np.sqrt(k * m))
            return float(2.0 / w * (np.sqrt(1.0 + z * z) - z))

        nn = self.neck_bank.n
        for t, term in enumerate(seat.terms):
            kk = nn + t
            k = float(slope[self.laws._lo[kk]:self.laws._hi[kk] + 1].max())
            j = self.j_terms[t]
            if k > 0:
                out.append((f"slide {term['slide']}", limit(k, T.mass[j], self.slide_c[j - self.no - 1])))
        for q in range(p.m):
            kk = nn + len(seat.terms) + q
            k = float(slope[self.laws._lo[kk]:self.laws._hi[kk] + 1].max())
            mo = T.mass[p.occ_link[q]]
            m = mo if p.fixed[q] else mo * T.mass[p.seat_idx[q]] / (mo + T.mass[p.seat_idx[q]])
            out.append((f"contact {p.names[q]}", limit(k, m, p.damping[q])))
        sb = seat.links[0]
        inertia = sb.iyy + sb.mass * float(np.dot(sb.com, sb.com))
        out.append(("recliner", limit(seat.recliner_k, inertia, seat.recliner_c)))
        return out

    def _check_steps(self, cfg):
        """Both steps (settling, pulse) within the stability limit of the stiffest seat or contact spring, with a
        margin of 0.5 for the coupling to the rest of the scene."""
        part, lim = min(self.stable_steps(), key=lambda x: x[1])
        for key, h in (("solver.settle_dt", self.settle_dt), ("solver.dt", self.dt)):
            if h > 0.5 * lim:
                raise ConfigError(f"{key} = {h:g}: above the stability limit of the stiffest spring ({part}); "
                                  f"accepted range (0, {0.5 * lim:.3g}] s")

    def circle_world(self, fr, name):
        li, c, r = self.occ.circles[name]
        x, z = self.occ.tree.to_world(fr, np.array([li]), np.array([c[0]]), np.array([c[1]]))
        return np.array([x[0], z[0]]), r

    def headrest_face(self, fr):
        """The headrest face `design.d_x.distance` behind the settled head (frames `fr` of the merged tree):
        (origin, tangent, normal) in the headrest link's frame, then the face point and the rearmost head point
        in the sled frame."""
        cfg, j0 = self.cfg, self.no + self.headrest_link
        cr = [self.circle_world(fr, c) for c in self.head_circles]
        th, org = (fr[0][j0], np.array([fr[1][j0], fr[2][j0]])) if self.headrest_link >= 0 else (0.0, np.zeros(2))
        a, t, n, f0, back, _ = hr.place(cfg.headrest, cfg.design.d_x.distance, [c for c, _ in cr],
                                        [r for _, r in cr], th, org)
        return a, t, n, f0, back

    def set_headrest_face(self, a, t, n):
        """Give the headrest's pairs their face (link frame)."""
        j = self.i_headrest
        self.pairs.a[j], self.pairs.t[j], self.pairs.nrm[j] = a, t, n

    def place_headrest(self, fr, F):
        """Put the headrest face `design.d_x.distance` behind the settled head (frames `fr` of the merged tree)
        and let its pairs take part (in the run's float array F); returns (rearmost head point, face point) in
        the sled frame."""
        a, t, n, f0, back = self.headrest_face(fr)
        self.set_headrest_face(a, t, n)
        j = self.i_headrest
        self._set_surfaces(F=F)
        lay.view(F, self.I, "p_enabled")[j] = 1.0
        return back, f0
