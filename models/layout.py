"""The kernel's array layout: the names of the blocks of its four flat arrays (floats `F`, integers `I`, state
`S`, scratch `W`) and of the recording `REC`, the names of the scalars inside the blocks `scal`, `iscal` and
`sscal`, and their indices as plain module constants (`B_<BLOCK>`, `SC_<NAME>`, `IS_<NAME>`, `SS_<NAME>`), which
numba's compiled kernel (models/kernel.py) reads as compile-time constants. `Layout` packs a scene's numbers into
the arrays (a block's start and length sit in the header of `I`); `view` and `rview` are a block on the Python side.

The constants are written out (a reader, a linter and numba see each one); the checks at the end hold them to
the names. numba's on-disk cache is invalidated by a change of the kernel's own file only, not of this one: the
kernel carries this layout's `digest()` and refuses to import with another (models/kernel.py LAYOUT_DIGEST), so
changing the layout means touching the kernel, which recompiles it.
"""
from __future__ import annotations

import hashlib

import numpy as np

# ----------------------------------------------------------------------------- block names
# floats (constants of the scene; the headrest face and the enabled flags change once, after settling)
F_BLOCKS = (
    "mass", "iyy", "off_x", "off_z", "axis_x", "axis_z", "com_x", "com_z", "is_rev",  # tree (n)
    "bx", "by", "bslope", "bcum",  # law bank: tables (L), segment slopes (L), cumulative energy (L + 1)
    "h_loss", "h_ku",  # hysteresis of every law (foam energy-loss ratio; plastic unloading slope, N/m)
    "neck_lo", "neck_hi",  # neck ranges of motion (rad)
    "limb_k", "limb_c", "limb_q0",
    "slide_c",  # slide damping, one per slide joint
    "p_cx", "p_cz", "p_r", "p_ax", "p_az", "p_tx", "p_tz", "p_nx", "p_nz", "p_s0", "p_s1",  # pairs (m)
    "p_damp", "p_inv_ramp", "p_mu", "p_kt", "p_ct", "p_dmax", "p_orient", "p_on_seat", "p_enabled",
    "p_headrest",  # 1 for the head/headrest pairs
    "scal",  # scalars, see SC_*
    "pulse_a",  # sled acceleration at every pulse step (n_pulse + 2), m/s^2
)
I_BLOCKS = (
    "parent",  # tree (n)
    "bstart", "bzero",  # law bank: first node of each law (laws + 1), node of x = 0
    "neck_j", "limb_j", "slide_j",  # joint indices
    "law_in",  # input of every law: its joint index (< n) or n + pair index (contacts)
    "law_out",  # where every law's load goes: joint index, or n + pair index
    "p_occ", "p_seat",  # pairs (m): occupant link, seat link (merged tree index; 0 when fixed)
    "iscal",  # integer scalars, see IS_*
)
S_BLOCKS = ("sscal", "q_prev", "tau_prev", "u_t", "x_max")  # state: scalars (SS_*), arrays
W_BLOCKS = (  # scratch
    "theta", "ox", "oz", "axx", "axz", "dx", "dz", "w", "vx", "vz", "cgx", "cgz", "vgx", "vgz",  # n
    "law_x", "law_f",  # laws
    "cx", "cz", "sax", "saz", "stx", "stz", "snx", "snz", "delta", "px", "pz", "active", "fx", "fz", "fn",  # m
)
W_PAIR = ("cx", "cz", "sax", "saz", "stx", "stz", "snx", "snz", "delta", "px", "pz", "active", "fx", "fz", "fn")
# recording columns (per sample row): blocks of n (joints) or m (pairs), and scalars
R_BLOCKS = ("r_q", "r_tau", "r_vgx0", "r_vgz0", "r_vgx1", "r_vgz1", "r_cgx", "r_cgz", "r_th",
            "r_fx", "r_fz", "r_fn", "r_px", "r_pz", "r_x", "r_en", "r_hr")  # r_x: qp, m_rec, a, dv; r_en: 6 energies; r_hr: 2

_ALL = F_BLOCKS + I_BLOCKS + S_BLOCKS + W_BLOCKS + R_BLOCKS
ALL = F_BLOCKS + I_BLOCKS + S_BLOCKS + W_BLOCKS + R_BLOCKS
NB = len(ALL)

