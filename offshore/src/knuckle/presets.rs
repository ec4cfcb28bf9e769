//! The named `[set]` tables of the knuckle crane (`--preset NAME`).

use engine::sim::Preset;

/// `nominal` (the model's defaults: Table 2 stiffnesses, Table 3 damping,
/// bulk modulus 1e9 Pa), `calibrated` (paper IV §5.3) and `rigid`.
pub fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "nominal",
            description: "the defaults: Table 2 stiffnesses, mid-range Table 3 damping multipliers, bulk modulus 1e9 Pa (seed 000 paper IV before §5.3)",
            values: vec![],
        },
        Preset {
            name: "calibrated",
            description: "paper IV §5.3 (seed 000): all stiffnesses x 0.55, damping multipliers 0.002 / 0.003 / 0.007, bulk modulus 5500 bar",
            values: vec![
                ("structure.stiffness_scale", 0.55),
                ("structure.pedestal_damping", 0.002),
                ("structure.inner_jib_damping", 0.003),
                ("structure.outer_jib_damping", 0.007),
                ("fluid.bulk_modulus", 5.5e8),
            ],
        },
        Preset {
            name: "rigid",
            description: "every member one rigid body, no segments (paper I §4's rigid reference)",
            values: vec![("structure.flexible", 0.0)],
        },
    ]
}
