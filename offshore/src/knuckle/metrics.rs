//! Metrics of one knuckle-crane run: the energy ledger (supply = losses +
//! stored energies, within 1 %), the outer jib's pressure oscillation (level
//! as paper III eq. 30-31, dominant frequency), peak and minimum pressures,
//! cavitation, settling after the extension, travel and tracking.
//! Metric names match the boom's where they mean the same thing
//! (`supply_energy`, `energy_balance_error`, `oscillation_p2`, ...).

use super::axis::{AxisEnergy, JointSpringDamper};
use super::drive::sequence_duration;
use super::params::KnuckleParams;
use engine::identify::spectrum::{detrend_linear, hann_amplitude_spectrum, parabolic_vertex};
use engine::mechanics::Mechanism;
use engine::metrics::{oscillation_level, zero_phase_lowpass, EnergyLedger, TrackingError};
use engine::sim::Metric;

/// What a run collects step by step for its metrics.
pub struct Samples {
    /// Outer piston and rod chamber pressures per mechanical step [Pa].
    p2: Vec<f64>,
    p3: Vec<f64>,
    dt: f64,
    /// Hydraulic forces of the cylinders in the current step [N] (friction
    /// and end stops act implicitly on the joints: their losses come from
    /// the joints' dampers and springs).
    pub forces: [f64; 3],
    friction: f64,
    end_stop: f64,
    mechanical_work: f64,
    /// The previous step's length changes [m] (0 before the first: at rest).
    last_dx: [f64; 3],
    damping: f64,
    potential0: f64,
    kinetic0: f64,
    elastic0: f64,
    outer_range: (f64, f64),
    tracking: TrackingError,
    max_error: f64,
    /// End of the first ramp [s] and the relative error there (paper V eq. 15).
    ramp_end: f64,
    ramp_error: Option<f64>,
    lengths0: [f64; 3],
    /// The yoke's vertical displacement due to the base's motion, per step [m].
    payload_heave: Vec<f64>,
    /// Work of the moving base's loads on the crane, gravity included [J].
    base_work: Option<f64>,
}

impl Samples {
    /// Starts at the initial state of `mech` with the cylinder lengths
    /// `lengths0` [m]; `ramp_end` [s] is the end of the first ramp up.
    pub fn new(mech: &Mechanism, steps: usize, lengths0: [f64; 3], ramp_end: f64) -> Self {
        Self {
            p2: Vec::with_capacity(steps),
            p3: Vec::with_capacity(steps),
            dt: mech.dt(),
            forces: [0.0; 3],
            friction: 0.0,
            end_stop: 0.0,
            mechanical_work: 0.0,
            last_dx: [0.0; 3],
            damping: 0.0,
            potential0: mech.potential_energy(),
            kinetic0: mech.kinetic_energy(),
            elastic0: mech.elastic_energy(),
            outer_range: (lengths0[2], lengths0[2]),
            tracking: TrackingError::default(),
            max_error: 0.0,
            ramp_end,
            ramp_error: None,
            lengths0,
            payload_heave: Vec::new(),
            base_work: None,
        }
    }

    /// Samples the outer chambers `(p2, p3)` [Pa], the lengths [m] and the
    /// outer reference [m] (NaN: none) once per mechanical step at `t`.
    pub fn sample(&mut self, t: f64, (p2, p3): (f64, f64), lengths: [f64; 3], x_ref_outer: f64) {
        self.p2.push(p2);
        self.p3.push(p3);
        self.outer_range.0 = self.outer_range.0.min(lengths[2]);
        self.outer_range.1 = self.outer_range.1.max(lengths[2]);
        if x_ref_outer.is_finite() {
            let e = x_ref_outer - lengths[2];
            self.tracking.add(e, self.dt);
            self.max_error = self.max_error.max(e.abs());
            if self.ramp_error.is_none() && t >= self.ramp_end {
                // Paper V eq. 15: the error at the end of the ramp over the
                // reference travel during the ramp.
                self.ramp_error = Some(e.abs() / (x_ref_outer - self.lengths0[2]).abs().max(1e-12));
            }
        }
    }

