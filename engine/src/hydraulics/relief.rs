//! Direct-operated pressure-relief valve, modelled like every valve of paper
//! III by a variable orifice (eq. (4), seed 000) with a spring-characteristic
//! opening analogous to eq. (12).
//!
//! Static characteristic and operating states as seed 001 §3.4 ("Pressure
//! relief valve", Fig. 3.4.3-3.4.4) describes the SimulationX component:
//! closed below the set (cracking) pressure; between it and the set
//! pressure plus the pressure regulation range (the *override* `k_spring`)
//! the opening rises linearly; beyond it the valve is fully open and passes
//! `Cv sqrt(dp)`. The *override gradient* is the flow's slope over the
//! pressure rise just above cracking, `dQ/dp = Cv sqrt(p_crack) / k_spring`.
//!
//! Dynamics: none of its own (the poppet is taken as fast against the
//! hydraulic substeps, 0.5-1.25 ms). Assumption, and why: a direct-operated
//! poppet settles within a few milliseconds; the static characteristic sits
//! inside the linearly implicit hydraulic step (`engine::sim::implicit`),
//! whose Jacobian carries the override gradient, so a relief held at its
//! cracking point is L-stable and does not chatter at the step's frequency
//! (test `a_relief_at_its_cracking_point_does_not_chatter`), whereas a
//! first-order lag stepped outside the implicit solve would be explicit in
//! the valve-volume loop and ring.

use super::orifice::orifice_flow;

crate::parameters! {
    /// Pressure relief valve (e.g. cylinder-port shock valve to tank).
    pub struct ReliefValve {
        /// Cracking pressure (differential, inlet over outlet).
        p_crack: "Pa" = 250.0e5, [1.0e6, 6.0e7],
            "assumption: rated cylinder pressure 250e5 Pa of seed 000 paper III §5.2.1";
        /// Override: pressure rise above cracking to full opening.
        k_spring: "Pa" = 10.0e5, [1.0e4, 1.0e7],
            "assumption: 10 bar pressure override, typical for direct acting relief valves; seeds give no value";
        /// Flow coefficient of the fully open relief valve.
        cv: "m^3/(s*Pa^0.5)" = 1.58e-6, [1.0e-8, 1.0e-4],
            "assumption: same size as the CBV (seed 000 paper III Table 2), ~7.9e-3 m^3/s at 250 bar";
        /// Half width of the regularised orifice region.
        dp_laminar: "Pa" = 1.0e4, [1.0, 1.0e6], "assumption: as the DCV and CBV orifices";
    }
}

/// Relief valve opening, - in [0, 1]:
/// `clamp((p_in - p_out - p_crack)/k_spring, 0, 1)` (form of paper III
/// eq. (12), seed 000). Pressures in Pa.
#[inline]
pub fn relief_opening(p_in: f64, p_out: f64, r: &ReliefValve) -> f64 {
    ((p_in - p_out - r.p_crack) / r.k_spring).clamp(0.0, 1.0)
}

/// Relief flow from `p_in` to `p_out` (Pa), m^3/s, >= 0: opening times the
/// orifice law of paper III eq. (4), seed 000.
#[inline]
pub fn relief_flow(p_in: f64, p_out: f64, r: &ReliefValve) -> f64 {
    let x = relief_opening(p_in, p_out, r);
    orifice_flow(x, r.cv, p_in - p_out, r.dp_laminar)
}

impl ReliefValve {
    /// Override gradient [m^3/(s*Pa)]: the slope of the static
    /// characteristic just above cracking, `Cv sqrt(p_crack) / k_spring`.
    pub fn override_gradient(&self) -> f64 {
        self.cv * self.p_crack.sqrt() / self.k_spring
    }

    /// Flow of the fully open valve at the full-opening pressure
    /// `p_crack + k_spring` [m^3/s].
    pub fn full_opening_flow(&self) -> f64 {
        self.cv * (self.p_crack + self.k_spring).sqrt()
    }

