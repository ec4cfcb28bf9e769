#!/usr/bin/env python3
"""Plant (iii) of issue 11: the single-boom crane of seed 000 paper III,
written again from the paper for the tests, independent of cranesim's code.

What is the same: the equations and the parameters of paper III (and the
assumptions DESIGN.md makes where the paper is silent: geometry, hose and
dead volumes, end stops, the regularised orifice). What differs, as a rig
differs from a model:

- the mechanics is the boom's own equation of motion in its angle theta
  (Lagrange, one degree of freedom, or two with a load on a rope), not a
  rapier multibody driven through a two-point cylinder element;
- everything (boom, spool, pressures, sensors) is one ODE integrated by
  scipy's LSODA with error control (rtol 1e-7), not cranesim's staggered
  5 ms step with linearly implicit Euler substeps;
- the command is the continuous feedforward of the duty cycle, not a
  sampled one; cavitation is a floor on the pressure rates, not a clamp of
  the state after each step;
- optionally, an effect no cause of cranesim's library has: a second load
  swinging on a rope from the boom tip (`rope_mass`, `rope_length`);
- with `geometry.bending_compliance` > 0, the boom beyond the rod eye is a
  chain of finite segments (tests/plants/segment_chain.py: paper I's
  springs, Lagrange's equations in absolute angles), not rapier's.

Usage: boom_plant.py SPEC.json OUT.csv. SPEC holds `experiments` (each a
`name`, `load` [kg] the true mass of boom and load, `known_load` [kg] the
value written to the `load` column, optional `cycle` overrides such as
{"stroke_low": 0.1}), `params` (cranesim's dotted paths, SI, the planted
effects), `noise` ({"x": 5e-4, "p": 1e5}), `seed`, `sample_dt` [s], and
optionally `rope_mass` [kg] and `rope_length` [m]. The CSV has the columns
t, experiment, load, u_ref, x, p1, p2, p3 (SI), the layout `cranesim
diagnose` reads with a channel map that maps `load` to `geometry.mass`.
"""

import json
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

from segment_chain import SegmentChain

G = 9.80665  # standard gravity [m/s^2] (ISO 80000-3)
MAX_EVALUATIONS = 2_000_000  # guard: a normal 22 s experiment takes ~30 000
VAPOUR_BAND = 1.0e3  # [Pa] width of the vapour floor (assumption: 0.01 bar, far below the 1 bar noise)