    /// Samples the yoke's vertical displacement due to the base's motion [m]
    /// (once per mechanical step, only on a moving base).
    pub fn sample_payload_heave(&mut self, z: f64) {
        self.payload_heave.push(z);
    }

    /// Rms [m] of the yoke's heave about its mean; NaN on a fixed base.
    pub fn payload_heave_rms(&self) -> f64 {
        heave_rms(&self.payload_heave)
    }

    /// Adds the work [J] of the moving base's loads over one step.
    pub fn add_base_work(&mut self, w: f64) {
        *self.base_work.get_or_insert(0.0) += w;
    }

    /// Adds one mechanical step: the hydraulic forces of [`Self::forces`]
    /// over the length changes `dx` [m], and the joint dampers'
    /// dissipation, split into the cylinders' friction (damping
    /// `friction_damping` [N m s/rad] on the jib joints at `jib_rates`
    /// [rad/s]) and the structure's.
    pub fn add_mechanics(
        &mut self,
        mech: &Mechanism,
        dx: [f64; 3],
        dt: f64,
        friction_damping: [f64; 3],
        jib_rates: [f64; 3],
    ) {
        // A kick's work over the centred displacement (x_{n+1} - x_{n-1})/2,
        // the scheme's staggering (see the boom's Accumulators::add_mechanics).
        for (i, &fh) in self.forces.iter().enumerate() {
            let centred = 0.5 * (dx[i] + self.last_dx[i]);
            self.mechanical_work += fh * centred;
        }
        self.last_dx = dx;
        let friction: f64 = (0..3)
            .map(|i| friction_damping[i] * jib_rates[i] * jib_rates[i])
            .sum();
        self.friction += friction * dt;
        self.damping += (mech.damping_power() - friction) * dt;
    }

    /// Adds the work [J] the cylinders' implicit end zones
    /// (`super::axis::JointSpringDamper`: end stop, column stiffening) absorbed over
    /// one step, at the jib joints' `angles` [rad] and `rates` [rad/s] of
    /// the step's end, to the end-stop loss; their damping, which
    /// [`Self::add_mechanics`] counted in the joints' damping power, is
    /// taken out of the structure's.
    pub fn add_end_zones(
        &mut self,
        zones: &[JointSpringDamper; 3],
        angles: [f64; 3],
        rates: [f64; 3],
        dt: f64,
    ) {
        for i in 0..3 {
            self.end_stop += zones[i].power(angles[i], rates[i]) * dt;
            self.damping -= zones[i].damping * rates[i] * rates[i] * dt;
        }
    }
}

/// The energy ledger of the run (dissipation and stored-energy changes).
pub fn ledger(s: &Samples, mech: &Mechanism, axes: &[AxisEnergy]) -> EnergyLedger {
    let sum = |f: fn(&AxisEnergy) -> f64| axes.iter().map(f).sum::<f64>();
    EnergyLedger {
        supply: sum(|e| e.supply) + s.base_work.unwrap_or(0.0),
        dissipated: vec![
            ("valve_loss", sum(|e| e.valve_loss)),
            ("leakage_loss", sum(|e| e.leakage_loss)),
            ("relief_loss", sum(|e| e.relief_loss)),
            ("friction_loss", s.friction),
            ("end_stop_loss", s.end_stop),
            ("structural_damping_loss", s.damping),
        ],
        stored: vec![
            // On a moving base gravity (tilted) is among the base's loads,
            // whose work enters as supply below.
            (
                "potential_energy_change",
                if s.base_work.is_some() {
                    0.0
                } else {
                    mech.potential_energy() - s.potential0
                },
            ),
            ("kinetic_energy_change", mech.kinetic_energy() - s.kinetic0),
            ("elastic_energy_change", mech.elastic_energy() - s.elastic0),
            ("compression_energy_change", sum(|e| e.compression)),
        ],
    }
}

