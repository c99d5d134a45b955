"""The payload × controller sweep (tests/python/sweep.py) gives identical results with
concurrent.futures (instances reused through fmi2Reset) and with dask.distributed (a LocalCluster of two
worker processes): every summary number equal (==; each case is the same deterministic computation).
Small grid (3 payloads × 2 controllers, 0.5 s each) to keep the suite fast; the reuse is checked too: a
worker ran more than one case, and a reset instance gives what a fresh one gives.
"""

import sweep


def strip(rows):
    return [{k: v for k, v in r.items() if k != "pid"} for r in rows]


def test_local_and_dask_sweeps_are_identical():
    grid = sweep.cases([0.0, 0.75, 1.5], ["pd-gravity", "computed-torque"], 0.5)
    local = sweep.run_local(grid, workers=2)
    assert len({r["pid"] for r in local}) <= 2 < len(local), "instances are reused across cases"
    dask_rows = sweep.run_dask(grid, workers=2)
    assert strip(local) == strip(dask_rows)
    # in this process: a fresh pair, then the same case after fmi2Reset, equal
    first = sweep.run_case(grid[1])
    again = sweep.run_case(grid[1])
    assert strip([first]) == strip([again]) == strip([local[1]])
    # the payload matters (the sweep is not trivially constant)
    by = {(r["controller"], r["payload"]): r for r in local}
    assert by[("pd-gravity", 1.5)]["max_error"] != by[("pd-gravity", 0.0)]["max_error"]
