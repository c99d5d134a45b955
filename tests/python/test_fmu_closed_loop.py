"""The controller FMU coupled to the plant FMU in a Python master (fmpy.fmi2.FMU2Slave) equals `rmc sim`.

For every controller of the FMU's `controller` Enumeration, on the bundled Panda (fingers locked), the
default quintic run (3 s at T_c = 1 ms), in the issue's order (plant q, qd → controller inputs → tau →
plant tau → step both) with h = T_c: the plant positions, the torques and the controller's reported error
equal the CSV of `rmc sim --controller NAME` (same settings) within 1e-9 (rad; N·m relative to
max(1, |τ|)). Both run the same rmc-core code on the same numbers, so they should agree to rounding; 1e-9
is the issue's bound and leaves room only for a different summation order, not for a different loop (a
one-tick shift of the torque changes q by ~1e-6 rad within the first 100 ms).

The reference is fed to the controller's q_ref/qd_ref/qdd_ref inputs from fmu_support.master's copy of
rmc-core's quintic, which is checked here to be bit-identical to the q_ref column rmc sim wrote.
Also with a 20 % model error (controller FMU `model_error`) and an unknown 1.5 kg payload (plant FMU
`payload`) against `rmc sim --model-error 0.2 --payload 1.5`.
"""

import numpy as np
import pytest

from fmu_support import build, params
from fmu_support.master import closed_loop, quintic_reference
from fmu_support.slave import Slave

TOL = 1e-9


@pytest.fixture(scope="module")
def fmus():
    return build.fmu("controller"), build.fmu("plant")


def test_enumeration_lists_every_cli_controller(fmus):
    """The `controller` parameter's items are exactly the CLI names of `rmc sim --list`, in that order."""
    ctrl = Slave(fmus[0], "enum")
    try:
        assert ctrl.enum_items("controller") == list(build.controller_names())
    finally:
        ctrl.free()


def run_pair(fmus, law, sim, ctrl_params=None, plant_params=None):
    ctrl, plant = Slave(fmus[0], "controller"), Slave(fmus[1], "plant")
    try:
        h = ctrl.md.defaultExperiment.stepSize
        assert float(h) == pytest.approx(1e-3, abs=0), "DefaultExperiment stepSize is T_c = 1 ms (rmc sim's --rate 1000)"
        ctrl.init({"controller": law, **params.external(ctrl), **(ctrl_params or {})})
        plant.init(plant_params or {})
        ref = quintic_reference(sim.q_ref[0], sim.q_ref[-1])
        return closed_loop(ctrl, plant, len(sim.t), float(h), reference=ref)
    finally:
        ctrl.free()
        plant.free()


def compare(res, sim, law):
    assert res.q.shape == sim.q.shape
    # the reference the FMU got is the one rmc sim used, bit for bit
    np.testing.assert_array_equal(res.q_ref, sim.q_ref)
    np.testing.assert_array_equal(res.t, sim.t)
    dq = np.abs(res.q - sim.q).max()
    dtau = (np.abs(res.tau - sim.tau) / np.maximum(1.0, np.abs(sim.tau))).max()
    assert dq <= TOL, f"{law}: max |q_fmu - q_sim| = {dq:.3e} rad > {TOL}"
    assert dtau <= TOL, f"{law}: max |tau_fmu - tau_sim| / max(1, |tau|) = {dtau:.3e} > {TOL}"
    if not np.isnan(res.e_norm).all():
        de = np.abs(res.e_norm - sim.e_norm).max()
        assert de <= TOL, f"{law}: e_norm differs by {de:.3e}"
    if not np.isnan(res.saturated).all():
        # the FMU reports saturation per tick (Boolean or a count); rmc sim counts joints
        np.testing.assert_array_equal(res.saturated > 0, sim.saturated > 0)


@pytest.mark.parametrize("law", build.controller_names())
def test_closed_loop_equals_rmc_sim(fmus, law):
    sim = build.rmc_sim(law)
    res = run_pair(fmus, law, sim)
    compare(res, sim, law)


@pytest.mark.parametrize("law", build.controller_names())
def test_closed_loop_with_model_error_and_payload_equals_rmc_sim(fmus, law):
    sim = build.rmc_sim(law, extra=("--model-error", "0.2", "--payload", "1.5"))
    res = run_pair(fmus, law, sim, ctrl_params={"model_error": 0.2}, plant_params={"payload": 1.5})
    compare(res, sim, law)


@pytest.mark.parametrize("law", ["computed-torque", "task-space-id"])
def test_builtin_quintic_equals_rmc_sim(fmus, law):
    """The controller FMU's own reference (trajectory.source = quintic, its start values: the default run)
    gives the same loop as the fed reference: equal to rmc sim within the same 1e-9."""
    sim = build.rmc_sim(law)
    ctrl, plant = Slave(fmus[0], "builtin"), Slave(fmus[1], "plant")
    try:
        ctrl.init({"controller": law, params.BUILTIN_TRAJECTORY: params.BUILTIN_QUINTIC})
        plant.init({})
        res = closed_loop(ctrl, plant, len(sim.t), float(ctrl.md.defaultExperiment.stepSize), reference=None)
    finally:
        ctrl.free()
        plant.free()
    res.q_ref = sim.q_ref  # not an input here: compare() checks the rest
    compare(res, sim, law)
