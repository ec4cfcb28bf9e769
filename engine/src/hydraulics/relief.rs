//! Direct acting pressure relief valve, modelled like every valve of paper
//! III by a variable orifice (eq. (4), seed 000) with a spring-characteristic
//! opening analogous to eq. (12).

use super::orifice::orifice_flow;

crate::parameters! {
    /// Pressure relief valve (e.g. cylinder-port shock valve to tank).
    pub struct ReliefValve {
        /// Cracking pressure (differential, inlet over outlet).
        p_crack: "Pa" = 250.0e5, [1.0e6, 6.0e7],
            "assumption: rated cylinder pressure 250e5 Pa of seed 000 paper III §5.2.1";
        /// Normalised spring stiffness: pressure rise above cracking to full opening.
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
