"""A co-simulation master over two FMU2Slave instances, and the default quintic reference.

The loop order is the issue's: get the plant's q, qd → set the controller's inputs → get tau → set the
plant's tau → step both, with t_k = t0 + k h computed (never accumulated), so with h = T_c it is the loop of
`rmc sim` (core/src/simulation.rs) without delay: the torque computed from the measurement at t_k acts
over [t_k, t_k+1).
"""

import time

import numpy as np


def quintic_reference(q_start, q_goal, motion=2.0):
    """The default run's reference of rmc-core: the quintic q_start → q_goal in `motion` s, then held.

    The arithmetic is rmc-core's (trajectory/quintic.rs, `blend`, Sequence, JointTrajectory::sample_into)
    in the same order, so the samples are bit-identical to what `rmc sim` feeds its controller.
    Returns f(t) -> (q, qd, qdd) as lists.
    """
    q_start, q_goal = [float(x) for x in q_start], [float(x) for x in q_goal]
    n, T = len(q_start), float(motion)

    def s(tau):
        return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))

    def sample(t):
        if t < T and t >= 0.0:
            tau = t / T
            u = 1.0 - tau
            ds, dds = 30.0 * tau * tau * u * u, 60.0 * tau * u * (1.0 - 2.0 * tau)
            q, qd, qdd = [], [], []
            for a, b in zip(q_start, q_goal):
                q.append(a + (b - a) * s(tau) if tau <= 0.5 else b - (b - a) * s(1.0 - tau))
                qd.append((b - a) * ds / T)
                qdd.append((b - a) * dds / (T * T))
            return q, qd, qdd
        if t < 0.0:
            return list(q_start), [0.0] * n, [0.0] * n
        return list(q_goal), [0.0] * n, [0.0] * n

    return sample


class Result:
    """Per-tick arrays of a closed-loop run: t, q, qd (plant outputs at t_k), tau, e_norm, V, saturated."""

    def __init__(self, n):
        self.n = n
        self._rows = {k: [] for k in ("t", "q", "qd", "q_ref", "tau", "e_norm", "V", "saturated")}
        self.wall_time_s = 0.0

    def append(self, **row):
        for k, v in row.items():
            self._rows[k].append(v)

    def finish(self):
        for k, v in self._rows.items():
            setattr(self, k, np.array(v, dtype=float))
        return self


def closed_loop(ctrl, plant, ticks, h, reference=None, t0=0.0, diagnostics=True):
    """Runs `ticks` communication steps of size h.

    ctrl: a Slave of the controller FMU (initialized); plant: a Slave of the plant FMU, or any object with
    `outputs() -> (q, qd)` and `step(tau, t, h)` (the independent Python plant). `reference(t)` gives
    (q_ref, qd_ref, qdd_ref) set as the controller's inputs; None uses the FMU's built-in trajectory
    (its q_ref inputs are then not set).
    """
    n = ctrl.n
    vr_q, vr_qd, vr_tau = ctrl.vrs("q"), ctrl.vrs("qd"), ctrl.vrs("tau")
    vr_in = vr_q + vr_qd
    if reference is not None:
        vr_in = vr_in + ctrl.vrs("q_ref") + ctrl.vrs("qd_ref") + ctrl.vrs("qdd_ref")
    diag = [ctrl.vr(x) for x in ("e_norm", "V") if ctrl.has(x)] if diagnostics else []
    sat = ctrl.vars.get("saturated") if diagnostics else None
    fmu_plant = hasattr(plant, "fmu")
    if fmu_plant:
        p_q, p_qd, p_tau = plant.vrs("q"), plant.vrs("qd"), plant.vrs("tau")
        p_out = p_q + p_qd
    res = Result(n)
    start = time.perf_counter()
    for k in range(ticks):
        t = t0 + k * h
        if fmu_plant:
            y = plant.fmu.getReal(p_out)
            q, qd = y[:n], y[n:]
        else:
            q, qd = plant.outputs()
        u = list(q) + list(qd)
        q_ref = None
        if reference is not None:
            q_ref, qd_ref, qdd_ref = reference(t)
            u += q_ref + qd_ref + qdd_ref
        ctrl.fmu.setReal(vr_in, u)
        tau = ctrl.fmu.getReal(vr_tau)
        d = ctrl.fmu.getReal(diag) if diag else [np.nan, np.nan]
        s = np.nan
        if sat is not None:
            s = ctrl.fmu.getBoolean([sat.valueReference])[0] if sat.type == "Boolean" else \
                ctrl.fmu.getInteger([sat.valueReference])[0]
        if fmu_plant:
            plant.fmu.setReal(p_tau, tau)
        ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        if fmu_plant:
            plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        else:
            plant.step(tau, t, h)
        res.append(t=t, q=list(q), qd=list(qd), q_ref=q_ref if q_ref is not None else [np.nan] * n,
                   tau=list(tau), e_norm=d[0], V=d[1] if len(d) > 1 else np.nan, saturated=float(s))
    res.wall_time_s = time.perf_counter() - start
    return res.finish()
