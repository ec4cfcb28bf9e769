//! Wave spectra (issue 10): Pierson–Moskowitz and JONSWAP in angular
//! frequency, S(w) [m^2 s/rad], with the cos-2s directional spreading.
//!
//! Forms (DNV-RP-C205 §3.5, the offshore standard's statement of them):
//! * Pierson–Moskowitz: `S(w) = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4)`,
//!   wp = 2 pi / Tp; its zeroth moment is exactly Hs^2/16.
//! * JONSWAP: `S_PM(w) gamma^r`, `r = exp(-(w - wp)^2 / (2 sigma^2 wp^2))`,
//!   sigma = 0.07 for w <= wp, 0.09 above, scaled so that its zeroth moment
//!   is Hs^2/16 (the standard's approximate factor 1 - 0.287 ln gamma is
//!   replaced by the exact one, computed by quadrature, so Hs is exact for
//!   any gamma).
//! * Spreading: `D(theta) = C(s) cos^(2s)((theta - theta0)/2)` on
//!   (-pi, pi] about the mean heading theta0, normalised to 1.

use std::f64::consts::PI;

/// Which spectrum (as a parameter value: 0 JONSWAP, 1 Pierson–Moskowitz).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SpectrumKind {
    /// JONSWAP with peak enhancement gamma.
    Jonswap {
        /// Peak enhancement factor gamma [-] (1 gives Pierson–Moskowitz).
        gamma: f64,
    },
    /// Pierson–Moskowitz (fully developed sea).
    PiersonMoskowitz,
}

/// A wave spectrum of significant wave height `hs` [m] and peak period `tp` [s].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveSpectrum {
    /// Significant wave height Hs [m] (4 sqrt(m0)).
    pub hs: f64,
    /// Peak period Tp [s].
    pub tp: f64,
    /// Shape.
    pub kind: SpectrumKind,
    /// JONSWAP scale making m0 = Hs^2/16 (1 for Pierson–Moskowitz) [-].
    scale: f64,
}

/// Pierson–Moskowitz spectral density [m^2 s/rad] at `w` [rad/s].
pub fn pierson_moskowitz(w: f64, hs: f64, tp: f64) -> f64 {
    if w <= 0.0 {
        return 0.0;
    }
    let wp = 2.0 * PI / tp;
    5.0 / 16.0 * hs * hs * wp.powi(4) * w.powi(-5) * (-1.25 * (wp / w).powi(4)).exp()
}

