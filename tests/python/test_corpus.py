"""The corpus sweep's fast subset (the `fast = true` arms of tests/corpus/arms.toml) × every law × the three
scenarios, through the release `rmc` (tests/python/corpus.py; `cargo xtask corpus` runs every arm).

The contract asserted per arm and scenario: no run FAILED, i.e. every run either reaches its goal (final
error ≤ 1e-2 rad or m) or exits 0 with a finite summary and a `warning:` on stderr that names the joint (or
task coordinate) at fault. A failure message lists each failed law with its cause, the worst joint at the end
and the command that reproduces it. The table of the subset is written to target/corpus/fast.md and .json.

Also: every declared arm (not only the fast ones) loads; the files the corpus declares unloadable are
refused with an `error:` line, never a panic; the verdict rules themselves on constructed cases.
"""

import math
import pathlib
import subprocess
import time

import pytest

import corpus

SPEC = corpus.corpus_spec()
ARMS = corpus.arms(SPEC)
FAST = [a for a in ARMS if a.fast]


@pytest.fixture(scope="module")
def rmc():
    path = corpus.rmc_path()
    if not path.exists():
        pytest.fail(f"{path} is missing: cargo build --release -p rmc-cli")
    return path


@pytest.fixture(scope="module")
def robots():
    return corpus.robots_dir()


@pytest.fixture(scope="module")
def fast_sweep(rmc, robots):
    """The fast subset, once, 2 `rmc` processes at a time; its table goes to target/corpus/fast.*."""
    t0 = time.monotonic()
    runs, load_errors, joints, laws = corpus.sweep(FAST, jobs=2, rmc=rmc, robots=robots)
    wall = time.monotonic() - t0
    out = corpus.target_dir() / "corpus"
    md, js = corpus.write_reports(runs, load_errors, FAST, laws, out, wall, "Corpus sweep (fast subset)", jobs=2)
    for p in (md, js):
        p.write_text(corpus.relative_command(p.read_text(), robots, rmc))
    print(f"\nfast corpus subset: {len(runs)} runs in {wall:.0f} s; table {md}")
    return {"runs": runs, "load_errors": load_errors, "joints": joints, "laws": laws, "wall": wall}


# ---------------------------------------------------------------- the declaration


def test_arms_toml_is_complete_and_consistent(robots):
    assert SPEC["package"] == "example-robot-data" and SPEC["version"] == "6.0.0"
    assert 0 < SPEC["payload_fraction"] <= 1
    assert FAST and len(FAST) < len(ARMS)
    for a in ARMS:
        urdf = a.urdf(robots)
        assert urdf.is_file(), f"{a.name}: {urdf} is not in the installed package"
        assert a.payload_kg > 0 and a.payload_note and a.licence, a.name
        joints = {j.get("name") for j in corpus.ET.parse(urdf).getroot().findall("joint")}
        links = {ln.get("name") for ln in corpus.ET.parse(urdf).getroot().findall("link")}
        for j, _ in a.lock:
            assert j in joints, f"{a.name}: --lock {j}: no such joint in {a.file}"
        for link in (a.base, a.tip):
            assert link is None or link in links, f"{a.name}: no link {link} in {a.file}"


def test_every_declared_arm_loads(rmc, robots):
    errors = {}
    for a in ARMS:
        names, err = corpus.joint_names(rmc, a, robots)
        if err or not names:
            errors[a.name] = err or "no joint listed"
    assert not errors, f"arms that do not load: {errors}"


@pytest.mark.parametrize("entry", SPEC.get("unloadable", []), ids=lambda e: e["name"])
def test_unloadable_files_are_refused_with_an_error(rmc, robots, entry):
    out = subprocess.run(
        [str(rmc), "info", "--urdf", str(pathlib.Path(robots) / entry["file"])], capture_output=True, text=True
    )
    assert out.returncode != 0, f"{entry['file']} loaded, but arms.toml says: {entry['reason']}"
    assert "panicked" not in out.stderr
    assert corpus.first_error(out.stderr), f"no `error:` line: {out.stderr!r}"


# ---------------------------------------------------------------- the verdict rules


def ok(final, **kw):
    return {"final_error": final, "rms_error": 0.1, "max_error": 0.2, "max_torque": 3.0, **kw}


