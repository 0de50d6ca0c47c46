"""The step loop: a thin pump between the engine and the controllers.

Each step reads the joint state from PyBullet (one call), hands it to the controllers (the compiled kernel of
models/kernel.py, or its plain numpy twin models/reference.py), writes their joint torques and the inertial
field back and steps the engine. The loop itself only settles the occupant (dynamic relaxation under gravity,
checked for rest), places the headrest once settled, and turns a status code of the controllers into the error
that says what went unstable.
"""
from __future__ import annotations

import time

import numpy as np

from . import kernel as kn
from . import layout as lay
from .errors import InstabilityError


def _error(scene, code, k, h, S, I):
    ss = lay.view(S, I, "sscal")
    g = {name: ss[lay.SS.index(name)] for name in lay.SS}
    t = f"t = {k * h:.4f} s"
    if code == lay.E_NAN:
        return InstabilityError(f"simulation unstable at {t}: non-finite state (NaN)")
    if code == lay.E_TAU:
        return InstabilityError(f"simulation unstable at {t}: non-finite joint load")
    if code == lay.E_PENETRATION:
        name = scene.pairs.names[int(g["err_i"])]
        return InstabilityError(f"penetration through a surface at {t}: {name} ({g['err_a'] * 1000:.0f} mm > "
                                f"delta_max {g['err_b'] * 1000:.0f} mm)")
    if code == lay.E_CREATED:
        return InstabilityError(f"runaway energy at {t}: the controllers created {-g['en_d']:.1f} J (pulse work "
                                f"{g['wp']:.1f} J)")
    return InstabilityError(f"runaway energy at {t}: the integration gained {g['en_b']:.1f} J (pulse work "
                            f"{g['wp']:.1f} J); the time step is too large for the stiffest law")


def _settle_check(scene, q, qd):
    T, cfg = scene.tree, scene.cfg
    fr = T.frames(q)
    vel = T.velocities(fr, qd)
    cgx, cgz = T.to_world(fr, T.all, T.com[:, 0], T.com[:, 1])
    vgx, vgz = T.point_velocity(fr, vel, T.all, cgx, cgz)
    speed = max(np.hypot(vgx, vgz).max(), 0.1 * np.abs(vel[0]).max())
    limit = float(cfg.solver.settle_speed)
    if speed > limit:
        raise InstabilityError(
            f"occupant did not settle: a body point still moves at {speed:.3g} m/s after solver.settle_time = "
            f"{cfg.solver.settle_time} s (limit solver.settle_speed = {limit} m/s); lengthen the settling")
    return fr


def run(scene, settled=None, settle_only=False, step=None):
    """Settle (or resume from `settled`), then the pulse; the Result, or the settled state with `settle_only`.

    `step`: the controllers with the kernel's `step` signature (models.reference.ReferenceStep, a test's twin);
    by default the compiled kernel, called through `kernel.advance`, which makes the same calls of `step` with
    the schedule's arguments worked out inside (fewer arguments to pass a step)."""
    from .engine import drop, pb, world

    T = scene.tree
    n = T.n
    F, I, S, W = scene.F.copy(), scene.I, scene.S.copy(), scene.W.copy()
    REC = np.zeros(scene.rec_shape)
    n_settle, n_pulse = scene.n_settle, scene.n_pulse
    g = scene.g
    cid = world()  # the process's client, its world emptied
    scene.client = cid
    ok = False
    timing = scene.timing = {"settle_steps": 0, "pulse_steps": 0, "settle_s": 0.0, "pulse_s": 0.0}
    try:
        pb.setPhysicsEngineParameter(fixedTimeStep=scene.settle_dt, numSubSteps=0, deterministicOverlappingPairs=1,
                                     physicsClientId=cid)
        body = T.build(pb, cid)
        idx = list(range(n))
        raised = np.flatnonzero(scene.settle_iyy != T.iyy)

        def inertia(values):  # settling inertias (Scene._settle_inertia) in the engine and the controllers
            lay.view(F, I, "iyy")[:] = values
            for j in raised:
                v = max(float(values[j]), 1e-9)
                pb.changeDynamics(body, int(j), localInertiaDiagonal=[v, v, v], physicsClientId=cid)

        if settled is None:
            inertia(scene.settle_iyy)
        q, qd, tau = np.zeros(n), np.zeros(n), np.zeros(n)
        start = 0
        if settled is not None:  # resume at the end of settling
            if len(settled["q"]) != n or len(settled["S"]) != len(S):
                raise ValueError("settled state of another scene: its joints or contact pairs differ")
            for j in range(n):
                pb.resetJointState(body, j, float(settled["q"][j]), float(settled["qd"][j]), physicsClientId=cid)
            S[:] = settled["S"]
            start = n_settle
        arrays = (F, I, S, W, tau, REC)
        # settling: gravity alone (constant: set once), the headrest not yet there
        pb.setGravity(0.0, 0.0, -g, physicsClientId=cid)
        t0 = time.perf_counter()
        _steps(scene, pb, cid, body, idx, range(start, n_settle), q, qd, arrays, step, read_first=True)
        timing["settle_s"], timing["settle_steps"] = time.perf_counter() - t0, n_settle - start

        js = pb.getJointStates(body, idx, physicsClientId=cid)
        q[:] = [x[0] for x in js]
        qd[:] = [x[1] for x in js]
        fr = _settle_check(scene, q, qd)
        settled_state = dict(q=q.copy(), qd=qd.copy(), S=S.copy())
        if settle_only:
            ok = True
            return settled_state
        if settled is None:
            inertia(T.iyy)  # the true inertias for the pulse
        back, face = scene.place_headrest(fr, F)
        ref = dict(theta=fr[0].copy(), q=q.copy(), qp=float(lay.view(S, I, "sscal")[lay.SS.index("qp")]),
                   head_back=back, headrest_face=face)
        pb.setPhysicsEngineParameter(fixedTimeStep=scene.dt, physicsClientId=cid)
        # the pulse; one step past the end closes the last sample. Its first step uses the state just read.
        t0 = time.perf_counter()
        _steps(scene, pb, cid, body, idx, range(n_settle, n_settle + n_pulse + 2), q, qd, arrays, step,
               read_first=False, field=scene.pulse_a)
        timing["pulse_s"], timing["pulse_steps"] = time.perf_counter() - t0, n_pulse + 2
        ok = True
    finally:
        scene.client = None  # the client is the process's: the scene lets go of it
        if not ok:  # an error (or an interrupt) mid-run: the next run starts in a new physics server
            drop()
    scene.settled_state = settled_state
    from .record import finish

    return finish(scene, REC, S, ref)


