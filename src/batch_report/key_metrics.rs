//! The metrics that matter for the model, for the headline: per aspect
//! (energy, peak pressure, oscillation, tracking error, heave
//! compensation) the first of its candidate names the file has with ok
//! values. The candidates cover the model families by their metric names
//! (boom and knuckle: `supply_energy`, `p_max`/`peak_pressure`; harvester
//! cranes: `pump_energy`, `max_pressure`, `tip_error_rms`; AHC:
//! `payload_heave_rms`, `compensation_ratio`); a file matching none gets
//! its first engineering metrics that vary.

use super::classify::is_engineering;
use super::spread::{of_metric, Spread};
use super::Context;
use scenarios::analysis::results_file::NumericColumn;

/// Aspects and their candidate metrics, most telling first.
const ASPECTS: [(&str, &[&str]); 5] = [
    ("energy", &["supply_energy", "pump_energy", "shaft_energy"]),
    (
        "peak pressure",
        &["p_max", "peak_pressure", "max_pressure", "winch_pressure_peak"],
    ),
    (
        "oscillation",
        &[
            "oscillation_p2",
            "payload_heave_rms",
            "oscillation_p3",
            "payload_sway_rms",
        ],
    ),
    (
        "tracking error",
        &[
            "tracking_rms",
            "tracking_error_rms",
            "tip_error_rms",
            "max_tracking_error",
            "tip_error_max",
        ],
    ),
    ("heave compensation", &["compensation_ratio"]),
];

/// Metrics shown when no candidate is in the file.
const FALLBACK: usize = 4;

/// The key metrics of `cx`: (aspect, metric), in [`ASPECTS`] order; the
/// fallback's aspect is empty.
pub fn choose<'a>(cx: &Context<'a>) -> Vec<(&'static str, &'a NumericColumn)> {
    let usable = |m: &NumericColumn| of_metric(cx, m) != Spread::Empty;
    let mut out = Vec::new();
    for (aspect, names) in ASPECTS {
        let found = names
            .iter()
            .find_map(|n| cx.metrics.iter().copied().find(|m| &m.name == n && usable(m)));
        if let Some(m) = found {
            if !out.iter().any(|(_, o): &(&str, &NumericColumn)| o.name == m.name) {
                out.push((aspect, m));
            }
        }
    }
    if out.is_empty() {
        out = cx
            .metrics
            .iter()
            .copied()
            .filter(|m| is_engineering(&m.name) && of_metric(cx, m) == Spread::Varies)
            .take(FALLBACK)
            .map(|m| ("", m))
            .collect();
    }
    out
}