/// Dominant frequency [Hz] of the oscillation of `p` (sampled at `dt`)
/// about its zero-phase low-pass level: the highest peak of the Hann
/// spectrum (its highest local maximum) between twice the low-pass cut-off (where the filter passes
/// less than a fifth of the level) and 20 Hz, refined by a parabola. NaN for a record
/// shorter than 2 s or without oscillation.
pub fn dominant_frequency(p: &[f64], dt: f64, cutoff_hz: f64) -> f64 {
    if (p.len() as f64) * dt < 2.0 {
        return f64::NAN;
    }
    let ss = zero_phase_lowpass(p, dt, cutoff_hz);
    let osc: Vec<f64> = p.iter().zip(&ss).map(|(a, b)| a - b).collect();
    let sp = hann_amplitude_spectrum(&osc, dt, 2);
    let (lo, hi) = (
        (2.0 * cutoff_hz / sp.df).ceil() as usize,
        ((20.0 / sp.df) as usize).min(sp.amplitude.len() - 2),
    );
    // The highest local maximum: a spectrum falling from the band's lower
    // edge (the filtered level's leakage) has no peak there.
    let a = &sp.amplitude;
    let Some(k) = (lo.max(1)..=hi)
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1])
        .max_by(|&x, &y| a[x].total_cmp(&a[y]))
    else {
        return f64::NAN;
    };
    if sp.amplitude[k].is_nan() || sp.amplitude[k] <= 0.0 {
        return f64::NAN;
    }
    let (d, _) = parabolic_vertex(sp.amplitude[k - 1], sp.amplitude[k], sp.amplitude[k + 1]);
    (k as f64 + d) * sp.df
}

/// Dominant frequency [Hz] of the ringing after the sequence's motion
/// changes: in each window `[t0, t1]` [s] (starting once a ramp has ended,
/// so the pressure's level no longer moves fast) the linearly detrended,
/// Hann-windowed pressure's power spectrum on a common frequency grid,
/// summed over the windows; its highest local maximum between 0.5 Hz
/// (below the lowest crane frequency of paper V Fig. 7, 0.65 Hz; lower bins
/// hold the leakage of the level's slow change in an 8 s window) and 20 Hz,
/// refined by a parabola. NaN without a peak, or when the peak's amplitude
/// (rms over the windows) is below [`RINGING_FLOOR`]: no ringing to speak of.
pub fn ringdown_frequency(p: &[f64], dt: f64, windows: &[(f64, f64)]) -> f64 {
    let longest = windows.iter().map(|w| w.1 - w.0).fold(0.0, f64::max);
    let n_fft = engine::identify::spectrum::next_pow2(((8.0 * longest / dt) as usize).max(64));
    let mut power = vec![0.0; n_fft / 2 + 1];
    let mut used = 0usize;
    for &(t0, t1) in windows {
        let (i0, i1) = ((t0 / dt) as usize, ((t1 / dt) as usize).min(p.len()));
        if i1 < i0 + 16 {
            continue;
        }
        let y = detrend_linear(&p[i0..i1]);
        let w = engine::identify::spectrum::hann(y.len());
        let gain = 2.0 / w.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        let mut re = vec![0.0; n_fft];
        let mut im = vec![0.0; n_fft];
        for (k, (&v, &wk)) in y.iter().zip(&w).enumerate() {
            re[k] = v * wk;
        }
        engine::identify::spectrum::fft(&mut re, &mut im, false);
        for (k, pk) in power.iter_mut().enumerate() {
            *pk += (re[k] * re[k] + im[k] * im[k]) * gain * gain;
        }
        used += 1;
    }
    let df = 1.0 / (n_fft as f64 * dt);
    let (lo, hi) = (
        ((0.5 / df).ceil() as usize).max(1),
        ((20.0 / df) as usize).min(power.len() - 2),
    );
    let a = &power;
    let Some(k) = (lo..=hi)
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1])
        .max_by(|&x, &y| a[x].total_cmp(&a[y]))
    else {
        return f64::NAN;
    };
    if (a[k] / used.max(1) as f64).sqrt() < RINGING_FLOOR {
        return f64::NAN;
    }
    let (d, _) = parabolic_vertex(a[k - 1].sqrt(), a[k].sqrt(), a[k + 1].sqrt());
    (k as f64 + d) * df
}

