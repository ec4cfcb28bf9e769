//! Unit conversion of measured columns to the SI units of the model channels.
//!
//! Every supported unit belongs to one quantity whose SI unit is the
//! conversion target: `si = value * factor + offset`.

/// One supported unit: its name, the SI unit of its quantity, the quantity's
/// name (for messages) and the affine map to SI.
struct UnitDef {
    name: &'static str,
    si: &'static str,
    quantity: &'static str,
    factor: f64,
    offset: f64,
}

const fn u(name: &'static str, si: &'static str, quantity: &'static str, factor: f64) -> UnitDef {
    UnitDef {
        name,
        si,
        quantity,
        factor,
        offset: 0.0,
    }
}

const UNITS: &[UnitDef] = &[
    u("Pa", "Pa", "pressure", 1.0),
    u("kPa", "Pa", "pressure", 1.0e3),
    u("bar", "Pa", "pressure", 1.0e5),
    u("mbar", "Pa", "pressure", 1.0e2),
    u("MPa", "Pa", "pressure", 1.0e6),
    u("psi", "Pa", "pressure", 6_894.757_293_168_361),
    u("m", "m", "length", 1.0),
    u("mm", "m", "length", 1.0e-3),
    u("cm", "m", "length", 1.0e-2),
    u("s", "s", "time", 1.0),
    u("ms", "s", "time", 1.0e-3),
    u("-", "-", "dimensionless", 1.0),
    u("%", "-", "dimensionless", 1.0e-2),
    u("rad", "rad", "angle", 1.0),
    u("deg", "rad", "angle", std::f64::consts::PI / 180.0),
    u("m/s", "m/s", "velocity", 1.0),
    u("mm/s", "m/s", "velocity", 1.0e-3),
    u("rad/s", "rad/s", "angular velocity", 1.0),
    u("deg/s", "rad/s", "angular velocity", std::f64::consts::PI / 180.0),
    u("N", "N", "force", 1.0),
    u("kN", "N", "force", 1.0e3),
    u("m^3/s", "m^3/s", "volume flow", 1.0),
    u("L/min", "m^3/s", "volume flow", 1.0e-3 / 60.0),
    u("l/min", "m^3/s", "volume flow", 1.0e-3 / 60.0),
    u("K", "K", "temperature", 1.0),
    u("kg", "kg", "mass", 1.0),
    u("g", "kg", "mass", 1.0e-3),
    u("t", "kg", "mass", 1.0e3),
    UnitDef {
        name: "degC",
        si: "K",
        quantity: "temperature",
        factor: 1.0,
        offset: 273.15,
    },
];

/// The affine map of one unit to SI: `si = value * factor + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conversion {
    pub factor: f64,
    pub offset: f64,
}

impl Conversion {
    /// The identity map.
    pub const IDENTITY: Conversion = Conversion {
        factor: 1.0,
        offset: 0.0,
    };

    /// `value` in SI.
    pub fn apply(&self, value: f64) -> f64 {
        value * self.factor + self.offset
    }

    /// Converts a whole column in place.
    pub fn apply_all(&self, values: &mut [f64]) {
        if *self != Self::IDENTITY {
            values.iter_mut().for_each(|v| *v = self.apply(*v));
        }
    }
}

fn find(unit: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|d| d.name == unit)
}

/// The units of the quantity whose SI unit is `si`, e.g. `m, mm, cm` for `m`.
pub fn units_for(si: &str) -> Vec<&'static str> {
    UNITS.iter().filter(|d| d.si == si).map(|d| d.name).collect()
}

/// The supported units grouped by quantity, for messages:
/// `Pa, kPa, bar, ... (pressure); m, mm, cm (length); ...`.
pub fn supported_units() -> String {
    let mut groups: Vec<(&str, Vec<&str>)> = Vec::new();
    for d in UNITS {
        match groups.iter_mut().find(|(q, _)| *q == d.quantity) {
            Some((_, v)) => v.push(d.name),
            None => groups.push((d.quantity, vec![d.name])),
        }
    }
    groups
        .iter()
        .map(|(q, v)| format!("{} ({q})", v.join(", ")))
        .collect::<Vec<_>>()
        .join("; ")
}

/// Whether `unit` is one this module knows (of any quantity).
pub fn is_known_unit(unit: &str) -> bool {
    find(unit).is_some()
}

/// The error for a unit name that is not known at all, with a hint for a
/// case slip (`BAR` -> `bar`, but never `mPa` silently as `MPa`).
pub fn unknown_unit_message(unit: &str) -> String {
    let hint = UNITS
        .iter()
        .find(|d| d.name.eq_ignore_ascii_case(unit.trim()))
        .map(|d| format!(" (did you mean `{}`? units are case-sensitive)", d.name))
        .unwrap_or_default();
    format!(
        "unit `{unit}` is not supported{hint}; supported units: {}",
        supported_units()
    )
}

/// The factor/offset that converts values in `unit` to `si_unit`.
///
/// `unit == si_unit` is always accepted (also for SI units outside the
/// table, e.g. `N*m`).
pub fn conversion(unit: &str, si_unit: &str) -> Result<Conversion, String> {
    if unit == si_unit {
        return Ok(Conversion::IDENTITY);
    }
    let Some(d) = find(unit) else {
        return Err(unknown_unit_message(unit));
    };
    if d.si == si_unit {
        return Ok(Conversion {
            factor: d.factor,
            offset: d.offset,
        });
    }
    let target = match find(si_unit) {
        Some(t) => format!("`{si_unit}` ({})", t.quantity),
        None => format!("`{si_unit}`"),
    };
    let allowed = units_for(si_unit);
    let allowed = if allowed.is_empty() {
        format!("only `{si_unit}` is accepted")
    } else {
        format!("use one of {}", allowed.join(", "))
    };
    Err(format!(
        "unit mismatch: `{unit}` is a {} unit, the channel is in {target}; {allowed}",
        d.quantity
    ))
}

/// `value` given in `unit` converted to `si_unit`, e.g. `to_si(2.0, "bar", "Pa") == 2e5`.
pub fn to_si(value: f64, unit: &str, si_unit: &str) -> Result<f64, String> {
    conversion(unit, si_unit).map(|c| c.apply(value))
}
