"""The simulated drives' EDS files, as the Rust side writes them, read by python-canopen.

The Rust example `export_eds` (can-bridge/drive-sim/examples) writes one EDS per simulated
CiA 402 node of a bridge configuration (what `rmc drive-sim --eds DIR` is to do) and lists,
one variable a line, what it wrote: index, sub-index, name, data type, access, PDO mapping and
the default value with $NODEID resolved. python-canopen (a CANopen stack this project did not
write) reads each file with `canopen.import_od`; every variable it finds must be the one the
Rust side wrote, and nothing more; its PDO objects read from the dictionary must give the
simulator's default PDOs (the codecs' frames), and `BaseNode402` must accept the dictionary.

Run:  python3 -m venv /tmp/venv && /tmp/venv/bin/pip install -r tests/requirements.txt
      /tmp/venv/bin/pytest tests/python/test_eds.py
RMC_CARGO_PROFILE=dev builds the example in the dev profile instead of --release.
"""

import collections
import os
import pathlib
import subprocess

import canopen
import pytest
from canopen.objectdictionary import ODArray, ODRecord, ODVariable

ROOT = pathlib.Path(__file__).resolve().parents[2]
CONFIG = ROOT / "can-bridge" / "examples" / "bridge.toml"

Row = collections.namedtuple("Row", "node index sub name data_type access pdo default")


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    out = tmp_path_factory.mktemp("eds")
    profile = [] if os.environ.get("RMC_CARGO_PROFILE") == "dev" else ["--release"]
    listing = subprocess.run(
        ["cargo", "run", "--quiet", *profile, "-p", "rmc-drive-sim", "--example", "export_eds", "--",
         str(CONFIG), str(out)],
        cwd=ROOT, check=True, capture_output=True, text=True,
    ).stdout
    files = collections.defaultdict(list)
    for line in listing.splitlines():
        file, node, index, sub, name, dt, access, pdo, default = line.split("\t")
        files[file].append(Row(int(node), int(index), int(sub), name, int(dt), access, pdo == "1", int(default)))
    assert len(files) == 4, "the four CiA 402 joints of bridge.toml (the others are MIT motors)"
    return files


def variables(od):
    """Every variable python-canopen holds: (index, sub) -> ODVariable."""
    found = {}
    for index in od:
        obj = od[index]
        if isinstance(obj, ODVariable):
            found[(obj.index, 0)] = obj
        elif isinstance(obj, (ODRecord, ODArray)):
            for sub in obj.subindices:
                found[(obj.index, sub)] = obj[sub]
    return found


def test_import_od_reads_what_rust_wrote(exported):
    for file, rows in exported.items():
        node = rows[0].node
        od = canopen.import_od(file, node)
        got = variables(od)
        assert set(got) == {(r.index, r.sub) for r in rows}, file
        for r in rows:
            v = got[(r.index, r.sub)]
            where = f"{file} 0x{r.index:04X}:{r.sub}"
            assert v.name == r.name, where
            assert v.data_type == r.data_type, where
            assert v.access_type == r.access, where
            assert v.pdo_mappable == r.pdo, where
            assert v.default == r.default, where
            assert v.writable == (r.access in ("rw", "wo", "rwr", "rww")), where
        info = od.device_information
        assert (info.vendor_number, info.product_number, info.revision_number) == (0, 0x0402, 1)
        assert info.nr_of_RXPDO == len({r.index for r in rows if 0x1400 <= r.index <= 0x15FF})
        assert info.nr_of_TXPDO == len({r.index for r in rows if 0x1800 <= r.index <= 0x19FF})
        assert info.allowed_baudrates == {1_000_000}


def test_default_pdos_from_the_dictionary(exported):
    for file, rows in exported.items():
        node_id = rows[0].node
        node = canopen.RemoteNode(node_id, canopen.import_od(file, node_id))
        default = {(r.index, r.sub): r.default for r in rows}
        # the PDO configuration from the dictionary's defaults (no bus), as the Rust side listed it
        for pdo, comm in ((node.rpdo, 0x1400), (node.tpdo, 0x1800)):
            assert len(pdo.map) == len({i for (i, _) in default if comm <= i < comm + 0x200})
            for number, m in pdo.map.items():
                # PdoMap.read(from_od=True) without its subscribe (there is no network here)
                m.subscribe = lambda: None
                m.read(from_od=True)
                index = comm + number - 1
                assert m.cob_id == default[(index, 1)] & 0x1FFFFFFF
                assert m.trans_type == default[(index, 2)]
                entries = [default[(index + 0x200, k)] for k in range(1, default[(index + 0x200, 0)] + 1)]
                assert [(v.index, v.subindex, v.length) for v in m.map] == [
                    (e >> 16, (e >> 8) & 0xFF, e & 0xFF) for e in entries if e
                ]
        # and they are the codecs' frames (rmc_can::cia402::pdo)
        rpdo1, tpdo1, tpdo2 = node.rpdo.map[1], node.tpdo.map[1], node.tpdo.map[2]
        assert rpdo1.cob_id == 0x200 + node_id and rpdo1.enabled
        assert tpdo1.cob_id == 0x180 + node_id and tpdo2.cob_id == 0x280 + node_id
        assert [v.index for v in rpdo1.map] == [0x6040, 0x6071]
        assert [v.index for v in tpdo1.map] == [0x6041, 0x6077]
        assert [v.index for v in tpdo2.map] == [0x6064, 0x606C]
        assert all(m.trans_type == 1 for m in (rpdo1, tpdo1, tpdo2)), "synchronous, every SYNC"
        assert [len(m.data) for m in (rpdo1, tpdo1, tpdo2)] == [4, 4, 8]


def test_base_node_402_accepts_it(exported):
    for file, rows in exported.items():
        node_id = rows[0].node
        drive = canopen.BaseNode402(node_id, canopen.import_od(file, node_id))
        od = drive.object_dictionary
        for index in (0x6040, 0x6041, 0x6060, 0x6061, 0x6064, 0x606C, 0x6071, 0x6077):
            assert index in od, f"0x{index:04X}"
        assert od[0x6040].pdo_mappable and od[0x6040].writable
        assert od[0x6041].pdo_mappable and not od[0x6041].writable
