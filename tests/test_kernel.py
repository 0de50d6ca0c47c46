"""The compiled step (models/kernel.py) against its plain numpy twin (models/reference.py)."""
import numpy as np
import pytest

from conftest import make_cfg
from models import kernel as kn
from models.reference import ReferenceStep
from models.scene import Scene

SHORT = ("solver.settle_time=0.05", "solver.duration=0.01", "solver.settle_speed=100")  # 200 settling steps (still
# moving: its rest check off), 201 pulse steps
VARIANTS = [(), ("seatback=advanced",), ("headrest=locked",), ("headrest=rigid",), ("neck=biofidelic",),
            ("neck=hybrid3",), ("seatback=advanced", "neck=biofidelic", "k_joint=stiff", "d_x=near")]


class Twin:
    """Calls the kernel and the reference on copies of the same state each step and keeps the largest
    relative differences of the joint torques, the controller state and the recorded samples."""

    def __init__(self, scene):
        self.ref = ReferenceStep(scene)
        self.worst = {"tau": 0.0, "S": 0.0, "REC": 0.0}
        self.steps = 0

    @staticmethod
    def _rel(a, b):
        scale = max(np.abs(b).max(), 1e-300)
        return float(np.abs(a - b).max() / scale)

    def __call__(self, i, k, a, h, event, record, prev_row, row, q, qd, F, I, S, W, tau, REC):
        S2, W2, REC2, tau2 = S.copy(), W.copy(), REC.copy(), tau.copy()
        c2 = self.ref(i, k, a, h, event, record, prev_row, row, q, qd, F, I, S2, W2, tau2, REC2)
        c1 = kn.step(i, k, a, h, event, record, prev_row, row, q, qd, F, I, S, W, tau, REC)
        assert c1 == c2
        for key, x, y in (("tau", tau, tau2), ("S", S, S2), ("REC", REC, REC2)):
            self.worst[key] = max(self.worst[key], self._rel(x, y))
        self.steps += 1
        return c1


@pytest.mark.parametrize("over", VARIANTS, ids=lambda o: " ".join(o) or "default")
def test_kernel_matches_the_numpy_step(over):
    scene = Scene(make_cfg(*SHORT, *over))
    twin = Twin(scene)
    scene.run(step=twin)
    assert twin.steps > 400
    for key, v in twin.worst.items():
        assert v < 1e-12, (key, v)


def test_whole_run_indicators_match_the_numpy_step():
    cfg = make_cfg("seatback=advanced", "neck=biofidelic")
    a = Scene(cfg).run().indicators
    s = Scene(cfg)
    b = s.run(step=ReferenceStep(s)).indicators
    for key in ("head_angle", "my_inf", "fx_inf", "my_sup", "fx_sup", "nic", "headrest_contact_time"):
        assert a[key] == pytest.approx(b[key], rel=1e-9, abs=1e-12), key


def test_the_kernel_refuses_a_layout_it_was_not_compiled_for():
    """numba's disk cache follows the kernel's own file: a changed models/layout.py must come with a change of the
    kernel (its LAYOUT_DIGEST), or the cached kernel would run with the old block indices."""
    import subprocess
    import sys

    from conftest import ROOT

    code = ("import models.layout as L; L.SS = L.SS + ('extra',)\n"
            "try:\n    import models.kernel\nexcept ImportError as e:\n    print(e)")
    p = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert "models/layout.py changed" in p.stdout and "LAYOUT_DIGEST" in p.stdout, p.stdout + p.stderr
    from models import layout

    assert kn.LAYOUT_DIGEST == layout.digest()
    assert [layout.SS_QP, layout.B_MASS, layout.B_R_HR] == [0, 0, len(layout.ALL) - 1]
