"""Names of the FMUs' parameters the suites set beyond the issue's fixed ones (one place to adapt)."""

# the controller FMU's built-in trajectory source: an Enumeration parameter choosing what drives the
# reference when the q_ref inputs are not set by the master, and its item for the default quintic
BUILTIN_TRAJECTORY = "trajectory"
BUILTIN_QUINTIC = "quintic"
