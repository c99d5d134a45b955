"""An independent plant: the planar 2-link arm of tests/data/urdf/two_link.urdf in closed form.

Both joints turn about +y, so the arm moves in the vertical x-z plane; with gravity g along -z and the
link-1 angle q1 measured from +x toward -z (a rotation R_y(q1) takes x to (cos q1, 0, -sin q1)):

  M(q) = [[I1 + I2 + m1 c1² + m2 (l1² + c2² + 2 l1 c2 cos q2),  I2 + m2 (c2² + l1 c2 cos q2)],
          [I2 + m2 (c2² + l1 c2 cos q2),                          I2 + m2 c2²]]
  C(q, q̇) q̇ = m2 l1 c2 sin q2 · [-(2 q̇1 q̇2 + q̇2²),  q̇1²]
  g(q) = -g · [(m1 c1 + m2 l1) cos q1 + m2 c2 cos(q1 + q2),  m2 c2 cos(q1 + q2)]

(Spong, Hutchinson & Vidyasagar, *Robot Modeling and Control*, §7.4.1, with the vertical axis flipped by
the rotation's sign: V = m1 g z1 + m2 g z2 with z1 = -c1 sin q1, z2 = -l1 sin q1 - c2 sin(q1 + q2)).
M q̈ + C q̇ + g = τ, τ clamped at the URDF's effort limit as rmc's plant does, integrated by classic RK4
with the torque held over the step (zero-order hold). Nothing here comes from rmc.
"""

import numpy as np

L1, M1, C1, I1 = 0.5, 2.0, 0.25, 0.04
L2, M2, C2, I2 = 0.4, 1.0, 0.20, 0.01
G = 9.81
EFFORT = 60.0


def mass_matrix(q):
    c = np.cos(q[1])
    m12 = I2 + M2 * (C2 * C2 + L1 * C2 * c)
    return np.array([[I1 + I2 + M1 * C1 * C1 + M2 * (L1 * L1 + C2 * C2 + 2.0 * L1 * C2 * c), m12],
                     [m12, I2 + M2 * C2 * C2]])


def coriolis(q, qd):
    h = M2 * L1 * C2 * np.sin(q[1])
    return np.array([-h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), h * qd[0] * qd[0]])


def gravity(q):
    c12 = np.cos(q[0] + q[1])
    return -G * np.array([(M1 * C1 + M2 * L1) * np.cos(q[0]) + M2 * C2 * c12, M2 * C2 * c12])


def forward_dynamics(q, qd, tau):
    return np.linalg.solve(mass_matrix(q), tau - coriolis(q, qd) - gravity(q))


def tool_position(q):
    """World position (x, y, z) of the tool frame at the end of link 2 (m)."""
    return np.array([L1 * np.cos(q[0]) + L2 * np.cos(q[0] + q[1]), 0.0,
                     -(L1 * np.sin(q[0]) + L2 * np.sin(q[0] + q[1]))])


def energy(q, qd):
    """Kinetic plus potential energy (J), for the passive check."""
    z1 = -C1 * np.sin(q[0])
    z2 = -L1 * np.sin(q[0]) - C2 * np.sin(q[0] + q[1])
    return 0.5 * qd @ mass_matrix(q) @ qd + G * (M1 * z1 + M2 * z2)


class TwoLinkPlant:
    """The arm as a co-simulation plant for fmu_support.master.closed_loop: outputs() and step(tau, t, h)."""

    n = 2

    def __init__(self, q0=(0.0, 0.0), qd0=(0.0, 0.0)):
        self.q = np.array(q0, dtype=float)
        self.qd = np.array(qd0, dtype=float)

    def outputs(self):
        return list(self.q), list(self.qd)

    def step(self, tau, t, h):
        tau = np.clip(np.asarray(tau, dtype=float), -EFFORT, EFFORT)

        def f(q, v):
            return v, forward_dynamics(q, v, tau)

        q, v = self.q, self.qd
        k1q, k1v = f(q, v)
        k2q, k2v = f(q + 0.5 * h * k1q, v + 0.5 * h * k1v)
        k3q, k3v = f(q + 0.5 * h * k2q, v + 0.5 * h * k2v)
        k4q, k4v = f(q + h * k3q, v + h * k3v)
        self.q = q + h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q)
        self.qd = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
