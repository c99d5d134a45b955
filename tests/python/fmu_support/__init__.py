"""Helpers of the FMU test suites (tests/python/test_fmu_*.py), the sweep and the demo report.

* `build`: the `rmc` binary (target/release, else target/debug) and `rmc fmu controller|plant`, cached per
  process; `rmc sim` runs read back from their CSV.
* `slave`: one FMU instance through `fmpy.fmi2.FMU2Slave`, variables by name, parameters by type.
* `master`: the closed loop of two FMUs in the issue's order (plant q → controller inputs → tau → plant tau
  → step both), and the default quintic reference computed as rmc-core computes it.
* `two_link`: an independent planar 2-link arm in closed form (numpy), for tests/data/urdf/two_link.urdf.
* `params`: names of the FMUs' parameters beyond the issue's fixed ones (the trajectory source).
* `ssp`: writes an .ssp (SystemStructure.ssd in a zip) for `fmpy.ssp.simulation.simulate_ssp`.
"""