# Paper III (seed 000) Table 1, Table 2, §2, §3 and DESIGN.md's assumptions,
# under cranesim's parameter paths so a test plants the same path in both.
DEFAULTS = {
    "geometry.base_below_pivot": 1.13,  # B = (0, -1.13) m, paper III Fig. 1 / DESIGN.md
    "geometry.rod_eye_distance": 1.75,  # |AC|, DESIGN.md
    "geometry.cylinder_min_length": 1.536,  # l_min, paper III Table 1
    "geometry.mass": 5000.0,  # boom and load, paper III §2
    "geometry.cog_distance": 4.0,  # paper III §2
    "geometry.bending_compliance": 0.0,  # 1/(E I) [1/(N m^2)]; 0: rigid, as paper III §3.1
    "geometry.flexible_segments": 4.0,  # paper IV §3.2 uses 4-5 segments per jib
    "geometry.structural_damping": 2.0e-3,  # beta_k [s], assumption: ~2 % at a 3 Hz bending mode (paper IV eq. 4)
    "cylinder.piston_diameter": 0.125,  # Table 1
    "cylinder.rod_diameter": 0.08,  # Table 1
    "cylinder.stroke": 1.0,  # Table 1
    "cylinder.dead_volume_piston": 1.0e-4,  # DESIGN.md
    "cylinder.dead_volume_rod": 1.0e-4,  # DESIGN.md
    "cylinder.end_stop_stiffness": 1.0e8,  # assumption (penalty contact)
    "cylinder.end_stop_damping": 1.0e6,  # assumption
    "cylinder.leakage": 0.0,  # a sound seal
    "cylinder.friction.fs": 580.0,  # paper III §3.2.1 eq. 9
    "cylinder.friction.cp": 0.02,  # paper III §3.2.1 eq. 9
    "cylinder.friction.v0": 0.005,  # paper III eq. 8
    "cylinder.friction.stribeck_excess": 0.0,  # seed 002 eq. 2.8 hump, none
    "cylinder.friction.v_stribeck": 0.01,  # seed 002 (typical)
    "dcv.cv_pa": 2.0e-6,  # Table 2
    "dcv.cv_pb": 2.0e-6,
    "dcv.cv_at": 2.0e-6,
    "dcv.cv_bt": 2.0e-6,
    "dcv.ol_pb": 0.1,  # paper II Table 1
    "dcv.ul_at": -0.05,
    "dcv.ol_pa": -0.1,
    "dcv.ul_bt": 0.05,
    "dcv.p0": 7.0e5,  # compensator drop, Table 2
    "dcv.dp_laminar": 1.0e4,  # regularisation, DESIGN.md assumption
    "dcv.command_deadband": 0.0,
    "dcv.spool.natural_frequency": 30.0,  # paper II §5
    "dcv.spool.damping_ratio": 0.8,
    "cbv.psi": 3.0,  # Table 2
    "cbv.cv": 1.58e-6,
    "cbv.p_crack": 235.0e5,
    "cbv.k_spring": 300.0e5,
    "cbv.check_p_crack": 2.0e5,
    "cbv.check_k_spring": 1.0e5,
    "cbv.check_cv": 1.58e-6,
    "cbv.dp_laminar": 1.0e4,
    "supply.pressure": 210.0e5,  # paper III §2
    "supply.tank_pressure": 0.0,
    "fluid.bulk_modulus": 1.0e9,  # DESIGN.md
    "fluid.vapour_pressure": -0.97e5,
    "hoses.piston_line_volume": 1.0e-3,  # DESIGN.md (1 l)
    "hoses.rod_line_volume": 1.0e-3,
    "hoses.compliance": 0.0,
    "sensors.lag": 0.0,
    "cycle.stroke_low": 0.1,  # DESIGN.md duty cycle
    "cycle.stroke_high": 0.9,
    "cycle.start_time": 1.0,
    "cycle.move_time": 8.0,
    "cycle.ramp_time": 1.0,
    "cycle.hold_time": 3.0,
    "cycle.rest_time": 2.0,
}


def clip01(v):
    return 0.0 if v < 0.0 else (1.0 if v > 1.0 else v)


def orifice(opening, cv, dp, dpl):
    """Paper III eq. 4, Q = xi Cv sign(dp) sqrt|dp|, below |dp| = dpl the
    odd cubic with the same value and slope at +-dpl (DESIGN.md)."""
    k = opening * cv
    if abs(dp) >= dpl:
        return math.copysign(k * math.sqrt(abs(dp)), dp)
    s = dp / dpl
    return k * math.sqrt(dpl) * s * (1.25 - 0.25 * s * s)


