"""The corpus sweep: every serial arm of example-robot-data × every control law × three scenarios, in `rmc sim`.

The arms are declared once in tests/corpus/arms.toml (file, --base/--tip/--lock, payload class, licence); their
URDFs are found at run time in the installed `example-robot-data` package (pinned in tests/requirements.txt),
under its `cmeel.prefix/share/example-robot-data/robots/`. The laws are what `rmc sim --list` prints. The
scenarios are:

* `quintic`: the default run (q_start → q_goal in 2 s, hold 1 s);
* `model-error`: the same with `--model-error 0.2 --payload P`, P = payload_fraction × the arm's payload class;
* `sine`: `--trajectory sine` (10 s).

Each run gets one verdict, read from its `--json` summary, exit status and stderr:

* `reached`: exit 0 and a finite final error ≤ 1e-2 (rad for the joint-space laws, m for the task-space laws);
* `warned`: exit 0, finite, not reached, and stderr holds a `warning:` line about the final error that names a
  joint of the arm (or, for a task-space law, a task coordinate): the CLI said why;
* `FAILED`: a non-zero exit (load error, CLI error, non-finite state), a panic, a non-finite summary, a
  timeout, or a silent non-convergence (not reached and no such warning).

A run that did not reach is diagnosed: the worst joint (task-space laws: coordinate) at the end and the
saturated ticks per joint, from `--json`'s `final_error_per_coordinate` and `saturated_steps_per_joint`
where rmc prints them, else from a second run with `--out` (its CSV time series: |q_i − q_ref,i| at the
end, the ticks at which |τ_i| sat at its URDF effort limit). The table (arm × law ×
scenario: final / RMS error, max |τ|, saturated steps, verdict, wall time) is written as Markdown and JSON.

    tests/.venv/bin/python tests/python/corpus.py [--jobs 2] [--fast] [--arms ur5,panda] [--laws pid,adaptive]
        [--out target/corpus] [--rmc target/release/rmc] [--no-diagnose]

`cargo xtask corpus [--jobs N]` runs every arm; `cargo xtask test` runs the `fast = true` arms through pytest
(tests/python/test_corpus.py). Standard library only.
"""

import argparse
import concurrent.futures
import csv
import dataclasses
import importlib.metadata
import json
import math
import os
import pathlib
import re
import shlex
import subprocess
import sys
import tempfile
import time
import tomllib
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[2]
ARMS_TOML = ROOT / "tests" / "corpus" / "arms.toml"
TOLERANCE = 1e-2
"""Final error (rad or m) at or below which a run reached its goal."""
SCENARIOS = ("quintic", "model-error", "sine")
TIMEOUT_S = 900
VERDICTS = ("reached", "warned", "FAILED")


def rmc_path():
    """The release `rmc` (RMC_BIN overrides; CARGO_TARGET_DIR is honoured)."""
    if os.environ.get("RMC_BIN"):
        return pathlib.Path(os.environ["RMC_BIN"])
    return target_dir() / "release" / "rmc"


def robots_dir():
    """The installed package's robots folder (RMC_CORPUS_ROBOTS overrides)."""
    if os.environ.get("RMC_CORPUS_ROBOTS"):
        return pathlib.Path(os.environ["RMC_CORPUS_ROBOTS"])
    spec = corpus_spec()
    try:
        dist = importlib.metadata.distribution(spec["package"])
    except importlib.metadata.PackageNotFoundError:
        raise RuntimeError(
            f"{spec['package']} {spec['version']} is not installed: pip install -r tests/requirements.txt"
        ) from None
    if dist.version != spec["version"]:
        raise RuntimeError(f"{spec['package']} {dist.version} is installed, the corpus is {spec['version']}")
    path = pathlib.Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots"))
    if not path.is_dir():
        raise RuntimeError(f"{spec['package']} is installed but {path} is missing")
    return path


def corpus_spec():
    """tests/corpus/arms.toml as a dict."""
    with open(ARMS_TOML, "rb") as f:
        return tomllib.load(f)


