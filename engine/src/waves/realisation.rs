//! A sea state realised as a sum of regular components with random phases
//! (and, short-crested, random directions), drawn from the caller's uniform
//! stream, so a sea state is reproducible from the stream's seed alone
//! (issue 10: the cycle's own stream, independent of `--jobs` and
//! `--shard`).
//!
//! Discretisation rule (no repetition within the record): the band of
//! [`WaveSpectrum::band`] is cut into N equal bins of width dw with
//! `N = max(min_components, ceil(band width x T / (2 pi)))`, so dw <=
//! 2 pi / T: a record of length T is shorter than the period 2 pi / dw with
//! which components on a regular grid would repeat. On top, each component's
//! frequency is drawn uniformly inside its bin, which makes the sum
//! aperiodic outright. Each amplitude is `a_i = sqrt(2 S(w_i) dw)`, so the
//! variance sum a_i^2 / 2 is the spectrum's zeroth moment over the band
//! (Hs^2/16 less the ~1e-4 beyond it).
//!
//! Elevation at a point (x, y) of the mean sea surface, deep water
//! (k = w^2/g): `eta = sum a_i cos(w_i t - k_i (x cos b_i + y sin b_i) + phi_i)`,
//! b_i the direction the component travels to.

use super::spectrum::{DirectionSampler, WaveSpectrum};
use std::f64::consts::PI;

use crate::mechanics::GRAVITY;

/// One regular wave component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveComponent {
    /// Angular frequency [rad/s].
    pub omega: f64,
    /// Amplitude [m].
    pub amplitude: f64,
    /// Phase [rad].
    pub phase: f64,
    /// Direction of travel [rad].
    pub direction: f64,
    /// Deep-water wave number w^2/g [rad/m].
    pub wavenumber: f64,
}

/// Directions of a sea state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spreading {
    /// Long-crested: every component travels to the mean heading [rad].
    LongCrested {
        /// Mean heading [rad].
        heading: f64,
    },
    /// Short-crested: cos-2s spreading about the mean heading.
    Cos2s {
        /// Mean heading [rad].
        heading: f64,
        /// Spreading exponent s [-] (larger: narrower).
        s: f64,
    },
}

/// A realised sea state.
#[derive(Clone, Debug, PartialEq)]
pub struct SeaRealisation {
    /// The components, in increasing frequency.
    pub components: Vec<WaveComponent>,
    /// Bin width dw [rad/s].
    pub bin_width: f64,
}

/// Fewest components of a realisation (a short record still gets a
/// spectrum's shape).
pub const MIN_COMPONENTS: usize = 64;

/// Most components (cost: one cosine per component per evaluation).
pub const MAX_COMPONENTS: usize = 20_000;

/// Number of components for a record of `record` [s] over the band
/// `(w0, w1)` [rad/s], by the rule in the module doc.
pub fn component_count(w0: f64, w1: f64, record: f64) -> usize {
    let n = ((w1 - w0) * record / (2.0 * PI)).ceil();
    if n.is_finite() {
        (n as usize).clamp(MIN_COMPONENTS, MAX_COMPONENTS)
    } else {
        MAX_COMPONENTS
    }
}

impl SeaRealisation {
    /// Realises `spectrum` for a record of `record` [s] with `spreading`,
    /// drawing from `uniform` (values in [0, 1)): per component first the
    /// in-bin frequency, then the phase, then (short-crested) the direction.
    pub fn new(
        spectrum: &WaveSpectrum,
        spreading: Spreading,
        record: f64,
        uniform: &mut dyn FnMut() -> f64,
    ) -> Self {
        let (w0, w1) = spectrum.band();
        let n = component_count(w0, w1, record);
        let dw = (w1 - w0) / n as f64;
        let sampler = match spreading {
            Spreading::Cos2s { heading, s } => Some(DirectionSampler::new(heading, s)),
            Spreading::LongCrested { .. } => None,
        };
        let heading = match spreading {
            Spreading::LongCrested { heading } | Spreading::Cos2s { heading, .. } => heading,
        };
        let components = (0..n)
            .map(|i| {
                let omega = w0 + (i as f64 + uniform()) * dw;
                let phase = 2.0 * PI * uniform();
                let direction = sampler.as_ref().map_or(heading, |s| s.sample(uniform()));
                WaveComponent {
                    omega,
                    amplitude: (2.0 * spectrum.density(omega) * dw).sqrt(),
                    phase,
                    direction,
                    wavenumber: omega * omega / GRAVITY,
                }
            })
            .collect();
        Self {
            components,
            bin_width: dw,
        }
    }

    /// Elevation [m] at time `t` [s] at the point (x, y) [m].
    pub fn elevation_at(&self, t: f64, x: f64, y: f64) -> f64 {
        self.components
            .iter()
            .map(|c| {
                let kx = c.wavenumber * (x * c.direction.cos() + y * c.direction.sin());
                c.amplitude * (c.omega * t - kx + c.phase).cos()
            })
            .sum()
    }

