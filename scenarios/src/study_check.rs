//! The checks every study file shares (issue 38): a scenario (`run`,
//! `sensitivity`) and an optimisation file (`optimize`) are refused for the
//! same faults with the same one-line message, whichever command reads them:
//!
//! * a fixed value (`[set]`, a load case's `set`): ``[SECTION] `path`:
//!   unknown parameter of model `M` (did you mean ...)`` or ``[SECTION]
//!   `path` = v is outside its allowed range [lo, hi] unit``;
//! * a path both fixed and varied: ``[SECTION] `path` is both fixed and
//!   varied (HOW); keep one``;
//! * a number that must be finite (weights, bounds, penalties):
//!   ``FIELD = NaN: WHAT``;
//! * a lower bound above its upper bound: ``FIELD: LO = a > HI = b, ...``;
//! * a name given twice in one list: ``FIELD `x` is given twice; ...``.

use engine::params::ParamEntry;
use engine::sim::Model;

/// Checks a fixed value of `section` (e.g. `set`, `load_case."min".set`):
/// `path` a parameter of every model of `models` (their declarations
/// `params`, in the same order), `value` finite and inside the range every
/// model allows. Returns the merged declaration.
pub fn fixed_value(
    models: &[&dyn Model],
    params: &[Vec<ParamEntry>],
    section: &str,
    path: &str,
    value: f64,
) -> Result<ParamEntry, String> {
    let e = crate::scenario::declaration(models, params, section, path)?;
    if !value.is_finite() || value < e.info.min || value > e.info.max {
        return Err(format!(
            "[{section}] `{path}` = {value} is outside its allowed range [{}, {}] {}{}",
            e.info.min,
            e.info.max,
            e.info.unit,
            if models.len() > 1 {
                " (allowed by every model)"
            } else {
                ""
            }
        ));
    }
    Ok(e)
}

/// Refuses a fixed `path` of `section` that is also varied (`varied`
/// names how, e.g. `in [vary]`, `a [[variable]]`): the fixed value would
/// silently win over, or lose to, the variation.
pub fn not_varied(section: &str, path: &str, is_varied: bool, varied: &str) -> Result<(), String> {
    if is_varied {
        return Err(format!(
            "[{section}] `{path}` is both fixed and varied ({varied}); keep one"
        ));
    }
    Ok(())
}

/// Refuses a non-finite `value` of `field`; `what` says what it must be.
pub fn finite(field: &str, value: f64, what: &str) -> Result<f64, String> {
    if value.is_finite() {
        return Ok(value);
    }
    Err(format!("{field} = {value}: {what}"))
}

/// Refuses bounds `lo` > `hi` of `field` (both given): no value satisfies them.
pub fn ordered(field: &str, lo: (&str, f64), hi: (&str, f64)) -> Result<(), String> {
    if lo.1 <= hi.1 {
        return Ok(());
    }
    Err(format!(
        "{field}: {} = {} > {} = {}: contradictory bounds, no value satisfies both",
        lo.0, lo.1, hi.0, hi.1
    ))
}

/// Refuses a name given twice among `names` (entries of `field`).
pub fn no_duplicates<'a>(field: &str, names: impl IntoIterator<Item = &'a str>) -> Result<(), String> {
    let mut seen: Vec<&str> = Vec::new();
    for n in names {
        if seen.contains(&n) {
            return Err(format!("{field} `{n}` is given twice; give each once"));
        }
        seen.push(n);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_field_and_the_range() {
        let model = crate::models::find("boom").unwrap();
        let params = vec![model.parameters()];
        let e = fixed_value(&[model], &params, "set", "geometry.mass", -5.0).unwrap_err();
        assert!(
            e.starts_with("[set] `geometry.mass` = -5 is outside its allowed range ["),
            "{e}"
        );
        let e = fixed_value(&[model], &params, "set", "geometry.maas", 1.0).unwrap_err();
        assert!(
            e.contains("unknown parameter") && e.contains("geometry.mass"),
            "{e}"
        );
        assert!(finite("weight", f64::NAN, "a finite number")
            .unwrap_err()
            .contains("weight = NaN"));
        assert!(ordered("c", ("min", 2.0), ("max", 1.0))
            .unwrap_err()
            .contains("min = 2 > max = 1"));
        assert!(ordered("c", ("min", 1.0), ("max", 1.0)).is_ok());
        assert!(no_duplicates("path", ["a", "b", "a"])
            .unwrap_err()
            .contains("`a` is given twice"));
        assert!(not_varied("set", "x", true, "a [[variable]]")
            .unwrap_err()
            .contains("keep one"));
    }
}
