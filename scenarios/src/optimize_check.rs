//! The checks of an optimisation file (`cranesim optimize`) beyond its
//! syntax and the variables' ranges, refused before any evaluation with
//! the messages of [`crate::study_check`], the same a scenario file gets:
//! fixed values (`[set]`, load cases' `set`) known and in range and not a
//! variable, finite weights, limits and penalties, no contradictory or
//! empty constraint, nothing given twice, and a budget that is neither
//! zero nor beyond [`crate::limits::MAX_OPTIMIZATION_SIMULATIONS`].

use crate::optimize::OptimizationFile;
use crate::study_check::{finite, fixed_value, no_duplicates, not_varied, ordered};
use engine::sim::Model;

/// Checks `f` (load cases already defaulted) against `model`.
pub fn check(f: &OptimizationFile, model: &dyn Model) -> Result<(), String> {
    let params = vec![model.parameters()];
    let is_variable = |p: &str| f.variable.iter().any(|v| v.path == p);
    no_duplicates("[[variable]] path", f.variable.iter().map(|v| v.path.as_str()))?;
    for v in &f.variable {
        if let Some(values) = &v.values {
            let shown: Vec<String> = values.iter().map(|x| x.to_string()).collect();
            no_duplicates(
                &format!("[[variable]] `{}` value", v.path),
                shown.iter().map(String::as_str),
            )?;
        }
    }
    for (path, value) in &f.set {
        fixed_value(&[model], &params, "set", path, *value)?;
        not_varied("set", path, is_variable(path), "a [[variable]]")?;
    }
    no_duplicates("[[load_case]] name", f.load_case.iter().map(|c| c.name.as_str()))?;
    for c in &f.load_case {
        let section = format!("load_case \"{}\" set", c.name);
        for (path, value) in &c.set {
            fixed_value(&[model], &params, &section, path, *value)?;
            not_varied(&section, path, is_variable(path), "a [[variable]]")?;
        }
    }
    let terms: Vec<String> = f
        .objective
        .iter()
        .map(|t| format!("{}{}", if t.complement { "1 - " } else { "" }, t.metric))
        .collect();
    no_duplicates("[[objective]] metric", terms.iter().map(String::as_str))?;
    for t in &f.objective {
        let field = format!("[[objective]] `{}` weight", t.metric);
        finite(&field, t.weight, "a finite number, not 0")?;
        if t.weight == 0.0 {
            return Err(format!(
                "{field} = 0: a finite number, not 0 (leave the term out instead)"
            ));
        }
    }
    no_duplicates(
        "[[constraint]] metric",
        f.constraint.iter().map(|c| c.metric.as_str()),
    )?;
    for c in &f.constraint {
        let field = format!("[[constraint]] `{}`", c.metric);
        if c.min.is_none() && c.max.is_none() {
            return Err(format!("{field}: give `min`, `max` or both"));
        }
        for (key, limit) in [("min", c.min), ("max", c.max)] {
            if let Some(l) = limit {
                finite(&format!("{field} {key}"), l, "a finite limit")?;
            }
        }
        if let (Some(lo), Some(hi)) = (c.min, c.max) {
            ordered(&field, ("min", lo), ("max", hi))?;
        }
        let penalty = finite(&format!("{field} penalty"), c.penalty, "a finite number > 0")?;
        if penalty <= 0.0 {
            return Err(format!(
                "{field} penalty = {penalty}: a finite number > 0 (default 100)"
            ));
        }
    }
    if let Some(ls) = &f.load_search {
        not_varied("load_search", &ls.path, is_variable(&ls.path), "a [[variable]]")?;
    }
    check_budget(f)
}

/// The evaluation budget: at least 1, the complex's points between n + 1
/// (to span the n variables) and the budget (the initial complex evaluates
/// every point), and at most [`crate::limits::MAX_OPTIMIZATION_SIMULATIONS`]
/// simulations over the load cases and search steps.
fn check_budget(f: &OptimizationFile) -> Result<(), String> {
    let limit = crate::limits::MAX_OPTIMIZATION_SIMULATIONS;
    if f.max_evaluations == 0 {
        return Err("max_evaluations = 0: at least 1 (default 200)".into());
    }
    let n = f.variable.len();
    if let Some(p) = f.points {
        if p < n + 1 || p > f.max_evaluations {
            return Err(format!(
                "points = {p}: from {} (the {n} variables + 1) to max_evaluations = {}, since the initial complex evaluates every point",
                n + 1,
                f.max_evaluations
            ));
        }
    }
    let steps = f
        .load_search
        .as_ref()
        .map_or(1, |ls| ((ls.from - ls.to) / ls.step).floor() as u64 + 1);
    let simulations = (f.max_evaluations as u64)
        .saturating_mul(f.load_case.len().max(1) as u64)
        .saturating_mul(steps);
    if simulations > limit {
        return Err(format!(
            "max_evaluations = {}: x {} load case(s) x {steps} search step(s) = {simulations} simulations, more than the limit of {limit} (every evaluation is kept in memory; 2.8 hours at 100/s)",
            f.max_evaluations,
            f.load_case.len().max(1)
        ));
    }
    Ok(())
}
