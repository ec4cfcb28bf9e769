//! A pump's flow limit on a supply line: a pressure-compensated pump holds
//! its setting only while the consumers draw at most its capacity,
//! displacement x speed (seed 001 §3.5: 140 cm^3 at 1800 rpm, 300 bar;
//! seed 002 Appendix B). Beyond it the supply line's pressure falls until
//! the consumers draw exactly the capacity.
//!
//! The line is taken quasi-statically: its volume is a few litres of hose,
//! so its own time constant `C / (dq/dp)` (C = V / beta) is milliseconds,
//! and at the models' 1-5 ms steps the pressure where demand meets capacity
//! is the line's state to within the step. The harvester's pump line is a
//! node of its own circuit state instead (its pump's displacement
//! regulator is part of that state, `super::pump`); this is for circuits
//! modelled with a constant-pressure supply.

/// The supply pressure [Pa] a pump of capacity `q_max` [m^3/s] can hold
/// under the consumers' `demand(p_supply)` [m^3/s]: `p_nominal` (its
/// compensator's setting) when `demand(p_nominal) <= q_max`; else the
/// pressure in `[p_floor, p_nominal]` where the demand equals the capacity
/// (bisection to 1 Pa), `p_floor` the highest load pressure the consumers
/// see (below it they draw nothing, a pressure-compensated valve's metering
/// flow rising with the supply). `demand` must not fall as the supply
/// rises. Returns the pressure and whether the pump saturated.
pub fn flow_limited_pressure(
    p_nominal: f64,
    p_floor: f64,
    q_max: f64,
    demand: impl Fn(f64) -> f64,
) -> (f64, bool) {
    if demand(p_nominal) <= q_max {
        return (p_nominal, false);
    }
    let (mut lo, mut hi) = (p_floor.min(p_nominal), p_nominal);
    while hi - lo > 1.0 {
        let mid = 0.5 * (lo + hi);
        if demand(mid) > q_max {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (lo, true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydraulics::{dcv_flows, DirectionalValve};

    /// A pressure-compensated DCV fully open on a 60 bar load draws its
    /// compensated flow q_full from a 210 bar supply. A pump of half that
    /// capacity cannot hold 210 bar: the line falls until the edge, no
    /// longer held at the compensator's drop p0, passes the capacity. With
    /// the ideal compensator (paper III eq. 18) the edge is then an orifice
    /// on p_s - p_load, q = q_full sqrt((p_s - p_load) / p0), so p_s =
    /// p_load + p0 (q_max / q_full)^2, and the valve draws exactly the
    /// capacity there. A pump of twice the flow holds the setting.
    #[test]
    fn a_saturated_pump_lets_the_supply_fall_until_demand_meets_capacity() {
        let valve = DirectionalValve::default();
        let (ps, pl) = (210.0e5, 60.0e5);
        let demand = |p: f64| dcv_flows(1.0, p, 0.0, 0.0, pl, &valve).q_p;
        let q_full = demand(ps);
        assert!(q_full > 0.0);
        let (p, saturated) = flow_limited_pressure(ps, pl, 2.0 * q_full, demand);
        assert_eq!((p, saturated), (ps, false));
        let q_max = 0.5 * q_full;
        let (p, saturated) = flow_limited_pressure(ps, pl, q_max, demand);
        assert!(saturated && p < ps && p > pl, "{p}");
        assert!(
            (demand(p) - q_max).abs() < 1e-4 * q_max,
            "{} vs {q_max}",
            demand(p)
        );
        let analytic = pl + valve.p0 * (q_max / q_full).powi(2);
        assert!((p - analytic).abs() < 1.0e3, "{p} vs {analytic}");
    }
}