    /// The pressure difference [Pa] at which the valve passes `q` [m^3/s]
    /// (the inverse of the static characteristic, `>= p_crack`): the bound
    /// the valve puts on its inlet when `q` is forced through it. Within the
    /// override by bisection of the monotonic characteristic (to 1 Pa),
    /// beyond full opening `(q / Cv)^2`.
    pub fn pressure_at_flow(&self, q: f64) -> f64 {
        if q <= 0.0 {
            return self.p_crack;
        }
        let full = self.p_crack + self.k_spring;
        if q >= self.full_opening_flow() {
            return (q / self.cv).powi(2).max(full);
        }
        let (mut lo, mut hi) = (self.p_crack, full);
        while hi - lo > 1.0 {
            let mid = 0.5 * (lo + hi);
            if relief_flow(mid, 0.0, self) < q {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    }

    /// A one-line error naming `field` (the valve's dotted path) when its
    /// cracking pressure does not lie above `operating` [Pa], the highest
    /// pressure the circuit holds in normal work (`what` names it): a relief
    /// set below it would dump the work flow.
    pub fn check_above(&self, field: &str, operating: f64, what: &str) -> Result<(), String> {
        if self.p_crack > operating {
            return Ok(());
        }
        Err(format!(
            "{field}.p_crack = {} Pa must lie above {what} = {operating} Pa: a relief set below the working pressure dumps the work flow",
            self.p_crack
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::LinearlyImplicitEuler;

    #[test]
    fn closed_below_crack_open_above() {
        let r = ReliefValve::default();
        assert_eq!(relief_flow(249.0e5, 0.0, &r), 0.0);
        assert_eq!(relief_flow(250.0e5, 0.0, &r), 0.0);
        assert_eq!(relief_flow(0.0, 300.0e5, &r), 0.0);
        // Half open at 255 bar: 0.5 Cv sqrt(255e5) (rounding only).
        let q = relief_flow(255.0e5, 0.0, &r);
        assert!((q - 0.5 * r.cv * 255.0e5f64.sqrt()).abs() < 1e-15);
        // Differential: outlet pressure shifts the cracking point.
        assert_eq!(relief_flow(255.0e5, 10.0e5, &r), 0.0);
        assert!(relief_flow(270.0e5, 0.0, &r) > q);
    }

    /// The static characteristic of seed 001 Fig. 3.4.4: the override
    /// gradient is the slope just above cracking; `pressure_at_flow`
    /// inverts the curve inside the override and beyond full opening.
    #[test]
    fn static_characteristic_and_its_inverse() {
        let r = ReliefValve::default();
        let dp = 1.0e3;
        let slope = relief_flow(r.p_crack + dp, 0.0, &r) / dp;
        // Secant over 1 kPa against the analytic slope: differ by the
        // sqrt's change over 1 kPa of 250 bar and the 1-kPa opening (< 1e-4).
        assert!((slope / r.override_gradient() - 1.0).abs() < 1e-4, "{slope}");
        for frac in [0.05, 0.3, 0.7, 0.999] {
            let q = frac * r.full_opening_flow();
            let p = r.pressure_at_flow(q);
            assert!(p > r.p_crack && p <= r.p_crack + r.k_spring);
            // Bisection to 1 Pa: the flow at p within 1 Pa of gradient.
            assert!((relief_flow(p, 0.0, &r) - q).abs() <= r.override_gradient() * 1.0 + 1e-15);
        }
        let q = 2.0 * r.full_opening_flow();
        let p = r.pressure_at_flow(q);
        assert!((relief_flow(p, 0.0, &r) / q - 1.0).abs() < 1e-12 && p > r.p_crack + r.k_spring);
        assert_eq!(r.pressure_at_flow(0.0), r.p_crack);
    }

    #[test]
    fn a_relief_below_the_working_pressure_is_refused() {
        let r = ReliefValve::default();
        assert!(r.check_above("x.relief", 210e5, "supply.pressure").is_ok());
        let e = r.check_above("x.relief", 260e5, "supply.pressure").unwrap_err();
        assert!(
            e.contains("x.relief.p_crack") && e.contains("supply.pressure"),
            "{e}"
        );
    }

    /// A 5 l volume fed with a constant flow just above what the relief
    /// passes at cracking, over a 20 s hold, stepped by the linearly
    /// implicit Euler at 1.25 ms and at half of it: the pressure settles at
    /// the characteristic's point and does not ring at the step's frequency
    /// (the step-to-step change at the end is below 1 Pa), and both steps
    /// agree within 1 Pa.
    #[test]
    fn a_relief_at_its_cracking_point_does_not_chatter() {
        let r = ReliefValve::default();
        let (beta, v) = (1.0e9, 5.0e-3);
        let q_in = 0.01 * r.full_opening_flow();
        let settle = |h: f64| {
            let mut p = [r.p_crack - 2.0e5];
            let int = LinearlyImplicitEuler { scale: [1e5] };
            let n = (20.0 / h) as usize;
            let mut last = [0.0; 2];
            for _ in 0..n {
                assert!(int.step(&mut p, h, |s| [beta / v * (q_in - relief_flow(s[0], 0.0, &r))]));
                last = [last[1], p[0]];
            }
            (p[0], (last[1] - last[0]).abs())
        };
        let (p1, ring1) = settle(1.25e-3);
        let (p2, ring2) = settle(0.625e-3);
        let expect = r.pressure_at_flow(q_in);
        assert!(ring1 < 1.0 && ring2 < 1.0, "{ring1} {ring2}");
        assert!(
            (p1 - expect).abs() < 2.0 && (p2 - expect).abs() < 2.0,
            "{p1} {p2} {expect}"
        );
        assert!((p1 - p2).abs() < 1.0);
    }
}