/// The JONSWAP peak enhancement gamma^r at `w` [rad/s] [-].
pub fn peak_enhancement(w: f64, tp: f64, gamma: f64) -> f64 {
    let wp = 2.0 * PI / tp;
    let sigma = if w <= wp { 0.07 } else { 0.09 };
    let r = (-(w - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp();
    gamma.powf(r)
}

/// Zeroth moment of `f` over (0, inf) [m^2] by the midpoint rule on the
/// dimensionless frequency w/wp in (0, 20] (the spectra decay as w^-5;
/// beyond 20 wp lies < 1e-6 of m0; below 0.2 wp, exp(-5/4 (wp/w)^4)
/// vanishes).
fn zeroth_moment(f: impl Fn(f64) -> f64, tp: f64) -> f64 {
    let wp = 2.0 * PI / tp;
    let n = 20_000;
    let dw = 20.0 * wp / n as f64;
    (0..n).map(|i| f((i as f64 + 0.5) * dw) * dw).sum()
}

impl WaveSpectrum {
    /// A spectrum; `hs` > 0 [m], `tp` > 0 [s], JONSWAP `gamma` >= 1.
    pub fn new(hs: f64, tp: f64, kind: SpectrumKind) -> Self {
        let scale = match kind {
            SpectrumKind::PiersonMoskowitz => 1.0,
            SpectrumKind::Jonswap { gamma } => {
                let m0 = zeroth_moment(
                    |w| pierson_moskowitz(w, hs, tp) * peak_enhancement(w, tp, gamma),
                    tp,
                );
                hs * hs / 16.0 / m0
            }
        };
        Self { hs, tp, kind, scale }
    }

    /// Spectral density S(w) [m^2 s/rad] at `w` [rad/s].
    pub fn density(&self, w: f64) -> f64 {
        let pm = pierson_moskowitz(w, self.hs, self.tp);
        match self.kind {
            SpectrumKind::PiersonMoskowitz => pm,
            SpectrumKind::Jonswap { gamma } => self.scale * pm * peak_enhancement(w, self.tp, gamma),
        }
    }

    /// Peak angular frequency [rad/s].
    pub fn peak_frequency(&self) -> f64 {
        2.0 * PI / self.tp
    }

    /// The band [rad/s] that holds all but ~1e-4 of the energy: 0.5 wp to
    /// 6 wp (below 0.5 wp the PM factor exp(-5/4 (wp/w)^4) is < 2e-9; above
    /// 6 wp the tail w^-5 holds 1.5e-4 of m0).
    pub fn band(&self) -> (f64, f64) {
        let wp = self.peak_frequency();
        (0.5 * wp, 6.0 * wp)
    }
}

/// Normalisation C(s) of the cos-2s spreading on (-pi, pi]:
/// C = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2)), by quadrature (no
/// gamma function in std).
pub fn spreading_density(theta: f64, theta0: f64, s: f64) -> f64 {
    let raw = |t: f64| ((t - theta0) / 2.0).cos().abs().powf(2.0 * s);
    let n = 4096;
    let dt = 2.0 * PI / n as f64;
    let norm: f64 = (0..n).map(|i| raw(-PI + (i as f64 + 0.5) * dt) * dt).sum();
    raw(theta) / norm
}

/// Inverse-CDF table of the cos-2s spreading about `theta0` [rad]: `n`
/// equally probable directions' quantile function, sampled by
/// [`DirectionSampler::sample`] from a uniform draw.
#[derive(Clone, Debug)]
pub struct DirectionSampler {
    angles: Vec<f64>,
    cdf: Vec<f64>,
}

impl DirectionSampler {
    /// The sampler of cos-2s spreading with exponent `s` > 0 about `theta0`.
    pub fn new(theta0: f64, s: f64) -> Self {
        let n = 2048;
        let dt = 2.0 * PI / n as f64;
        let mut angles = Vec::with_capacity(n + 1);
        let mut cdf = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        angles.push(theta0 - PI);
        cdf.push(0.0);
        for i in 0..n {
            let t = theta0 - PI + (i as f64 + 0.5) * dt;
            acc += ((t - theta0) / 2.0).cos().abs().powf(2.0 * s) * dt;
            angles.push(theta0 - PI + (i + 1) as f64 * dt);
            cdf.push(acc);
        }
        for c in &mut cdf {
            *c /= acc;
        }
        Self { angles, cdf }
    }

    /// The direction [rad] whose cumulative probability is `u` in [0, 1).
    pub fn sample(&self, u: f64) -> f64 {
        let k = self.cdf.partition_point(|&c| c < u).clamp(1, self.cdf.len() - 1);
        let (c0, c1) = (self.cdf[k - 1], self.cdf[k]);
        let w = if c1 > c0 { (u - c0) / (c1 - c0) } else { 0.5 };
        self.angles[k - 1] + w * (self.angles[k] - self.angles[k - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeroth_moments_give_hs() {
        for kind in [
            SpectrumKind::PiersonMoskowitz,
            SpectrumKind::Jonswap { gamma: 1.0 },
            SpectrumKind::Jonswap { gamma: 3.3 },
            SpectrumKind::Jonswap { gamma: 7.0 },
        ] {
            let s = WaveSpectrum::new(2.5, 9.0, kind);
            let m0 = zeroth_moment(|w| s.density(w), 9.0);
            assert!(
                (4.0 * m0.sqrt() / 2.5 - 1.0).abs() < 1e-4,
                "{kind:?}: Hs {}",
                4.0 * m0.sqrt()
            );
        }
    }

    #[test]
    fn peak_at_tp_and_jonswap_sharper() {
        let pm = WaveSpectrum::new(2.0, 8.0, SpectrumKind::PiersonMoskowitz);
        let js = WaveSpectrum::new(2.0, 8.0, SpectrumKind::Jonswap { gamma: 3.3 });
        let wp = 2.0 * PI / 8.0;
        for s in [&pm, &js] {
            let (dw, mut best) = (1e-4, (0.0, 0.0));
            let mut w = 0.3 * wp;
            while w < 3.0 * wp {
                let d = s.density(w);
                if d > best.1 {
                    best = (w, d);
                }
                w += dw;
            }
            assert!((best.0 / wp - 1.0).abs() < 2e-3, "peak at {} vs {wp}", best.0);
        }
        assert!(js.density(wp) > 1.8 * pm.density(wp));
    }

    #[test]
    fn spreading_is_normalised_and_centred() {
        let (t0, s) = (0.4, 4.0);
        let n = 10_000;
        let dt = 2.0 * PI / n as f64;
        let total: f64 = (0..n)
            .map(|i| spreading_density(-PI + (i as f64 + 0.5) * dt, t0, s) * dt)
            .sum();
        assert!((total - 1.0).abs() < 1e-9);
        let sampler = DirectionSampler::new(t0, s);
        let m = 20_000;
        let mean = (0..m)
            .map(|i| sampler.sample((i as f64 + 0.5) / m as f64))
            .sum::<f64>()
            / m as f64;
        assert!((mean - t0).abs() < 1e-3, "{mean}");
    }
}
