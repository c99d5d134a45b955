"""The bridge's candump frame log read by an independent tool: cantools parses every line of `frames.log`
and decodes the frames with the DBC that `rmc dbc` writes for the same configuration.

`rmc bridge --sim` runs the real master against the simulated drives in-process (in-memory buses), so this
runs on any host. The arm is core/robots/planar2.urdf with one CiA 402 drive (can0) and one MIT motor
(can1), as in cli/tests/bridge_sim.rs.
"""

import pathlib
import subprocess

import cantools
import pytest
from cantools.logreader import Parser

from fmu_support.build import ROOT, rmc_binary

MIXED = """
[master]
rate_hz = 250

[safety]
feedback_timeout_cycles = 10

[[bus]]
interface = "can0"

[[bus]]
interface = "can1"

[[joint]]
name = "joint1"
bus = "can0"
protocol = "cia402"
node_id = 1
gear_ratio = 50.0
max_torque_nm = 100.0
rated_torque_mnm = 1000
counts_per_rad = 651.8986469044033

[[joint]]
name = "joint2"
bus = "can1"
protocol = "mit"
node_id = 2
gear_ratio = 2.0
direction = -1
max_torque_nm = 50.0
p_max = 12.5
v_max = 50.0
t_max = 30.0
master_id = 0x7E
command_timeout_ms = 40
"""

# CiA 402 statusword: "operation enabled" is xxxx xxxx x01x 0111 (mask 0x6F, value 0x27).
OPERATION_ENABLED = (0x6F, 0x27)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("bridge")
    cfg = d / "mixed.toml"
    cfg.write_text(MIXED)
    dbc = d / "mixed.dbc"
    subprocess.run([str(rmc_binary()), "dbc", "--config", str(cfg), "-o", str(dbc)], cwd=ROOT, check=True)
    p = subprocess.run(
        [str(rmc_binary()), "bridge", "--sim", "--no-rt", "--config", str(cfg), "--urdf", "core/robots/planar2.urdf",
         "--controller", "pd-gravity", "--trajectory", "quintic", "--duration", "1", "--feedback-window", "0.9",
         "--log", str(d / "log")],
        cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    return d / "log" / "frames.log", cantools.database.load_file(str(dbc))


def test_every_line_of_the_frame_log_is_candump_format(run):
    log, _ = run
    lines = [line for line in log.read_text().splitlines() if line.strip()]
    with log.open() as f:
        parsed = [frame for _, frame in Parser(f).iterlines(keep_unknowns=True)]
    # every line parses: a line cantools cannot read gives None
    assert len(lines) > 500, "a 1 s run at 250 Hz sends and receives hundreds of frames"
    assert all(f is not None for f in parsed), [l for l, f in zip(lines, parsed) if f is None][:5]
    channels = {f.channel for f in parsed}
    assert channels == {"can0", "can1"}
    # timestamps are absolute (seconds since the epoch) and never go backwards by more than a receive race
    ts = [f.timestamp.timestamp() for f in parsed]
    assert all(b - a > -1e-3 for a, b in zip(ts, ts[1:]))


def test_dbc_decodes_the_pdos_and_mit_frames_and_shows_the_drive_enabled(run):
    log, db = run
    with log.open() as f:
        frames = [frame for _, frame in Parser(f).iterlines() if frame is not None]
    ids = {m.frame_id: m for m in db.messages}
    decoded, statuswords, mit_torques = 0, [], []
    for fr in frames:
        msg = ids.get(fr.frame_id)
        if msg is None or len(fr.data) != msg.length:
            continue  # NMT/SDO/heartbeat frames of other lengths, MIT enter/exit commands
        values = msg.decode(fr.data)
        decoded += 1
        if msg.name == "joint1_TPDO1":
            statuswords.append(int(values["Statusword"]))
        if msg.name == "joint2_MIT_Cmd":
            mit_torques.append(float(values["Torque"]))
    assert decoded > 300
    mask, value = OPERATION_ENABLED
    assert any(sw & mask == value for sw in statuswords), "the CiA 402 drive reached operation enabled"
    # the orderly stop leaves the drive out of operation enabled
    assert statuswords[-1] & mask != value
    # MIT torques decode inside the configured range (t_max = 30 N.m on the motor side)
    assert mit_torques and all(abs(t) <= 60.0 for t in mit_torques)
