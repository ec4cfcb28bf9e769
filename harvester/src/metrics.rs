//! Metrics of a harvester cycle (issue 8 item 8), SI units, and the energy
//! ledger that closes them: supply (pump, plus the work an outside agent
//! does through the C2's chain in the thesis's simplification, plus the
//! flow work `p_vap dV` (<= 0) of the volume the cavitation floor adds)
//! equals dissipation (valves, relief and shock valves, make-up checks,
//! end stops, friction, chain damper), plus the change of stored energy
//! (potential, kinetic, oil compression, chain), plus the residual.

use crate::rig::ValveNames;
use crate::simulate::RawCycle;
use engine::metrics::EnergyLedger;
use engine::sim::Metric;

/// What a crane adds to the common metrics: its cylinder and valve names.
pub struct MetricNames {
    /// Work metric of every cylinder, in rig order.
    pub work: &'static [&'static str],
    /// The valves' names, in rig order.
    pub valves: &'static [ValveNames],
}

fn metric(name: &'static str, unit: &'static str, doc: &'static str) -> Metric {
    Metric {
        name,
        value: f64::NAN,
        unit,
        doc,
    }
}

/// What the work metric `name` is: the hydraulic work F_h dx integrated
/// on that cylinder (`cranesim metrics c2`; issue 36 item 6, one meaning
/// per metric).
fn work_doc(name: &str) -> &'static str {
    match name {
        "work_lift" => "hydraulic work on the lift cylinder, integral of F_h dx",
        "work_tilt" => "hydraulic work on the tilt cylinder, integral of F_h dx",
        "work_luff" => "hydraulic work on the luff cylinder, integral of F_h dx",
        "work_pump" => "hydraulic work on the C22's pump cylinder (strokes with the luffing cylinder and pumps oil into the lift cylinder, seed 002 §2.2.2), integral of F_h dx",
        "work_extension" => "hydraulic work on the extension cylinder, integral of F_h dx",
        _ => "hydraulic work on a cylinder, integral of F_h dx",
    }
}

/// What the throttling metric `name` is: the loss of that section's
/// valve (compensator, metering and return edges).
fn throttling_doc(name: &str) -> &'static str {
    match name {
        "throttling_lift" => {
            "throttling loss of the lift section's valve (compensator, metering and return edges)"
        }
        "throttling_tilt" => {
            "throttling loss of the tilt section's valve (compensator, metering and return edges)"
        }
        "throttling_luff" => {
            "throttling loss of the luff section's valve (compensator, metering and return edges)"
        }
        "throttling_extension" => {
            "throttling loss of the extension section's valve (compensator, metering and return edges)"
        }
        _ => "throttling loss of a section's valve (compensator, metering and return edges)",
    }
}

/// The metrics a cycle reports, in order (values NaN).
pub fn declarations(names: &MetricNames) -> Vec<Metric> {
    let mut m = vec![
        metric(
            "pump_energy",
            "J",
            "hydraulic energy delivered by the pump, integral of p_pump Q_pump",
        ),
        metric(
            "pump_mean_power",
            "W",
            "pump_energy over the cycle duration (seed 002 Table 11's average power)",
        ),
        metric(
            "shaft_energy",
            "J",
            "mechanical energy into the pump shaft (total efficiency of Appendix B)",
        ),
    ];
    for w in names.work {
        m.push(metric(w, "J", work_doc(w)));
    }
    for v in names.valves {
        m.push(metric(v.throttling, "J", throttling_doc(v.throttling)));
    }
    m.extend([
        metric("throttling_relief", "J", "loss in the pump-line relief valve"),
        metric("friction_loss", "J", "cylinder friction loss"),
        metric("potential_energy_change", "J", "change of gravitational potential energy (crane + payload)"),
        metric("kinetic_energy_change", "J", "change of kinetic energy"),
        metric("compression_energy", "J", "energy stored in the oil's compression over the cycle"),
        metric("chain_external_work", "J", "C2: work supplied from outside through the chain (thesis simplification; ~0 on the physical path; null for the C22, which has no chain)"),
        metric("chain_tension_max", "N", "C2: largest chain tension (null for the C22, which has no chain)"),
        metric("energy_per_tonne_metre", "J/(t*m)", "pump_energy per tonne of moved mass (crane's moving bodies + payload) and metre of tip path"),
        metric("energy_balance_error", "-", "|supply - losses - stored| / supply"),
        metric("tip_error_rms", "m", "rms distance of the tip from its reference over the cycle"),
        metric("tip_error_max", "m", "largest distance of the tip from its reference"),
        metric("max_pressure", "Pa", "highest node pressure"),
        metric("pump_peak_flow", "m^3/s", "highest pump delivery"),
        metric("makeup_volume", "m^3", "oil the port lines' anti-cavitation make-up checks drew from tank (overrunning loads): oil the pump did not deliver"),
        metric("relief_energy", "J", "energy dumped over the pump-line relief and the port shock valves (a loss in the ledger)"),
        metric("relief_time", "s", "time any port shock valve passed flow"),
        metric("cavitation_time", "s", "time the chambers sat at the vapour pressure (the make-up checks could not keep up), summed over chambers"),
        metric("end_stop_loss", "J", "kinetic energy the end stops (rapier's inelastic joint limits) took in hits, f dt (v_before + v_after) / 2 summed over contact steps"),
        metric("pump_saturation_time", "s", "time the pump ran at full displacement, its demand at its capacity (the pump line's pressure then falls below the regulator's band)"),
        metric("slew_inertia", "kg*m^2", "moment of inertia about the slew axis at the final pose (crane, head and payload)"),
        metric("slewing_energy", "J", "J w^2 / 2 at cycle.slew_speed and the final pose (seed 002 §2.5)"),
    ]);
    m
}