@dataclasses.dataclass(frozen=True)
class Arm:
    """One arm of the corpus: a URDF and how it is cut."""

    name: str
    file: str
    payload_kg: float
    payload_note: str
    licence: str
    base: str = None
    tip: str = None
    lock: tuple = ()
    fast: bool = False

    def urdf(self, robots):
        return pathlib.Path(robots) / self.file

    def arm_args(self, robots):
        """The `--urdf/--base/--tip/--lock` options of every rmc command for this arm."""
        args = ["--urdf", str(self.urdf(robots))]
        if self.base:
            args += ["--base", self.base]
        if self.tip:
            args += ["--tip", self.tip]
        for joint, value in self.lock:
            args += ["--lock", f"{joint}={value:g}"]
        return args


def arms(spec=None):
    """The arms of arms.toml, in file order."""
    spec = spec or corpus_spec()
    out = []
    for a in spec["arm"]:
        lock = tuple(sorted((str(k), float(v)) for k, v in a.get("lock", {}).items()))
        out.append(
            Arm(
                name=a["name"],
                file=a["file"],
                payload_kg=float(a["payload_kg"]),
                payload_note=a["payload_note"],
                licence=a["licence"],
                base=a.get("base"),
                tip=a.get("tip"),
                lock=lock,
                fast=bool(a.get("fast", False)),
            )
        )
    names = [a.name for a in out]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ValueError(f"{ARMS_TOML}: arm names given twice: {sorted(dup)}")
    return out


def laws(rmc):
    """The law names `rmc sim --list` prints (first word of each unindented line but `common`)."""
    # `--urdf` is passed for rmc versions that require it with --list; any URDF does
    cmd = [str(rmc), "sim", "--list", "--urdf", str(ROOT / "core" / "robots" / "ur5.urdf")]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    if out.returncode != 0:
        raise RuntimeError(f"{shlex.join(cmd)} failed: {out.stderr.strip()}")
    names = [ln.split()[0] for ln in out.stdout.splitlines() if ln and not ln[0].isspace()]
    names = [n for n in names if not n.startswith("common")]
    if not names:
        raise RuntimeError(f"{shlex.join(cmd)} listed no law")
    return names


def scenario_args(scenario, arm, fraction):
    """The `rmc sim` options of a scenario."""
    if scenario == "quintic":
        return []
    if scenario == "model-error":
        return ["--model-error", "0.2", "--payload", f"{fraction * arm.payload_kg:g}"]
    if scenario == "sine":
        return ["--trajectory", "sine"]
    raise ValueError(f"unknown scenario {scenario}")


def joint_names(rmc, arm, robots):
    """The arm's movable joints in model order (`joint_names` of `rmc dynamics` at no sample); (None, the
    error line) if the arm does not load."""
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        f.write('{"samples": []}')
    try:
        cmd = [str(rmc), "dynamics", *arm.arm_args(robots), "--samples", f.name]
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    finally:
        os.unlink(f.name)
    if out.returncode != 0:
        return None, first_error(out.stderr) or f"exit {out.returncode}"
    try:
        names = json.loads(out.stdout)["joint_names"]
    except (json.JSONDecodeError, KeyError, TypeError):
        return None, f"{shlex.join(cmd)} printed no joint_names"
    return [str(n) for n in names], None


def target_dir():
    """The Cargo target folder (CARGO_TARGET_DIR honoured)."""
    return pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def effort_limits(urdf):
    """Effort limit per joint name from the URDF (`inf` where none or ≤ 0 is given)."""
    out = {}
    # direct children of <robot> only: a <transmission> holds <joint> elements too
    for j in ET.parse(urdf).getroot().findall("joint"):
        lim = j.find("limit")
        e = float(lim.get("effort", "inf")) if lim is not None else math.inf
        out[j.get("name")] = e if e > 0 else math.inf
    return out


def first_error(stderr):
    """The first line of stderr that reports an error or a panic."""
    for ln in stderr.splitlines():
        s = ln.strip()
        if s.startswith("error") or "panicked" in s:
            return s
    return None


def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


