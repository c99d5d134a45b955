"""FMU state and error paths through fmpy: save/restore replays bit-identically, bad blobs and bad inputs
are refused with fmi2Error (or fmi2Discard for a NaN) and a logged message, and the importer goes on.

Replay: the Panda pair runs the default quintic to t = 1 s; both FMUs' states are taken (fmi2GetFMUstate)
and serialized; the loop runs on to 2 s (run A); a disturbance (a 0.5 N·m torque kick on the plant for 20 ms,
other inputs to the controller) changes everything; fmi2SetFMUstate restores both and 1 s → 2 s is run
again (run B); then fresh instances restored from the serialized blobs run it (run C). A, B and C must be
equal bit for bit (==, no tolerance: the same arithmetic on the same state).
"""

import os

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from fmu_support import build, params
from fmu_support.master import closed_loop, quintic_reference
from fmu_support.slave import Slave

DISCARD, ERROR = 2, 3


@pytest.fixture(scope="module")
def fmus():
    return build.fmu("controller"), build.fmu("plant")


def reference():
    sim = build.rmc_sim("computed-torque")
    return quintic_reference(sim.q_ref[0], sim.q_ref[-1])


def pair(fmus, law, tag):
    ctrl, plant = Slave(fmus[0], f"ctrl-{tag}"), Slave(fmus[1], f"plant-{tag}")
    ctrl.init({"controller": law, **params.external(ctrl)})
    plant.init({})
    return ctrl, plant


@pytest.mark.parametrize("law", ["adaptive", "pid", "feedforward-computed-torque"])
def test_restore_replays_bit_identically(fmus, law):
    ctrl, plant = pair(fmus, law, "a")
    h = float(ctrl.md.defaultExperiment.stepSize)
    ref = reference()
    try:
        closed_loop(ctrl, plant, 1000, h, reference=ref)
        s_ctrl, s_plant = ctrl.fmu.getFMUstate(), plant.fmu.getFMUstate()
        blob_ctrl, blob_plant = ctrl.fmu.serializeFMUstate(s_ctrl), plant.fmu.serializeFMUstate(s_plant)
        a = closed_loop(ctrl, plant, 1000, h, reference=ref, t0=1.0)
        # disturb: a torque kick on the plant and odd inputs to the controller for 20 ms
        vr_tau = plant.vrs("tau")
        for k in range(20):
            t = 2.0 + k * h
            plant.fmu.setReal(vr_tau, [0.5] * plant.n)
            ctrl.fmu.setReal(ctrl.vrs("q"), [0.1] * ctrl.n)
            ctrl.fmu.doStep(t, h)
            plant.fmu.doStep(t, h)
        ctrl.fmu.setFMUstate(s_ctrl)
        plant.fmu.setFMUstate(s_plant)
        b = closed_loop(ctrl, plant, 1000, h, reference=ref, t0=1.0)
        ctrl.fmu.freeFMUstate(s_ctrl)
        plant.fmu.freeFMUstate(s_plant)
    finally:
        ctrl.free()
        plant.free()
    ctrl2, plant2 = pair(fmus, law, "c")
    try:
        ctrl2.fmu.setFMUstate(ctrl2.fmu.deSerializeFMUstate(blob_ctrl))
        plant2.fmu.setFMUstate(plant2.fmu.deSerializeFMUstate(blob_plant))
        c = closed_loop(ctrl2, plant2, 1000, h, reference=ref, t0=1.0)
    finally:
        ctrl2.free()
        plant2.free()
    assert np.abs(a.q - a.q_ref).max() > 0, "the run moves"
    for name in ("q", "qd", "tau"):
        np.testing.assert_array_equal(getattr(b, name), getattr(a, name), err_msg=f"{law}: restored {name}")
        np.testing.assert_array_equal(getattr(c, name), getattr(a, name), err_msg=f"{law}: deserialized {name}")


def expect_status(call, statuses):
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status in statuses, f"status {e.value.status}, expected one of {statuses}"


def still_works(s, params=None):
    """After an error the instance can be reset, initialized and stepped again (the importer is fine)."""
    s.messages.clear()
    s.reset()
    s.init(params or {})
    s.fmu.doStep(0.0, float(s.md.defaultExperiment.stepSize))


