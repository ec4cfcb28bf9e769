//! Tests of the parent module.
use super::*;
use std::f64::consts::PI;

/// Deterministic Gaussian generator (splitmix64 + Box–Muller).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
    }
}

fn damped(n: usize, dt: f64, f: f64, zeta: f64, amp: f64) -> Vec<f64> {
    let wn = 2.0 * PI * f / (1.0 - zeta * zeta).sqrt(); // f is the damped frequency
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            amp * (-zeta * wn * t).exp() * (2.0 * PI * f * t + 0.4).cos()
        })
        .collect()
}

#[test]
fn rmse_and_fit_analytic() {
    // r = ±2 alternating: rmse exactly 2.
    let r: Vec<f64> = (0..100).map(|i| if i % 2 == 0 { 2.0 } else { -2.0 }).collect();
    assert!((rmse(&r) - 2.0).abs() < 1e-12);
    // y = sin over whole periods (‖y - ȳ‖² = n/2), ŷ = 0.9 y:
    // fit = 1 - 0.1 exactly.
    let y: Vec<f64> = (0..1000)
        .map(|i| (2.0 * PI * i as f64 / 100.0).sin() + 5.0)
        .collect();
    let s: Vec<f64> = y.iter().map(|v| 5.0 + 0.9 * (v - 5.0)).collect();
    assert!((normalized_fit(&y, &y) - 1.0).abs() < 1e-12);
    assert!((normalized_fit(&y, &s) - 0.9).abs() < 1e-12);
    // The constant mean gives 0.
    let m = vec![5.0; 1000];
    assert!(normalized_fit(&y, &m).abs() < 1e-9);
    assert!(rmse(&[]).is_nan());
}

/// Smooth signal (two sines and a ramp, amplitude 1e5 as a pressure
/// would be) plus white noise σ = 300: estimate within 10 % (statistical
/// error ≈ 1.6/√n = 1.6 % at n = 10⁴; the smooth part contributes
/// second differences ≤ 1e5·(2π·2·1e-3)² ≈ 16, i.e. 5 % of σ√6 at most,
/// which the median mostly rejects). Also with 2 % spikes and 3 steps.
#[test]
fn noise_std_recovers_white_noise() {
    let dt = 1e-3;
    let mut g = Rng(1);
    let sigma = 300.0;
    let mut y: Vec<f64> = (0..10_000)
        .map(|i| {
            let t = i as f64 * dt;
            1e7 + 1e6 * t
                + 1e5 * (2.0 * PI * 0.7 * t).sin()
                + 3e4 * (2.0 * PI * 2.0 * t).cos()
                + sigma * g.normal()
        })
        .collect();
    let est = noise_std(&y);
    assert!((est / sigma - 1.0).abs() < 0.1, "est {est}");
    for i in (0..y.len()).step_by(50) {
        y[i] += 1e5; // spike
    }
    for i in [2000, 5000, 8000] {
        for v in &mut y[i..] {
            *v += 2e5; // step
        }
    }
    let est = noise_std(&y);
    assert!((est / sigma - 1.0).abs() < 0.1, "with outliers: est {est}");
    // A pure smooth signal has (nearly) no noise.
    let smooth: Vec<f64> = (0..10_000).map(|i| (i as f64 * 1e-3).sin()).collect();
    assert!(noise_std(&smooth) < 1e-6);
}

