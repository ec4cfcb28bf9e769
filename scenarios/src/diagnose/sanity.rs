//! Checks of the measured data against the nominal model before any fit
//! (issue 7): a channel whose values are right in range but wrong in scale
//! (metres declared as mm: 0.9 m read as 0.9 mm, still inside the stroke)
//! or far off in level is a unit or offset error of the data, not a cause
//! for the diagnosis to explain.
//!
//! Rules:
//!
//! * **Scale**: per channel, the robust span (1st to 99th percentile) of the
//!   measured values over the estimation experiments is compared with that
//!   of the nominal model's replay. When one of them exceeds
//!   [`SCALE_MIN_SIGMAS`] noise sigmas (else the channel holds still and
//!   shows nothing but noise) and their ratio lies beyond a factor
//!   [`SCALE_RATIO_LIMIT`], the data are refused if another unit of the
//!   quantity brings the ratio within a factor [`UNIT_FIT_RATIO`] (a probable
//!   unit error, naming column and unit); otherwise it is a warning.
//! * **Offset**: the nominal model's fitted sensor offset of a channel (the
//!   mean residual) must not exceed [`OFFSET_SPAN_FRACTION`] of the
//!   channel's plausible span (`Model::plausible_range`).

use super::evaluate::{Evaluator, Replayed};
use crate::measured::sanity::robust_span;
use crate::measured::{conversion, units_for, ChannelSpec};
use engine::sim::Model;

/// A measured/nominal spread ratio beyond this factor (either way) is
/// checked for a unit error [-]. Assumption: the causes of the library
/// change a channel's spread by well under 2 x (planted effects of the
/// diagnosis tests), while distinct units of one quantity differ by at
/// least 6.9 (psi/kPa), 10 (mm/cm, bar/MPa) or more.
pub const SCALE_RATIO_LIMIT: f64 = 4.0;
/// A unit that brings the spread ratio within this factor of 1 is named as
/// the probable unit of the data [-].
pub const UNIT_FIT_RATIO: f64 = 2.0;
/// The scale check applies only when the measured or the simulated span
/// exceeds this many noise sigmas of the channel [-]: a channel at rest
/// shows only noise, whose 1st to 99th percentile spans 4.7 sigmas
/// (Gaussian); 20 leaves a margin.
pub const SCALE_MIN_SIGMAS: f64 = 20.0;
/// Largest fitted sensor offset of the nominal model as a fraction of the
/// channel's plausible span [-]. Assumption: a calibration offset is a few
/// % of a sensor's range (the model accepts ±5e6 Pa on a ~1e8 Pa span,
/// ±0.1 m on 1.2 m); a quarter of the span is a unit, zero or column error.
pub const OFFSET_SPAN_FRACTION: f64 = 0.25;

/// The declared spec of output `name`: from `declared`, else the model's
/// channel name in its SI unit (what a default channel map means).
fn spec_of(declared: &[ChannelSpec], name: &str, si: &str) -> ChannelSpec {
    declared
        .iter()
        .find(|s| s.name == name)
        .cloned()
        .unwrap_or_else(|| ChannelSpec {
            name: name.to_string(),
            column: name.to_string(),
            unit: si.to_string(),
        })
}

/// The SI unit of output `name` of `model`.
fn si_unit(model: &dyn Model, name: &str) -> String {
    model
        .replay_channels()
        .outputs
        .iter()
        .find(|c| c.name == name)
        .map_or_else(String::new, |c| c.unit.to_string())
}

/// The unmasked samples of channel `c` over experiments `which`: measured
/// and simulated by `nominal` (one replay per experiment of `which`).
fn pooled(ev: &Evaluator, which: &[usize], nominal: &[Replayed], c: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut meas, mut sim) = (Vec::new(), Vec::new());
    for (&i, r) in which.iter().zip(nominal) {
        let mask = &ev.experiment(i).mask;
        let y = ev.measured(i, c);
        for k in (0..y.len()).filter(|&k| mask[k]) {
            meas.push(y[k]);
            sim.push(r.outputs[c][k]);
        }
    }
    (meas, sim)
}

/// The scale check of every channel (see the module rules): `Err` for a
/// probable unit error, warnings for a scale mismatch no unit explains.
pub fn check_scales(
    ev: &Evaluator,
    model: &dyn Model,
    which: &[usize],
    nominal: &[Replayed],
    declared: &[ChannelSpec],
    warnings: &mut Vec<String>,
) -> Result<(), String> {
    for (c, (name, sigma)) in ev.channels.iter().enumerate() {
        let (meas, sim) = pooled(ev, which, nominal, c);
        let (span_m, span_s) = (robust_span(&meas), robust_span(&sim));
        if span_m.max(span_s) < SCALE_MIN_SIGMAS * sigma {
            continue;
        }
        let ratio = span_m / span_s;
        if (1.0 / SCALE_RATIO_LIMIT..=SCALE_RATIO_LIMIT).contains(&ratio) {
            continue;
        }
        let si = si_unit(model, name);
        let spec = spec_of(declared, name, &si);
        let at = format!(
            "output {name} (column `{}`, unit `{}`): the measured values span {:.3e} {si} (1st to 99th percentile), the nominal model's replay {:.3e} {si}, {:.3e} x",
            spec.column, spec.unit, span_m, span_s, ratio
        );
        let declared_factor = conversion(&spec.unit, &si).map_or(f64::NAN, |k| k.factor);
        let best = units_for(&si)
            .into_iter()
            .filter(|u| *u != spec.unit)
            .filter_map(|u| {
                conversion(u, &si)
                    .ok()
                    .map(|k| (u, ratio * k.factor / declared_factor))
            })
            .filter(|(_, r)| r.is_finite() && *r > 0.0)
            .min_by(|a, b| a.1.ln().abs().total_cmp(&b.1.ln().abs()));
        match best {
            Some((u, r)) if r.ln().abs() <= UNIT_FIT_RATIO.ln() => {
                return Err(format!(
                    "probable unit error in {at}; in {u} the ratio would be {r:.2} — the values look like {u}, not {} (declare unit = \"{u}\" for column `{}` in the channel map)",
                    spec.unit, spec.column
                ));
            }
            _ => warnings.push(format!(
                "{at} (more than {SCALE_RATIO_LIMIT} x apart and no unit explains it): check the column and its unit"
            )),
        }
    }
    Ok(())
}

/// The offset check (see the module rules): `offsets` are the nominal
/// model's sensor offsets (normalised by each channel's noise sigma),
/// `overrides` the settings the ranges are taken at.
pub fn check_offsets(
    ev: &Evaluator,
    model: &dyn Model,
    offsets: &[f64],
    overrides: &[(String, f64)],
    declared: &[ChannelSpec],
) -> Result<(), String> {
    for ((name, sigma), o) in ev.channels.iter().zip(offsets) {
        let Some(range) = model.plausible_range(name, overrides) else {
            continue;
        };
        let offset = o * sigma;
        if offset.is_nan() || offset.abs() <= OFFSET_SPAN_FRACTION * range.span() {
            continue;
        }
        let si = si_unit(model, name);
        let spec = spec_of(declared, name, &si);
        return Err(format!(
            "probable unit or offset error in output {name} (column `{}`, unit `{}`): the measured values sit {offset:.4e} {si} from the nominal model's replay on average, more than {} % of the channel's plausible span [{:.4e}, {:.4e}] {si} ({}); a sensor offset that large is no calibration error — check the column's unit and zero",
            spec.column,
            spec.unit,
            100.0 * OFFSET_SPAN_FRACTION,
            range.lo,
            range.hi,
            range.basis
        ));
    }
    Ok(())
}
