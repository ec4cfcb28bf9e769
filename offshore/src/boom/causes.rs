//! The diagnosis cause library of the boom (issue 4): each candidate effect
//! as the boom parameters it frees, their no-effect values and bounds, and
//! the residual signature it explains. Sensor offsets are not a cause here:
//! the diagnosis estimates them with every fit (nuisance parameters) and
//! reports them as a finding of their own.

use engine::identify::cause::{Cause, CauseParam, Tolerance};

// Engineering tolerances (issue 11): a fitted change inside them is no
// finding. Each is an assumption, stated where it is used; the user
// adjusts them with `cranesim diagnose --tolerance path=value`.

fn lin(path: &'static str, no_effect: f64, lo: f64, hi: f64, tolerance: Tolerance) -> CauseParam {
    CauseParam {
        path,
        no_effect,
        lo,
        hi,
        log: false,
        start: no_effect,
        tolerance,
    }
}

fn log(path: &'static str, no_effect: f64, lo: f64, hi: f64, start: f64, tolerance: Tolerance) -> CauseParam {
    CauseParam {
        path,
        no_effect,
        lo,
        hi,
        log: true,
        start,
        tolerance,
    }
}

use Tolerance::{Absolute, Relative};

/// Every cause, nominal values as in `BoomParams::default()`.
pub fn boom_causes() -> Vec<Cause> {
    vec![
        Cause {
            name: "flexibility",
            description: "the boom bends between rod eye and load (finite segments, paper IV §3.2); the model is too stiff",
            signature: "an extra low-frequency mode in p2/p3 whose frequency hardly changes with stroke",
            // Assumption: a fifth of a steel crane boom's 1/(E I) ~ 5e-8 1/(N m^2) counts as rigid.
            params: vec![log("geometry.bending_compliance", 0.0, 1e-9, 1e-5, 1e-9, Absolute(1e-8))],
        },
        Cause {
            name: "bulk_modulus",
            description: "effective bulk modulus of the oil differs (air, paper IV identified 5.5e8 Pa)",
            signature: "oil-column frequency off by the same factor at every stroke, scaling with 1/sqrt(volume)",
            // Assumption: ±5 % (issue 11's example; oil data sheets scatter by about that with temperature).
            params: vec![log("fluid.bulk_modulus", 1.0e9, 1.0e8, 2.0e9, 1.0e9, Relative(0.05))],
        },
        Cause {
            name: "hose_compliance",
            description: "hose walls expand with pressure (lines p1 and p3 only)",
            signature: "softer rod-side and line dynamics, piston chamber unaffected",
            // Assumption: 10 % of a 1 l line's oil capacitance V/beta = 1e-12 m^3/Pa.
            params: vec![log("hoses.compliance", 0.0, 1e-14, 1e-10, 1e-14, Absolute(1e-13))],
        },
        Cause {
            name: "friction_static",
            description: "static cylinder friction F_s differs (paper III eq. 9)",
            signature: "p2 offset that flips sign with direction, constant magnitude",
            // Assumption: ±50 %; seal friction varies that much with temperature and wear.
            params: vec![lin("cylinder.friction.fs", 580.0, 0.0, 3.0e4, Relative(0.5))],
        },
        Cause {
            name: "friction_pressure",
            description: "pressure-dependent cylinder friction C_p differs (paper III eq. 9)",
            signature: "p2 offset that flips sign with direction, growing with the load pressure",
            // Assumption: ±50 %, as for F_s.
            params: vec![lin("cylinder.friction.cp", 0.02, 0.0, 0.1, Relative(0.5))],
        },
        Cause {
            name: "friction_stribeck",
            description: "a breakaway (Stribeck) friction hump at low speed (seed 002 eq. 2.8) on top of paper III eq. 9",
            signature: "p2 offset at the start and end of every move, where the speed is low, not at full speed",
            // Assumption: a hump below F_s's own tolerance (290 N) is no finding; 500 N.
            params: vec![lin("cylinder.friction.stribeck_excess", 0.0, 0.0, 3.0e4, Absolute(500.0))],
        },
        Cause {
            name: "cbv_pilot_ratio",
            description: "counterbalance valve pilot area ratio psi differs (paper III eq. 13)",
            signature: "p3 level while lowering scales with 1/psi, lowering oscillation changes",
            // Assumption: ±5 %, the machining tolerance of the pilot and seat areas.
            params: vec![lin("cbv.psi", 3.0, 1.0, 10.0, Relative(0.05))],
        },
        Cause {
            name: "cbv_cracking",
            description: "counterbalance valve cracking pressure differs (paper III eq. 13)",
            signature: "p3 level while lowering shifted by dp_cr/psi",
            // Assumption: ±5 %, a spring setting's tolerance.
            params: vec![lin("cbv.p_crack", 235.0e5, 1.5e7, 3.0e7, Relative(0.05))],
        },
        Cause {
            name: "valve_bandwidth",
            description: "DCV bandwidth differs (paper II: 30 rad/s, zeta 0.8)",
            signature: "flow, hence stroke and pressures, lag the command at every move start",
            // Assumption: ±20 %, the spread of a valve's bandwidth with supply pressure and amplitude.
            params: vec![log("dcv.spool.natural_frequency", 30.0, 3.0, 300.0, 30.0, Relative(0.2))],
        },
        Cause {
            name: "valve_deadband",
            description: "dead band of the valve actuation beyond the spool overlap",
            signature: "slow motions start late and run slow; full-speed motions unaffected",
            // Assumption: 1 % of the command, the residue of a dead-band compensation.
            params: vec![lin("dcv.command_deadband", 0.0, 0.0, 0.4, Absolute(0.01))],
        },
        Cause {
            name: "payload_mass",
            description: "the load is heavier or lighter than the assumed 5000 kg (boom and load, paper III §2)",
            signature: "p2 level off at rest and in every motion in proportion, oil-column frequency shifted",
            // ±1 % (issue 11's example: a weighed load).
            params: vec![log("geometry.mass", 5000.0, 1000.0, 2.0e4, 5000.0, Relative(0.01))],
        },
        Cause {
            name: "payload_cog",
            description: "the centre of gravity lies nearer or farther than the assumed 4 m from the pivot",
            signature: "p2 level off in proportion; the frequency shifts more than for a mass change of the same static effect",
            // Assumption: 5 cm, how well a load's centre of gravity is known on a rig.
            params: vec![lin("geometry.cog_distance", 4.0, 2.0, 8.0, Absolute(0.05))],
        },
        Cause {
            name: "internal_leakage",
            description: "the piston seal leaks between the chambers",
            signature: "the boom creeps down while holding; p3 rises with p2 at rest",
            // Assumption: 2e-13 m^3/(s Pa), 0.12 L/min at 100 bar, a worn but serviceable seal.
            params: vec![log("cylinder.leakage", 0.0, 1e-14, 1e-10, 1e-14, Absolute(2e-13))],
        },
        Cause {
            name: "sensor_lag",
            description: "the sensors filter (common first-order lag)",
            signature: "measured signals lag the simulated ones equally, oscillations attenuated",
            // Assumption: 5 ms, a transducer of about 30 Hz bandwidth.
            params: vec![log("sensors.lag", 0.0, 1e-3, 1.0, 1e-3, Absolute(5e-3))],
        },
    ]
}
