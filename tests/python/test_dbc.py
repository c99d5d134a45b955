"""Cross-check of rmc-can's frame encoders against its generated DBC with cantools.

For each bridge configuration the Rust example `encode_frames` (can-bridge/protocol/examples) prints
JSON of frames made by the Rust encoders, together with the physical joint-side values they
were made from, and writes the DBC file. cantools decodes every frame with that DBC; each
signal must come back within one quantisation step (|factor| of the signal).

Run:  python3 -m venv /tmp/venv && /tmp/venv/bin/pip install -r tests/requirements.txt
      /tmp/venv/bin/pytest tests/python/test_dbc.py
The cargo target directory is taken from CARGO_TARGET_DIR if set.
"""

import json
import os
import pathlib
import subprocess
import textwrap

import cantools
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "can-bridge" / "examples"

# A configuration that exercises what the example configurations do not: negative direction
# with offsets on both protocols, gear ratios on MIT joints, a reply torque range different from
# the command range, non-default Kp/Kd ranges, two MIT motors sharing a master id on a bus with
# CiA 402 drives, and a slower rate.
TRICKY = textwrap.dedent(
    """
    [master]
    node_id = 100
    heartbeat_ms = 50
    rate_hz = 250

    [[bus]]
    interface = "vcan0"
    bitrate = 1000000

    [[bus]]
    interface = "vcan1"
    bitrate = 500000

    [[joint]]
    name = "j1"
    bus = "vcan0"
    protocol = "cia402"
    node_id = 10
    gear_ratio = 121.5
    direction = -1
    offset_counts = -98765
    max_torque_nm = 300.0
    rated_torque_mnm = 2390
    counts_per_rad = 1591.5494309189535
    velocity_counts_per_rad_s = 159.15494309189535

    [[joint]]
    name = "j2"
    bus = "vcan0"
    protocol = "mit"
    node_id = 11
    gear_ratio = 3.0
    direction = -1
    offset_counts = 1234
    max_torque_nm = 40.0
    p_max = 95.5
    v_max = 30.0
    t_max = 10.0
    t_max_reply = 24.0
    kp_max = 200.0
    kd_max = 10.0
    master_id = 0x101

    [[joint]]
    name = "j3"
    bus = "vcan0"
    protocol = "mit"
    node_id = 12
    gear_ratio = 1.0
    direction = 1
    offset_counts = -500
    max_torque_nm = 5.0
    p_max = 12.5
    v_max = 65.0
    t_max = 18.0
    master_id = 0x101

    [[joint]]
    name = "j-4/wrist"
    bus = "vcan1"
    protocol = "cia402"
    node_id = 13
    gear_ratio = 50.0
    direction = 1
    offset_counts = 77
    max_torque_nm = 20.0
    rated_torque_mnm = 640
    counts_per_rad = 2607.5945876176133
    """
)


def run_example(config: pathlib.Path, dbc: pathlib.Path, *extra: str) -> dict:
    cmd = [
        # --release: reuse the release build `cargo xtask test` made just before
        "cargo", "run", "--quiet", "--release", "-p", "rmc-can", "--example", "encode_frames", "--",
        str(config), "--dbc", str(dbc), *extra,
    ]
    res = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=1800)
    assert res.returncode == 0, f"{' '.join(cmd)} failed:\n{res.stderr}"
    return json.loads(res.stdout)


def configs(tmp: pathlib.Path):
    tricky = tmp / "tricky.toml"
    tricky.write_text(TRICKY)
    return {"panda": EXAMPLES / "bridge.toml", "ur5": EXAMPLES / "ur5.toml", "tricky": tricky}


@pytest.fixture(scope="module", params=["panda", "ur5", "tricky"])
def decoded(request, tmp_path_factory):
    tmp = tmp_path_factory.mktemp(request.param)
    config = configs(tmp)[request.param]
    dbc_path = tmp / "out.dbc"
    frames = run_example(config, dbc_path)["frames"]
    db = cantools.database.load_file(str(dbc_path), database_format="dbc", strict=True)
    return request.param, frames, db