/// Smallest ringing amplitude [Pa] whose frequency [`ringdown_frequency`]
/// reports: 0.1 bar (assumption: the resolution of a 250 bar transducer of
/// 0.05 % full scale, so a real test could see it).
pub const RINGING_FLOOR: f64 = 1.0e4;

/// Time [s] after `t0` until the oscillation of `p` about its low-pass
/// level stays below `threshold` [Pa] within the window [t0, t1].
fn settling_time(p: &[f64], dt: f64, cutoff_hz: f64, t0: f64, t1: f64, threshold: f64) -> f64 {
    let (i0, i1) = ((t0 / dt) as usize, ((t1 / dt) as usize).min(p.len()));
    if i0 + 2 >= i1 {
        return f64::NAN;
    }
    let w = &p[i0..i1];
    let ss = zero_phase_lowpass(w, dt, cutoff_hz);
    let last = w.iter().zip(&ss).rposition(|(a, b)| (a - b).abs() > threshold);
    last.map_or(0.0, |k| k as f64 * dt)
}

/// The metrics of the run, in the order of [`declarations`], without those
/// that do not apply to it.
pub fn collect_metrics(
    prm: &KnuckleParams,
    s: &Samples,
    mech: &Mechanism,
    axes: &[(AxisEnergy, (f64, f64), f64); 3],
    final_lengths: [f64; 3],
    duration: f64,
    sequence: bool,
) -> Vec<Metric> {
    let energies: Vec<AxisEnergy> = axes.iter().map(|a| a.0).collect();
    let led = ledger(s, mech, &energies);
    let dt = s.dt;
    let cut = prm.metrics.lowpass_cutoff;
    let c = &prm.cycle;
    // Oscillation over the motion of the sequence (start to 10 s after the
    // retraction), the whole record when replaying.
    // (`sequence` false: the crane held its pose, `drive::Drive::Hold`.)
    let seq = sequence && (duration - sequence_duration(prm)).abs() < 0.5 * dt;
    let (w0, w1) = if seq {
        let end = c.start_time + c.extend_time + c.hold_time + c.retract_time + c.rest_time.min(10.0);
        (c.start_time, end)
    } else {
        (0.0, duration)
    };
    let window = |p: &[f64]| {
        let (i0, i1) = ((w0 / dt) as usize, ((w1 / dt) as usize).min(p.len()));
        p[i0.min(i1)..i1].to_vec()
    };
    let (p2w, p3w) = (window(&s.p2), window(&s.p3));
    let t_ext = c.start_time + c.extend_time;
    // The holding chamber after the extension: the higher of the two.
    let mean_at = |p: &[f64]| {
        let (i0, i1) = (
            ((t_ext + 0.5 * c.hold_time) / dt) as usize,
            ((t_ext + c.hold_time) / dt) as usize,
        );
        let w = &p[i0.min(p.len())..i1.min(p.len())];
        w.iter().sum::<f64>() / w.len().max(1) as f64
    };
    let (m2, m3) = (mean_at(&s.p2), mean_at(&s.p3));
    let holding = if m2 >= m3 { &s.p2 } else { &s.p3 };
    let settle = if seq {
        settling_time(
            holding,
            dt,
            cut,
            t_ext,
            t_ext + c.hold_time,
            (0.02 * m2.max(m3)).max(1.0e5),
        )
    } else {
        f64::NAN
    };
    // Ring-down windows after each motion change of the sequence (8 s, or
    // up to the next change); the whole record when replaying.
    let r = c.ramp_time;
    let t_ret = t_ext + c.hold_time;
    let t_end = t_ret + c.retract_time;
    let changes = [
        (c.start_time + r, t_ext - r),
        (t_ext, t_ret),
        (t_ret + r, t_end - r),
        (t_end, t_end + c.rest_time),
    ];
    let windows: Vec<(f64, f64)> = changes.iter().map(|&(a, b)| (a, b.min(a + 8.0))).collect();
    let frequency = |p: &[f64]| {
        if seq {
            ringdown_frequency(p, dt, &windows)
        } else {
            dominant_frequency(p, dt, cut)
        }
    };
    let peak = axes.iter().map(|a| a.1 .1).fold(f64::NEG_INFINITY, f64::max);
    let low = axes.iter().map(|a| a.1 .0).fold(f64::INFINITY, f64::min);
    let cavitation: f64 = axes.iter().map(|a| a.2).sum();
    // Tracking metrics exist in closed loop only.
    let closed = |v: f64| if prm.control.mode >= 0.5 { v } else { f64::NAN };
    let tracking = closed(s.tracking.rms());
    let values = [
        led.supply,
        led.relative_residual(),
        led.dissipated_term("valve_loss"),
        led.dissipated_term("friction_loss"),
        // On a moving base gravity's work is part of base_work.
        if s.base_work.is_some() {
            f64::NAN
        } else {
            led.stored[0].1
        },
        oscillation_level(&p2w, dt, cut),
        oscillation_level(&p3w, dt, cut),
        frequency(&s.p2),
        frequency(&s.p3),
        peak,
        low,
        cavitation,
        settle,
        s.outer_range.1 - s.outer_range.0,
        final_lengths[2] - prm.outer.mounting.min_length,
        (final_lengths[0] - s.lengths0[0])
            .abs()
            .max((final_lengths[1] - s.lengths0[1]).abs()),
        tracking,
        (energies.iter().map(|e| e.piston_work).sum::<f64>() - s.mechanical_work)
            / led.supply.abs().max(1e-30),
        closed(s.ramp_error.unwrap_or(f64::NAN)),
        closed(s.max_error),
        heave_rms(&s.payload_heave),
        heave_peak(&s.payload_heave),
        s.base_work.unwrap_or(f64::NAN),
        // Not NaN: zero is a result (no shock valve opened, nothing drawn).
        sum_of(&energies, |e| e.relief_loss),
        sum_of(&energies, |e| e.relief_time),
        sum_of(&energies, |e| e.makeup_volume),
    ];
    // A metric that does not apply to the run is left out (the batch writes
    // null): tracking errors in open loop, a frequency without ringing.
    declarations()
        .into_iter()
        .zip(values)
        .filter(|(_, value)| !value.is_nan())
        .map(|(m, value)| Metric { value, ..m })
        .collect()
}