class Boom:
    """Parameters and right-hand side of one experiment."""

    def __init__(self, prm, rope_mass=0.0, rope_length=1.0):
        self.q = prm
        p = prm
        self.r = p["geometry.rod_eye_distance"]
        self.b = p["geometry.base_below_pivot"]
        self.lmin = p["geometry.cylinder_min_length"]
        self.m = p["geometry.mass"]
        self.d = p["geometry.cog_distance"]
        self.ap = math.pi / 4 * p["cylinder.piston_diameter"] ** 2
        self.aa = self.ap - math.pi / 4 * p["cylinder.rod_diameter"] ** 2
        self.m2 = rope_mass
        self.lr = rope_length
        self.v_ext = p["cycle.stroke_high"] - p["cycle.stroke_low"]
        # Feedforward of paper III eq. 28-29: u = v A / (Cv sqrt(p0)).
        qmax = min(p["dcv.cv_pb"], p["dcv.cv_pa"]) * math.sqrt(p["dcv.p0"])
        self.k_ext = self.ap / qmax
        self.k_ret = self.aa / qmax
        self.lag = p["sensors.lag"]
        self.chain = None
        if p["geometry.bending_compliance"] > 0:
            if rope_mass > 0:
                raise SystemExit("boom_plant.py: a rope load on the flexible boom is not modelled")
            self.chain = SegmentChain(self.m, self.r, self.d, p["geometry.bending_compliance"],
                                      p["geometry.flexible_segments"], p["geometry.structural_damping"])
        # State layout: theta, omega, p1, p2, p3, spool, spool rate; then
        # phi, phi' with the rope, or the segments' absolute angles and
        # rates with the flexible boom; then the four lagged sensor readings.
        self.sensor_index = 7 + self.mechanical_extra()
        self.evaluations = 0

    def mechanical_extra(self):
        """Number of mechanical states beyond theta and omega."""
        if self.chain is not None:
            return 2 * self.chain.n
        return 2 if self.m2 > 0 else 0

    def extra_atol(self):
        """Absolute tolerances of the extra mechanical states. The segments'
        rates get 1e-5 rad/s (a tip speed of 2.5e-5 m/s, far below what the
        0.5 mm sensor sees): at 1e-8 the solver's finite-difference Jacobian
        steps (~sqrt(eps) atol) drown the stiff damping's columns in the
        round-off of the gravity moments, and LSODA stalls at t ~ 0.1 s."""
        if self.chain is not None:
            return [1e-9] * self.chain.n + [1e-5] * self.chain.n
        return [1e-9, 1e-8] if self.m2 > 0 else []

    # --- duty cycle (DESIGN.md): trapezoidal lift then lower -----------
    def moves(self):
        c = self.q
        t1 = c["cycle.start_time"]
        t2 = t1 + c["cycle.move_time"] + c["cycle.hold_time"]
        return [(t1, self.v_ext), (t2, -self.v_ext)]

    def duration(self):
        c = self.q
        return c["cycle.start_time"] + 2 * c["cycle.move_time"] + c["cycle.hold_time"] + c["cycle.rest_time"]

    def corners(self):
        """Times where the command has a corner (integration restarts there)."""
        c = self.q
        T, tr = c["cycle.move_time"], c["cycle.ramp_time"]
        return sorted(t0 + s for t0, _ in self.moves() for s in (0.0, tr, T - tr, T))

    def v_ref(self, t):
        c = self.q
        T, tr = c["cycle.move_time"], c["cycle.ramp_time"]
        v = 0.0
        for t0, dist in self.moves():
            vmax = dist / (T - tr)
            s = t - t0
            if 0.0 <= s < tr:
                v += vmax * s / tr
            elif tr <= s < T - tr:
                v += vmax
            elif T - tr <= s < T:
                v += vmax * (T - s) / tr
        return v

    def u_ref(self, t):
        v = self.v_ref(t)
        u = v * (self.k_ext if v >= 0 else self.k_ret)
        return max(-1.0, min(1.0, u))

    # --- kinematics (paper III Fig. 1) ---------------------------------
    def length(self, th):
        r, b = self.r, self.b
        return math.sqrt(r * r + b * b + 2 * r * b * math.sin(th))

    def dl_dtheta(self, th):
        """Lever of the cylinder about A: dl/dtheta [m]."""
        return self.r * self.b * math.cos(th) / self.length(th)

    def angle(self, x):
        r, b = self.r, self.b
        l = self.lmin + x
        return math.asin((l * l - r * r - b * b) / (2 * r * b))

    # --- valve (paper II eq. 2-5, paper III eq. 18-19) ----------------
    def openings(self, u):
        q = self.q
        olb, ula, ola, ulb = q["dcv.ol_pb"], q["dcv.ul_at"], q["dcv.ol_pa"], q["dcv.ul_bt"]
        pb = (u - olb) / (1 - olb) if u >= olb else 0.0
        if u < ula:
            at = 0.0
        elif u < 2 * olb:
            at = (u - ula) * olb / ((1 - olb) * (2 * olb - ula))
        else:
            at = (u - olb) / (1 - olb)
        pa = -(u - ola) / (1 + ola) if u <= ola else 0.0
        if u > ulb:
            bt = 0.0
        elif u > 2 * ola:
            bt = (u - ulb) * ola / ((1 + ola) * (ulb - 2 * ola))
        else:
            bt = -(u - ola) / (1 + ola)
        return clip01(pa), clip01(pb), clip01(at), clip01(bt)

    def valve_flows(self, u, p1, p3):
        """Flows into port B (line p1) and port A (rod side) [m^3/s]."""
        q = self.q
        ps, pt, p0, dpl = q["supply.pressure"], q["supply.tank_pressure"], q["dcv.p0"], q["dcv.dp_laminar"]
        pa, pb, at, bt = self.openings(u)
        pls = p1 if u > 0 else (p3 if u < 0 else 0.0)
        margin = ps - pls
        pc = pls + p0 if margin > p0 else (ps if margin >= 0 else pls)
        q_pa = max(orifice(pa, q["dcv.cv_pa"], pc - p3, dpl), 0.0)
        q_pb = max(orifice(pb, q["dcv.cv_pb"], pc - p1, dpl), 0.0)
        q_at = orifice(at, q["dcv.cv_at"], p3 - pt, dpl)
        q_bt = orifice(bt, q["dcv.cv_bt"], p1 - pt, dpl)
        return q_pb - q_bt, q_pa - q_at

    def cbv_flow(self, p1, p2, p3):
        """Paper III eq. 4, 12, 13: net flow p1 -> p2 through check valve and CBV."""
        q = self.q
        dpl = q["cbv.dp_laminar"]
        xc = clip01((p1 - p2 - q["cbv.check_p_crack"]) / q["cbv.check_k_spring"])
        xr = clip01((p2 + q["cbv.psi"] * p3 - q["cbv.p_crack"]) / q["cbv.k_spring"])
        return orifice(xc, q["cbv.check_cv"], p1 - p2, dpl) - orifice(xr, q["cbv.cv"], p2 - p1, dpl)

    # --- cylinder (paper III eq. 8-11) ---------------------------------
    def friction(self, v, fh):
        q = self.q
        v0 = q["cylinder.friction.v0"]
        hump = q["cylinder.friction.stribeck_excess"] * math.exp(-max(abs(v), v0) / q["cylinder.friction.v_stribeck"])
        ff = q["cylinder.friction.fs"] + q["cylinder.friction.cp"] * abs(fh) + hump
        return -math.copysign(ff, v) if abs(v) >= v0 else -ff * v / v0

    def end_stop(self, x, v):
        q = self.q
        k, c, h = q["cylinder.end_stop_stiffness"], q["cylinder.end_stop_damping"], q["cylinder.stroke"]
        if x < 0:
            return max(k * -x - c * v, 0.0)
        if x > h:
            return -max(k * (x - h) + c * v, 0.0)
        return 0.0

    def rhs(self, t, y):
        self.evaluations += 1
        if self.evaluations > MAX_EVALUATIONS:
            raise RuntimeError(f"more than {MAX_EVALUATIONS} evaluations at t = {t:.6f} s (state {list(y)}): the integration stalls")
        q = self.q
        th, om, p1, p2, p3, us, vs = y[:7]
        pv = q["fluid.vapour_pressure"]
        p1e, p2e, p3e = max(p1, pv), max(p2, pv), max(p3, pv)
        dl = self.dl_dtheta(th)
        x, v = self.length(th) - self.lmin, dl * om
        # Spool, paper II eq. 1 (second order, limiter at +-1), after the dead band.
        u = self.u_ref(t)
        db = q["dcv.command_deadband"]
        if db > 0:
            u = math.copysign(max(abs(u) - db, 0.0) / (1 - db), u)
        wn, ze = q["dcv.spool.natural_frequency"], q["dcv.spool.damping_ratio"]
        acc_s = wn * wn * (u - us) - 2 * ze * wn * vs
        if (us >= 1 and vs >= 0 and acc_s > 0) or (us <= -1 and vs <= 0 and acc_s < 0):
            acc_s, dus = 0.0, 0.0
        else:
            dus = vs
        # Flows and pressures, paper III eq. 7, 10, 11 (+ hose wall compliance, leakage).
        qb, qa = self.valve_flows(us, p1e, p3e)
        qc = self.cbv_flow(p1e, p2e, p3e)
        xs = min(max(x, 0.0), q["cylinder.stroke"])
        beta, hose = q["fluid.bulk_modulus"], q["hoses.compliance"]
        c1 = q["hoses.piston_line_volume"] / beta + hose
        c2 = (q["cylinder.dead_volume_piston"] + self.ap * xs) / beta
        c3 = (q["cylinder.dead_volume_rod"] + self.aa * (q["cylinder.stroke"] - xs) + q["hoses.rod_line_volume"]) / beta + hose
        leak = q["cylinder.leakage"] * (p2e - p3e)
        dp = [(qb - qc) / c1, (qc - v * self.ap - leak) / c2, (qa + v * self.aa + leak) / c3]
        for i, pi in enumerate((p1, p2, p3)):
            if dp[i] < 0 and pi < pv + VAPOUR_BAND:
                # Vapour floor: the liquid boils instead of expanding below
                # p_v, the falling rate fading to 0 over the last 0.01 bar
                # (continuous, so the stiff solver does not chatter on it).
                dp[i] *= max(pi - pv, 0.0) / VAPOUR_BAND
        # Boom, Lagrange in theta: J theta'' = F dl/dtheta - m g d cos(theta).
        fh = p2e * self.ap - p3e * self.aa
        f = fh + self.friction(v, fh) + self.end_stop(x, v)
        tau = f * dl - self.m * G * self.d * math.cos(th)
        J = self.m * self.d * self.d
        out = [om, 0.0, dp[0], dp[1], dp[2], dus, acc_s]
        if self.chain is not None:
            # Flexible boom: the cylinder's torque f dl/dtheta drives link 0;
            # gravity, springs and inertia come from the chain.
            n = self.chain.n
            alpha = np.concatenate(([th], y[7:7 + n]))
            rate = np.concatenate(([om], y[7 + n:7 + 2 * n]))
            acc = self.chain.accelerations(alpha, rate, f * dl, G)
            out[1] = acc[0]
            out += list(rate[1:]) + list(acc[1:])
        elif self.m2 > 0:
            # Second load on a rope of length L from the boom tip (distance d),
            # angle phi from the vertical: M [th'', phi''] = rhs (Lagrange).
            phi, dphi = y[7], y[8]
            m2, d, L = self.m2, self.d, self.lr
            s, c = math.sin(phi - th), math.cos(phi - th)
            M11, M12, M22 = J + m2 * d * d, m2 * d * L * s, m2 * L * L
            r1 = tau - m2 * G * d * math.cos(th) - m2 * d * L * c * dphi * dphi
            r2 = -m2 * G * L * math.sin(phi) + m2 * d * L * c * om * om
            det = M11 * M22 - M12 * M12
            out[1] = (r1 * M22 - M12 * r2) / det
            out += [dphi, (M11 * r2 - M12 * r1) / det]
        else:
            out[1] = tau / J
        if self.lag > 0:
            k = self.sensor_index
            meas = (x, p1e, p2e, p3e)
            out += [(meas[i] - y[k + i]) / self.lag for i in range(4)]
        return out

    def initial_state(self):
        q = self.q
        x0 = q["cycle.stroke_low"]
        th = self.angle(x0)
        l = self.lmin + x0
        # At rest holding boom, load and the rope's load: moment balance about A.
        f = (self.m + self.m2) * G * self.d * l / (self.r * self.b)
        extra = [0.0, 0.0] if self.m2 > 0 else []
        if self.chain is not None:
            # The chain's exact static deflection; the cylinder holds its moment.
            phi = self.chain.static_relative_angles(th, G)
            alpha = th + np.concatenate(([0.0], np.cumsum(phi)))
            f = -self.chain.gravity_moment(alpha, G) / self.dl_dtheta(th)
            extra = list(alpha[1:]) + [0.0] * self.chain.n
        y = [th, 0.0, 0.0, f / self.ap, 0.0, 0.0, 0.0] + extra
        if self.lag > 0:
            y += [x0, 0.0, f / self.ap, 0.0]
        return y

    def run(self, sample_dt):
        """Integrates the experiment; returns times and [u_ref, x, p1, p2, p3] rows."""
        T = self.duration()
        n = int(round(T / sample_dt))
        ts = np.arange(n + 1) * sample_dt
        y = self.initial_state()
        breaks = [0.0] + [c for c in self.corners() if 0 < c < T] + [T]
        states = []
        pv = self.q["fluid.vapour_pressure"]
        atol = [1e-9, 1e-8, 1.0, 1.0, 1.0, 1e-7, 1e-5] + self.extra_atol() + ([1e-9, 1.0, 1.0, 1.0] if self.lag > 0 else [])
        for a, b in zip(breaks[:-1], breaks[1:]):
            sel = ts[(ts >= a) & ((ts < b) if b < T else (ts <= b))]
            sol = solve_ivp(self.rhs, (a, b), y, method="LSODA", dense_output=True, rtol=1e-7, atol=atol, max_step=2e-3)
            if not sol.success:
                raise RuntimeError(f"integration failed in [{a}, {b}] s: {sol.message}")
            if sel.size:
                states.append(sol.sol(sel))
            y = sol.y[:, -1].tolist()
            for i in (2, 3, 4):
                y[i] = max(y[i], pv)
        Y = np.concatenate(states, axis=1)
        rows = []
        for k, t in enumerate(ts):
            th = Y[0, k]
            x = self.length(th) - self.lmin
            meas = [x, max(Y[2, k], pv), max(Y[3, k], pv), max(Y[4, k], pv)]
            if self.lag > 0:
                j = self.sensor_index
                meas = list(Y[j:j + 4, k])
            rows.append([self.u_ref(t)] + meas)
        return ts, np.array(rows)


