//! Oscillation level of a pressure (seed 000 paper III eq. 30–31).
//!
//! The pressure is low-pass filtered to its steady level p^ss; the
//! oscillation is p^osc = p - p^ss (eq. 30) and the level is
//! O = ∫_{t1}^{t2} (p^osc)^2 dt over the lowering (eq. 31) [Pa^2 s].
//!
//! The paper does not give its filter. Assumption: a first-order low-pass
//! run forwards and backwards (zero phase, so a ramping steady level is not
//! mistaken for oscillation through filter lag), cut-off a model parameter.

/// Zero-phase low-pass: first-order filter with cut-off `cutoff_hz` applied
/// forwards then backwards to samples at spacing `dt` [s]. The ends are
/// padded by odd reflection over 5 time constants (as scipy's `filtfilt`), so
/// a linear trend passes without end transients.
pub fn zero_phase_lowpass(x: &[f64], dt: f64, cutoff_hz: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return x.to_vec();
    }
    let tau = 1.0 / (2.0 * std::f64::consts::PI * cutoff_hz);
    let pad = ((5.0 * tau / dt).ceil() as usize).min(n - 1);
    let mut y = Vec::with_capacity(n + 2 * pad);
    y.extend((1..=pad).rev().map(|k| 2.0 * x[0] - x[k]));
    y.extend_from_slice(x);
    y.extend((1..=pad).map(|k| 2.0 * x[n - 1] - x[n - 1 - k]));
    // Exact discretisation of dy/dt = (x - y)/tau for piecewise-constant input.
    let a = (-dt / tau).exp();
    let mut s = y[0];
    for v in y.iter_mut() {
        s = a * s + (1.0 - a) * *v;
        *v = s;
    }
    let mut s = y[y.len() - 1];
    for v in y.iter_mut().rev() {
        s = a * s + (1.0 - a) * *v;
        *v = s;
    }
    y[pad..pad + n].to_vec()
}

/// Oscillation level O = ∫ (p - p^ss)^2 dt [unit^2 s] of uniformly sampled `p`
/// (paper III eq. 30–31), trapezoidal rule.
pub fn oscillation_level(p: &[f64], dt: f64, cutoff_hz: f64) -> f64 {
    let ss = zero_phase_lowpass(p, dt, cutoff_hz);
    let sq: Vec<f64> = p.iter().zip(&ss).map(|(a, b)| (a - b).powi(2)).collect();
    if sq.len() < 2 {
        return 0.0;
    }
    dt * (sq.iter().sum::<f64>() - 0.5 * (sq[0] + sq[sq.len() - 1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sine of amplitude a at 3 Hz on a slow ramp: level ≈ a^2/2 · T (the
    /// filter at 0.5 Hz passes (1/(1+36))^2 of the 3 Hz power, zero-phase twice).
    #[test]
    fn sine_on_ramp() {
        let dt = 1e-3;
        let n = 8000;
        let a = 2.0e5;
        let p: Vec<f64> = (0..n)
            .map(|k| {
                let t = k as f64 * dt;
                1.0e7 + 1.0e5 * t + a * (2.0 * std::f64::consts::PI * 3.0 * t).sin()
            })
            .collect();
        let o = oscillation_level(&p, dt, 0.5);
        let expect = a * a / 2.0 * (n as f64 * dt);
        // Filter leakage: the zero-phase filter passes |H|^2 = 1/(1+(3/0.5)^2) = 2.7 %
        // of the sine, so the deviation keeps (1-0.027)^2 ≈ 95 % of its power; ends add ~1 %.
        let ratio = o / expect;
        assert!(ratio > 0.92 && ratio < 0.98, "ratio {ratio}");
        // A pure ramp has (almost) no oscillation.
        let ramp: Vec<f64> = (0..n).map(|k| 1e7 + 1e5 * k as f64 * dt).collect();
        assert!(oscillation_level(&ramp, dt, 0.5) < 1e-4 * expect);
    }
}
