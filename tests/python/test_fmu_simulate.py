"""fmpy's own checks and drivers on each FMU alone: validate_fmu, then simulate_fmu with input tables.

* validate_fmu (schema, name grammar, ModelStructure, start values, causality/variability, units) returns
  no problem for the controller and the plant FMU of the Panda and of the 2-link arm.
* The controller alone, its inputs a constant table at rest on the reference (q = q_ref = q_start,
  q̇ = q̇_ref = q̈_ref = 0): PD + gravity and computed torque both command τ = g(q_start) (zero error, zero
  velocity, exact model), equal to `rmc dynamics`' g within 1e-9 N·m (the same RNEA on the same numbers).
* The plant alone, its torque table g(q_start): the arm stays at rest within 1e-9 rad for 1 s (gravity
  cancelled to rounding; an unstable equilibrium amplifies a 1e-16 residual by at most ~e^(5·1)).
* Always with output_interval (fmpy otherwise doubles the DefaultExperiment step until ≤ 1000 steps).
"""

import json

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from fmu_support import build, params


@pytest.mark.parametrize("arm", ["panda", "two_link"])
@pytest.mark.parametrize("kind", ["controller", "plant"])
def test_validate_fmu_finds_no_problem(kind, arm):
    problems = validate_fmu(build.fmu(kind, arm))
    assert problems == [], "\n".join(problems)


def q_start_and_gravity(tmp_path):
    sim = build.rmc_sim("computed-torque")
    q0 = list(sim.q_ref[0])
    f = tmp_path / "s.json"
    n = len(q0)
    f.write_text(json.dumps({"samples": [{"q": q0, "v": [0.0] * n, "a": [0.0] * n}]}))
    g = json.loads(build.run_rmc("dynamics", *build.PANDA, "--samples", f).stdout)["samples"][0]["g"]
    return np.array(q0), np.array(g)


def table(names, values, stop):
    dtype = [("time", np.float64)] + [(nm, np.float64) for nm in names]
    return np.array([(0.0, *values), (stop, *values)], dtype=dtype)


@pytest.mark.parametrize("law", ["pd-gravity", "computed-torque"])
def test_controller_alone_commands_gravity_at_rest(tmp_path, law):
    q0, g = q_start_and_gravity(tmp_path)
    n = len(q0)
    path = build.fmu("controller")
    md = read_model_description(path)
    by_name = {v.name: v for v in md.modelVariables}

    def item(var, name):
        return int(next(it.value for it in by_name[var].declaredType.items if it.name == name))
    j = range(1, n + 1)
    names = [f"q[{i}]" for i in j] + [f"qd[{i}]" for i in j] + [f"q_ref[{i}]" for i in j] + \
        [f"qd_ref[{i}]" for i in j] + [f"qdd_ref[{i}]" for i in j]
    values = list(q0) + [0.0] * n + list(q0) + [0.0] * (2 * n)
    out = simulate_fmu(
        path, start_values={"controller": item("controller", law),
                      params.BUILTIN_TRAJECTORY: item(params.BUILTIN_TRAJECTORY, params.EXTERNAL)}, input=table(names, values, 0.5), stop_time=0.5,
        output_interval=1e-3, output=[f"tau[{i}]" for i in j],
    )
    tau = np.column_stack([out[f"tau[{i}]"] for i in j])
    assert len(out) == 501, f"{len(out)} rows for 0.5 s at 1 ms"
    np.testing.assert_allclose(tau, np.tile(g, (len(out), 1)), rtol=0, atol=1e-9)


def test_plant_alone_holds_still_under_gravity_torque(tmp_path):
    q0, g = q_start_and_gravity(tmp_path)
    n = len(q0)
    j = range(1, n + 1)
    out = simulate_fmu(
        build.fmu("plant"), input=table([f"tau[{i}]" for i in j], list(g), 1.0), stop_time=1.0,
        output_interval=1e-3, output=[f"q[{i}]" for i in j] + [f"qd[{i}]" for i in j],
    )
    q = np.column_stack([out[f"q[{i}]"] for i in j])
    assert len(out) == 1001
    np.testing.assert_allclose(q, np.tile(q0, (len(out), 1)), rtol=0, atol=1e-9)


def test_plant_alone_falls_under_zero_torque():
    """Zero torque: the arm falls (it is not held by anything), so the inputs do reach the plant."""
    out = simulate_fmu(build.fmu("plant", "two_link"), stop_time=0.2, output_interval=1e-3,
                       output=["q[1]", "q[2]"])
    # 0.2 s of free fall of the horizontal 2-link arm from rest: the shoulder accelerates down at about
    # g(0)/M11 = 11.8 N.m / 0.665 kg.m² = 17.7 rad/s², so it turns by about 0.35 rad; > 0.2 rad asserted
    assert out["q[1]"][-1] - out["q[1]"][0] > 0.2


def test_a_discarded_plant_step_says_why_without_debug_logging(capfd):
    """fmpy's default (debug_logging=False: loggingOn = fmi2False) still prints the reason of a discarded
    step: the plant driven far past its limits answers fmi2Discard, fmpy ends the run there, and the
    message, at logStatusDiscard, names the joint and the limit it left (measured: `[DISCARD] rmc_plant:
    fmi2DoStep: the arm's state left its limits in [0.011, 0.012]: joint 7 (panda_joint7) at q̇ = 27.3 is
    faster than velocity_factor = 10 × its velocity limit 2.61; ...`, 13 rows)."""
    n = build.rmc_sim("computed-torque").n
    j = range(1, n + 1)
    res = simulate_fmu(build.fmu("plant"), input=table([f"tau[{i}]" for i in j], [1e4] * n, 1.0), stop_time=1.0,
                       output_interval=1e-3, output=[f"q[{i}]" for i in j])
    assert len(res) < 100, f"fmpy stops at the discarded step: {len(res)} rows"
    out = capfd.readouterr().out
    line = next((l for l in out.splitlines() if l.startswith("[DISCARD]")), None)
    assert line and "fmi2DoStep" in line and "left its limits" in line and "joint" in line, out
