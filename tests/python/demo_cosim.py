"""The co-simulation report of `cargo xtask demo`: every controller FMU closed around the plant FMU.

For the bundled Panda (fingers locked) and every controller of the controller FMU's Enumeration: the
default run (quintic q_start → q_goal in 2 s, hold 1 s) at h = T_c = 1 ms through fmpy.fmi2.FMU2Slave,
the controller's model 20 % heavier (`model_error` = 0.2) and an unknown 1.5 kg payload on the plant
(`payload` = 1.5), as `rmc sim --model-error 0.2 --payload 1.5` runs it. The reference is the master's
quintic fed through the controller FMU's declared inputs q_ref/qd_ref/qdd_ref, with `trajectory.source =
external` set explicitly (it is also the start value of an FMU built without `--trajectory`). Writes into
OUT_DIR:

* report.md: a table of RMS / max / final tracking error as the controller FMU reports it (`e_norm`:
  ‖q_d − q‖ in rad for the joint-space laws, the tip position error in m for the task-space laws, which
  track the tip only — rmc sim's definition, so the RMS is checked against `rmc sim --json`'s), max |τ|
  (N·m), saturated ticks and wall time per controller, and the run settings;
* tracking_error.png (every controller, log scale) and torque_<controller>.png (τ_i over time);
* results.json (the same numbers).

    tests/.venv/bin/python tests/python/demo_cosim.py --controller-fmu C.fmu --plant-fmu P.fmu OUT_DIR

The FMUs default to the ones fmu_support.build makes (rmc fmu from target/release).
"""

import argparse
import json
import pathlib
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from fmu_support import build, params  # noqa: E402
from fmu_support.master import closed_loop, quintic_reference  # noqa: E402
from fmu_support.slave import Slave  # noqa: E402

MODEL_ERROR, PAYLOAD = 0.2, 1.5


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=pathlib.Path)
    ap.add_argument("--controller-fmu", default=None)
    ap.add_argument("--plant-fmu", default=None)
    ap.add_argument("--controllers", default=None, help="comma-separated subset (default: every one)")
    a = ap.parse_args()
    ctrl_fmu = a.controller_fmu or build.fmu("controller")
    plant_fmu = a.plant_fmu or build.fmu("plant")
    a.out.mkdir(parents=True, exist_ok=True)

    probe = Slave(ctrl_fmu, "probe")
    laws = a.controllers.split(",") if a.controllers else probe.enum_items("controller")
    h = float(probe.md.defaultExperiment.stepSize)
    probe.free()
    # the default run's start and goal, as rmc sim samples them (the first and last reference rows)
    sim = build.rmc_sim("pd-gravity")
    q_start, q_goal = sim.q_ref[0], sim.q_ref[-1]
    ticks = len(sim.t)
    ref = quintic_reference(q_start, q_goal)

    rows, runs = [], {}
    total = time.perf_counter()
    for k, law in enumerate(laws, 1):
        print(f"[{k}/{len(laws)}] {law}: {ticks} steps of {h * 1e3:g} ms ...", end="", flush=True)
        ctrl, plant = Slave(ctrl_fmu, f"c-{law}"), Slave(plant_fmu, f"p-{law}")
        try:
            ctrl.init({"controller": law, "model_error": MODEL_ERROR, **params.external(ctrl)})
            plant.init({"payload": PAYLOAD})
            res = closed_loop(ctrl, plant, ticks, h, reference=ref)
        finally:
            ctrl.free()
            plant.free()
        err = res.e_norm
        ref_rms = build.rmc_sim_summary(law, ("--model-error", str(MODEL_ERROR), "--payload", str(PAYLOAD)))["rms_error"]
        row = {
            "controller": law,
            "unit": "m" if law.startswith("task-space") else "rad",
            "rmc_sim_rms_error": ref_rms,
            "rms_error": float(np.sqrt(np.mean(err**2))),
            "max_error": float(err.max()),
            "final_error": float(err[-1]),
            "max_torque": float(np.abs(res.tau).max()),
            "saturated_ticks": int(np.nansum(res.saturated > 0)),
            "wall_time_s": res.wall_time_s,
        }
        rows.append(row)
        runs[law] = (res, err)
        print(f" rms {row['rms_error']:.2e} {row['unit']} (rmc sim: {ref_rms:.2e}), max |tau| "
              f"{row['max_torque']:.1f} N.m, {row['wall_time_s']:.2f} s")

    fig, ax = plt.subplots(figsize=(10, 6))
    for law, (res, err) in runs.items():
        unit = "m" if law.startswith("task-space") else "rad"
        ax.semilogy(res.t, np.maximum(err, 1e-7), label=f"{law} [{unit}]", lw=1, ls="--" if unit == "m" else "-")
    ax.set_ylim(bottom=1e-6)  # the error starts at exactly 0 (the arm starts on the reference)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tracking error e_norm [rad, or m for task-space laws]")
    ax.set_title(f"Panda, FMU co-simulation: model error {MODEL_ERROR:.0%}, payload {PAYLOAD} kg")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(a.out / "tracking_error.png", dpi=110)
    plt.close(fig)
    for law, (res, _) in runs.items():
        fig, ax = plt.subplots(figsize=(10, 4.5))
        for i in range(res.tau.shape[1]):
            ax.plot(res.t, res.tau[:, i], lw=1, label=f"τ{i + 1}")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("τ [N·m]")
        ax.set_title(f"{law}: commanded torque")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, ncol=7)
        fig.tight_layout()
        fig.savefig(a.out / f"torque_{law}.png", dpi=110)
        plt.close(fig)

    lines = [
        "# FMU co-simulation of the bundled Panda",
        "",
        f"Controller FMU `{pathlib.Path(ctrl_fmu).name}` closed around plant FMU `{pathlib.Path(plant_fmu).name}` "
        f"in fmpy (`FMU2Slave` master loop: plant q → controller inputs → τ → plant τ → step both), h = T_c = "
        f"{h * 1e3:g} ms, {ticks} steps: the default quintic (q_start → q_goal in 2 s, hold 1 s), the controller's "
        f"model {MODEL_ERROR:.0%} heavier (`model_error`), an unknown {PAYLOAD} kg payload at the tip (plant "
        f"`payload`). The error is the controller's `e_norm`: ‖q_d − q‖ (rad) for joint-space laws, the tip "
        f"position error (m) for the task-space laws; the last column is `rmc sim --model-error {MODEL_ERROR} "
        f"--payload {PAYLOAD} --json`'s RMS for the same run.",
        "",
        "| controller | RMS error | max error | final error | unit | max abs τ [N·m] | saturated ticks | wall time [s] | rmc sim RMS |",
        "|---|---:|---:|---:|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['controller']} | {r['rms_error']:.3e} | {r['max_error']:.3e} | {r['final_error']:.3e} | {r['unit']} | "
            f"{r['max_torque']:.2f} | {r['saturated_ticks']} | {r['wall_time_s']:.2f} | {r['rmc_sim_rms_error']:.3e} |"
        )
    lines += ["", "![tracking error](tracking_error.png)", ""]
    lines += [f"![{r['controller']} torque](torque_{r['controller']}.png)" for r in rows]
    (a.out / "report.md").write_text("\n".join(lines) + "\n")
    (a.out / "results.json").write_text(json.dumps(rows, indent=1))
    print(f"co-simulation of {len(rows)} controllers in {time.perf_counter() - total:.1f} s")


if __name__ == "__main__":
    main()
