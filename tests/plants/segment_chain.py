"""The flexible boom of plant (iii) (tests/plants/boom_plant.py): the part
of the boom beyond the rod eye C as a chain of finite segments, written
again from seed 000 paper I §3.2 and paper IV §3.2 for the tests,
independent of cranesim's rapier multibody.

The segments are those of the papers:
- N rigid segments of length l = L/N, each carrying two springs of segment
  stiffness ks = 2 E I / l (paper I eq. 1);
- two adjoining springs in series, kc = ks/2, between segments (paper I
  eq. 3, paper IV eq. 2), the segment's own ks at the root, where the chain
  is fixed to the rigid root part (paper I eq. 4);
- stiffness-proportional damping c = beta_k k (paper IV eq. 4).

The mass split is cranesim's stated assumption (DESIGN.md; paper III gives
only the total mass and its centre of gravity): 10 % as a point at the rod
eye, 0.1 % spread over the segments (slender rods, m l^2/12 about their
centres), the rest a point load at the tip, whose distance keeps the first
moment m g d of the rigid boom.

What differs from cranesim's formulation: Lagrange's equations of the
planar chain in the links' absolute angles alpha_0 (the boom angle theta)
.. alpha_N, a dense (N+1)x(N+1) mass matrix solved at every evaluation and
integrated with the rest of the plant by LSODA under error control, not
rapier's reduced-coordinate multibody with implicit joint springs at a
fixed step; and the static deflection at the start is the exact
equilibrium of the chain, not the small-deflection formula.
"""

import math

import numpy as np

ROOT_SHARE = 0.1  # point mass at the rod eye [share of the total], DESIGN.md assumption
SEGMENT_SHARE = 1e-3  # mass spread over the segments [share], the same assumption


class SegmentChain:
    """The boom from the hinge A: link 0 is the rigid root part A-C (length
    r), links 1..N the segments. Each point mass k sits on link n_k at the
    distance s_k from that link's start, so its position is
    p_k = sum_i a_ki e(alpha_i), with a_ki = len_i (i < n_k), s_k (i = n_k),
    0 (i > n_k), and e(alpha) = (cos alpha, sin alpha)."""

    def __init__(self, mass, rod_eye_distance, cog_distance, compliance, segments, damping_multiplier):
        m, r, d = mass, rod_eye_distance, cog_distance
        n = int(round(segments))
        m_root, m_b = ROOT_SHARE * m, SEGMENT_SHARE * m
        m_t = m - m_root - m_b
        # Tip distance from the first moment: m_r r + m_b (r + d')/2 + m_t d' = m d.
        d_tip = (m * d - m_root * r - 0.5 * m_b * r) / (m_t + 0.5 * m_b)
        if d_tip <= r:
            raise SystemExit(f"segment_chain.py: the load ({d_tip:.3f} m) must lie beyond the rod eye ({r} m)")
        length = d_tip - r
        l = length / n
        self.n = n
        self.lengths = np.array([r] + [l] * n)
        points = [(0, r, m_root)] + [(i, 0.5 * l, m_b / n) for i in range(1, n + 1)] + [(n, l, m_t)]
        a = np.zeros((len(points), n + 1))
        for k, (link, s, _) in enumerate(points):
            a[k, :link] = self.lengths[:link]
            a[k, link] = s
        masses = np.array([p[2] for p in points])
        # T = 1/2 sum_ij M_ij cos(alpha_i - alpha_j) alpha_i' alpha_j', M = a^T diag(m) a.
        self.M = a.T @ (masses[:, None] * a)
        self.inertia = np.array([0.0] + [m_b / n * l * l / 12.0] * n)
        # sum_k m_k a_ki: the gravity generalised force is -g cos(alpha_i) times this.
        self.first_moments = a.T @ masses
        ks = 2.0 / (compliance * l)  # paper I eq. 1, E I = 1 / compliance
        self.k = np.array([ks] + [0.5 * ks] * (n - 1))  # joints 1..N: root ks, then series ks/2
        self.c = damping_multiplier * self.k

    def accelerations(self, alpha, rate, torque_on_root, g):
        """Absolute angular accelerations [rad/s^2] of links 0..N, Lagrange:
        sum_j M_ij [cos(a_i - a_j) a_j'' + sin(a_i - a_j) a_j'^2] + I_i a_i'' = Q_i."""
        diff = alpha[:, None] - alpha[None, :]
        A = self.M * np.cos(diff) + np.diag(self.inertia)
        Q = -g * np.cos(alpha) * self.first_moments - (self.M * np.sin(diff)) @ (rate * rate)
        Q[0] += torque_on_root
        # Joint springs and dampers on the relative angles phi_j = a_j - a_{j-1}.
        tau = -self.k * np.diff(alpha) - self.c * np.diff(rate)
        Q[1:] += tau
        Q[:-1] -= tau
        return np.linalg.solve(A, Q)

    def static_relative_angles(self, theta, g, iterations=50):
        """Relative joint angles [rad] at rest with the root at `theta`: each
        spring j carries the gravity moment of everything beyond joint j,
        k_j phi_j = -g sum_{i >= j} cos(alpha_i) sum_k m_k a_ki (fixed point;
        a deflection of ~1e-2 rad converges to 1e-15 in a handful of steps)."""
        phi = np.zeros(self.n)
        for _ in range(iterations):
            alpha = theta + np.concatenate(([0.0], np.cumsum(phi)))
            moments = -g * np.cos(alpha) * self.first_moments
            outboard = np.cumsum(moments[::-1])[::-1][1:]
            new = outboard / self.k
            if np.max(np.abs(new - phi)) < 1e-15:
                return new
            phi = new
        return phi

    def gravity_moment(self, alpha, g):
        """Moment of gravity about the hinge A [N m] (positive lifts), for the holding force."""
        return -g * float(np.dot(np.cos(alpha), self.first_moments))
