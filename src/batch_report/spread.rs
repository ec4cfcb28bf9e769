//! Whether a metric has anything to plot over the ok cycles: no finite
//! value, one value only (a constant such as a gain fixed by the design),
//! or a spread.

use super::Context;
use scenarios::analysis::results_file::NumericColumn;

/// Relative width below which values count as one constant: 10^-9 of
/// their magnitude, far above the ~10^-15 jitter of a value computed
/// alike every cycle (e.g. a feed-forward gain from fixed geometry) and far
/// below any physical spread.
const CONSTANT_WIDTH: f64 = 1e-9;

/// The values of a metric over the ok cycles of every group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spread {
    /// No ok cycle has a finite value (not applicable, or none finished).
    Empty,
    /// Every ok value is this one (SI).
    Constant(f64),
    /// The values differ.
    Varies,
}

/// The spread of `values` (their finite entries).
pub fn of_values(values: impl IntoIterator<Item = f64>) -> Spread {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        Spread::Empty
    } else if hi - lo <= CONSTANT_WIDTH * lo.abs().max(hi.abs()) {
        Spread::Constant(lo)
    } else {
        Spread::Varies
    }
}

/// The spread of metric `m` over the ok rows of every group of `cx`.
pub fn of_metric(cx: &Context, m: &NumericColumn) -> Spread {
    of_values(
        (0..cx.split.groups.len()).flat_map(|g| cx.ok_rows(g, &m.values).into_iter().map(|i| m.values[i])),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_and_rounding_jitter_are_constant_a_tiny_spread_is_not() {
        assert_eq!(of_values([0.0, 0.0, f64::NAN]), Spread::Constant(0.0));
        assert_eq!(of_values([7.334, 7.334 + 5e-15]), Spread::Constant(7.334));
        assert_eq!(of_values([f64::NAN]), Spread::Empty);
        assert_eq!(of_values([]), Spread::Empty);
        // kinetic_energy_change of a boom cycle: 1e-16 .. 4e-4 J varies.
        assert_eq!(of_values([1e-16, 4e-4]), Spread::Varies);
    }
}