    /// Elevation [m] at time `t` [s] at the origin.
    pub fn elevation(&self, t: f64) -> f64 {
        self.components
            .iter()
            .map(|c| c.amplitude * (c.omega * t + c.phase).cos())
            .sum()
    }

    /// Variance of the realised elevation in expectation, sum a_i^2 / 2 [m^2].
    pub fn variance(&self) -> f64 {
        self.components
            .iter()
            .map(|c| 0.5 * c.amplitude * c.amplitude)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::super::spectrum::SpectrumKind;
    use super::*;

    /// A small counter-based uniform stream for the tests (splitmix64).
    fn stream(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1);
        move || {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn component_count_follows_the_rule() {
        assert_eq!(component_count(0.0, 2.0 * PI, 100.0), 100);
        assert_eq!(component_count(0.0, 1.0, 1.0), MIN_COMPONENTS);
        assert_eq!(component_count(0.0, 1.0, f64::INFINITY), MAX_COMPONENTS);
    }

    /// Hs of the realised record (4 x its standard deviation) over 1200 s,
    /// averaged over 24 seeds, within 2 % of the target; each seed within
    /// 15 % (a 1200 s record of a 9 s sea holds ~130 waves: the sample
    /// variance scatters by ~10 %).
    #[test]
    fn realised_hs_matches_the_target() {
        let spectrum = WaveSpectrum::new(2.5, 9.0, SpectrumKind::Jonswap { gamma: 3.3 });
        let (record, dt) = (1200.0, 0.5);
        let mut mean = 0.0;
        let seeds = 24;
        for seed in 0..seeds {
            let sea = SeaRealisation::new(
                &spectrum,
                Spreading::LongCrested { heading: 0.0 },
                record,
                &mut stream(seed),
            );
            let n = (record / dt) as usize;
            let eta: Vec<f64> = (0..n).map(|k| sea.elevation(k as f64 * dt)).collect();
            let m = eta.iter().sum::<f64>() / n as f64;
            let var = eta.iter().map(|e| (e - m).powi(2)).sum::<f64>() / n as f64;
            let hs = 4.0 * var.sqrt();
            assert!((hs / 2.5 - 1.0).abs() < 0.15, "seed {seed}: Hs {hs}");
            mean += hs / seeds as f64;
        }
        assert!((mean / 2.5 - 1.0).abs() < 0.02, "mean Hs {mean}");
    }

    /// The realised records' spectrum (periodograms averaged over 8 seeds,
    /// smoothed over 9 bins of 1/2048 Hz) peaks at the target's Tp within
    /// 5 % (the smoothing window is 4 % of fp wide at Tp = 9 s).
    #[test]
    fn realised_spectrum_peaks_at_tp() {
        let spectrum = WaveSpectrum::new(2.0, 9.0, SpectrumKind::Jonswap { gamma: 3.3 });
        let (n, dt) = (4096usize, 0.5);
        let mut power = vec![0.0; n / 2 + 1];
        for seed in 0..8 {
            let sea = SeaRealisation::new(
                &spectrum,
                Spreading::LongCrested { heading: 0.0 },
                n as f64 * dt,
                &mut stream(100 + seed),
            );
            let mut re: Vec<f64> = (0..n).map(|k| sea.elevation(k as f64 * dt)).collect();
            let mut im = vec![0.0; n];
            crate::identify::spectrum::fft(&mut re, &mut im, false);
            for (k, p) in power.iter_mut().enumerate() {
                *p += re[k] * re[k] + im[k] * im[k];
            }
        }
        let smooth: Vec<f64> = (0..power.len())
            .map(|k| power[k.saturating_sub(4)..(k + 5).min(power.len())].iter().sum())
            .collect();
        let k = (1..smooth.len())
            .max_by(|&a, &b| smooth[a].total_cmp(&smooth[b]))
            .unwrap();
        let tp = n as f64 * dt / k as f64;
        assert!((tp / 9.0 - 1.0).abs() < 0.05, "realised peak period {tp} s");
    }

    #[test]
    fn the_same_stream_gives_the_same_sea() {
        let spectrum = WaveSpectrum::new(1.5, 7.0, SpectrumKind::PiersonMoskowitz);
        let spread = Spreading::Cos2s { heading: 0.3, s: 5.0 };
        let a = SeaRealisation::new(&spectrum, spread, 120.0, &mut stream(7));
        let b = SeaRealisation::new(&spectrum, spread, 120.0, &mut stream(7));
        let c = SeaRealisation::new(&spectrum, spread, 120.0, &mut stream(8));
        assert_eq!(a, b);
        assert_ne!(a, c);
        // In expectation the variance is m0 over the band (Hs^2/16 less ~1e-4).
        assert!((a.variance() / (1.5f64 * 1.5 / 16.0) - 1.0).abs() < 0.05);
    }
}