# ----------------------------------------------------------------------------- scalars inside blocks
# float scalars (F block "scal")
SC = ("rec_k", "rec_m", "rec_c", "n_damp", "n_stop_damp", "relax", "g", "e_tol", "settle_dt", "dt")
# int scalars (I block "iscal")
IS = ("n", "m", "no", "j_rec", "n_laws", "every", "energy_every", "n_pulse", "i_hr0", "n_settle")
# state scalars (S block "sscal"); m_rec_reach: the largest elastic trial moment |k (q - q_plastic)| the recliner
# has reached (before its yield cap), so a run knows which yield moments it never read (pipeline/runs/cache.py)
SS = ("qp", "wp", "wc", "mx_prev", "a_prev", "has_prev", "dv", "e0_k", "e0_g", "e0_e", "has_e0",
      "en_k", "en_g", "en_e", "en_w", "en_d", "en_b", "first_contact", "err_a", "err_b", "err_i", "m_rec",
      "m_rec_reach")
EN_KEYS = ("energy_kinetic", "energy_gravity", "energy_elastic", "work_pulse", "energy_dissipated",
           "energy_balance")


# status codes returned by the kernel
OK, E_NAN, E_PENETRATION, E_TAU, E_CREATED, E_BALANCE = 0, 1, 2, 3, 4, 5

# ----------------------------------------------------------------------------- the indices, written out
# blocks (their order in ALL)
B_MASS = 0
B_IYY = 1
B_OFF_X = 2
B_OFF_Z = 3
B_AXIS_X = 4
B_AXIS_Z = 5
B_COM_X = 6
B_COM_Z = 7
B_IS_REV = 8
B_BX = 9
B_BY = 10
B_BSLOPE = 11
B_BCUM = 12
B_H_LOSS = 13
B_H_KU = 14
B_NECK_LO = 15
B_NECK_HI = 16
B_LIMB_K = 17
B_LIMB_C = 18
B_LIMB_Q0 = 19
B_SLIDE_C = 20
B_P_CX = 21
B_P_CZ = 22
B_P_R = 23
B_P_AX = 24
B_P_AZ = 25
B_P_TX = 26
B_P_TZ = 27
B_P_NX = 28
B_P_NZ = 29
B_P_S0 = 30
B_P_S1 = 31
B_P_DAMP = 32
B_P_INV_RAMP = 33
B_P_MU = 34
B_P_KT = 35
B_P_CT = 36
B_P_DMAX = 37
B_P_ORIENT = 38
B_P_ON_SEAT = 39
B_P_ENABLED = 40
B_P_HEADREST = 41
B_SCAL = 42
B_PULSE_A = 43
B_PARENT = 44
B_BSTART = 45
B_BZERO = 46
B_NECK_J = 47
B_LIMB_J = 48
B_SLIDE_J = 49
B_LAW_IN = 50
B_LAW_OUT = 51
B_P_OCC = 52
B_P_SEAT = 53
B_ISCAL = 54
B_SSCAL = 55
B_Q_PREV = 56
B_TAU_PREV = 57
B_U_T = 58
B_X_MAX = 59
B_THETA = 60
B_OX = 61
B_OZ = 62
B_AXX = 63
B_AXZ = 64
B_DX = 65
B_DZ = 66
B_W = 67
B_VX = 68
B_VZ = 69
B_CGX = 70
B_CGZ = 71
B_VGX = 72
B_VGZ = 73
B_LAW_X = 74
B_LAW_F = 75
B_CX = 76
B_CZ = 77
B_SAX = 78
B_SAZ = 79
B_STX = 80
B_STZ = 81
B_SNX = 82
B_SNZ = 83
B_DELTA = 84
B_PX = 85
B_PZ = 86
B_ACTIVE = 87
B_FX = 88
B_FZ = 89
B_FN = 90
B_R_Q = 91
B_R_TAU = 92
B_R_VGX0 = 93
B_R_VGZ0 = 94
B_R_VGX1 = 95
B_R_VGZ1 = 96
B_R_CGX = 97
B_R_CGZ = 98
B_R_TH = 99
B_R_FX = 100
B_R_FZ = 101
B_R_FN = 102
B_R_PX = 103
B_R_PZ = 104
B_R_X = 105
B_R_EN = 106
B_R_HR = 107
# float scalars (SC), integer scalars (IS), state scalars (SS)
SC_REC_K = 0
SC_REC_M = 1
SC_REC_C = 2
SC_N_DAMP = 3
SC_N_STOP_DAMP = 4
SC_RELAX = 5
SC_G = 6
SC_E_TOL = 7
SC_SETTLE_DT = 8
SC_DT = 9
IS_N = 0
IS_M = 1
IS_NO = 2
IS_J_REC = 3
IS_N_LAWS = 4
IS_EVERY = 5
IS_ENERGY_EVERY = 6
IS_N_PULSE = 7
IS_I_HR0 = 8
IS_N_SETTLE = 9
SS_QP = 0
SS_WP = 1
SS_WC = 2
SS_MX_PREV = 3
SS_A_PREV = 4
SS_HAS_PREV = 5
SS_DV = 6
SS_E0_K = 7
SS_E0_G = 8
SS_E0_E = 9
SS_HAS_E0 = 10
SS_EN_K = 11
SS_EN_G = 12
SS_EN_E = 13
SS_EN_W = 14
SS_EN_D = 15
SS_EN_B = 16
SS_FIRST_CONTACT = 17
SS_ERR_A = 18
SS_ERR_B = 19
SS_ERR_I = 20
SS_M_REC = 21
SS_M_REC_REACH = 22