def _steps(scene, pb, cid, body, idx, steps, q, qd, arrays, step, read_first, field=None):
    """The pump over `steps` (indices of the run's schedule): read the joint state (one call), the controllers,
    write the torques, the inertial field of the pulse (`field`: sled acceleration by pulse step; None while
    settling, whose gravity is set once), step the engine."""
    F, I, S, W, tau, REC = arrays
    get, setm, stepsim, setg = pb.getJointStates, pb.setJointMotorControlArray, pb.stepSimulation, pb.setGravity
    TORQUE = pb.TORQUE_CONTROL
    g = -scene.g
    first = steps.start
    if step is not None:  # the controllers of a test or the plain numpy twin: the plain schedule
        return _steps_plain(scene, pb, cid, body, idx, steps, q, qd, arrays, step, read_first, field)
    advance = kn.advance
    tl = tau.tolist
    n_settle, h = scene.n_settle, (scene.settle_dt if first < scene.n_settle else scene.dt)
    # the field's x component by step as Python floats (the same doubles the engine got from numpy before)
    gx = None if field is None else (-field[:len(steps)]).tolist()
    skip = not read_first
    for i in steps:
        if skip:  # the first step uses the state just read
            skip = False
        else:
            js = get(body, idx, cid)
            q[:] = [x[0] for x in js]
            qd[:] = [x[1] for x in js]
        code = advance(i, q, qd, F, I, S, W, tau, REC)
        if code:
            raise _error(scene, code, i - n_settle, h, S, I)
        setm(body, idx, TORQUE, forces=tl(), physicsClientId=cid)
        if gx is not None:
            setg(gx[i - first], 0.0, g, cid)
        stepsim(cid)


def _steps_plain(scene, pb, cid, body, idx, steps, q, qd, arrays, step, read_first, field):
    """The same pump with the schedule's arguments worked out here, for any `step` of the kernel's signature."""
    F, I, S, W, tau, REC = arrays
    n_settle, n_pulse, every = scene.n_settle, scene.n_pulse, scene.every
    get, setm, stepsim, setg = pb.getJointStates, pb.setJointMotorControlArray, pb.stepSimulation, pb.setGravity
    TORQUE = pb.TORQUE_CONTROL
    first = steps.start

    def row_of(k):
        return k // every if (k % every == 0 and 0 <= k <= n_pulse) else -1

    for i in steps:
        if read_first or i != first:
            js = get(body, idx, physicsClientId=cid)
            q[:] = [x[0] for x in js]
            qd[:] = [x[1] for x in js]
        k = i - n_settle
        if k < 0:
            h = scene.settle_dt
            code = step(i, k, 0.0, h, 0, False, -1, -1, q, qd, F, I, S, W, tau, REC)
        else:
            h = scene.dt
            row = row_of(k)
            code = step(i, k, scene.pulse_a[k], h, 1 if k == 0 else 0, row >= 0, row_of(k - 1) if k else -1, row,
                        q, qd, F, I, S, W, tau, REC)
        if code:
            raise _error(scene, code, k, h, S, I)
        setm(body, idx, TORQUE, forces=tau.tolist(), physicsClientId=cid)
        if field is not None:
            setg(-field[i - first], 0.0, -scene.g, physicsClientId=cid)
        stepsim(physicsClientId=cid)