#[test]
fn phases_and_bias() {
    assert_eq!(phase_of(0.003, 0.002), Phase::Extending);
    assert_eq!(phase_of(-0.003, 0.002), Phase::Retracting);
    assert_eq!(phase_of(0.002, 0.002), Phase::Holding);
    assert_eq!(phase_of(-0.001, 0.002), Phase::Holding);
    // v cycles +0.1, 0, -0.1; r = 1 + 10 v + 0.5·(i mod 2 ... ) pattern.
    let v: Vec<f64> = (0..300).map(|i| [0.1, 0.0, -0.1][i % 3]).collect();
    let r: Vec<f64> = v.iter().map(|&v| 0.5 + 10.0 * v).collect();
    let b = bias_by_phase(&r, &v, 0.002);
    assert_eq!(b[0].0, Phase::Holding);
    assert_eq!(b[1].0, Phase::Extending);
    assert_eq!(b[2].0, Phase::Retracting);
    assert!((b[0].1 - 0.5).abs() < 1e-12 && b[0].2 == 100);
    assert!((b[1].1 - 1.5).abs() < 1e-12 && b[1].2 == 100);
    assert!((b[2].1 + 0.5).abs() < 1e-12 && b[2].2 == 100);
    let b = bias_by_phase(&[1.0], &[0.0], 0.002);
    assert!(b[1].1.is_nan() && b[1].2 == 0);
}

/// The brief's case: 3 Hz, ζ = 0.05, amplitude 1, noise σ = 0.05, on a
/// ramp, 10 s at 1 kHz. Frequency within 2 %, damping within 30 %
/// (achieved: far better, asserted at 0.5 % and 10 %).
#[test]
fn damped_sine_frequency_and_damping() {
    let dt = 1e-3;
    let n = 10_000;
    let mut g = Rng(2);
    let y: Vec<f64> = damped(n, dt, 3.0, 0.05, 1.0)
        .iter()
        .enumerate()
        .map(|(i, v)| v + 2.0 + 0.3 * i as f64 * dt + 0.05 * g.normal())
        .collect();
    let (o, m) = dominant_oscillation_with_method(&y, dt, 0.3, 15.0).expect("peak");
    assert_eq!(m, DampingMethod::EnvelopeDecay);
    assert!((o.frequency_hz / 3.0 - 1.0).abs() < 0.005, "{o:?}");
    assert!((o.damping_ratio / 0.05 - 1.0).abs() < 0.1, "{o:?}");
    // Amplitude: envelope max after edge + never above the initial 1.
    assert!(o.amplitude < 1.05 && o.amplitude > 0.2, "{o:?}");
    assert!((o.damping_ratio / 0.05 - 1.0).abs() < 0.3);
}

/// Accuracy sweep behind the doc claim: decays starting abruptly at
/// t = 2 s in a 20 s record at 1 kHz, f ∈ {0.5, 3, 10} Hz,
/// ζ ∈ {0.01, 0.02, 0.05, 0.1}, white noise 5 % of the initial
/// amplitude: frequency within 1 %, ζ within 10 % (envelope method).
/// ζ = 0.2 is printed only (outside the documented range).
#[test]
fn damping_accuracy_sweep() {
    let dt = 1e-3;
    let n = 20_000;
    let onset = 2000;
    let mut worst_f: f64 = 0.0;
    let mut worst_z: f64 = 0.0;
    for (seed, &f) in [0.5, 3.0, 10.0].iter().enumerate() {
        for &z in &[0.01, 0.02, 0.05, 0.1, 0.2] {
            let mut g = Rng(10 + seed as u64);
            let d = damped(n - onset, dt, f, z, 1.0);
            let y: Vec<f64> = (0..n)
                .map(|i| if i >= onset { d[i - onset] } else { 0.0 } + 0.05 * g.normal())
                .collect();
            let r = dominant_oscillation_with_method(&y, dt, 0.3, 15.0);
            eprintln!("f {f} z {z}: {r:?}");
            if z > 0.15 {
                continue;
            }
            let (o, m) = r.unwrap_or_else(|| panic!("no peak f {f} z {z}"));
            assert_eq!(m, DampingMethod::EnvelopeDecay, "f {f} z {z}");
            worst_f = worst_f.max((o.frequency_hz / f - 1.0).abs());
            worst_z = worst_z.max((o.damping_ratio / z - 1.0).abs());
        }
    }
    eprintln!("worst rel. error: f {worst_f:.2e}, zeta {worst_z:.3}");
    assert!(worst_f < 0.01 && worst_z < 0.1, "f {worst_f} z {worst_z}");
}