JOINTS = ["shoulder", "elbow", "wrist"]
# the CLI's wording (rmc_core::simulation::Diagnosis)
WARNING = (
    "warning: final error 3.10e-2 rad exceeds 1e-2 rad: worst joint elbow (3.00e-2 rad); likely cause: joint "
    "elbow saturated at its effort limit 28 N.m in 512 of 3000 steps"
)
TASK_WARNING = "warning: final error 5.00e-1 m exceeds 1e-2 m: worst coordinate z (4.00e-1 m); likely cause: ..."


@pytest.mark.parametrize(
    "rc, summary, stderr, verdict",
    [
        (0, ok(corpus.TOLERANCE), "", "reached"),  # the tolerance itself reaches
        (0, ok(0.0), "warning: link `x` violates the triangle inequality", "reached"),
        (0, ok(math.nextafter(corpus.TOLERANCE, 1)), "", "FAILED"),  # silent non-convergence
        (0, ok(0.5), WARNING, "warned"),
        (0, ok(0.5), WARNING.replace("elbow", "knee"), "FAILED"),  # names no joint of this arm
        (0, ok(0.5), "warning: joint elbow has no effort limit", "FAILED"),  # a load warning is no reason
        (0, ok(0.5), TASK_WARNING, "warned"),
        (0, ok(float("nan")), "", "FAILED"),
        (0, ok(0.0, max_torque=None), "", "FAILED"),  # serde_json writes NaN as null
        (0, None, "", "FAILED"),
        (1, None, "error: plant state after step[0] is not finite (NaN)", "FAILED"),
        (101, None, "thread 'main' panicked at core/src/x.rs:1:1", "FAILED"),
        (0, ok(0.0), "thread 'main' panicked at core/src/x.rs:1:1", "FAILED"),
    ],
)
def test_verdict_rules(rc, summary, stderr, verdict):
    got, cause = corpus.classify(rc, summary, stderr, JOINTS)
    assert got == verdict, cause
    assert (cause == "") == (verdict == "reached")


def test_a_timeout_fails():
    assert corpus.classify(0, ok(0.0), "", JOINTS, timed_out=True)[0] == "FAILED"


# ---------------------------------------------------------------- the fast sweep


@pytest.mark.parametrize("scenario", corpus.SCENARIOS)
@pytest.mark.parametrize("arm", [a.name for a in FAST])
def test_no_run_fails(fast_sweep, arm, scenario):
    runs = [r for r in fast_sweep["runs"] if r.arm == arm and r.scenario == scenario]
    assert len(runs) == len(fast_sweep["laws"]), "one run per law"
    bad = [r for r in runs if r.verdict == "FAILED"]
    lines = []
    for r in bad:
        d = r.diagnosis or {}
        where = f" [worst {d['worst_joint']} {d['worst_joint_error']:.2e}]" if d else ""
        lines.append(f"  {r.law}: {r.cause}{where}\n    {r.command()}")
    if bad:
        pytest.fail(f"{arm} / {scenario}: {len(bad)} of {len(runs)} laws FAILED:\n" + "\n".join(lines), pytrace=False)


def test_the_fast_table_holds_every_run(fast_sweep):
    runs = fast_sweep["runs"]
    assert len(runs) == len(FAST) * len(fast_sweep["laws"]) * len(corpus.SCENARIOS)
    assert {r.verdict for r in runs} <= set(corpus.VERDICTS)
    out = corpus.target_dir() / "corpus"
    doc = corpus.json.loads((out / "fast.json").read_text())
    assert len(doc["runs"]) == len(runs)
    assert sum(sum(c.values()) for c in doc["counts_per_law"].values()) == len(runs)
    text = (out / "fast.md").read_text()
    for a in FAST:
        assert a.licence in text, f"the table names {a.name}'s licence"
    # a run that exited 0 has its numbers in the table
    for r in runs:
        if not r.cause.startswith(("error", "load", "panic", "timeout", "no JSON")):
            assert corpus.finite(r.final_error) or r.verdict == "FAILED"


def test_adaptive_ends_no_worse_than_twice_computed_torque_with_model_error(fast_sweep):
    """Issue 13: adaptive starts from computed torque's model, so with model error and payload its final error
    is at most 2× computed torque's (or within the tolerance)."""
    rows = [r for r in corpus.adaptive_vs_computed_torque(fast_sweep["runs"]) if r["scenario"] == "model-error"]
    assert rows, "no arm has both runs finite"
    worse = [r for r in rows if r["adaptive"] > max(2 * r["computed_torque"], corpus.TOLERANCE)]
    assert not worse, "adaptive ends worse than 2× computed torque: " + "; ".join(
        f"{r['arm']}: {r['adaptive']:.3g} vs {r['computed_torque']:.3g}" for r in worse
    )
