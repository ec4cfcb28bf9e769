//! The metrics of the heave-compensated crane (issue 10 item 4): the
//! payload's heave in the world, the compensation's effect against the same
//! sea with compensation off, and what the hydraulics had to deliver.

use super::params::PUMP_MAX_FLOW;
use engine::sim::Metric;

/// What is sampled once per mechanical step.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Tip sheave height in the world [m].
    pub tip_z: f64,
    /// Payload height in the world [m].
    pub payload_z: f64,
    /// Payload's horizontal distance from the sheave's plumb line [m].
    pub sway: f64,
    /// Rope tension [N].
    pub tension: f64,
    /// Winch DCV's supply flow [m^3/s].
    pub winch_flow: f64,
    /// Supply flow of all DCVs [m^3/s].
    pub pump_flow: f64,
    /// Higher winch motor chamber pressure [Pa].
    pub winch_pressure: f64,
}

/// Collects the samples after the settling time.
pub struct Samples {
    settle_time: f64,
    tip: Vec<f64>,
    payload: Vec<f64>,
    sway_sq: f64,
    tension: (f64, f64),
    slack_time: f64,
    winch_flow_peak: f64,
    pump_flow_peak: f64,
    winch_pressure_peak: f64,
}

/// A run's summary.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// Rms about its mean of the payload's world height [m].
    pub payload_heave_rms: f64,
    /// Largest deviation from its mean [m].
    pub payload_heave_peak: f64,
    /// Rms about its mean of the tip sheave's world height [m].
    pub tip_heave_rms: f64,
    /// Rms of the payload's sway [m].
    pub sway_rms: f64,
    /// Highest and lowest rope tension [N].
    pub tension: (f64, f64),
    /// Time the rope was slack [s].
    pub slack_time: f64,
    /// Peak winch DCV supply flow [m^3/s].
    pub winch_flow_peak: f64,
    /// Peak supply flow of all DCVs [m^3/s].
    pub pump_flow_peak: f64,
    /// Peak winch motor pressure [Pa].
    pub winch_pressure_peak: f64,
    /// Energy delivered by the supply [J] (whole run).
    pub pump_energy: f64,
    /// Work of the oil on the winch motor's shaft [J] (whole run).
    pub winch_shaft_work: f64,
}

/// Rms about the mean and the largest deviation from it.
fn rms_and_peak(x: &[f64]) -> (f64, f64) {
    if x.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let ms = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
    let peak = x.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max);
    (ms.sqrt(), peak)
}

impl Samples {
    /// Starts collecting at `settle_time` [s].
    pub fn new(settle_time: f64) -> Self {
        Self {
            settle_time,
            tip: Vec::new(),
            payload: Vec::new(),
            sway_sq: 0.0,
            tension: (f64::NEG_INFINITY, f64::INFINITY),
            slack_time: 0.0,
            winch_flow_peak: 0.0,
            pump_flow_peak: 0.0,
            winch_pressure_peak: 0.0,
        }
    }

    /// Adds the sample at `t` [s] for a step `dt` [s].
    pub fn sample(&mut self, t: f64, s: Sample, dt: f64) {
        if t < self.settle_time {
            return;
        }
        self.tip.push(s.tip_z);
        self.payload.push(s.payload_z);
        self.sway_sq += s.sway * s.sway;
        self.tension = (self.tension.0.max(s.tension), self.tension.1.min(s.tension));
        if s.tension <= 0.0 {
            self.slack_time += dt;
        }
        self.winch_flow_peak = self.winch_flow_peak.max(s.winch_flow.abs());
        self.pump_flow_peak = self.pump_flow_peak.max(s.pump_flow);
        self.winch_pressure_peak = self.winch_pressure_peak.max(s.winch_pressure);
    }

    /// The summary, with the run's supply energy and winch shaft work [J].
    pub fn finish(self, pump_energy: f64, winch_shaft_work: f64) -> RunSummary {
        let (payload_heave_rms, payload_heave_peak) = rms_and_peak(&self.payload);
        let (tip_heave_rms, _) = rms_and_peak(&self.tip);
        RunSummary {
            payload_heave_rms,
            payload_heave_peak,
            tip_heave_rms,
            sway_rms: (self.sway_sq / self.payload.len().max(1) as f64).sqrt(),
            tension: self.tension,
            slack_time: self.slack_time,
            winch_flow_peak: self.winch_flow_peak,
            pump_flow_peak: self.pump_flow_peak,
            winch_pressure_peak: self.winch_pressure_peak,
            pump_energy,
            winch_shaft_work,
        }
    }
}

/// The metric declarations (values NaN).
pub fn declarations() -> Vec<Metric> {
    let m = |name, unit, doc| Metric {
        name,
        value: f64::NAN,
        unit,
        doc,
    };
    vec![
        m("payload_heave_rms", "m", "rms about its mean of the payload's height in the world, after cycle.settle_time"),
        m("payload_heave_peak", "m", "largest deviation of the payload's world height from its mean, after cycle.settle_time"),
        m("tip_heave_rms", "m", "rms about its mean of the tip sheave's height in the world (what the payload rides with compensation off)"),
        m("compensation_ratio", "-", "payload_heave_rms over that of the same sea state with compensation off (ahc.mode = 0); 1 with it off"),
        m("payload_heave_off_rms", "m", "payload_heave_rms of the same sea state with compensation off"),
        m("payload_sway_rms", "m", "rms of the payload's horizontal distance from the plumb line through the tip sheave"),
        m("rope_tension_peak", "N", "highest rope tension"),
        m("rope_tension_min", "N", "lowest rope tension (0: the rope went slack)"),
        m("rope_slack_time", "s", "time the rope was slack"),
        m("winch_flow_peak", "m^3/s", "highest supply flow of the winch DCV"),
        m("winch_pressure_peak", "Pa", "highest pressure in the winch motor's chambers"),
        m("pump_flow_peak", "m^3/s", "highest supply flow of all DCVs (the pump delivers 140 cm^3 x 1800 rpm = 4.2e-3 m^3/s, seed 001 §3.5)"),
        m("pump_flow_margin", "-", "pump_flow_peak over the pump's 4.2e-3 m^3/s; above 1 the constant-pressure supply is an overestimate"),
        m("pump_energy", "J", "energy delivered by the supply (p_s q_p - p_T q_T) to the boom, jib and winch circuits over the run"),
        m("winch_shaft_work", "J", "work of the oil on the winch motor's shaft over the run"),
    ]
}

/// The metric values of `s`, with `off` the same sea with compensation off
/// (`None`: this run is the one with compensation off).
pub fn collect(s: &RunSummary, off: Option<&RunSummary>) -> Vec<Metric> {
    let off_rms = off.map_or(s.payload_heave_rms, |o| o.payload_heave_rms);
    let values = [
        s.payload_heave_rms,
        s.payload_heave_peak,
        s.tip_heave_rms,
        // No heave to compensate (calm water): no ratio.
        if off_rms > 1e-9 {
            s.payload_heave_rms / off_rms
        } else {
            f64::NAN
        },
        off_rms,
        s.sway_rms,
        s.tension.0,
        s.tension.1,
        s.slack_time,
        s.winch_flow_peak,
        s.winch_pressure_peak,
        s.pump_flow_peak,
        s.pump_flow_peak / PUMP_MAX_FLOW,
        s.pump_energy,
        s.winch_shaft_work,
    ];
    declarations()
        .into_iter()
        .zip(values)
        .map(|(m, value)| Metric { value, ..m })
        .collect()
}
