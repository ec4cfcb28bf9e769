//! The diagnosis cause library of the knuckle crane (issue 9, item 11): the
//! uncertain parameters paper IV calibrates in its three steps (§5: friction
//! and masses, CBV parameters, stiffness, damping and bulk modulus), each
//! with its no-effect value (the model's default), fit bounds and the
//! residual signature it explains.

use engine::identify::cause::{Cause, CauseParam, Tolerance};
use Tolerance::{Absolute, Relative};

/// A cause parameter; `tolerance` its engineering tolerance (issue 11), each
/// an assumption stated where it is used.
fn param(
    path: &'static str,
    no_effect: f64,
    lo: f64,
    hi: f64,
    log: bool,
    tolerance: Tolerance,
) -> CauseParam {
    CauseParam {
        path,
        no_effect,
        lo,
        hi,
        log,
        start: no_effect,
        tolerance,
    }
}

/// Every cause, no-effect values as in `KnuckleParams::default()`.
pub fn knuckle_causes() -> Vec<Cause> {
    vec![
        Cause {
            name: "structural_stiffness",
            description: "every segment and connection stiffness scaled (paper IV §5.3 found 0.55 of the Table 2 estimate)",
            signature: "the crane's pressure ringing off in frequency by the same factor at every pose, the static pressures unchanged",
            params: vec![param("structure.stiffness_scale", 1.0, 0.2, 3.0, true, Relative(0.1)) /* assumption: ±10 %, a beam model's usual accuracy */],
        },
        Cause {
            name: "bulk_modulus",
            description: "effective bulk modulus of the oil with hoses differs (paper IV §5.3: 5500 bar)",
            signature: "ringing frequency off, more so where the oil columns are long (the hydraulic share of the mode grows with the chamber volume)",
            params: vec![param("fluid.bulk_modulus", 1.0e9, 1.0e8, 2.0e9, true, Relative(0.05)) /* assumption: ±5 % */],
        },
        Cause {
            name: "structural_damping",
            description: "the outer jib's stiffness-proportional damping multiplier differs (paper IV Table 3, §5.3: 0.007)",
            signature: "ringing decays at another rate, frequency and static pressures unchanged",
            params: vec![param("structure.outer_jib_damping", 3.0e-3, 1.0e-4, 0.05, true, Relative(0.3)) /* assumption: ±30 %, damping is poorly known */],
        },
        Cause {
            name: "cbv_cracking",
            description: "the outer CBVs' corrected cracking line differs (paper IV eq. 29, Table 8: C1)",
            signature: "the counter pressure on the outlet side while the load is lowered off, the pilot line pressure with it",
            params: vec![param("outer.cbv.c1", 1.6267, 0.3, 6.0, false, Relative(0.05)) /* assumption: ±5 %, a spring setting */],
        },
        Cause {
            name: "cbv_flow_gain",
            description: "the outer CBVs' flow gain differs (paper IV eq. 21, Table 8: A0)",
            signature: "the pilot pressure needed for a given flow off, most at low pilot ratio",
            params: vec![param("outer.cbv.a0", 27.84e-3 / 60.0, 1.0e-5, 1.0e-2, true, Relative(0.1)) /* assumption: ±10 % */],
        },
        Cause {
            name: "friction_static",
            description: "the outer cylinder's static friction differs (paper IV eq. 26, Table 7: 6.4 kN)",
            signature: "a pressure-force offset that flips sign with the direction of motion",
            params: vec![param("outer.cylinder.friction.fs", 6.4e3, 0.0, 5.0e4, false, Relative(0.5)) /* assumption: ±50 % */],
        },
        Cause {
            name: "friction_pressure",
            description: "the outer cylinder's pressure-dependent friction differs (paper IV eq. 26, Table 7: 0.029)",
            signature: "an offset proportional to the load pressure, flipping with direction",
            params: vec![param("outer.cylinder.friction.cp", 0.029, 0.0, 0.1, false, Relative(0.5)) /* assumption: ±50 % */],
        },
        Cause {
            name: "payload_mass",
            description: "a mass in the yoke the model does not know",
            signature: "every holding pressure higher in proportion to its lever to the yoke, at rest and in motion",
            params: vec![param("bodies.payload_mass", 0.0, 0.0, 5.0e3, false, Absolute(20.0)) /* assumption: 20 kg of tools or debris is no finding */],
        },
    ]
}
