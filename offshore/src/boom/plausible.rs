//! Plausible ranges of the boom's replay channels (issue 7): what a
//! measured stroke, pressure or command can hold at all, from the model's
//! parameters. A reading outside is a unit error, a wrong column or a
//! broken sensor; the measured-data import refuses it before any fit.

use super::params::BoomParams;
use engine::params::Parameters;
use engine::sim::PlausibleRange;

/// Atmospheric pressure [Pa]: the model's pressures are gauge pressures, so
/// absolute vacuum is -1.0e5 Pa (the atmosphere of `fluid.vapour_pressure`'s
/// source, engine/src/hydraulics/fluid.rs).
pub const ATMOSPHERE: f64 = 1.0e5;

/// Highest plausible pressure as a multiple of the highest set pressure of
/// the circuit (supply pressure, CBV cracking pressure) [-]. Assumption: the
/// duty cycle peaks at 1.26 x (p_max 296 bar against the 235 bar CBV, issue
/// 7 measurement); 4 x leaves room for water hammer and any `--set` of the
/// circuit, while a unit slip is a factor of 6.9 (psi/kPa) or more, so
/// psi, kPa or Pa stored where bar is declared fall far outside.
pub const PRESSURE_PEAK_FACTOR: f64 = 4.0;

/// Margin beyond the command saturation [-]: the replay clamps the command
/// to [-1, 1] (drive.rs); assumption: a recorded command may overshoot the
/// saturation by 5 % (signal scaling tolerance), while a command in percent
/// declared as `-` is 100 x too large.
pub const COMMAND_MARGIN: f64 = 0.05;

/// Longest sample step of measured data the boom is compared at [s]: the
/// boom's pressure oscillation lies at ~1-5 Hz (seed 000 paper III Fig. 9;
/// 3.5 Hz in the diagnosis of `cranesim measure` data), which a step of
/// 0.1 s (Nyquist 5 Hz) still resolves. Assumption: coarser data cannot
/// show the hydraulic dynamics; a time column in ms declared as s (steps
/// of 10 s, replays 1000 x longer) is refused here.
pub const MAX_SAMPLE_STEP: f64 = 0.1;

/// The largest magnitude of the declared range of parameter `path`.
fn range_magnitude(prm: &BoomParams, path: &str) -> f64 {
    prm.entries()
        .iter()
        .find(|e| e.path == path)
        .map_or(0.0, |e| e.info.min.abs().max(e.info.max.abs()))
}

/// The plausible range of channel `name` of `prm`:
///
/// * `x` [m]: from -o to `cylinder.stroke` + o, o = the largest stroke
///   sensor offset the model accepts (`sensors.x_offset`, 0.1 m): the
///   cylinder cannot move beyond its stroke (seed 000 paper III Table 1).
/// * `p1`, `p2`, `p3` [Pa]: from absolute vacuum (-[`ATMOSPHERE`]) - o to
///   [`PRESSURE_PEAK_FACTOR`] x max(`supply.pressure`, `cbv.p_crack`) + o,
///   o = the largest pressure sensor offset the model accepts
///   (`sensors.p2_offset`, 5e6 Pa).
/// * `u_ref` [-]: the saturation ±1 widened by [`COMMAND_MARGIN`].
pub fn plausible_range(prm: &BoomParams, name: &str) -> Option<PlausibleRange> {
    match name {
        "x" => {
            let o = range_magnitude(prm, "sensors.x_offset");
            Some(PlausibleRange {
                lo: -o,
                hi: prm.cylinder.stroke + o,
                basis: format!(
                    "the cylinder stroke cylinder.stroke = {} m plus the largest stroke sensor offset {o} m at either end",
                    prm.cylinder.stroke
                ),
            })
        }
        "p1" | "p2" | "p3" => {
            let o = range_magnitude(prm, &format!("sensors.{name}_offset"));
            let set = prm.supply.pressure.max(prm.cbv.p_crack);
            Some(PlausibleRange {
                lo: -ATMOSPHERE - o,
                hi: PRESSURE_PEAK_FACTOR * set + o,
                basis: format!(
                    "gauge pressure from absolute vacuum to {PRESSURE_PEAK_FACTOR} x the highest set pressure {set:.4e} Pa (supply, CBV cracking), widened by the largest pressure sensor offset {o:.1e} Pa"
                ),
            })
        }
        "u_ref" => Some(PlausibleRange {
            lo: -1.0 - COMMAND_MARGIN,
            hi: 1.0 + COMMAND_MARGIN,
            basis: format!(
                "the valve command saturates at ±1 (the replay clamps it), {} % margin",
                100.0 * COMMAND_MARGIN
            ),
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_follow_the_parameters() {
        let mut prm = BoomParams::default();
        let x = plausible_range(&prm, "x").unwrap();
        assert_eq!((x.lo, x.hi), (-0.1, 1.1));
        let p = plausible_range(&prm, "p2").unwrap();
        assert_eq!(p.lo, -1.0e5 - 5.0e6);
        assert_eq!(p.hi, 4.0 * 235.0e5 + 5.0e6);
        // The duty cycle's 296 bar peak is plausible, 1e9 bar (1e14 Pa) or
        // 2e7 "bar" (Pa declared as bar) is not.
        assert!(p.contains(296.0e5) && !p.contains(1e14) && !p.contains(2e12));
        prm.cylinder.stroke = 2.0;
        prm.supply.pressure = 300.0e5;
        assert_eq!(plausible_range(&prm, "x").unwrap().hi, 2.1);
        assert_eq!(plausible_range(&prm, "p1").unwrap().hi, 4.0 * 300.0e5 + 5.0e6);
        let u = plausible_range(&prm, "u_ref").unwrap();
        assert!(u.contains(1.0) && u.contains(-1.05) && !u.contains(100.0));
        assert!(plausible_range(&prm, "theta").is_none());
    }
}