/// A stationary sine reads its amplitude and ζ ≈ 0; a sine of 1 % of the
/// noise level is not found but a clear one on top of a big ramp is.
#[test]
fn stationary_sine_and_noise() {
    let dt = 2e-3;
    let n = 20_000;
    let mut g = Rng(3);
    let y: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            100.0 * t + 0.2 * (2.0 * PI * 5.5 * t).sin() + 0.02 * g.normal()
        })
        .collect();
    let o = dominant_oscillation(&y, dt, 0.3, 15.0).expect("sine");
    assert!((o.frequency_hz - 5.5).abs() < 0.005, "{o:?}");
    assert!((o.amplitude - 0.2).abs() < 0.01, "{o:?}");
    assert!(o.damping_ratio < 0.002, "{o:?}");
    // Pure white noise (σ = 1): no significant peak, over several seeds.
    for seed in 0..5 {
        let mut g = Rng(100 + seed);
        let w: Vec<f64> = (0..n).map(|_| g.normal()).collect();
        let o = dominant_oscillation(&w, dt, 0.3, 15.0);
        assert!(o.is_none(), "noise gave {o:?}");
    }
    // Ramp-hold-ramp trajectory (stroke-like, no oscillation): None.
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            0.1 * t.min(10.0) - 0.05 * (t - 25.0).max(0.0) + 1e-5 * g.normal()
        })
        .collect();
    assert!(dominant_oscillation(&x, dt, 0.3, 15.0).is_none());
}

/// Shifted smooth signal (sum of sines and a Gaussian bump) with a
/// non-integer shift of 13.7 samples and -6.3 samples: within dt/5.
#[test]
fn lag_of_shifted_signal() {
    let dt = 0.01;
    let f = |t: f64| {
        (2.0 * PI * 0.3 * t).sin()
            + 0.5 * (2.0 * PI * 0.71 * t + 1.0).sin()
            + 2.0 * (-(t - 20.0).powi(2) / 2.0).exp()
    };
    for &tau in &[0.137, -0.063, 0.0] {
        let sim: Vec<f64> = (0..4000).map(|i| f(i as f64 * dt)).collect();
        let meas: Vec<f64> = (0..4000).map(|i| 3.0 + 1.5 * f(i as f64 * dt - tau)).collect();
        let lag = lag_by_cross_correlation(&meas, &sim, dt, 1.0);
        assert!((lag - tau).abs() < dt / 5.0, "tau {tau} lag {lag}");
    }
}

#[test]
fn binned_equal_count_and_ties() {
    // by = 0..100 in scrambled order, r = 2 by: 5 bins of 20.
    let by: Vec<f64> = (0..100).map(|i| ((i * 37) % 100) as f64).collect();
    let r: Vec<f64> = by.iter().map(|b| 2.0 * b).collect();
    let b = binned(&r, &by, 5);
    assert_eq!(b.len(), 5);
    for (j, bin) in b.iter().enumerate() {
        assert_eq!(bin.count, 20);
        assert_eq!(bin.lo, 20.0 * j as f64);
        assert_eq!(bin.hi, 20.0 * j as f64 + 19.0);
        assert!((bin.mean - 2.0 * (20.0 * j as f64 + 9.5)).abs() < 1e-12);
        let ms: f64 = (0..20).map(|k| (2.0 * (20 * j + k) as f64).powi(2)).sum::<f64>() / 20.0;
        assert!((bin.rms - ms.sqrt()).abs() < 1e-9);
    }
    // 60 of 100 samples at v = 0 exactly: the tie is never split.
    let v: Vec<f64> = (0..100).map(|i| if i < 60 { 0.0 } else { i as f64 }).collect();
    let b = binned(&v, &v, 5);
    assert_eq!(b.iter().map(|b| b.count).sum::<usize>(), 100);
    assert_eq!(b[0].count, 60);
    assert!(b[0].lo == 0.0 && b[0].hi == 0.0);
    assert!(b.windows(2).all(|w| w[0].hi < w[1].lo));
    // Non-finite pairs skipped.
    let b = binned(&[1.0, f64::NAN, 3.0], &[0.0, 1.0, f64::INFINITY], 3);
    assert_eq!(b.len(), 1);
}