def convergence_warning(stderr, joints):
    """The `warning:` line that says why the final error exceeds the tolerance, naming a joint of the arm or
    a task coordinate (the CLI's contract: `warning: final error E rad exceeds 1e-2 rad: worst joint NAME ...`);
    None if there is none."""
    coords = {"x", "y", "z", "rx", "ry", "rz", "roll", "pitch", "yaw"}
    for ln in stderr.splitlines():
        s = ln.strip()
        if not s.startswith("warning:") or "final error" not in s:
            continue
        words = set(re.findall(r"[A-Za-z0-9_.\-]+", s))
        if words & set(joints or ()) or words & coords:
            return s
    return None


def classify(rc, summary, stderr, joints, timed_out=False):
    """(verdict, cause) of one run; `summary` is the parsed `--json` object or None."""
    if timed_out:
        return "FAILED", f"timeout after {TIMEOUT_S} s"
    if "panicked" in stderr or "RUST_BACKTRACE" in stderr:
        return "FAILED", "panic: " + (first_error(stderr) or "")
    if rc != 0:
        return "FAILED", first_error(stderr) or f"exit status {rc}"
    if not isinstance(summary, dict):
        return "FAILED", "no JSON summary on stdout"
    for key in ("final_error", "rms_error", "max_error", "max_torque"):
        if not finite(summary.get(key)):
            return "FAILED", f"non-finite {key} ({summary.get(key)!r}) with exit 0"
    if summary["final_error"] <= TOLERANCE:
        return "reached", ""
    warning = convergence_warning(stderr, joints)
    if warning:
        return "warned", warning
    return "FAILED", f"silent non-convergence: final error {summary['final_error']:.3g} > {TOLERANCE:g}, no warning"


@dataclasses.dataclass
class Run:
    """One arm × law × scenario and what came of it."""

    arm: str
    law: str
    scenario: str
    cmd: list
    verdict: str = ""
    cause: str = ""
    final_error: float = None
    rms_error: float = None
    max_torque: float = None
    saturated_steps: int = None
    saturated_steps_per_joint: dict = None
    wall_s: float = None
    warnings: list = dataclasses.field(default_factory=list)
    diagnosis: dict = None

    def command(self):
        """The command that reproduces this run."""
        return shlex.join(self.cmd)


def _saturation_per_joint(summary, joints):
    s = summary.get("saturated_steps_per_joint") if isinstance(summary, dict) else None
    if isinstance(s, dict):
        return {str(k): int(v) for k, v in s.items()}
    if isinstance(s, list) and joints and len(s) == len(joints):
        return dict(zip(joints, (int(v) for v in s)))
    return None


def execute(run, joints):
    """Runs `run.cmd`, fills the verdict and numbers; returns the run."""
    t0 = time.monotonic()
    timed_out = False
    try:
        out = subprocess.run(run.cmd, capture_output=True, text=True, timeout=TIMEOUT_S)
        rc, stdout, stderr = out.returncode, out.stdout, out.stderr
    except subprocess.TimeoutExpired as e:
        rc, stdout, stderr, timed_out = -1, e.stdout or "", e.stderr or "", True
        stdout = stdout.decode() if isinstance(stdout, bytes) else stdout
        stderr = stderr.decode() if isinstance(stderr, bytes) else stderr
    run.wall_s = time.monotonic() - t0
    summary = None
    for ln in reversed(stdout.splitlines()):
        if ln.lstrip().startswith("{"):
            try:
                summary = json.loads(ln)
            except json.JSONDecodeError:
                pass
            break
    if isinstance(summary, dict):
        run.final_error = summary.get("final_error")
        run.rms_error = summary.get("rms_error")
        run.max_torque = summary.get("max_torque")
        run.saturated_steps = summary.get("saturated_steps")
        run.saturated_steps_per_joint = _saturation_per_joint(summary, joints)
        per = summary.get("final_error_per_coordinate")
        if run.final_error is not None and isinstance(per, dict) and per and all(map(finite, per.values())):
            # rmc names the worst coordinate itself (a joint, or x/y/z for task-space laws): no rerun needed
            worst = max(per, key=per.get)
            sat = {j: k for j, k in (run.saturated_steps_per_joint or {}).items() if k}
            run.diagnosis = {"worst_joint": worst, "worst_joint_error": per[worst], "saturated_ticks": sat}
    run.warnings = [ln.strip() for ln in stderr.splitlines() if ln.strip().startswith("warning:")]
    run.verdict, run.cause = classify(rc, summary, stderr, joints, timed_out)
    return run