/// The sum over the axes of one ledger term.
fn sum_of(axes: &[AxisEnergy], f: fn(&AxisEnergy) -> f64) -> f64 {
    axes.iter().map(f).sum()
}

/// Mean of a record; NaN when empty.
fn mean_of(z: &[f64]) -> f64 {
    z.iter().sum::<f64>() / z.len() as f64
}

/// Rms [m] of a displacement record about its mean; NaN when empty (a fixed base).
fn heave_rms(z: &[f64]) -> f64 {
    let m = mean_of(z);
    (z.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / z.len() as f64).sqrt()
}

/// Largest |deviation| [m] of a displacement record from its mean; NaN when empty.
fn heave_peak(z: &[f64]) -> f64 {
    let m = mean_of(z);
    z.iter().fold(f64::NAN, |p, v| p.max((v - m).abs()))
}

/// Why a run leaves out metric `name` (the cases [`collect_metrics`] and
/// the compensated run leave out).
pub fn why_undefined(name: &str) -> &'static str {
    match name {
        "potential_energy_change" => "moving base: gravity's work is part of base_work",
        "dominant_frequency_p2" | "dominant_frequency_p3" => {
            "no ringing: no spectral peak between 0.5 and 20 Hz above RINGING_FLOOR (1e4 Pa rms) after the motion changes"
        }
        "settling_time" => "defined for the built-in sequence only (not when replaying a command or holding)",
        "tracking_error_rms" | "ramp_error_relative" | "max_tracking_error" => {
            "open loop (control.mode = 0): no position reference to track"
        }
        "payload_heave_rms" | "payload_heave_peak" | "base_work" => "fixed base: no vessel motion",
        "compensation_ratio" | "payload_heave_off_rms" => {
            "defined for ahc.mode = 3 on a moving vessel only (the uncompensated reference run does not move the payload)"
        }
        _ => "not computable for this run",
    }
}