/// Known values: χ²₁ sf(3.841458820694124) = 0.05, χ²₁₀
/// sf(18.307038053275146) = 0.05 (tables, asserted to 1e-9), and the
/// closed forms sf_2(x) = e^{-x/2}, sf_1(1) = erfc(1/√2), across both
/// the series and continued-fraction branches.
#[test]
fn chi_square_tail() {
    assert!((chi2_sf(3.841458820694124, 1.0) - 0.05).abs() < 1e-9);
    assert!((chi2_sf(18.307038053275146, 10.0) - 0.05).abs() < 1e-9);
    assert!((chi2_sf(1.0, 1.0) - 0.317_310_507_862_914_1).abs() < 1e-12);
    for &x in &[0.01, 0.5, 2.0, 3.0, 10.0, 50.0] {
        assert!((chi2_sf(x, 2.0) - (-x / 2.0).exp()).abs() < 1e-13, "x {x}");
    }
    // Mean of χ²_30 is 30; sf(30, 30) = 0.46565 (table value).
    assert!((chi2_sf(30.0, 30.0) - 0.465_654_7).abs() < 1e-6);
    assert!((ln_gamma(10.0) - (362_880f64).ln()).abs() < 1e-12);
    assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-12);
}

#[test]
fn autocorrelation_and_ljung_box() {
    // Alternating ±1 (n = 100, mean 0): ρ_k = (-1)^k (n-k)/n exactly.
    let r: Vec<f64> = (0..100).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
    let rho = autocorrelation(&r, 3);
    let expect = [1.0, -0.99, 0.98, -0.97];
    for (a, b) in rho.iter().zip(expect) {
        assert!((a - b).abs() < 1e-12);
    }
    // Q by hand for h = 2: n(n+2)(ρ1²/(n-1) + ρ2²/(n-2)).
    let (q, p) = ljung_box(&r, 2);
    let qh = 100.0 * 102.0 * (0.99f64.powi(2) / 99.0 + 0.98f64.powi(2) / 98.0);
    assert!((q - qh).abs() < 1e-9 && p < 1e-10);

    // White noise: Q ~ χ²₁₀. Over 200 records of n = 2000 the mean Q is
    // 10 ± 0.32 (std √20/√200) — assert within 1.0 — and the fraction
    // with p < 0.05 is 5 % ± 1.5 % — assert in [1 %, 10 %].
    let mut g = Rng(4);
    let (mut qs, mut rej) = (0.0, 0);
    for _ in 0..200 {
        let w: Vec<f64> = (0..2000).map(|_| g.normal()).collect();
        let (q, p) = ljung_box(&w, 10);
        qs += q;
        rej += (p < 0.05) as usize;
    }
    assert!((qs / 200.0 - 10.0).abs() < 1.0, "mean Q {}", qs / 200.0);
    assert!((2..=20).contains(&rej), "rejections {rej}");
    // AR(1) with φ = 0.5 is clearly not white.
    let mut x = 0.0;
    let ar: Vec<f64> = (0..2000)
        .map(|_| {
            x = 0.5 * x + g.normal();
            x
        })
        .collect();
    assert!(ljung_box(&ar, 10).1 < 1e-10);
    // ρ_1 of AR(1) ≈ φ = 0.5 within 4/√n.
    assert!((autocorrelation(&ar, 1)[1] - 0.5).abs() < 4.0 / 2000f64.sqrt());
    assert!((white_band(10_000) - 0.0196).abs() < 1e-12);
}

