//! Replaying measured data on the knuckle crane (issue 9, item 11; the
//! workflow of issue 4): the outer jib's recorded valve command drives the
//! model from the recorded initial cylinder lengths; the outputs compared
//! are the three lengths (paper IV §5 watches the two held ones too) and
//! the outer circuit's four pressures (paper IV Table 1). Plausible ranges
//! refuse unit slips before any fit.

use super::drive::Drive;
use super::params::KnuckleParams;
use super::simulate::{min_lengths, simulate_with};
use engine::sim::{CycleOutput, ModelError, PlausibleRange, ReplayInput, RunOptions};

/// Replay input channel.
pub const INPUTS: &[&str] = &["u_outer"];
/// Replay output channels.
pub const OUTPUTS: &[&str] = &[
    "x_inner",
    "x_intermediate",
    "x_outer",
    "p1_outer",
    "p2_outer",
    "p3_outer",
    "p4_outer",
];

/// Longest sample step of measured data [s]: the crane rings at 0.65-1.9 Hz
/// (paper V Fig. 7); 0.05 s gives at least 10 samples per period.
pub const MAX_SAMPLE_STEP: f64 = 0.05;

/// Highest plausible pressure as a multiple of the highest set pressure
/// (supply, CBV cracking) [-]: as the boom's (a unit slip is a factor of 6.9
/// or more).
pub const PRESSURE_PEAK_FACTOR: f64 = 4.0;

/// The plausible range of replay channel `name`.
pub fn plausible_range(prm: &KnuckleParams, name: &str) -> Option<PlausibleRange> {
    let cyl = |n: &str| match n {
        "inner" => Some((prm.inner.mounting.min_length, prm.inner.cylinder.stroke)),
        "intermediate" => Some((
            prm.intermediate.mounting.min_length,
            prm.intermediate.cylinder.stroke,
        )),
        "outer" => Some((prm.outer.mounting.min_length, prm.outer.cylinder.stroke)),
        _ => None,
    };
    if let Some(which) = name.strip_prefix("x_") {
        let (l0, h) = cyl(which)?;
        return Some(PlausibleRange {
            lo: l0 - 0.05,
            hi: l0 + h + 0.05,
            basis: format!(
                "the cylinder's pin-to-pin length {l0} ... {} m (Table 6) with 5 cm margin",
                l0 + h
            ),
        });
    }
    if name.starts_with('p') && name.ends_with("_outer") {
        let set = prm.supply.pressure.max(prm.outer.cbv.p_crack);
        return Some(PlausibleRange {
            lo: -1.0e5,
            hi: PRESSURE_PEAK_FACTOR * set,
            basis: format!(
                "absolute vacuum to {PRESSURE_PEAK_FACTOR} x the highest set pressure ({set:.3e} Pa)"
            ),
        });
    }
    (name == "u_outer").then(|| PlausibleRange {
        lo: -1.05,
        hi: 1.05,
        basis: "the valve command's saturation +-1 with 5 % margin".into(),
    })
}

/// Runs the crane driven by the measured outer-jib command from the measured
/// initial cylinder lengths, recording at the data's step.
pub fn replay(
    prm: &KnuckleParams,
    input: &ReplayInput,
    options: &RunOptions,
) -> Result<CycleOutput, ModelError> {
    let u_outer = input
        .inputs
        .iter()
        .find(|(n, _)| n == "u_outer")
        .map(|(_, v)| v.as_slice())
        .ok_or_else(|| ModelError::Invalid("replaying the knuckle crane needs the input `u_outer`".into()))?;
    let mut prm = prm.clone();
    let l0 = min_lengths(&prm);
    let strokes = [
        &mut prm.cycle.inner_stroke,
        &mut prm.cycle.intermediate_stroke,
        &mut prm.cycle.outer_stroke,
    ];
    for ((stroke, name), l) in strokes
        .into_iter()
        .zip(["x_inner", "x_intermediate", "x_outer"])
        .zip(l0)
    {
        if let Some((_, x)) = input.initial.iter().find(|(n, _)| n == name) {
            *stroke = (x - l).max(0.0);
        }
    }
    let opts = RunOptions {
        record_interval: Some(input.dt),
        ..options.clone()
    };
    simulate_with(
        &prm,
        Drive::Replay {
            dt: input.dt,
            u_outer,
        },
        None,
        &opts,
    )
}

/// The experiments of synthetic measured data (`cranesim measure knuckle`):
/// the outer jib's extend-hold-retract at the default pose and at a pose
/// with the intermediate jib 25 deg higher, about 40 s each.
pub fn experiments() -> Vec<(&'static str, Vec<(&'static str, f64)>)> {
    let timing = vec![
        ("cycle.start_time", 2.0),
        ("cycle.extend_time", 15.0),
        ("cycle.hold_time", 8.0),
        ("cycle.retract_time", 11.0),
        ("cycle.rest_time", 5.0),
    ];
    let mut high = timing.clone();
    high.push(("cycle.intermediate_stroke", 0.6));
    vec![("default-pose", timing), ("high-pose", high)]
}
