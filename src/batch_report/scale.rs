//! Display units of the report's axes and tables: values stay SI in the
//! file; a figure shows pressures in bar (moduli of 10^8 Pa and more in
//! MPa, GPa), flows in L/min, simple units with
//! an SI prefix (kJ, kW, mm) and compound units (m³/(s·Pa^0.5)) with a
//! power of ten, so the axis numbers are readable and the label is right
//! (an SI prefix before a compound unit would scale only its first factor).

use scenarios::analysis::results_file::NumericColumn;

/// How a column is shown: shown value = SI value × `factor`, in `unit`.
#[derive(Clone, Debug, PartialEq)]
pub struct Scale {
    /// Multiplier from SI to shown.
    pub factor: f64,
    /// The shown unit (empty: dimensionless).
    pub unit: String,
}

/// Units an SI prefix may precede (one symbol, no product or quotient).
const PREFIXABLE: [&str; 8] = ["J", "W", "N", "m", "s", "Pa", "Hz", "N·m"];

/// SI prefixes by power of ten.
const PREFIXES: [(i32, &str); 6] = [(9, "G"), (6, "M"), (3, "k"), (0, ""), (-3, "m"), (-6, "µ")];

impl Scale {
    /// The scale for values of `unit` whose largest magnitude is `max_abs`.
    pub fn for_values(unit: &str, max_abs: f64) -> Scale {
        let m = if max_abs.is_finite() && max_abs > 0.0 {
            max_abs
        } else {
            1.0
        };
        match unit {
            // Pressures in bar; moduli (bulk modulus ~10^9 Pa) keep MPa/GPa.
            "Pa" if (1e4..1e8).contains(&m) => return Scale::named(1e-5, "bar"),
            "m^3/s" | "m³/s" => return Scale::named(6e4, "L/min"),
            _ => {}
        }
        let exp3 = 3 * (m.log10() / 3.0).floor() as i32;
        if PREFIXABLE.contains(&unit) {
            if let Some((p, name)) = PREFIXES.iter().find(|(p, _)| *p <= exp3.clamp(-6, 9)) {
                return Scale::named(10f64.powi(-p), &format!("{name}{unit}"));
            }
        }
        // Readable as is between 0.01 and 10^5 (a payload of 13 500 kg, a
        // slew inertia of 42 000 kg·m²); else a power of ten.
        if (1e-2..1e5).contains(&m) {
            return Scale::named(1.0, unit);
        }
        let p = m.log10().floor() as i32;
        let shown = if matches!(unit, "" | "1" | "-") {
            format!("×10^{p}")
        } else {
            format!("×10^{p} {unit}")
        };
        Scale::named(10f64.powi(-p), &shown)
    }

    /// The scale of a column of the results file: the one every table,
    /// axis and headline of the report uses for it (from its unit and its
    /// largest magnitude over all rows), so a column reads alike
    /// everywhere.
    pub fn of(column: &NumericColumn) -> Scale {
        Scale::for_values(&column.unit, max_abs(&column.values))
    }

    /// `v` (SI) in this scale's unit.
    pub fn show(&self, v: f64) -> f64 {
        v * self.factor
    }

    fn named(factor: f64, unit: &str) -> Scale {
        Scale {
            factor,
            unit: unit.to_string(),
        }
    }

    /// Whether the shown unit is dimensionless (no unit to print).
    pub fn is_dimensionless(&self) -> bool {
        matches!(self.unit.as_str(), "" | "1" | "-")
    }

    /// `v` (SI) shown with its unit, e.g. `240.3 bar` (four significant
    /// digits, as the tables).
    pub fn text(&self, v: f64) -> String {
        let n = crate::text_table::num(self.show(v));
        if self.is_dimensionless() {
            n
        } else {
            format!("{n} {}", self.unit)
        }
    }

    /// `name [unit]`, or `name` when dimensionless.
    pub fn label(&self, name: &str) -> String {
        if self.is_dimensionless() {
            name.to_string()
        } else {
            format!("{name} [{}]", self.unit)
        }
    }
}

/// The largest finite magnitude of `v` (0 if none).
pub fn max_abs(v: &[f64]) -> f64 {
    v.iter()
        .filter(|x| x.is_finite())
        .fold(0.0, |m: f64, x| m.max(x.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressures_in_bar_flows_in_litres_per_minute() {
        assert_eq!(Scale::for_values("Pa", 2.4e7), Scale::named(1e-5, "bar"));
        let q = Scale::for_values("m^3/s", 1e-3);
        assert_eq!(q.unit, "L/min");
        assert!((1e-3 * q.factor - 60.0).abs() < 1e-12);
    }

    #[test]
    fn simple_units_take_a_prefix() {
        assert_eq!(Scale::for_values("J", 3.2e5), Scale::named(1e-3, "kJ"));
        assert_eq!(Scale::for_values("m", 0.004), Scale::named(1e3, "mm"));
        assert_eq!(Scale::for_values("W", 12.0), Scale::named(1.0, "W"));
        assert_eq!(Scale::for_values("Pa", 50.0), Scale::named(1.0, "Pa"));
        assert_eq!(Scale::for_values("Pa", 1.8e9), Scale::named(1e-9, "GPa"));
    }

    /// The case of issue 12 item 5: a valve coefficient of ~5e-4
    /// m³/(s·Pa^0.5) is shown as ~5 ×10^-4 of that unit, never with a
    /// prefix or a pressure conversion applied to part of it.
    #[test]
    fn compound_units_take_a_power_of_ten() {
        let s = Scale::for_values("m^3/(s*Pa^0.5)", 5e-4);
        assert_eq!(s.unit, "×10^-4 m^3/(s*Pa^0.5)");
        assert!((5e-4 * s.factor - 5.0).abs() < 1e-12);
        assert_eq!(Scale::for_values("kg", 3000.0), Scale::named(1.0, "kg"));
        assert_eq!(Scale::for_values("kg", 13530.0), Scale::named(1.0, "kg"));
        assert_eq!(Scale::for_values("kg", 2e5).unit, "×10^5 kg");
        assert_eq!(Scale::for_values("", 2e-5).unit, "×10^-5");
    }
}