def check_frames(frames, db):
    checked = 0
    for fr in frames:
        msg = db.get_message_by_frame_id(fr["id"])
        assert msg.name == fr["message"], fr
        data = bytes.fromhex(fr["data"])
        assert len(data) == msg.length, (fr, msg.length)
        values = msg.decode(data, decode_choices=False, scaling=True)
        for name, expected in fr["signals"].items():
            sig = msg.get_signal_by_name(name)
            got = values[name]
            step = abs(sig.scale)
            tol = step * (1 + 1e-6) + 1e-9 * max(1.0, abs(expected))
            assert abs(got - expected) <= tol, (
                f"{fr['message']}.{name}: cantools {got}, expected {expected} (step {step})"
            )
            checked += 1
        # every signal of the (multiplexed) message that was decoded was also checked
        assert set(values) == set(fr["signals"]) or not fr["signals"], (fr["message"], set(values))
    return checked


def test_every_frame_decodes_to_the_encoded_values(decoded):
    name, frames, db = decoded
    n = check_frames(frames, db)
    assert n > 0
    # one DBC message per frame kind, and the DBC has nothing we did not encode
    assert {fr["id"] for fr in frames} == {m.frame_id for m in db.messages}, name


def test_units_and_byte_order(decoded):
    _, _, db = decoded
    for m in db.messages:
        for s in m.signals:
            if s.name.endswith("Torque") or s.name in ("TargetTorque", "TorqueActual"):
                assert s.unit == "Nm", (m.name, s.name)
            if s.name.endswith("Position") or s.name == "PositionActual":
                assert s.unit == "rad"
            if s.name.endswith("Velocity") or s.name == "VelocityActual":
                assert s.unit == "rad/s"
        if m.name.endswith("_MIT_Cmd") or m.name.startswith("MIT_Reply_"):
            for s in m.signals:
                if s.length in (12, 16):
                    assert s.byte_order == "big_endian", (m.name, s.name)
        if m.name.endswith(("_RPDO1", "_TPDO1", "_TPDO2")):
            assert all(s.byte_order == "little_endian" for s in m.signals)


def test_committed_dbc_matches_generated(tmp_path):
    out = tmp_path / "bridge.dbc"
    run_example(EXAMPLES / "bridge.toml", out)
    assert out.read_bytes() == (EXAMPLES / "bridge.dbc").read_bytes()


def test_per_bus_dbc(tmp_path):
    dbc_path = tmp_path / "can2.dbc"
    frames = run_example(EXAMPLES / "bridge.toml", dbc_path, "--bus", "can2")["frames"]
    db = cantools.database.load_file(str(dbc_path), database_format="dbc", strict=True)
    assert check_frames(frames, db) > 0
    assert {m.name for m in db.messages} == {
        "panda_joint5_MIT_Cmd", "panda_joint6_MIT_Cmd", "MIT_Reply_07F",
    }


def test_mit_reference_vector_through_cantools(tmp_path):
    """The AK80-9 test vector p=1, v=0, Kp=20, Kd=0.5, tau=1.5 -> 8A 3C 7F F0 A3 19 98 AA."""
    dbc_path = tmp_path / "panda.dbc"
    run_example(EXAMPLES / "bridge.toml", dbc_path)
    db = cantools.database.load_file(str(dbc_path))
    msg = db.get_message_by_name("panda_joint5_MIT_Cmd")
    v = msg.decode(bytes.fromhex("8A3C7FF0A31998AA"))
    assert v["Position"] == pytest.approx(1.0, abs=msg.get_signal_by_name("Position").scale)
    assert v["Velocity"] == pytest.approx(0.0, abs=msg.get_signal_by_name("Velocity").scale)
    assert v["Kp"] == pytest.approx(20.0, abs=msg.get_signal_by_name("Kp").scale)
    assert v["Kd"] == pytest.approx(0.5, abs=msg.get_signal_by_name("Kd").scale)
    assert v["Torque"] == pytest.approx(1.5, abs=msg.get_signal_by_name("Torque").scale)
    zero = msg.decode(bytes.fromhex("7FFF7FF0000007FF"))
    assert all(abs(zero[k]) <= msg.get_signal_by_name(k).scale for k in ("Position", "Velocity", "Torque"))