/// The metrics a run reports (values NaN).
pub fn declarations() -> Vec<Metric> {
    let m = |name, unit, doc| Metric {
        name,
        value: f64::NAN,
        unit,
        doc,
    };
    vec![
        m("supply_energy", "J", "energy delivered by the supply to the three DCVs"),
        m("energy_balance_error", "-", "|supply - dissipated - stored| / supply (energy ledger residual)"),
        m("valve_loss", "J", "throttling in the DCVs and CBVs of all three jibs"),
        m("friction_loss", "J", "cylinder friction work"),
        m("potential_energy_change", "J", "change of the crane's potential energy"),
        m("oscillation_p2", "Pa^2*s", "outer jib piston pressure oscillation level over the motion (paper III eq. 30-31)"),
        m("oscillation_p3", "Pa^2*s", "outer jib rod pressure oscillation level over the motion"),
        m("dominant_frequency_p2", "Hz", "peak of the outer piston pressure's spectrum in the 8 s after each motion change (the whole record when replaying)"),
        m("dominant_frequency_p3", "Hz", "as dominant_frequency_p2, outer rod pressure"),
        m("peak_pressure", "Pa", "highest pressure in any volume"),
        m("min_pressure", "Pa", "lowest pressure in any volume"),
        m("cavitation_time", "s", "time any volume sat at the vapour pressure, summed over volumes"),
        m("settling_time", "s", "after the extension, until the outer holding pressure's oscillation stays within 2 % (at least 1 bar)"),
        m("outer_travel", "m", "range of cylinder 3's length over the run"),
        m("final_stroke_outer", "m", "cylinder 3 stroke at the end"),
        m("hold_drift", "m", "largest change of cylinder 1 or 2 length over the run (they should hold)"),
        m("tracking_error_rms", "m", "rms of cylinder 3's length error against its reference (closed loop; NaN in open loop)"),
        m("mechanical_coupling_error", "-", "(piston work on the oil side - cylinder work on the multibody) / supply: the explicit coupling's share of the ledger residual"),
        m("ramp_error_relative", "-", "cylinder 3's position error at the end of the first ramp over the reference travel in that ramp (paper V eq. 15, Fig. 9; closed loop)"),
        m("max_tracking_error", "m", "largest |reference - length| of cylinder 3 over the run (paper V Fig. 10; closed loop)"),
        m("payload_heave_rms", "m", "rms about its mean of the yoke's vertical displacement due to the vessel's motion (moving base only)"),
        m("payload_heave_peak", "m", "largest deviation from its mean of that displacement (moving base only)"),
        m("base_work", "J", "work of the moving base's inertial loads and gravity on the crane, counted as supply in the ledger (moving base only)"),
        m("relief_energy", "J", "energy dumped over the chambers' shock valves of all three jibs (a loss in the ledger)"),
        m("relief_time", "s", "time any chamber's shock valve passed flow, summed over the three jibs"),
        m("makeup_volume", "m^3", "oil the chambers' anti-cavitation make-up valves drew from the return line"),
        m("compensation_ratio", "-", "payload_heave_rms over that of the same sea with compensation off, the crane holding its pose both times (ahc.mode = 3 on a vessel only)"),
        m("payload_heave_off_rms", "m", "payload_heave_rms of the same sea with compensation off, the crane holding its pose (ahc.mode = 3 on a vessel only)"),
    ]
}
