//! Turbulent orifice (variable or fixed), paper III eq. (4)-(6), seed 000,
//! with a C1 laminar-like regularisation around zero pressure drop.

/// Flow through an orifice, m^3/s, positive in the direction of `dp`.
///
/// - `opening`: relative opening xi in [0, 1] (-), paper III eq. (4);
/// - `cv`: flow coefficient of the fully open orifice, m^3/(s*Pa^0.5);
/// - `dp`: pressure drop across the orifice (upstream - downstream), Pa;
/// - `dp_laminar`: half width of the regularised region, Pa.
///
/// For `|dp| >= dp_laminar`: `Q = opening*cv*sign(dp)*sqrt(|dp|)`
/// (paper III eq. (4), seed 000). Below, an odd cubic in `dp` that matches
/// the value and the slope of the square-root law at `±dp_laminar`:
/// `Q = opening*cv*sqrt(dpl)*(1.25*x - 0.25*x^3)`, `x = dp/dpl`
/// (assumption: regularisation, because the square-root law has an infinite
/// slope at dp = 0, which makes implicit solvers and linearisations fail).
/// The cubic is monotonic on [-1, 1] and its slope at 0 is
/// `1.25*opening*cv/sqrt(dpl)`. `dp_laminar <= 0` gives the pure square-root law.
#[inline]
pub fn orifice_flow(opening: f64, cv: f64, dp: f64, dp_laminar: f64) -> f64 {
    let k = opening * cv;
    let a = dp.abs();
    if a >= dp_laminar {
        k * dp.signum() * a.sqrt()
    } else {
        let s = dp_laminar.sqrt();
        let x = dp / dp_laminar;
        k * s * x * (1.25 - 0.25 * x * x)
    }
}

/// Derivative dQ/d(dp) of [`orifice_flow`], m^3/(s*Pa).
///
/// Above the transition `opening*cv/(2*sqrt(|dp|))` (derivative of paper III
/// eq. (4)), below it the slope of the regularising cubic. With
/// `dp_laminar <= 0` and `dp = 0` the slope is infinite (`f64::INFINITY`
/// times the sign of `opening*cv`).
#[inline]
pub fn orifice_flow_derivative(opening: f64, cv: f64, dp: f64, dp_laminar: f64) -> f64 {
    let k = opening * cv;
    let a = dp.abs();
    if a >= dp_laminar {
        if a == 0.0 {
            return k * f64::INFINITY;
        }
        0.5 * k / a.sqrt()
    } else {
        let x = dp / dp_laminar;
        k / dp_laminar.sqrt() * (1.25 - 0.75 * x * x)
    }
}

/// Flow coefficient of a fully open valve from one point of its datasheet
/// characteristic, m^3/(s*Pa^0.5): `Cv = Q_nom / sqrt(dp_nom)` (paper III
/// eq. (6), seed 000). `q_nom` in m^3/s, `dp_nom` in Pa.
#[inline]
pub fn flow_coefficient_from_nominal(q_nom: f64, dp_nom: f64) -> f64 {
    q_nom / dp_nom.sqrt()
}

/// Hydraulic power dissipated (throttling loss) by a flow `q` (m^3/s) across
/// a pressure drop `dp` (Pa) in the direction of the flow: `P = q*dp`, W.
/// Non-negative whenever the flow follows the pressure drop (as for every
/// orifice of this library).
#[inline]
pub fn orifice_power_loss(q: f64, dp: f64) -> f64 {
    q * dp
}

#[cfg(test)]
mod tests {
    use super::*;

    const CV: f64 = 2.0e-6;
    const DPL: f64 = 1.0e4;