/// Everything the metrics need besides the raw cycle.
pub struct CycleContext {
    /// Tip path length [m].
    pub path_length: f64,
    /// Moving mass [kg] (bodies + payload).
    pub moving_mass: f64,
    /// Slewing inertia at the final pose [kg m^2].
    pub slew_inertia: f64,
    /// Slew speed [rad/s].
    pub slew_speed: f64,
}

/// The energy ledger of a cycle.
pub fn ledger(raw: &RawCycle) -> EnergyLedger {
    let l = &raw.ledger;
    let chain_external = l.chain_on_bodies + raw.chain_elastic_change + l.chain_damping;
    let mut dissipated: Vec<(&'static str, f64)> = vec![
        ("relief", l.relief),
        ("shock_valves", l.shock),
        ("makeup_valves", l.makeup_loss),
        ("end_stops", l.end_stop_loss),
        ("friction", l.friction),
        ("chain_damping", l.chain_damping),
    ];
    dissipated.push(("valves", l.throttling.iter().sum()));
    EnergyLedger {
        supply: l.pump + chain_external + l.vapour_fill,
        dissipated,
        stored: vec![
            ("potential", raw.potential_change),
            ("kinetic", raw.kinetic_change),
            ("compression", l.compression),
            ("chain", raw.chain_elastic_change),
        ],
    }
}

/// The metrics of a cycle, in the order of [`declarations`].
pub fn collect(raw: &RawCycle, names: &MetricNames, ctx: &CycleContext) -> Vec<Metric> {
    let l = &raw.ledger;
    let book = ledger(raw);
    let chain_external = book.supply - l.pump - l.vapour_fill;
    let mut values = vec![l.pump, l.pump / raw.duration, l.shaft];
    values.extend(l.work.iter().take(names.work.len()));
    values.extend(l.throttling.iter().take(names.valves.len()));
    values.extend([
        l.relief,
        l.friction,
        raw.potential_change,
        raw.kinetic_change,
        l.compression,
        // A crane without a chain has no chain metrics (null, `why_undefined`).
        if raw.has_chain { chain_external } else { f64::NAN },
        if raw.has_chain {
            l.chain_tension_max
        } else {
            f64::NAN
        },
        l.pump / (ctx.moving_mass / 1000.0 * ctx.path_length.max(1e-9)),
        book.relative_residual(),
        (l.tip_error_sq / raw.duration).sqrt(),
        l.tip_error_max,
        l.p_max,
        l.q_max,
        l.makeup_volume,
        l.relief + l.shock,
        l.relief_time,
        raw.cavitation_time,
        l.end_stop_loss,
        l.pump_saturation_time,
        ctx.slew_inertia,
        0.5 * ctx.slew_inertia * ctx.slew_speed * ctx.slew_speed,
    ]);
    declarations(names)
        .into_iter()
        .zip(values)
        .map(|(m, value)| Metric { value, ..m })
        .collect()
}

/// Why a cycle's metric `name` has no value.
pub fn why_undefined(name: &str) -> &'static str {
    match name {
        "chain_external_work" | "chain_tension_max" => {
            "no chain: the C22's extension cylinder drives its boom directly (seed 002 Table 5)"
        }
        _ => "not computable for this cycle",
    }
}
