"""The FMUs against a plant written independently here: the planar 2-link arm in closed form.

fmu_support/two_link.py writes M, C, g of tests/data/urdf/two_link.urdf by hand (numpy, nothing from
rmc). Checked in three steps:
1. the closed form equals `rmc dynamics` (RNEA, CRBA) at random states within 1e-12 (the terms are O(1)
   N·m and kg·m²: rounding of a few operations);
2. the plant FMU of that URDF driven by a torque table follows the closed form (RK4, same step, torque
   held over the step) within 1e-9 rad over 1 s (two RK4s of the same ODE differ by the rounding of the
   dynamics, ~1e-16 per step), and its x_tip output is the closed-form tool position of its q within
   1e-12 m (a few rounded operations on O(1) m);
3. the controller FMU generated for that URDF, closed around the Python plant (h = T_c), tracks the
   default quintic like `rmc sim` on the same arm: within 1e-8 rad of its positions and 1e-8 N·m of its
   torques for every controller (the difference is rounding of two dynamics codes fed back through a
   stable loop, ~1e-13 here; 1e-8 would still flag a wrong sign or a missing term, which shows at 1e-3).
"""

import json

import numpy as np
import pytest

from fmu_support import build, params, two_link
from fmu_support.master import closed_loop, quintic_reference
from fmu_support.slave import Slave


def rmc_dynamics(samples, tmp_path):
    f = tmp_path / "samples.json"
    f.write_text(json.dumps({"samples": samples}))
    out = build.run_rmc("dynamics", *build.TWO_LINK, "--samples", f).stdout
    return json.loads(out)["samples"]


def test_closed_form_equals_rmc_dynamics(tmp_path):
    rng = np.random.default_rng(7)
    states = [(rng.uniform(-2, 2, 2), rng.uniform(-3, 3, 2)) for _ in range(10)]
    got = rmc_dynamics([{"q": list(q), "v": list(v), "a": [0.0, 0.0]} for q, v in states], tmp_path)
    for (q, v), s in zip(states, got):
        np.testing.assert_allclose(np.array(s["M"]), two_link.mass_matrix(q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(np.array(s["g"]), two_link.gravity(q), rtol=0, atol=1e-12)
        nle = two_link.coriolis(q, v) + two_link.gravity(q)
        np.testing.assert_allclose(np.array(s["nle"]), nle, rtol=0, atol=1e-12)


def test_plant_fmu_follows_the_closed_form():
    plant = Slave(build.fmu("plant", "two_link"), "plant2")
    try:
        plant.init({})
        q0 = np.array(plant.fmu.getReal(plant.vrs("q")))
        py = two_link.TwoLinkPlant(q0)
        h = 1e-3
        vr_q, vr_qd, vr_tau = plant.vrs("q"), plant.vrs("qd"), plant.vrs("tau")
        vr_x = plant.vrs("x_tip", 3)
        worst = worst_x = 0.0
        for k in range(1000):
            t = k * h
            # gravity compensation plus a small swing (0.3 N.m, 0.01 N.m): the arm moves, within its limits
            tau = list(two_link.gravity(py.q) + np.array([0.3 * np.sin(3 * t), 0.01 * np.sin(2 * t)]))
            plant.fmu.setReal(vr_tau, tau)
            plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            py.step(tau, t, h)
            q, qd = plant.fmu.getReal(vr_q), plant.fmu.getReal(vr_qd)
            worst = max(worst, np.abs(np.array(q) - py.q).max(), np.abs(np.array(qd) - py.qd).max() * h)
            # the tip output is the tool frame's position, the closed-form kinematics of the FMU's own q
            x = np.array(plant.fmu.getReal(vr_x))
            worst_x = max(worst_x, np.abs(x - two_link.tool_position(q)).max())
        assert np.abs(py.q - q0).max() > 0.02, "the torque table moves the arm (not a trivial rest)"
        assert worst <= 1e-9, f"plant FMU vs closed form: {worst:.3e} rad"
        assert worst_x <= 1e-12, f"x_tip vs the closed-form tool position: {worst_x:.3e} m"
    finally:
        plant.free()


@pytest.mark.parametrize("law", build.controller_names())
def test_controller_fmu_against_the_python_plant(law):
    sim = build.rmc_sim(law, arm="two_link")
    ctrl = Slave(build.fmu("controller", "two_link"), "ctrl2")
    try:
        ctrl.init({"controller": law, **params.external(ctrl)})
        h = float(ctrl.md.defaultExperiment.stepSize)
        ref = quintic_reference(sim.q_ref[0], sim.q_ref[-1])
        res = closed_loop(ctrl, two_link.TwoLinkPlant(sim.q[0]), len(sim.t), h, reference=ref)
    finally:
        ctrl.free()
    dq, dtau = np.abs(res.q - sim.q).max(), np.abs(res.tau - sim.tau).max()
    assert dq <= 1e-8, f"{law}: |q - q_sim| = {dq:.3e} rad"
    assert dtau <= 1e-8, f"{law}: |tau - tau_sim| = {dtau:.3e} N.m"
    # and it tracks: the last tick's error is what rmc sim reports for that law on this arm (to 1e-8)
    assert abs(np.linalg.norm(res.q[-1] - res.q_ref[-1]) - np.linalg.norm(sim.q[-1] - sim.q_ref[-1])) <= 1e-8


def test_plant_fmu_discards_a_step_that_leaves_the_limits():
    """Free fall (zero torque) from the horizontal: the elbow swings past its limit (2.5 rad + 10 % of the
    range) within 1 s; that fmi2DoStep returns fmi2Discard naming the joint, the state stays at the last
    good communication point, fmi2GetRealStatus(LastSuccessfulTime) says which (exactly: t0 + whole
    ticks), and the Python plant, stepped alike, is past the limit there too."""
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import fmi2LastSuccessfulTime

    plant = Slave(build.fmu("plant", "two_link"), "fall", logging_on=True)
    py = two_link.TwoLinkPlant()
    h = 1e-3
    try:
        plant.init({})
        for k in range(2000):
            t = k * h
            try:
                plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            except FMICallException as e:
                assert e.status == 2, f"status {e.status} (expected discard)"
                break
            py.step([0.0, 0.0], t, h)
        else:
            raise AssertionError("the free fall never left the limits")
        assert plant.fmu.getRealStatus(fmi2LastSuccessfulTime) == k * h
        py.step([0.0, 0.0], t, h)
        assert np.abs(py.q).max() > 2.5 + 0.1 * 5.0, f"the closed form is past the limit too: {py.q}"
        assert any("limit" in m and ("elbow" in m or "shoulder" in m) for _, _, m in plant.messages), plant.messages
        q_held = np.array(plant.fmu.getReal(plant.vrs("q")))
        assert np.abs(q_held).max() <= 3.0, f"outputs are the last good state: {q_held}"
    finally:
        plant.free()
