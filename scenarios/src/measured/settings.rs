//! Known settings per experiment (issue 11 item 3): the load, supply
//! pressure, temperature etc. differ between experiments and are known.
//! The channel map gives them as a column constant within each experiment
//! (`[settings."geometry.mass"] column = "load", unit = "kg"`) or as a
//! table per experiment (`[experiments."low-load"] "geometry.mass" =
//! 3000.0`, in the parameter's own unit). The diagnosis replays each
//! experiment with its settings.

use super::read::Table;
use super::units::conversion;
use super::{ChannelMap, ModelChannels};
use crate::measured::nearest;
use std::ops::Range;

/// A model parameter read from a file column, constant within each experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct SettingSpec {
    /// Dotted parameter path, e.g. `geometry.mass`.
    pub path: String,
    /// Column name in the file.
    pub column: String,
    /// Unit of the column's values, e.g. `kg` or `t`.
    pub unit: String,
}

/// A parameter a model accepts, for checking settings: path, SI unit, range.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamInfo {
    pub path: String,
    pub unit: String,
    pub min: f64,
    pub max: f64,
}

/// The parameter `path` of `model`, or why not (with the nearest path).
/// A model that lists no parameters accepts any path.
fn param<'m>(model: &'m ModelChannels, path: &str, what: &str) -> Result<Option<&'m ParamInfo>, String> {
    if model.parameters.is_empty() {
        return Ok(None);
    }
    match model.parameters.iter().find(|p| p.path == path) {
        Some(p) => Ok(Some(p)),
        None => {
            let hint = nearest(path, model.parameters.iter().map(|p| p.path.as_str()))
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            Err(format!(
                "{what}: `{path}` is not a parameter of model `{}`{hint}; `cranesim params {}` lists them",
                model.model, model.model
            ))
        }
    }
}

fn in_range(p: Option<&ParamInfo>, value: f64, what: &str) -> Result<(), String> {
    match p {
        Some(p) if !(value.is_finite() && value >= p.min && value <= p.max) => Err(format!(
            "{what}: {value} {} is outside the parameter's range [{}, {}] {}",
            p.unit, p.min, p.max, p.unit
        )),
        _ if !value.is_finite() => Err(format!("{what}: {value} is not a finite number")),
        _ => Ok(()),
    }
}

/// Checks the map's settings against the model: known paths, convertible
/// units, in-range table values.
pub(crate) fn check(map: &ChannelMap, model: &ModelChannels) -> Result<(), String> {
    for s in &map.settings {
        let what = format!("setting `{}` (column `{}`)", s.path, s.column);
        if let Some(p) = param(model, &s.path, &what)? {
            if s.unit != p.unit {
                conversion(&s.unit, &p.unit).map_err(|e| format!("{what}: {e}"))?;
            }
        }
    }
    for (name, table) in &map.experiment_settings {
        for (path, value) in table {
            let what = format!("experiments.\"{name}\".\"{path}\"");
            in_range(param(model, path, &what)?, *value, &what)?;
        }
    }
    Ok(())
}

/// The settings of each experiment (`runs`: name and rows), in SI: the
/// columns' values (constant within an experiment, else an error naming
/// the rows) then the map's per-experiment tables. A table for an
/// experiment the file does not hold is refused.
pub(crate) fn per_experiment(
    table: &Table,
    map: &ChannelMap,
    model: &ModelChannels,
    file: &str,
    runs: &[(String, Range<usize>)],
) -> Result<Vec<Vec<(String, f64)>>, String> {
    for (name, _) in &map.experiment_settings {
        if !runs.iter().any(|(n, _)| n == name) {
            let names: Vec<&str> = runs.iter().map(|(n, _)| n.as_str()).collect();
            let hint = nearest(name, names.iter().copied())
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            return Err(format!(
                "{file}: channel map [experiments.\"{name}\"]: no such experiment in the file{hint}; it has {}",
                names.join(", ")
            ));
        }
    }
    let mut columns = Vec::new();
    for s in &map.settings {
        let what = format!("setting `{}`", s.path);
        if table.column(&s.column).is_none() {
            return Err(super::validate::missing_column(file, table, &s.column, &what));
        }
        let values = table
            .numeric(&s.column, &what)
            .map_err(|e| format!("{file}: {e}"))?;
        let p = param(model, &s.path, &what)?;
        let conv = match p {
            Some(p) if p.unit != s.unit => {
                Some(conversion(&s.unit, &p.unit).map_err(|e| format!("{file}: {what}: {e}"))?)
            }
            _ => None,
        };
        columns.push((s, p, values, conv));
    }
    let mut out = Vec::with_capacity(runs.len());
    for (name, rows) in runs {
        let mut settings = Vec::new();
        for (s, p, values, conv) in &columns {
            let what = format!(
                "{file}: experiment {name}: setting `{}` (column `{}`, {})",
                s.path, s.column, s.unit
            );
            let first = values[rows.start];
            if let Some(k) = rows
                .clone()
                .find(|&k| !(values[k] == first || (values[k] - first).abs() <= 1e-9 * first.abs()))
            {
                return Err(format!(
                    "{what} varies within the experiment: {} at {}, {} at {}; a setting is constant within an experiment (split the experiment, or map the column as a channel)",
                    first,
                    table.row_label(rows.start),
                    values[k],
                    table.row_label(k)
                ));
            }
            let si = conv.as_ref().map_or(first, |c| c.apply(first));
            in_range(*p, si, &what)?;
            settings.push((s.path.clone(), si));
        }
        if let Some((_, t)) = map.experiment_settings.iter().find(|(n, _)| n == name) {
            for (path, v) in t {
                if settings.iter().any(|(p, _)| p == path) {
                    return Err(format!(
                        "{file}: experiment {name}: setting `{path}` is given both by a [settings] column and by [experiments.\"{name}\"]; give it once"
                    ));
                }
                settings.push((path.clone(), *v));
            }
        }
        out.push(settings);
    }
    Ok(out)
}
