//! The diagnosis cause library of the boom (issue 4): each candidate effect
//! as the boom parameters it frees, their no-effect values and bounds, and
//! the residual signature it explains. Sensor offsets are not a cause here:
//! the diagnosis estimates them with every fit (nuisance parameters) and
//! reports them as a finding of their own.

use engine::identify::cause::{Cause, CauseParam};

fn lin(path: &'static str, no_effect: f64, lo: f64, hi: f64) -> CauseParam {
    CauseParam {
        path,
        no_effect,
        lo,
        hi,
        log: false,
        start: no_effect,
    }
}

fn log(path: &'static str, no_effect: f64, lo: f64, hi: f64, start: f64) -> CauseParam {
    CauseParam {
        path,
        no_effect,
        lo,
        hi,
        log: true,
        start,
    }
}

/// Every cause, nominal values as in `BoomParams::default()`.
pub fn boom_causes() -> Vec<Cause> {
    vec![
        Cause {
            name: "flexibility",
            description: "the boom bends between rod eye and load (finite segments, paper IV §3.2); the model is too stiff",
            signature: "an extra low-frequency mode in p2/p3 whose frequency hardly changes with stroke",
            params: vec![log("geometry.bending_compliance", 0.0, 1e-9, 1e-5, 1e-9)],
        },
        Cause {
            name: "bulk_modulus",
            description: "effective bulk modulus of the oil differs (air, paper IV identified 5.5e8 Pa)",
            signature: "oil-column frequency off by the same factor at every stroke, scaling with 1/sqrt(volume)",
            params: vec![log("fluid.bulk_modulus", 1.0e9, 1.0e8, 2.0e9, 1.0e9)],
        },
        Cause {
            name: "hose_compliance",
            description: "hose walls expand with pressure (lines p1 and p3 only)",
            signature: "softer rod-side and line dynamics, piston chamber unaffected",
            params: vec![log("hoses.compliance", 0.0, 1e-14, 1e-10, 1e-14)],
        },
        Cause {
            name: "friction_static",
            description: "static cylinder friction F_s differs (paper III eq. 9)",
            signature: "p2 offset that flips sign with direction, constant magnitude",
            params: vec![lin("cylinder.friction.fs", 580.0, 0.0, 3.0e4)],
        },
        Cause {
            name: "friction_pressure",
            description: "pressure-dependent cylinder friction C_p differs (paper III eq. 9)",
            signature: "p2 offset that flips sign with direction, growing with the load pressure",
            params: vec![lin("cylinder.friction.cp", 0.02, 0.0, 0.1)],
        },
        Cause {
            name: "friction_stribeck",
            description: "a breakaway (Stribeck) friction hump at low speed (seed 002 eq. 2.8) on top of paper III eq. 9",
            signature: "p2 offset at the start and end of every move, where the speed is low, not at full speed",
            params: vec![lin("cylinder.friction.stribeck_excess", 0.0, 0.0, 3.0e4)],
        },
        Cause {
            name: "cbv_pilot_ratio",
            description: "counterbalance valve pilot area ratio psi differs (paper III eq. 13)",
            signature: "p3 level while lowering scales with 1/psi, lowering oscillation changes",
            params: vec![lin("cbv.psi", 3.0, 1.0, 10.0)],
        },
        Cause {
            name: "cbv_cracking",
            description: "counterbalance valve cracking pressure differs (paper III eq. 13)",
            signature: "p3 level while lowering shifted by dp_cr/psi",
            params: vec![lin("cbv.p_crack", 235.0e5, 1.5e7, 3.0e7)],
        },
        Cause {
            name: "valve_bandwidth",
            description: "DCV bandwidth differs (paper II: 30 rad/s, zeta 0.8)",
            signature: "flow, hence stroke and pressures, lag the command at every move start",
            params: vec![log("dcv.spool.natural_frequency", 30.0, 3.0, 300.0, 30.0)],
        },
        Cause {
            name: "valve_deadband",
            description: "dead band of the valve actuation beyond the spool overlap",
            signature: "slow motions start late and run slow; full-speed motions unaffected",
            params: vec![lin("dcv.command_deadband", 0.0, 0.0, 0.4)],
        },
        Cause {
            name: "payload_mass",
            description: "the load is heavier or lighter than the assumed 5000 kg (boom and load, paper III §2)",
            signature: "p2 level off at rest and in every motion in proportion, oil-column frequency shifted",
            params: vec![log("geometry.mass", 5000.0, 1000.0, 2.0e4, 5000.0)],
        },
        Cause {
            name: "payload_cog",
            description: "the centre of gravity lies nearer or farther than the assumed 4 m from the pivot",
            signature: "p2 level off in proportion; the frequency shifts more than for a mass change of the same static effect",
            params: vec![lin("geometry.cog_distance", 4.0, 2.0, 8.0)],
        },
        Cause {
            name: "internal_leakage",
            description: "the piston seal leaks between the chambers",
            signature: "the boom creeps down while holding; p3 rises with p2 at rest",
            params: vec![log("cylinder.leakage", 0.0, 1e-14, 1e-10, 1e-14)],
        },
        Cause {
            name: "sensor_lag",
            description: "the sensors filter (common first-order lag)",
            signature: "measured signals lag the simulated ones equally, oscillations attenuated",
            params: vec![log("sensors.lag", 0.0, 1e-3, 1.0, 1e-3)],
        },
    ]
}
