"""Names of the FMUs' parameters the suites set beyond the issue's fixed ones (one place to adapt).

From fmu/src/variables.rs: `trajectory.source` (Enumeration rmc.TrajectorySource: external | quintic |
sine) selects the reference; its start is `external` (the q_ref/qd_ref/qdd_ref inputs) unless the FMU was
built with `rmc fmu controller --trajectory quintic|sine`; `quintic` generates the default run of `rmc sim`
from the `trajectory.*` parameters (start values: q_start, q_goal, 2 s motion, 1 s hold) and ignores the
q_ref inputs. The suites set the source they use explicitly either way.
"""

BUILTIN_TRAJECTORY = "trajectory.source"
BUILTIN_QUINTIC = "quintic"
EXTERNAL = "external"


def external(slave):
    """The parameters that make the controller FMU read its q_ref/qd_ref/qdd_ref inputs ({} if it has
    no trajectory source)."""
    return {BUILTIN_TRAJECTORY: EXTERNAL} if slave.has(BUILTIN_TRAJECTORY) else {}