def diagnose(run, joints, efforts):
    """For a run that did not reach: rerun it with `--out` and read the CSV time series: the worst joint at the
    end (|q_i − q_ref,i|) and, per joint, the ticks at which |τ_i| sat at its effort limit. Best effort:
    None where the CSV's columns are not recognized."""
    with tempfile.TemporaryDirectory(prefix="rmc-corpus-") as d:
        try:
            out = subprocess.run(run.cmd + ["--out", d], capture_output=True, text=True, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return None
        path = pathlib.Path(d) / "timeseries.csv"
        if out.returncode != 0 or not path.exists():
            return None
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    header, data = rows[0], [r for r in rows[1:] if r and not r[0].startswith("#")]
    # columns q_<i>, q_ref_<i>, tau_<i> (1-based) or named after the joints, with or without a unit
    def col(prefix, i):
        keys = {f"{prefix}_{i + 1}", f"{prefix}_{joints[i]}"}
        for k, h in enumerate(header):
            base = h.split(" [")[0].strip()
            if base in keys:
                return k
        return None

    n = len(joints)
    cq, cr, ct = ([col(p, i) for i in range(n)] for p in ("q", "q_ref", "tau"))
    if not data or None in cq or None in cr:
        return None
    try:
        last = [float(x) for x in data[-1]]
        err = [abs(last[cq[i]] - last[cr[i]]) for i in range(n)]
        sat = {}
        if None not in ct:
            for i, j in enumerate(joints):
                e = efforts.get(j, math.inf)
                if math.isfinite(e):
                    k = sum(1 for r in data if abs(float(r[ct[i]])) >= e * (1 - 1e-9))
                    if k:
                        sat[j] = k
    except (ValueError, IndexError):
        return None
    worst = max(range(n), key=lambda i: err[i])
    return {"worst_joint": joints[worst], "worst_joint_error": err[worst], "saturated_ticks": sat}


def plan(arm_list, law_list, robots, rmc, fraction, scenarios=SCENARIOS):
    """Every run of the sweep, arm-major."""
    runs = []
    for a in arm_list:
        for law in law_list:
            for sc in scenarios:
                cmd = [str(rmc), "sim", *a.arm_args(robots), "--controller", law, *scenario_args(sc, a, fraction)]
                runs.append(Run(arm=a.name, law=law, scenario=sc, cmd=cmd + ["--json"]))
    return runs


def sweep(arm_list, law_list=None, jobs=2, diagnose_failures=True, rmc=None, robots=None, progress=None):
    """Runs the sweep; returns (runs, load_errors, joints per arm, laws)."""
    rmc = rmc or rmc_path()
    if not pathlib.Path(rmc).exists():
        raise RuntimeError(f"{rmc} is missing: cargo build --release -p rmc-cli")
    robots = robots or robots_dir()
    spec = corpus_spec()
    law_list = law_list or laws(rmc)
    joints, load_errors = {}, {}
    for a in arm_list:
        names, err = joint_names(rmc, a, robots)
        if err:
            load_errors[a.name] = err
        joints[a.name] = names
    runs = plan(arm_list, law_list, robots, rmc, spec["payload_fraction"])
    by_name = {a.name: a for a in arm_list}
    for r in runs:
        if r.arm in load_errors:
            r.verdict, r.cause, r.wall_s = "FAILED", "load: " + load_errors[r.arm], 0.0
    todo = [r for r in runs if not r.verdict]
    done = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        # threads only wait: each runs one `rmc` process, so `jobs` processes run at once
        futs = {pool.submit(execute, r, joints[r.arm]): r for r in todo}
        for fut in concurrent.futures.as_completed(futs):
            fut.result()
            done += 1
            if progress:
                progress(done, len(todo), futs[fut])
        if diagnose_failures:
            cache = {}

            def diag(r):
                a = by_name[r.arm]
                if a.name not in cache:
                    cache[a.name] = effort_limits(a.urdf(robots))
                r.diagnosis = diagnose(r, joints[r.arm], cache[a.name])

            bad = [r for r in todo if r.verdict != "reached" and finite(r.final_error) and r.diagnosis is None]
            list(pool.map(diag, bad))
    return runs, load_errors, joints, law_list


# ---------------------------------------------------------------- reports


def _fmt(x, spec=".2e"):
    return "—" if x is None else (format(x, spec) if isinstance(x, float) else str(x))


def counts(runs, key):
    """{key value: {verdict: count}} over the runs."""
    out = {}
    for r in runs:
        c = out.setdefault(getattr(r, key), {v: 0 for v in VERDICTS})
        c[r.verdict] += 1
    return out


def summary_table(runs, key, title):
    """A Markdown table of verdict counts per `key` (law, scenario or arm)."""
    lines = [f"| {title} | " + " | ".join(VERDICTS) + " |", "|---|" + "---:|" * len(VERDICTS)]
    total = {v: 0 for v in VERDICTS}
    for k, c in counts(runs, key).items():
        lines.append(f"| {k} | " + " | ".join(str(c[v]) for v in VERDICTS) + " |")
        for v in VERDICTS:
            total[v] += c[v]
    lines.append("| **all** | " + " | ".join(f"**{total[v]}**" for v in VERDICTS) + " |")
    return "\n".join(lines)


def cause_group(r):
    """A short name for why a run did not reach, to group the findings."""
    c = r.cause
    if r.verdict == "reached":
        return None
    if c.startswith("load:"):
        return "loader error"
    if c.startswith("panic"):
        return "panic"
    if "timeout" in c:
        return "timeout"
    if "not finite" in c or "non-finite" in c or "NaN" in c:
        return "non-finite state or torque"
    if c.startswith("error"):
        if "trajectory" in c or "limit" in c or "--" in c:
            return "CLI error (trajectory / limits / option)"
        return "CLI error"
    sat = (r.diagnosis or {}).get("saturated_ticks") or r.saturated_steps_per_joint
    if sat and any(sat.values()):
        return "non-convergence with saturation at an effort limit"
    if r.law == "adaptive":
        return "non-convergence: adaptive drift"
    return "non-convergence without saturation"


def adaptive_vs_computed_torque(runs):
    """Per arm and scenario, adaptive's final error beside computed torque's (the same initial model: adaptive
    starts from it). Issue 13's bar: with model error and payload adaptive ends no worse than 2× computed
    torque; rows where either run has no finite final error are left out."""
    by = {(r.arm, r.law, r.scenario): r for r in runs}
    rows = []
    for (arm, law, sc), r in by.items():
        ct = by.get((arm, "computed-torque", sc))
        if law != "adaptive" or ct is None or not (finite(r.final_error) and finite(ct.final_error)):
            continue
        ratio = r.final_error / ct.final_error if ct.final_error > 0 else math.inf
        rows.append({"arm": arm, "scenario": sc, "adaptive": r.final_error, "computed_torque": ct.final_error,
                     "ratio": ratio})
    return rows


def write_reports(runs, load_errors, arm_list, law_list, out_dir, wall_s, title="Corpus sweep", jobs=2):
    """target/corpus/<name>.md and .json."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    spec = corpus_spec()
    doc = {
        "corpus": f"{spec['package']} {spec['version']}",
        "tolerance": TOLERANCE,
        "payload_fraction": spec["payload_fraction"],
        "jobs": jobs,
        "wall_time_s": wall_s,
        "laws": law_list,
        "scenarios": list(SCENARIOS),
        "arms": [dataclasses.asdict(a) for a in arm_list],
        "load_errors": load_errors,
        "counts_per_law": counts(runs, "law"),
        "counts_per_scenario": counts(runs, "scenario"),
        "adaptive_vs_computed_torque": adaptive_vs_computed_torque(runs),
        "runs": [{**dataclasses.asdict(r), "cmd": r.command()} for r in runs],
    }
    stem = "fast" if title.endswith("(fast subset)") else "corpus"
    (out_dir / f"{stem}.json").write_text(json.dumps(doc, indent=1, allow_nan=True))
    md = [f"# {title}: {spec['package']} {spec['version']}", ""]
    md.append(
        f"{len(arm_list)} arms × {len(law_list)} laws × {len(SCENARIOS)} scenarios = {len(runs)} runs, "
        f"{jobs} at a time, {wall_s:.0f} s wall. Reached: final error ≤ {TOLERANCE:g} rad (m for task-space laws). "
        f"Model-error scenario: `--model-error 0.2 --payload P`, P = {spec['payload_fraction']:g} × payload class."
    )
    md += ["", "## Verdicts per law", "", summary_table(runs, "law", "law"), ""]
    md += ["## Verdicts per scenario", "", summary_table(runs, "scenario", "scenario"), ""]
    md += ["## Verdicts per arm", "", summary_table(runs, "arm", "arm"), ""]
    md += ["## Adaptive against computed torque (final error)", ""]
    md += ["| arm | scenario | adaptive | computed-torque | ratio |", "|---|---|---:|---:|---:|"]
    for row in adaptive_vs_computed_torque(runs):
        md.append(
            f"| {row['arm']} | {row['scenario']} | {row['adaptive']:.2e} | {row['computed_torque']:.2e} | "
            f"{row['ratio']:.3g} |"
        )
    md += [""]
    md += ["## Arms", "", "| arm | file | settings | payload class (P) | licence |", "|---|---|---|---|---|"]
    for a in arm_list:
        settings = " ".join(a.arm_args("")[2:]) or "defaults"
        p = spec["payload_fraction"] * a.payload_kg
        err = f" **load error: {load_errors[a.name]}**" if a.name in load_errors else ""
        payload = f"{a.payload_kg:g} kg ({p:g} kg): {a.payload_note}"
        md.append(f"| {a.name} | `{a.file}` | `{settings}`{err} | {payload} | {a.licence} |")
    md += ["", "## Runs", ""]
    md.append(
        "saturated: rmc's `saturated_steps`; in parentheses per joint its `saturated_steps_per_joint` where "
        "`--json` gives it, else the ticks at the URDF effort limit in the `--out` rerun. wall s: the whole "
        "`rmc sim` process. Worst joint: |q_i − q_ref,i| at the end of the `--out` rerun."
    )
    md.append("")
    md.append("| arm | law | scenario | final error | RMS error | max τ | saturated | verdict | wall s | cause |")
    md.append("|---|---|---|---:|---:|---:|---:|---|---:|---|")
    for r in runs:
        sat = _fmt(r.saturated_steps)
        per = r.saturated_steps_per_joint or (r.diagnosis or {}).get("saturated_ticks")
        if per and any(per.values()):
            sat += " (" + ", ".join(f"{j} {k}" for j, k in per.items() if k) + ")"
        cause = r.cause.replace("|", "\\|")
        if r.diagnosis:
            d = r.diagnosis
            cause += f" [worst {d['worst_joint']} {d['worst_joint_error']:.2e}]"
        md.append(
            f"| {r.arm} | {r.law} | {r.scenario} | {_fmt(r.final_error)} | {_fmt(r.rms_error)} | "
            f"{_fmt(r.max_torque, '.3g')} | {sat} | {r.verdict} | {_fmt(r.wall_s, '.1f')} | {cause} |"
        )
    (out_dir / f"{stem}.md").write_text("\n".join(md) + "\n")
    return out_dir / f"{stem}.md", out_dir / f"{stem}.json"


def findings(runs, wall_s=None):
    """Plain Markdown: every run that did not reach, grouped by cause (then by arm), with the command that
    reproduces it."""
    groups = {}
    for r in runs:
        g = cause_group(r)
        if g:
            groups.setdefault(g, []).append(r)
    md = ["# Corpus sweep findings", ""]
    n_bad = sum(len(v) for v in groups.values())
    took = f" ({wall_s:.0f} s wall)" if wall_s else ""
    md.append(f"{n_bad} of {len(runs)} runs did not reach their goal (final error > {TOLERANCE:g}){took}.")
    md.append("Paths: `$ERD` = the installed example-robot-data robots folder; rmc = target/release/rmc.")
    md += ["", "| cause | runs | arms |", "|---|---:|---|"]
    for g, rs in sorted(groups.items(), key=lambda kv: -len(kv[1])):
        arms_ = sorted({r.arm for r in rs})
        md.append(f"| {g} | {len(rs)} | {', '.join(arms_)} |")
    md.append("")
    for g, rs in sorted(groups.items(), key=lambda kv: -len(kv[1])):
        md += [f"## {g} ({len(rs)} runs)", ""]
        by_arm = {}
        for r in rs:
            by_arm.setdefault(r.arm, []).append(r)
        for arm, ars in by_arm.items():
            md.append(f"### {arm} ({len(ars)} runs)")
            md.append("")
            for r in ars:
                d = r.diagnosis or {}
                extra = ""
                if d:
                    extra = f"; worst {d['worst_joint']} ({d['worst_joint_error']:.2e})"
                    if d.get("saturated_ticks"):
                        extra += "; ticks at the effort limit " + ", ".join(
                            f"{j}: {k}" for j, k in d["saturated_ticks"].items()
                        )
                fe = "" if r.final_error is None else f" final {r.final_error:.3g}, RMS {r.rms_error:.3g};"
                md.append(f"- {r.law} / {r.scenario}:{fe} {r.cause}{extra}")
                md.append(f"  `{r.command()}`")
            md.append("")
    return "\n".join(md) + "\n"


def relative_command(text, robots, rmc):
    """Shortens the absolute paths in a report to `$ERD/...` and `target/release/rmc`."""
    return text.replace(str(robots), "$ERD").replace(str(rmc), "target/release/rmc")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=2, help="rmc processes at a time (default 2)")
    ap.add_argument("--fast", action="store_true", help="only the arms marked fast = true (the CI subset)")
    ap.add_argument("--arms", help="comma-separated arm names (default: every arm)")
    ap.add_argument("--laws", help="comma-separated law names (default: rmc sim --list)")
    ap.add_argument("--out", default=str(target_dir() / "corpus"), help="report folder (default target/corpus)")
    ap.add_argument("--rmc", help="rmc binary (default target/release/rmc)")
    ap.add_argument("--no-diagnose", action="store_true", help="skip the --out rerun of runs that did not reach")
    ap.add_argument("--findings", help="also write the grouped findings (Markdown) to this file")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        ap.error("--jobs must be ≥ 1")
    arm_list = arms()
    if args.fast:
        arm_list = [a for a in arm_list if a.fast]
    if args.arms:
        want = args.arms.split(",")
        unknown = set(want) - {a.name for a in arm_list}
        if unknown:
            ap.error(f"unknown arms {sorted(unknown)}; arms.toml has {[a.name for a in arms()]}")
        arm_list = [a for a in arm_list if a.name in want]
    rmc = pathlib.Path(args.rmc) if args.rmc else rmc_path()
    robots = robots_dir()

    def progress(done, total, r):
        if sys.stderr.isatty() or done % 25 == 0 or done == total:
            print(f"[{done}/{total}] {r.arm} {r.law} {r.scenario}: {r.verdict}", file=sys.stderr)

    t0 = time.monotonic()
    runs, load_errors, _, law_list = sweep(
        arm_list,
        args.laws.split(",") if args.laws else None,
        jobs=args.jobs,
        diagnose_failures=not args.no_diagnose,
        rmc=rmc,
        robots=robots,
        progress=progress,
    )
    wall = time.monotonic() - t0
    title = "Corpus sweep (fast subset)" if args.fast else "Corpus sweep"
    md, js = write_reports(runs, load_errors, arm_list, law_list, args.out, wall, title, args.jobs)
    for p in (md, js):
        p.write_text(relative_command(p.read_text(), robots, rmc))
    if args.findings:
        pathlib.Path(args.findings).write_text(relative_command(findings(runs, wall), robots, rmc))
    print(summary_table(runs, "law", "law"))
    c = {v: sum(1 for r in runs if r.verdict == v) for v in VERDICTS}
    print(f"\n{len(runs)} runs in {wall:.0f} s: " + ", ".join(f"{v} {c[v]}" for v in VERDICTS))
    print(f"table: {md}\n       {js}")
    return 0 if c["FAILED"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