def main():
    spec = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    rng_seed = int(spec.get("seed", 0))
    noise = spec.get("noise", {})
    sx, sp = noise.get("x", 0.0), noise.get("p", 0.0)
    lines = ["# plant: tests/plants/boom_plant.py (issue 11 plant iii), scipy LSODA rtol 1e-7",
             "# units: t [s], load [kg], u_ref [-], x [m], p1 [Pa], p2 [Pa], p3 [Pa]",
             "t,experiment,load,u_ref,x,p1,p2,p3"]
    for i, e in enumerate(spec["experiments"]):
        prm = dict(DEFAULTS)
        for k, v in spec.get("params", {}).items():
            if k not in prm:
                raise SystemExit(f"boom_plant.py: unknown parameter `{k}`")
            prm[k] = float(v)
        for k, v in e.get("cycle", {}).items():
            prm["cycle." + k] = float(v)
        prm["geometry.mass"] = float(e["load"])
        boom = Boom(prm, spec.get("rope_mass", 0.0), spec.get("rope_length", 1.0))
        t0 = time.time()
        ts, rows = boom.run(float(spec.get("sample_dt", 0.01)))
        print(f"boom_plant.py: {e['name']}: {ts[-1]:.1f} s simulated in {time.time() - t0:.1f} s", file=sys.stderr)
        rng = np.random.default_rng([rng_seed, i])
        rows[:, 1] += rng.normal(0.0, sx, len(ts)) if sx > 0 else 0.0
        for j in (2, 3, 4):
            rows[:, j] += rng.normal(0.0, sp, len(ts)) if sp > 0 else 0.0
        for t, r in zip(ts, rows):
            lines.append(f"{float(t)!r},{e['name']},{float(e['known_load'])!r}," + ",".join(repr(float(v)) for v in r))
    with open(out + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(out + ".tmp", out)


if __name__ == "__main__":
    main()
