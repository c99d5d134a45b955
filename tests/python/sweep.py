"""Parameter sweep of the FMU pair: payload mass × controller, on one machine or on a Dask cluster.

Each case couples the controller FMU to the plant FMU of the bundled Panda (fmu_support.master, h = T_c)
on the default quintic, with the plant FMU's `payload` set to the case's mass (unknown to the controller),
and returns its summary: RMS / max / final tracking error as the controller reports it (`e_norm`: rad
for the joint-space laws, m of tip position for the task-space laws, as `rmc sim` defines it), max |τ|
(N·m).

* `run_local(cases, workers)`: concurrent.futures.ProcessPoolExecutor; every worker process keeps one
  controller and one plant instance and reuses them for each case through fmi2Reset (no re-instantiation,
  no re-extraction).
* `run_dask(cases, address=None)`: the same function mapped over a dask.distributed cluster — a
  LocalCluster when no address is given, else the scheduler at `address` (`tcp://host:8786`) for users who
  outgrow one machine (its workers need this repository's tests/python on their path and the FMUs at
  the same paths, e.g. a shared filesystem).

Both run the same deterministic code per case, so their results are identical (==).

    tests/.venv/bin/python tests/python/sweep.py [--payloads 0,0.5,1,1.5] [--controllers a,b] \
        [--duration 3] [--workers 2] [--dask [ADDRESS]]
"""

import argparse
import concurrent.futures
import os
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from fmu_support import build, params  # noqa: E402
from fmu_support.master import closed_loop, quintic_reference  # noqa: E402

_instances = {}


def _pair(ctrl_path, plant_path):
    """This process's controller and plant instances (created once, reset before each case)."""
    from fmu_support.slave import Slave

    key = (ctrl_path, plant_path)
    if key not in _instances:
        _instances[key] = (Slave(ctrl_path, f"sweep-ctrl-{os.getpid()}"), Slave(plant_path, f"sweep-plant-{os.getpid()}"))
        _instances[key][0].fresh = _instances[key][1].fresh = True
    return _instances[key]


def run_case(case):
    """One case: a dict with controller, payload, duration, ctrl_fmu, plant_fmu, q_start, q_goal."""
    import numpy as np

    ctrl, plant = _pair(case["ctrl_fmu"], case["plant_fmu"])
    for s in (ctrl, plant):
        if not s.fresh:
            s.reset()  # fmi2Reset: back to the start values, same instance
        s.fresh = False
    ctrl.init({"controller": case["controller"], **params.external(ctrl)})
    plant.init({"payload": case["payload"]})
    h = float(ctrl.md.defaultExperiment.stepSize)
    ticks = int(round(case["duration"] / h))
    res = closed_loop(ctrl, plant, ticks, h, reference=quintic_reference(case["q_start"], case["q_goal"]))
    err = res.e_norm
    return {
        "controller": case["controller"],
        "payload": case["payload"],
        "rms_error": float(np.sqrt(np.mean(err**2))),
        "max_error": float(err.max()),
        "final_error": float(err[-1]),
        "max_torque": float(np.abs(res.tau).max()),
        "pid": os.getpid(),
    }


def cases(payloads, controllers, duration):
    sim = build.rmc_sim("pd-gravity")  # the default run's q_start and q_goal, as rmc sim sampled them
    ctrl_fmu, plant_fmu = build.fmu("controller"), build.fmu("plant")
    return [
        {"controller": c, "payload": float(m), "duration": duration, "ctrl_fmu": ctrl_fmu, "plant_fmu": plant_fmu,
         "q_start": [float(x) for x in sim.q_ref[0]], "q_goal": [float(x) for x in sim.q_ref[-1]]}
        for c in controllers for m in payloads
    ]


def run_local(case_list, workers=2):
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as ex:
        return list(ex.map(run_case, case_list))


def run_dask(case_list, address=None, workers=2):
    from dask.distributed import Client, LocalCluster

    # workers import fmu_support and this module by name
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(HERE), os.environ.get("PYTHONPATH")]))
    if address:
        with Client(address) as client:
            return client.gather(client.map(run_case, case_list, pure=False))
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            return client.gather(client.map(run_case, case_list, pure=False))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--payloads", default="0,0.5,1,1.5", help="payload masses (kg), comma separated")
    ap.add_argument("--controllers", default=None, help="controller names (default: every one)")
    ap.add_argument("--duration", type=float, default=3.0, help="simulated time per case (s)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--dask", nargs="?", const="", default=None, metavar="ADDRESS",
                    help="run on Dask: a LocalCluster, or the scheduler at ADDRESS")
    a = ap.parse_args()
    controllers = a.controllers.split(",") if a.controllers else list(build.controller_names())
    cl = cases([float(x) for x in a.payloads.split(",")], controllers, a.duration)
    rows = run_dask(cl, a.dask or None, a.workers) if a.dask is not None else run_local(cl, a.workers)
    print(f"{'controller':<30} {'payload kg':>10} {'rms':>10} {'max':>10} {'final':>10} {'unit':>4} {'max |tau|':>10}")
    for r in rows:
        unit = "m" if r["controller"].startswith("task-space") else "rad"
        print(f"{r['controller']:<30} {r['payload']:>10.2f} {r['rms_error']:>10.2e} {r['max_error']:>10.2e} "
              f"{r['final_error']:>10.2e} {unit:>4} {r['max_torque']:>10.1f}")


if __name__ == "__main__":
    main()