def _check() -> None:
    """Every name has its constant and every constant its place; the names are unique."""
    g = globals()
    for prefix, names in (("B_", ALL), ("SC_", SC), ("IS_", IS), ("SS_", SS)):
        assert len(set(names)) == len(names), f"{prefix}: a name appears twice"
        written = {k for k in g if k.startswith(prefix) and k.isupper()}
        assert written == {prefix + n.upper() for n in names}, f"{prefix}: constants and names differ"
        assert all(g[prefix + n.upper()] == k for k, n in enumerate(names)), f"{prefix}: a constant is misplaced"
    assert set(W_PAIR) <= set(W_BLOCKS)


_check()


def digest() -> str:
    """The layout's fingerprint: its names in order (the indices follow from them) and the status codes."""
    text = repr((F_BLOCKS, I_BLOCKS, S_BLOCKS, W_BLOCKS, R_BLOCKS, SC, IS, SS, OK, E_NAN, E_PENETRATION,
                                        E_TAU, E_CREATED, E_BALANCE))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class Layout:
    """Named blocks packed into the kernel's flat arrays: `add(name, values)`, then `build()`."""

    def __init__(self):
        self.blocks = {}

    def add(self, name, values):
        if name not in ALL:
            raise KeyError(f"unknown kernel block {name}")
        self.blocks[name] = np.asarray(values)

    def build(self, n_rows: int, cols: dict):
        """(F, I, S, W, REC) with every block in place; `cols`: size of each recording block per row."""
        header = np.zeros(2 * NB, np.int64)

        def pack(names, dtype, base, default_len):
            parts, pos = [], base
            for name in names:
                v = self.blocks.get(name)
                if v is None:
                    v = np.zeros(default_len(name), dtype)
                v = np.asarray(v, dtype).ravel()
                k = ALL.index(name)
                header[2 * k], header[2 * k + 1] = pos, v.size
                parts.append(v)
                pos += v.size
            return np.concatenate(parts) if parts else np.zeros(0, dtype)

        F = pack(F_BLOCKS, np.float64, 0, lambda nm: 0)
        ints = pack(I_BLOCKS, np.int64, 2 * NB, lambda nm: 0)
        S = pack(S_BLOCKS, np.float64, 0, lambda nm: 0)
        W = pack(W_BLOCKS, np.float64, 0, lambda nm: 0)
        pos = 0
        for name in R_BLOCKS:
            k = ALL.index(name)
            header[2 * k], header[2 * k + 1] = pos, cols[name]
            pos += cols[name]
        I = np.concatenate([header, ints])
        REC = np.zeros((max(n_rows, 1), pos))
        return F, I, S, W, REC


def view(arr, I, name):
    """Block `name` of `arr` (Python side)."""
    k = ALL.index(name)
    s = int(I[2 * k])
    return arr[s:s + int(I[2 * k + 1])]


def rview(REC, I, name):
    k = ALL.index(name)
    s = int(I[2 * k])
    return REC[:, s:s + int(I[2 * k + 1])]