@pytest.mark.parametrize("kind", ["controller", "plant"])
def test_garbage_blobs_are_rejected(fmus, kind):
    path = fmus[0] if kind == "controller" else fmus[1]
    other = fmus[1] if kind == "controller" else fmus[0]
    s, o = Slave(path, f"blob-{kind}", logging_on=True), Slave(other, "other")
    try:
        s.init({"controller": "computed-torque"} if kind == "controller" else {})
        o.init({"controller": "computed-torque"} if kind == "plant" else {})
        good = s.fmu.serializeFMUstate(s.fmu.getFMUstate())
        foreign = o.fmu.serializeFMUstate(o.fmu.getFMUstate())
        rng = np.random.default_rng(1)
        flipped = bytearray(good)
        flipped[len(flipped) // 2] ^= 0xFF
        for label, blob in [
            ("empty-ish", b"\0"),
            ("random", rng.bytes(len(good))),
            ("truncated", good[: len(good) // 2]),
            ("header only", good[:16]),
            ("foreign FMU", foreign),
            ("garbage after a good header", good[:16] + os.urandom(64)),
        ]:
            with pytest.raises(FMICallException) as e:
                s.fmu.deSerializeFMUstate(blob)
            assert e.value.status in (ERROR,), f"{label}: status {e.value.status}"
            still_works(s, {"controller": "computed-torque"} if kind == "controller" else {})
        # a flipped byte in the payload either fails to decode or decodes to a state that is refused or
        # different; it must never crash the process
        try:
            s.fmu.deSerializeFMUstate(bytes(flipped))
        except FMICallException as e:
            assert e.status == ERROR
        # the good blob still restores
        s.reset()
        s.init({"controller": "computed-torque"} if kind == "controller" else {})
        s.fmu.setFMUstate(s.fmu.deSerializeFMUstate(good))
    finally:
        s.free()
        o.free()


def logged(s, text):
    return any(text in m for _, _, m in s.messages)


def test_bad_inputs_are_refused(fmus):
    s = Slave(fmus[0], "bad", logging_on=True)
    try:
        s.init({"controller": "computed-torque"})
        vr = s.vr("q[1]")
        before = s.fmu.getReal([vr])[0]
        for bad in (float("nan"), float("inf"), float("-inf")):
            expect_status(lambda: s.fmu.setReal([vr], [bad]), (DISCARD, ERROR))
            assert logged(s, "q[1]"), f"no message naming q[1] for {bad}: {s.messages}"
            if s.messages and s.messages[-1][0] == ERROR:
                still_works(s, {"controller": "computed-torque"})
            assert s.fmu.getReal([vr])[0] == before, "a non-finite value is not taken"
            s.messages.clear()

        used = {v.valueReference for v in s.md.modelVariables}
        unknown = max(used) + 1000
        expect_status(lambda: s.fmu.setReal([unknown], [1.0]), (ERROR,))
        assert logged(s, str(unknown)), f"message names the value reference {unknown}: {s.messages}"
        still_works(s, {"controller": "computed-torque"})

        expect_status(lambda: s.fmu.getReal([unknown]), (ERROR,))
        still_works(s, {"controller": "computed-torque"})

        # fixed parameters: allowed before exitInitializationMode (init() did it), refused after
        fixed = [v for v in s.md.modelVariables if v.variability == "fixed" and v.causality == "parameter"]
        assert any(v.name == "controller" for v in fixed), "controller is a fixed parameter"
        for v in [x for x in fixed if x.name == "controller"] + [x for x in fixed if x.type == "Real"][:1]:
            call = (lambda: s.fmu.setInteger([v.valueReference], [1])) if v.type != "Real" else \
                (lambda: s.fmu.setReal([v.valueReference], [0.5]))
            expect_status(call, (ERROR,))
            assert logged(s, v.name), f"message names {v.name}: {s.messages}"
            still_works(s, {"controller": "computed-torque"})

        # wrong type: a Real variable through the Integer and Boolean setters (where its value reference
        # is not also an Integer's or Boolean's)
        ints = {v.valueReference for v in s.md.modelVariables if v.type in ("Integer", "Enumeration")}
        bools = {v.valueReference for v in s.md.modelVariables if v.type == "Boolean"}
        if vr not in ints:
            expect_status(lambda: s.fmu.setInteger([vr], [1]), (ERROR,))
            still_works(s, {"controller": "computed-torque"})
        if vr not in bools:
            expect_status(lambda: s.fmu.setBoolean([vr], [True]), (ERROR,))
            still_works(s, {"controller": "computed-torque"})
        # a communication step h <= 0 is refused (still_works stepped once from 0: the FMU is at t = h)
        h = float(s.md.defaultExperiment.stepSize)
        expect_status(lambda: s.fmu.doStep(h, 0.0), (ERROR,))
        still_works(s, {"controller": "computed-torque"})
        expect_status(lambda: s.fmu.doStep(h, -h), (ERROR,))
    finally:
        s.free()