/// r_i = 0.8 u_{i-5} + noise: the cross-correlation peaks at lag +5
/// (residual after input) with ρ = 0.8/√(0.64 + 0.36) = 0.8 (± 3/√n),
/// while at other lags it stays inside ~2× the white band.
#[test]
fn residual_input_cross_correlation() {
    let mut g = Rng(5);
    let n = 5000;
    let u: Vec<f64> = (0..n).map(|_| g.normal()).collect();
    let r: Vec<f64> = (0..n)
        .map(|i| 0.8 * if i >= 5 { u[i - 5] } else { 0.0 } + 0.6 * g.normal())
        .collect();
    let c = cross_correlation(&r, &u, 20);
    assert_eq!(c.len(), 41);
    let (lag, v) = max_abs_cross_correlation(&r, &u, 20);
    assert_eq!(lag, 5);
    assert!((v - 0.8).abs() < 3.0 / (n as f64).sqrt(), "v {v}");
    for (j, &cv) in c.iter().enumerate() {
        if j != 25 {
            assert!(cv.abs() < 2.5 * white_band(n), "lag {} {cv}", j as isize - 20);
        }
    }
    // Sign convention: swapping a and b mirrors the lag.
    assert_eq!(max_abs_cross_correlation(&u, &r, 20).0, -5);
}

/// End to end: a pressure with a 2.5 Hz, ζ = 0.08 ringing, measured
/// = simulated delayed by 30 ms + 2e4 Pa bias while extending (a bias
/// step much larger than the signal's own variation would pull the lag).
#[test]
fn channel_features_combine() {
    let dt = 1e-3;
    let n = 20_000;
    let mut g = Rng(6);
    let v: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            if (2.0..8.0).contains(&t) {
                0.05
            } else {
                0.0
            }
        })
        .collect();
    let mut x = vec![0.0; n];
    for i in 1..n {
        x[i] = x[i - 1] + v[i] * dt;
    }
    let ring = damped(n - 8000, dt, 2.5, 0.08, 3e5);
    let sim_at = |t: f64| {
        let i = (t / dt).round().max(0.0) as usize;
        let base = 1e7 + 5e5 * (2.0 * PI * 0.1 * t).sin();
        base + if i >= 8000 && i < n { ring[i - 8000] } else { 0.0 }
    };
    let sim: Vec<f64> = (0..n).map(|i| sim_at(i as f64 * dt)).collect();
    let meas: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            sim_at(t - 0.03) + if v[i] > 0.0 { 2e4 } else { 0.0 } + 1e3 * g.normal()
        })
        .collect();
    let u: Vec<f64> = v.iter().map(|v| v / 0.1).collect();
    let cf = channel_features(&meas, &sim, &u, &v, &x, dt);
    assert!((cf.lag_s - 0.03).abs() < 0.003, "{cf:?}");
    assert!(cf.bias[1].2 == 6000 && cf.bias[0].2 == 14_000);
    // The extending bias shows up (the delay adds ±1.5e4 of slope error).
    assert!((cf.bias[1].1 - 2e4).abs() < 1e4, "{:?}", cf.bias);
    let om = cf.oscillation_measured.expect("measured ringing");
    let os = cf.oscillation_simulated.expect("simulated ringing");
    assert!((om.frequency_hz - 2.5).abs() < 0.05 && (os.frequency_hz - 2.5).abs() < 0.05);
    assert!((os.damping_ratio / 0.08 - 1.0).abs() < 0.2, "{os:?}");
    assert!(cf.ljung_box_p < 1e-6);
    assert!(cf.fit < 1.0 && cf.fit > 0.0 && cf.rmse > 0.0);
    assert_eq!(cf.by_velocity.iter().map(|b| b.count).sum::<usize>(), n);
    assert_eq!(cf.by_level.len(), 5);
    assert_eq!(cf.by_stroke.iter().map(|b| b.count).sum::<usize>(), n);
    assert!(cf.max_input_xcorr.1.abs() > white_band(n));
}
