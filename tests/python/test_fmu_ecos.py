"""Both FMUs in a second importer: the Ecos co-simulation engine (PyPI `ecospy`, its own C++ FMI 2.0
loader, MIT licence), closed loop plant q, qd → controller q, qd and controller tau → plant tau.

Ecos cannot be told to feed the controller's reference inputs here, and some importers cannot set an
Enumeration, so the controller FMU is built with its law and reference fixed at build time (`rmc fmu
controller --controller LAW --trajectory quintic`: the start values of `controller` and
`trajectory.source`), the way README tells users of such importers. Ecos steps every instance from t_k,
then copies outputs to inputs: the plant's step from t_k uses the torque computed from the measurement of
t_k-1, one period of delay, as `rmc sim --delay-cycles 1` models (the same two differences as the SSP run
of test_fmu_ssp.py remain: Ecos starts every connection at its start value, and the controller's built-in
reference leads by one tick). Measured (2026-12-22, Panda, 3000 steps in 0.9 s): after 0.5 s the plant
stays within 4.69e-4 rad (computed torque) and 4.87e-4 rad (PD + gravity) of `rmc sim --delay-cycles 1`,
final errors 5.4e-14 and 3.6e-6 rad: the numbers of fmpy's SSP run, so Ecos steps as fmpy's SSP master
does. Asserted like the SSP run: ECOS_TOL after 0.5 s and FINAL_TOL at 3 s. (Ecos accumulates its time,
t += h: 2.9999999999997806 after 3000 steps, inside the FMU's 1e-9 tolerance for a communication point.)

Needs the Debian package libtbb12 (ecospy's engine links libtbb.so.12); the test is skipped, saying so,
where it is missing.
"""

import numpy as np
import pytest

from fmu_support import build

ECOS_TOL = 1e-3  # rad, plant q against rmc sim --delay-cycles 1 after 0.5 s
FINAL_TOL = 1e-4  # rad, ‖q_ref − q‖ at 3 s


def ecos():
    try:
        import ecospy
    except ImportError:
        pytest.skip("ecospy is not installed (pip install -r tests/requirements.txt)")
    except OSError as e:  # the engine's shared libraries
        pytest.skip(f"ecospy cannot load its engine ({e}): apt-get install libtbb12")
    return ecospy


def controller_fmu(law):
    out = build.ARTIFACTS / "fmu" / f"ecos_controller_{law}.fmu"
    out.parent.mkdir(parents=True, exist_ok=True)
    build.run_rmc("fmu", "controller", *build.PANDA, "--controller", law, "--trajectory", "quintic", "-o", out)
    return str(out)


@pytest.mark.parametrize("law", ["computed-torque", "pd-gravity"])
def test_ecos_closed_loop_converges_near_rmc_sim_with_one_cycle_delay(law):
    ecospy = ecos()
    sim = build.rmc_sim(law, extra=("--delay-cycles", "1"))
    n, h = sim.n, 1e-3
    structure = ecospy.EcosSimulationStructure()
    structure.add_model("controller", controller_fmu(law))
    structure.add_model("plant", build.fmu("plant"))
    for i in range(1, n + 1):
        for v in ("q", "qd"):
            structure.make_real_connection(f"plant::{v}[{i}]", f"controller::{v}[{i}]")
        structure.make_real_connection(f"controller::tau[{i}]", f"plant::tau[{i}]")
    run = ecospy.EcosSimulation(structure=structure, step_size=h)
    try:
        assert run.init(), "Ecos could not initialize the two FMUs"
        # row k: the plant after the step from t_k, i.e. at t_k+1 (as simulate_ssp's rows)
        q = np.empty((len(sim.t) - 1, n))
        for k in range(len(q)):
            run.step(1)
            q[k] = [run.get_real(f"plant::q[{i}]") for i in range(1, n + 1)]
        assert abs(run.get_time() - len(q) * h) < 1e-9, run.get_time()
        run.terminate()
    finally:
        run.free()
    q_sim, q_ref, t = sim.q[1:], sim.q_ref[1:], sim.t[1:]
    settled = t >= 0.5
    dev = np.abs(q[settled] - q_sim[settled]).max()
    final = np.linalg.norm(q[-1] - q_ref[-1])
    print(f"{law}: Ecos vs rmc sim --delay-cycles 1: max {dev:.3e} rad after 0.5 s, final error {final:.3e} rad")
    assert dev <= ECOS_TOL, f"{law}: Ecos vs rmc sim --delay-cycles 1 after 0.5 s: {dev:.3e} rad > {ECOS_TOL}"
    assert final <= FINAL_TOL, f"{law}: final error {final:.3e} rad > {FINAL_TOL}"
