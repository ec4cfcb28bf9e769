//! Scenarios embedded in the binary, so `cranesim run` works with no file.

/// (name, TOML text) of every built-in scenario; the first is the default.
pub const BUILTIN: &[(&str, &str)] = &[
    ("boom-robustness", include_str!("../builtin/boom-robustness.toml")),
    ("boom-load-range", include_str!("../builtin/boom-load-range.toml")),
    (
        "harvester-table9",
        include_str!("../builtin/harvester-table9.toml"),
    ),
    (
        "harvester-compare",
        include_str!("../builtin/harvester-compare.toml"),
    ),
    (
        "knuckle-robustness",
        include_str!("../builtin/knuckle-robustness.toml"),
    ),
    (
        "knuckle-frequency-map",
        include_str!("../builtin/knuckle-frequency-map.toml"),
    ),
    (
        "knuckle-ramp-bandwidth",
        include_str!("../builtin/knuckle-ramp-bandwidth.toml"),
    ),
    (
        "knuckle-sea-states",
        include_str!("../builtin/knuckle-sea-states.toml"),
    ),
    ("ahc-sea-states", include_str!("../builtin/ahc-sea-states.toml")),
    (
        "offshore-sea-states",
        include_str!("../builtin/offshore-sea-states.toml"),
    ),
    (
        "offshore-sea-states-knuckle",
        include_str!("../builtin/offshore-sea-states-knuckle.toml"),
    ),
    (
        "offshore-landing",
        include_str!("../builtin/offshore-landing.toml"),
    ),
];

/// (name, TOML text) of every built-in optimisation file (`cranesim
/// optimize NAME`): paper III §5.2's two concepts.
pub const BUILTIN_OPTIMIZATIONS: &[(&str, &str)] = &[
    ("paper3-dcv", include_str!("../builtin/paper3-dcv.toml")),
    ("paper3-cbv-dcv", include_str!("../builtin/paper3-cbv-dcv.toml")),
];

/// The text of built-in optimisation file `name`.
pub fn builtin_optimization(name: &str) -> Option<&'static str> {
    BUILTIN_OPTIMIZATIONS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// The text of built-in scenario `name`.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The default scenario's name.
pub fn default_name() -> &'static str {
    BUILTIN[0].0
}
