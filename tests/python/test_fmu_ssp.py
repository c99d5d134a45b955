"""The controller and plant FMUs as an SSP system run by fmpy.ssp.simulation.simulate_ssp.

The .ssp (fmu_support/ssp.py) connects plant q[i], qd[i] → controller q[i], qd[i] and controller tau[i] →
plant tau[i]; these are every input either component declares in the system (fmpy sets each declared
input every step, 0 until a connection writes it). The reference comes from the controller FMU's built-in
trajectory source (the default quintic), its q_ref inputs not declared.

fmpy's master steps every component, then copies outputs to inputs: the torque a plant step uses was
read after the controller's previous step, from the measurement of the step before — one period of
delay, as `rmc sim --delay-cycles 1` models. Two differences remain, so this is not equality:
* fmpy starts every connection at 0: the first tick sees q = 0 instead of q_start (a kick of a few ms);
* the torque is read after the controller's step to t_k, so it is computed from the measurement of
  t_k-1 but with the built-in reference of t_k and the state after tick k-1 (direct feedthrough of the
  current time), where rmc sim's delayed torque used the reference of t_k-1: the feedforward leads by
  one tick.
Measured (2026-12-15): after 0.5 s the plant positions stay within 4.7e-4 rad (computed torque) and
4.9e-4 rad (PD + gravity) of `rmc sim --delay-cycles 1`'s, the final errors are 5e-14 and 3.6e-6 rad.
Asserted: SSP_TOL = 1e-3 rad after 0.5 s (twice the measured, well under the 0.5 rad move: a missing
connection or a sign error shows at > 1e-2) and FINAL_TOL = 1e-4 rad at 3 s (converged: 1 s of hold).
"""

import numpy as np
import pytest

from fmu_support import build, params
from fmu_support.slave import Slave
from fmu_support.ssp import parameter_set, write_ssp

SSP_TOL = 1e-3  # rad, after 0.5 s
FINAL_TOL = 1e-4  # rad, ‖q_ref − q‖ at 3 s


@pytest.mark.parametrize("law", ["computed-torque", "pd-gravity"])
def test_ssp_converges_near_rmc_sim_with_one_cycle_delay(tmp_path, law):
    ctrl_path, plant_path = build.fmu("controller"), build.fmu("plant")
    probe = Slave(ctrl_path, "probe")
    try:
        n, h = probe.n, float(probe.md.defaultExperiment.stepSize)
        law_value = probe.enum_value("controller", law)
        builtin = {}
        if probe.has(params.BUILTIN_TRAJECTORY):
            builtin = {f"controller.{params.BUILTIN_TRAJECTORY}": (
                "Integer", probe.enum_value(params.BUILTIN_TRAJECTORY, params.BUILTIN_QUINTIC))}
    finally:
        probe.free()
    joints = range(1, n + 1)
    ctrl_conn = [(f"{v}[{i}]", "input", "Real") for v in ("q", "qd") for i in joints] + [
        (f"tau[{i}]", "output", "Real") for i in joints]
    plant_conn = [(f"tau[{i}]", "input", "Real") for i in joints] + [
        (f"{v}[{i}]", "output", "Real") for v in ("q", "qd") for i in joints]
    links = [("plant", f"{v}[{i}]", "controller", f"{v}[{i}]") for v in ("q", "qd") for i in joints] + [
        ("controller", f"tau[{i}]", "plant", f"tau[{i}]") for i in joints]
    path = write_ssp(
        tmp_path / "arm.ssp",
        {"controller": (ctrl_path, ctrl_conn), "plant": (plant_path, plant_conn)},
        links,
        {"controller.controller": ("Integer", law_value), **builtin},
    )
    sim = build.rmc_sim(law, extra=("--delay-cycles", "1"))
    from fmpy.ssp.simulation import simulate_ssp

    stop = sim.t[-1] + h  # the same 3000 ticks
    out = simulate_ssp(str(path), stop_time=stop, step_size=h, parameter_set=parameter_set(path))
    # row k holds the outputs after the step from t_k, i.e. the plant at t_k+1
    q = np.column_stack([out[f"plant.q[{i}]"] for i in joints])
    m = min(len(q), len(sim.q) - 1)
    q, q_sim, q_ref = q[:m], sim.q[1 : m + 1], sim.q_ref[1 : m + 1]
    t = sim.t[1 : m + 1]
    assert m >= len(sim.q) - 2, f"simulate_ssp ran {len(out)} steps for {len(sim.q)} ticks"
    settled = t >= 0.5
    dev = np.abs(q[settled] - q_sim[settled]).max()
    final = np.linalg.norm(q[-1] - q_ref[-1])
    assert dev <= SSP_TOL, f"{law}: SSP vs rmc sim --delay-cycles 1 after 0.5 s: {dev:.3e} rad > {SSP_TOL}"
    assert final <= FINAL_TOL, f"{law}: final error {final:.3e} rad > {FINAL_TOL}"
    print(f"{law}: SSP vs rmc sim --delay-cycles 1: max {dev:.3e} rad after 0.5 s, final error {final:.3e} rad")
