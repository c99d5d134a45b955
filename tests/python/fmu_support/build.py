"""Building the FMUs with the `rmc` binary and running `rmc sim` for reference results.

The binary is target/release/rmc (what `cargo xtask test` builds), else target/debug/rmc; CARGO_TARGET_DIR
is honoured and RMC_BIN overrides both. FMUs are written under tests/artifacts/fmu/ (git-ignored) and built
once per process for each (kind, arm) pair.
"""

import csv
import functools
import json
import os
import pathlib
import subprocess

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[3]
ARTIFACTS = ROOT / "tests" / "artifacts"

PANDA = ("--urdf", "core/robots/panda.urdf", "--lock", "panda_finger_joint1=0", "--lock", "panda_finger_joint2=0")
TWO_LINK = ("--urdf", "tests/data/urdf/two_link.urdf", "--tip", "tool")
ARMS = {"panda": PANDA, "two_link": TWO_LINK}


def target_dir():
    return pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def rmc_binary():
    """Path of the `rmc` executable (release preferred); raises with the build command when none exists."""
    if "RMC_BIN" in os.environ:
        return pathlib.Path(os.environ["RMC_BIN"])
    for profile in ("release", "debug"):
        p = target_dir() / profile / "rmc"
        if p.exists():
            return p
    raise RuntimeError("no rmc binary: run `cargo build --release -p rmc-cli -p rmc-fmu` first")


def run_rmc(*args, check=True):
    """Runs `rmc ARGS` in the workspace root; returns the CompletedProcess (text)."""
    cmd = [str(rmc_binary()), *map(str, args)]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    return p


@functools.lru_cache(maxsize=None)
def fmu(kind, arm="panda"):
    """The `kind` ('controller' or 'plant') FMU of `arm` (a key of ARMS), built by `rmc fmu` (once per process)."""
    out = ARTIFACTS / "fmu" / f"{arm}_{kind}.fmu"
    out.parent.mkdir(parents=True, exist_ok=True)
    run_rmc("fmu", kind, *ARMS[arm], "-o", out)
    return str(out)


@functools.lru_cache(maxsize=None)
def controller_names():
    """CLI names of every control law, as `rmc sim --list` prints them."""
    text = run_rmc("sim", "--list", "--urdf", "-").stdout
    return tuple(
        line.split()[0] for line in text.splitlines() if line and not line.startswith((" ", "common"))
    )


class SimRun:
    """An `rmc sim` run read back from its timeseries.csv and --json summary.

    Arrays per tick k (t_k = k T): t, q[k, i] (true plant position), q_ref, tau (command), error, e_norm,
    lyapunov, saturated (joints saturated); `summary` is the JSON object.
    """

    def __init__(self, directory, summary):
        self.summary = summary
        with open(pathlib.Path(directory) / "timeseries.csv", newline="") as f:
            rows = list(csv.reader(f))
        header, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
        # `name [unit]` columns; per joint `q_<joint>`, `q_ref_<joint>`, `tau_<joint>` in the URDF's order
        names = [h.split(" [")[0] for h in header]
        col = {h: j for j, h in enumerate(names)}
        self.n = names.index("q_ref_" + names[1][len("q_"):]) - 1
        self.joints = [h[len("q_"):] for h in names[1 : 1 + self.n]]

        def block(prefix):
            return data[:, [col[f"{prefix}_{j}"] for j in self.joints]]

        self.t = data[:, col["t"]]
        self.q, self.q_ref, self.tau = block("q"), block("q_ref"), block("tau")
        self.error, self.e_norm = data[:, col["error"]], data[:, col["e_norm"]]
        self.lyapunov, self.saturated = data[:, col["lyapunov"]], data[:, col["saturated"]]


@functools.lru_cache(maxsize=None)
def rmc_sim(controller, arm="panda", extra=()):
    """`rmc sim --controller NAME` on `arm` with `extra` options, CSV and JSON (cached per process)."""
    key = "_".join([arm, controller, *[e.replace("-", "").replace(".", "p") for e in extra]])
    out = ARTIFACTS / "sim" / key
    p = run_rmc("sim", *ARMS[arm], "--controller", controller, "--json", "--out", out, *extra)
    line = [l for l in p.stdout.splitlines() if l.startswith("{")][-1]
    return SimRun(out, json.loads(line))


def rmc_sim_summary(controller, extra=(), arm="panda"):
    """`rmc sim --controller NAME --json` on `arm` with `extra` options: the summary object only (no CSV)."""
    p = run_rmc("sim", *ARMS[arm], "--controller", controller, "--json", *extra)
    return json.loads([l for l in p.stdout.splitlines() if l.startswith("{")][-1])
