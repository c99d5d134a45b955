"""fmpy's own per-step overhead: the controller FMU of the Panda (computed torque, h = 1 ms) stepped
from Python through fmpy.fmi2.FMU2Slave, against the same calls timed in Rust (the criterion bench
tests/fmi-import/benches/do_step.rs gives the FMU's own cost).

Prints, best of 5 rounds of 20 000 steps each, µs per step:
* doStep alone (fmpy's ctypes call of fmi2DoStep),
* a master tick: setReal(q, qd) + getReal(tau) + doStep (what fmu_support.master does per FMU),
* the same tick calling the ctypes functions directly with preallocated arrays (the floor of any
  ctypes-based Python master),
* the closed-loop tick of fmu_support.master.closed_loop with the plant FMU too.

    tests/.venv/bin/python tests/python/fmpy_overhead.py
"""

import ctypes
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from fmu_support import build, params  # noqa: E402
from fmu_support.master import closed_loop  # noqa: E402
from fmu_support.slave import Slave  # noqa: E402

STEPS, ROUNDS = 20_000, 5


def best(f):
    times = []
    for _ in range(ROUNDS):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times) / STEPS * 1e6


def main():
    c = Slave(build.fmu("controller"), "overhead")
    c.init({"controller": "computed-torque", params.BUILTIN_TRAJECTORY: params.BUILTIN_QUINTIC})
    n, h = c.n, 1e-3
    vq = c.vrs("q") + c.vrs("qd")
    vtau = c.vrs("tau")
    q = c.fmu.getReal(c.vrs("trajectory.q_start")) + [0.0] * n
    c.fmu.setReal(vq, q)
    state = {"k": 0}

    def step_only():
        f, k = c.fmu, state["k"]
        for j in range(STEPS):
            f.doStep(currentCommunicationPoint=(k + j) * h, communicationStepSize=h)
        state["k"] = k + STEPS

    def tick():
        f, k = c.fmu, state["k"]
        for j in range(STEPS):
            f.setReal(vq, q)
            f.getReal(vtau)
            f.doStep(currentCommunicationPoint=(k + j) * h, communicationStepSize=h)
        state["k"] = k + STEPS

    vr_in = (ctypes.c_uint32 * len(vq))(*vq)
    val_in = (ctypes.c_double * len(q))(*q)
    vr_out = (ctypes.c_uint32 * n)(*vtau)
    val_out = (ctypes.c_double * n)()
    comp = c.fmu.component
    set_real = c.fmu.dll.fmi2SetReal
    get_real = c.fmu.dll.fmi2GetReal
    do_step = c.fmu.dll.fmi2DoStep
    do_step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]

    def raw_tick():
        k = state["k"]
        for j in range(STEPS):
            set_real(comp, vr_in, len(vq), val_in)
            get_real(comp, vr_out, n, val_out)
            do_step(comp, (k + j) * h, h, 1)
        state["k"] = k + STEPS

    results = {
        "fmpy doStep alone": best(step_only),
        "fmpy tick (setReal q,qd + getReal tau + doStep)": best(tick),
        "raw ctypes tick (same three calls, preallocated)": best(raw_tick),
    }
    c.free()

    ctrl, plant = Slave(build.fmu("controller"), "oc"), Slave(build.fmu("plant"), "op")
    ctrl.init({"controller": "computed-torque", params.BUILTIN_TRAJECTORY: params.BUILTIN_QUINTIC})
    plant.init({})
    res = closed_loop(ctrl, plant, 3000, h, reference=None)
    results["fmu_support closed_loop tick (controller + plant FMU)"] = res.wall_time_s / 3000 * 1e6
    ctrl.free()
    plant.free()
    width = max(map(len, results))
    for k, v in results.items():
        print(f"{k:<{width}}  {v:8.2f} µs/step")


if __name__ == "__main__":
    main()