    #[test]
    fn sqrt_law_above_transition() {
        // Exactly eq. (4): only rounding differences allowed (1e-14 relative).
        for &dp in &[1.0e4, 7.0e5, 2.1e7] {
            let q = orifice_flow(0.4, CV, dp, DPL);
            let expect = 0.4 * CV * dp.sqrt();
            assert!((q - expect).abs() <= 1e-14 * expect, "{q} {expect}");
        }
        // Quadrupling the pressure drop doubles the flow.
        let r = orifice_flow(1.0, CV, 4.0e6, DPL) / orifice_flow(1.0, CV, 1.0e6, DPL);
        assert!((r - 2.0).abs() < 1e-14);
    }

    #[test]
    fn continuous_value_and_slope_at_transition() {
        // Evaluate just inside and just outside dp_laminar: the jump must be
        // of the order of the step times the slope (here 1e-6 Pa * slope),
        // i.e. no discontinuity beyond 1e-9 relative.
        let eps = 1.0e-6;
        for &sgn in &[1.0, -1.0] {
            let inside = orifice_flow(1.0, CV, sgn * (DPL - eps), DPL);
            let outside = orifice_flow(1.0, CV, sgn * (DPL + eps), DPL);
            let q = CV * DPL.sqrt();
            assert!((inside - outside).abs() < 1e-9 * q, "{inside} {outside}");
            let d_in = orifice_flow_derivative(1.0, CV, sgn * (DPL - eps), DPL);
            let d_out = orifice_flow_derivative(1.0, CV, sgn * (DPL + eps), DPL);
            let d = 0.5 * CV / DPL.sqrt();
            assert!((d_in - d_out).abs() < 1e-9 * d, "{d_in} {d_out}");
        }
    }

    #[test]
    fn odd_and_finite_slope_at_zero() {
        for &dp in &[0.0, 1.0, 3.3e3, 9.9e3, 5.0e4, 1.0e7] {
            let a = orifice_flow(0.7, CV, dp, DPL);
            let b = orifice_flow(0.7, CV, -dp, DPL);
            assert_eq!(a, -b);
        }
        assert_eq!(orifice_flow(0.7, CV, 0.0, DPL), 0.0);
        let d0 = orifice_flow_derivative(1.0, CV, 0.0, DPL);
        assert!(d0.is_finite());
        assert!((d0 - 1.25 * CV / DPL.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn derivative_matches_finite_difference_and_is_monotone() {
        // Central difference with h = 1 Pa; the error of O(h^2 * f''') is far
        // below 1e-6 relative for these pressure levels.
        for &dp in &[-3.0e6, -5.0e3, 0.0, 2.0e3, 9.0e3, 1.2e4, 7.0e5] {
            let h = 1.0;
            let fd = (orifice_flow(1.0, CV, dp + h, DPL) - orifice_flow(1.0, CV, dp - h, DPL)) / (2.0 * h);
            let an = orifice_flow_derivative(1.0, CV, dp, DPL);
            assert!((fd - an).abs() < 1e-6 * an.abs(), "dp {dp}: {fd} vs {an}");
            assert!(an > 0.0);
        }
    }

    #[test]
    fn pure_sqrt_without_regularisation() {
        assert_eq!(orifice_flow(1.0, CV, 1.0, 0.0), CV);
        assert_eq!(orifice_flow(1.0, CV, 0.0, 0.0), 0.0);
        assert!(orifice_flow_derivative(1.0, CV, 0.0, 0.0).is_infinite());
    }

    #[test]
    fn eq6_with_cbv_datasheet() {
        // Paper III §3.2.2: 120 l/min at 16e5 Pa gives 1.58e-6 m^3/(s*Pa^0.5);
        // the paper rounds to 3 significant digits, hence 0.5 % tolerance.
        let cv = flow_coefficient_from_nominal(120.0e-3 / 60.0, 16.0e5);
        assert!((cv - 1.58e-6).abs() < 0.005 * 1.58e-6, "{cv}");
    }

    #[test]
    fn power_loss() {
        assert_eq!(orifice_power_loss(1.0e-3, 7.0e5), 700.0);
        let q = orifice_flow(1.0, CV, -2.0e5, DPL);
        assert!(orifice_power_loss(q, -2.0e5) > 0.0);
    }
}
