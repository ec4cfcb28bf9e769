//! Scenario files (TOML; unknown keys rejected).
//!
//! ```toml
//! name = "boom-robustness"
//! model = "boom"               # or several, paired: models = ["c2", "c22"]
//! description = "..."
//! cycles = 500                 # optional when grid axes are given (default: one pass over the grid)
//! seed = 1
//! preset = "NAME"              # optional: a named [set] table the model ships (`cranesim params MODEL`)
//! metrics = ["supply_energy"]  # optional, default: all metrics of the model(s)
//! wall_time_budget = 30.0      # s per cycle, optional
//!
//! [set]                        # fixed overrides, e.g. duty-cycle settings
//! "cycle.move_time" = 8.0
//!
//! [vary."cbv.psi"]             # one table per varied parameter (dotted path)
//! dist = "choice"
//! values = [1.0, 1.5, 2.25, 3.0, 4.0, 5.0]
//!
//! [vary."geometry.mass"]        # grids multiply (full factorial), except those
//! dist = "grid"                 # naming the same `axis`, which step together
//! values = [2000.0, 5000.0]     # (equal lengths; optional)
//! axis = "load"
//!
//! [timeseries]                 # optional: channels kept by --timeseries
//! channels = ["x", "p2", "p3"]
//! interval = 0.05              # s
//! cycles = 10                  # only the first K cycles (default: all)
//! ```
//!
//! Exactly one of `model` and `models` names what is simulated. With
//! `models`, every cycle's draws (seed, cycle index, its random stream) are
//! made once and applied to every listed model (common random numbers), so
//! the models are compared on identical inputs: one row per cycle and model,
//! in cycle order, then in the order of the list. Every `[set]` and `[vary]`
//! path must be a parameter of every listed model (a varied value is drawn
//! inside the range all of them allow); metrics and channels are the union
//! over the models, null where a model lacks one. `cycles` counts cycles,
//! not rows.
//!
//! Overrides apply in this order, later winning: the model's defaults, the
//! preset (`preset`, or `--preset`, which replaces it; applied to every
//! model, each of which must ship it), `[set]`, `--set` (which also removes
//! a `[vary]` entry of the same path), the `[vary]` draws.

use crate::distribution::Distribution;
use crate::limits::{MAX_CYCLES, MAX_WALL_TIME_BUDGET};
use engine::params::{nearest, ParamEntry};
use engine::sim::{preset_overrides, ChannelInfo, Model};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// A parsed scenario file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Scenario name (also the default output file stem).
    pub name: String,
    /// Model name (`cranesim list`); exactly one of `model` and `models`.
    pub model: Option<String>,
    /// Several model names, run as pairs on the same draws (common random
    /// numbers); exactly one of `model` and `models`.
    pub models: Option<Vec<String>>,
    /// Preset applied to every model before `[set]` (`Model::presets`).
    pub preset: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Number of cycles (default: the number of grid points, or 1).
    pub cycles: Option<u64>,
    /// Seed of the per-cycle random streams.
    #[serde(default)]
    pub seed: u64,
    /// Metrics to keep (default: all).
    pub metrics: Option<Vec<String>>,
    /// Wall-time budget per cycle [s].
    pub wall_time_budget: Option<f64>,
    /// Fixed overrides by dotted path.
    #[serde(default)]
    pub set: BTreeMap<String, f64>,
    /// Varied parameters by dotted path, in path order.
    #[serde(default)]
    pub vary: BTreeMap<String, Distribution>,
    /// Time-series settings.
    pub timeseries: Option<TimeseriesSpec>,
    /// CSV file of the vessel's tabulated RAOs (`engine::vessel::table`),
    /// relative to the scenario file's directory; replaces the parametric
    /// RAOs of `vessel.*` (`cranesim run --rao-table` overrides it).
    pub rao_table: Option<String>,
}

/// Which channels `--timeseries` keeps.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TimeseriesSpec {
    /// Channel names (default: all).
    pub channels: Option<Vec<String>>,
    /// Sample interval [s] (decimation).
    #[serde(default = "default_interval")]
    pub interval: f64,
    /// Only the first K cycles (default: all).
    pub cycles: Option<u64>,
}

fn default_interval() -> f64 {
    0.05
}

impl Scenario {
    /// The names of the models it simulates, in row order: `model`, or the
    /// list `models` (non-empty, no name twice). Errors name the key.
    pub fn model_names(&self) -> Result<Vec<String>, String> {
        match (&self.model, &self.models) {
            (Some(m), None) => Ok(vec![m.clone()]),
            (None, Some(list)) => {
                if list.is_empty() {
                    return Err("`models` is empty; name at least one model (`cranesim list`)".into());
                }
                for (i, name) in list.iter().enumerate() {
                    if list[..i].contains(name) {
                        return Err(format!(
                            "`models` lists `{name}` twice; every model is run once per cycle"
                        ));
                    }
                }
                Ok(list.clone())
            }
            (Some(_), Some(_)) => Err(
                "both `model` and `models` are given; keep one (`models = [...]` runs several models on the same draws)"
                    .into(),
            ),
            (None, None) => Err(
                "missing field `model`: name the model (`model = \"boom\"`) or several (`models = [\"c2\", \"c22\"]`)"
                    .into(),
            ),
        }
    }

    /// The key that names the models (`model` or `models`), for messages.
    pub fn models_key(&self) -> &'static str {
        if self.models.is_some() {
            "models"
        } else {
            "model"
        }
    }
}

/// One model of a plan: what it contributes to each row.
#[derive(Clone, Debug)]
pub struct PlanModel {
    /// Model name (the `model` column).
    pub name: String,
    /// The preset's values for this model, in the preset's order (empty without a preset).
    pub preset: Vec<(String, f64)>,
    /// For each kept metric (in [`Plan::metrics`] order): whether this model reports it.
    pub has_metric: Vec<bool>,
    /// For each kept channel (in [`Plan::channels`] order): whether this model records it.
    pub has_channel: Vec<bool>,
}

/// A scenario checked against its model(s).
#[derive(Clone, Debug)]
pub struct Plan {
    /// The scenario as written.
    pub scenario: Scenario,
    /// The models in row order (one for `model`, the list for `models`).
    pub models: Vec<PlanModel>,
    /// Its source text (stored in the Parquet metadata).
    pub text: String,
    /// Declarations of the varied parameters, in column order (with several
    /// models: the first model's, its range narrowed to what all allow).
    pub varied: Vec<(String, Distribution, ParamEntry)>,
    /// Declarations of the fixed parameters (`[set]`, `--set`) and their
    /// values, in path order (with several models: the first model's).
    /// They are constant columns of the results, so runs that fix a
    /// parameter and runs that vary it have the same columns.
    pub fixed: Vec<(String, f64, ParamEntry)>,
    /// Grid axes in enumeration order (first slowest).
    pub grid: Vec<GridAxis>,
    /// Number of grid combinations (1 without grid).
    pub grid_size: u64,
    /// Total number of cycles.
    pub cycles: u64,
    /// Metric names kept, in column order, with units and descriptions
    /// (the union over the models, in first-seen order).
    pub metrics: Vec<(String, &'static str, &'static str)>,
    /// Channels kept for time series (the union over the models, in first-seen order).
    pub channels: Vec<ChannelInfo>,
    /// A design of experiments replacing the draws: row `cycle` holds the
    /// varied values of that cycle (column order of [`Plan::varied`]); set
    /// by `cranesim sensitivity` for its Saltelli design (None: draw).
    pub design: Option<std::sync::Arc<Vec<Vec<f64>>>>,
    /// The vessel's tabulated RAOs for every cycle (the scenario's
    /// `rao_table` or `--rao-table`, loaded by the caller with
    /// [`crate::rao_table::load`]); None: the parametric RAOs.
    pub vessel_rao: Option<crate::rao_table::LoadedRaoTable>,
}

/// Where a parameter column's values come from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ColumnValue {
    /// The cycle's draw of `Plan::varied[i]`.
    Varied(usize),
    /// The same value in every row (`[set]`, `--set`).
    Fixed(f64),
}

/// One parameter column of the results table.
#[derive(Clone, Copy, Debug)]
pub struct ParamColumn<'a> {
    /// Dotted path (the column name).
    pub path: &'a str,
    /// Its declaration (unit, description).
    pub entry: &'a ParamEntry,
    /// Its values.
    pub value: ColumnValue,
}

/// One grid axis: the varied parameters (indices into `Plan::varied`) that
/// step together (one, or all grids naming the same `axis`) and their points.
#[derive(Clone, Debug, PartialEq)]
pub struct GridAxis {
    /// Indices into `Plan::varied`.
    pub params: Vec<usize>,
    /// Points per parameter, all of the same length.
    pub points: Vec<Vec<f64>>,
}

impl GridAxis {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.points[0].len()
    }

    /// Whether the axis has no points (never: grids are validated non-empty).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The grid axes of `varied`: every grid its own axis, except grids naming
/// the same `axis`, which form one (their lengths must agree).
fn grid_axes(varied: &[(String, Distribution, ParamEntry)]) -> Result<Vec<GridAxis>, String> {
    let mut axes: Vec<(Option<String>, GridAxis)> = Vec::new();
    for (i, (path, d, _)) in varied.iter().enumerate().filter(|(_, (_, d, _))| d.is_grid()) {
        let pts = d.grid_points().expect("validated above");
        let name = d.grid_axis().map(str::to_string);
        match axes.iter_mut().find(|(n, _)| n.is_some() && *n == name) {
            Some((_, axis)) => {
                if axis.len() != pts.len() {
                    return Err(format!(
                        "[vary.\"{path}\"] has {} grid points but the other grids of axis `{}` ({}) have {}; linked axes step together and need the same number",
                        pts.len(),
                        name.unwrap_or_default(),
                        axis.params.iter().map(|&j| format!("`{}`", varied[j].0)).collect::<Vec<_>>().join(", "),
                        axis.len()
                    ));
                }
                axis.params.push(i);
                axis.points.push(pts);
            }
            None => axes.push((
                name,
                GridAxis {
                    params: vec![i],
                    points: vec![pts],
                },
            )),
        }
    }
    Ok(axes.into_iter().map(|(_, a)| a).collect())
}

/// The number of full-factorial grid combinations, checked against
/// [`MAX_CYCLES`] (the product of the axes' lengths overflowed u64 before).
fn grid_size(varied: &[(String, Distribution, ParamEntry)], grid: &[GridAxis]) -> Result<u64, String> {
    let mut size: u64 = 1;
    let name = |a: &GridAxis| format!("`{}`", varied[a.params[0]].0);
    for axis in grid {
        size = size
            .checked_mul(axis.len() as u64)
            .filter(|s| *s <= MAX_CYCLES)
            .ok_or_else(|| {
                let axes: Vec<String> = grid.iter().map(|a| format!("{} {}", name(a), a.len())).collect();
                format!(
                    "the grid axes ({}) multiply past the maximum of {MAX_CYCLES} cycles (at axis {}); use fewer points",
                    axes.join(" x "),
                    name(axis)
                )
            })?;
    }
    Ok(size)
}

/// Parses TOML text; errors carry line and column and the key of the line
/// (`s.toml:3:10: \`cycles\`: invalid type: floating point ..., expected
/// a whole number ...`).
pub fn parse(text: &str, origin: &str) -> Result<Scenario, String> {
    toml::from_str(text).map_err(|e| {
        let message = e.message().replace(
            "expected u64",
            "expected a whole number from 0 to 18446744073709551615",
        );
        let Some(span) = e.span() else {
            return format!("{origin}: {message}");
        };
        let start = span.start.min(text.len());
        let before = &text[..start];
        let line_start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
        let (line, col) = (
            before.matches('\n').count() + 1,
            before[line_start..].chars().count() + 1,
        );
        let line_text = text[line_start..].lines().next().unwrap_or("");
        let key = line_text
            .split_once('=')
            .map(|(k, _)| k.trim().trim_matches('"'))
            .filter(|k| !k.is_empty() && !k.starts_with('['))
            .map(|k| format!("`{k}`: "))
            .unwrap_or_default();
        format!("{origin}:{line}:{col}: {key}{message}")
    })
}

/// How messages name the models: `model \`boom\`` or `models \`c2\`, \`c22\``.
fn who(models: &[&dyn Model]) -> String {
    let names: Vec<String> = models.iter().map(|m| format!("`{}`", m.name())).collect();
    match names.len() {
        1 => format!("model {}", names[0]),
        _ => format!("models {}", names.join(", ")),
    }
}

/// The union of named items over the models (first-seen order) and, per
/// model, which of them it has; an item with two different units is an
/// error (`kind` names it in the message).
fn union<T: Clone>(
    models: &[&dyn Model],
    kind: &str,
    items: impl Fn(&dyn Model) -> Vec<T>,
    key: impl Fn(&T) -> (&str, &str),
) -> Result<(Vec<T>, Vec<Vec<String>>), String> {
    let mut all: Vec<(T, &'static str)> = Vec::new();
    let mut per_model = Vec::new();
    for m in models {
        let mut names = Vec::new();
        for item in items(*m) {
            let (name, unit) = key(&item);
            names.push(name.to_string());
            match all.iter().find(|(x, _)| key(x).0 == name) {
                Some((x, first)) if key(x).1 != unit => {
                    return Err(format!(
                        "{kind} `{name}` is in {} in model `{first}` but in {unit} in model `{}`; the models cannot share its column",
                        key(x).1,
                        m.name()
                    ))
                }
                Some(_) => {}
                None => all.push((item.clone(), m.name())),
            }
        }
        per_model.push(names);
    }
    Ok((all.into_iter().map(|(x, _)| x).collect(), per_model))
}

/// Picks `wanted` (all when `None`) from `available` by name; an unknown
/// name is an error with the nearest known one (`what` names the key).
fn select<T: Clone>(
    available: &[T],
    wanted: Option<&Vec<String>>,
    name: impl Fn(&T) -> &str,
    what: impl Fn(&str, String) -> String,
) -> Result<Vec<T>, String> {
    let Some(wanted) = wanted else {
        return Ok(available.to_vec());
    };
    wanted
        .iter()
        .map(|n| {
            available.iter().find(|x| name(x) == n).cloned().ok_or_else(|| {
                let known: Vec<String> = available.iter().map(|x| name(x).to_string()).collect();
                let hint = nearest(n, &known)
                    .map(|x| format!(" (did you mean `{x}`?)"))
                    .unwrap_or_default();
                what(n, hint)
            })
        })
        .collect()
}

/// The declaration of `path` (listed in `[section]`) for all `models`: the
/// first model's, its range narrowed to what every model allows. A model
/// lacking the path, another unit, or ranges that do not overlap are errors
/// naming the path and the model.
pub(crate) fn declaration(
    models: &[&dyn Model],
    params: &[Vec<ParamEntry>],
    section: &str,
    path: &str,
) -> Result<ParamEntry, String> {
    let mut merged: Option<ParamEntry> = None;
    for (m, params) in models.iter().zip(params) {
        let Some(e) = params.iter().find(|e| e.path == path) else {
            let known: Vec<String> = params.iter().map(|e| e.path.clone()).collect();
            let hint = nearest(path, &known)
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            return Err(format!(
                "[{section}] `{path}`: unknown parameter of model `{}`{hint}; `cranesim params {}` lists them",
                m.name(),
                m.name()
            ));
        };
        let Some(d) = merged.as_mut() else {
            merged = Some(e.clone());
            continue;
        };
        if d.info.unit != e.info.unit {
            return Err(format!(
                "[{section}] `{path}` is in {} in model `{}` but in {} in model `{}`; vary it per model in separate scenarios",
                d.info.unit,
                models[0].name(),
                e.info.unit,
                m.name()
            ));
        }
        d.info.min = d.info.min.max(e.info.min);
        d.info.max = d.info.max.min(e.info.max);
        if d.info.min > d.info.max {
            return Err(format!(
                "[{section}] `{path}`: the allowed ranges of the models do not overlap (model `{}` allows [{}, {}] {})",
                m.name(),
                e.info.min,
                e.info.max,
                e.info.unit
            ));
        }
    }
    merged.ok_or_else(|| "internal error: a plan without models".to_string())
}

impl Plan {
    /// Checks `scenario` against `models` (the models its `model` or
    /// `models` names, in that order): paths and ranges against every
    /// model, the preset of every model, metrics and channels against their
    /// union; and expands its grid.
    pub fn new(scenario: Scenario, text: String, models: &[&dyn Model]) -> Result<Plan, String> {
        let names = scenario.model_names()?;
        if names
            .iter()
            .map(String::as_str)
            .ne(models.iter().map(|m| m.name()))
        {
            return Err(format!(
                "internal error: the scenario names the models {names:?}, but {} were given",
                who(models)
            ));
        }
        let params: Vec<Vec<ParamEntry>> = models.iter().map(|m| m.parameters()).collect();
        let mut fixed = Vec::new();
        for (path, value) in &scenario.set {
            let e = crate::study_check::fixed_value(models, &params, "set", path, *value)?;
            fixed.push((path.clone(), *value, e));
        }
        let mut varied = Vec::new();
        for (path, dist) in &scenario.vary {
            let e = declaration(models, &params, "vary", path)?;
            crate::study_check::not_varied("set", path, scenario.set.contains_key(path), "in [vary]")?;
            dist.validate(e.info.min, e.info.max)
                .map_err(|m| format!("[vary.\"{path}\"] {m}"))?;
            varied.push((path.clone(), dist.clone(), e));
        }
        let grid = grid_axes(&varied)?;
        let grid_size = grid_size(&varied, &grid)?;
        let cycles = match scenario.cycles {
            Some(c) => crate::limits::check_cycles(c, "`cycles`")?,
            None => grid_size,
        };
        let (available, model_metrics) = union(
            models,
            "metric",
            |m| {
                m.metrics()
                    .into_iter()
                    .map(|x| (x.name.to_string(), x.unit, x.doc))
                    .collect()
            },
            |x: &(String, &'static str, &'static str)| (x.0.as_str(), x.1),
        )?;
        let metrics = select(
            &available,
            scenario.metrics.as_ref(),
            |m| m.0.as_str(),
            |n, hint| format!("`metrics`: unknown metric `{n}` of {}{hint}", who(models)),
        )?;
        if let Some(b) = scenario.wall_time_budget {
            if !(b.is_finite() && b > 0.0 && b <= MAX_WALL_TIME_BUDGET) {
                return Err(format!(
                    "`wall_time_budget` = {b} must be a positive number of seconds, at most {MAX_WALL_TIME_BUDGET:e} (leave it out for no budget)"
                ));
            }
        }
        let (all_channels, model_channels) = union(
            models,
            "channel",
            |m| m.channels(),
            |c: &ChannelInfo| (c.name, c.unit),
        )?;
        let wanted = scenario.timeseries.as_ref().and_then(|t| t.channels.as_ref());
        let channels = select(
            &all_channels,
            wanted,
            |c| c.name,
            |n, hint| format!("[timeseries] `channels`: unknown channel `{n}`{hint}"),
        )?;
        if let Some(t) = &scenario.timeseries {
            if !(t.interval.is_finite() && t.interval > 0.0) {
                return Err(format!(
                    "[timeseries] `interval` = {} must be a positive number of seconds",
                    t.interval
                ));
            }
        }
        let mut plan_models = Vec::with_capacity(models.len());
        for (k, m) in models.iter().enumerate() {
            let preset = match &scenario.preset {
                Some(name) => preset_overrides(*m, name)?,
                None => Vec::new(),
            };
            plan_models.push(PlanModel {
                name: m.name().to_string(),
                preset,
                has_metric: metrics.iter().map(|x| model_metrics[k].contains(&x.0)).collect(),
                has_channel: channels
                    .iter()
                    .map(|c| model_channels[k].iter().any(|n| n == c.name))
                    .collect(),
            });
        }
        Ok(Plan {
            scenario,
            models: plan_models,
            text,
            varied,
            fixed,
            grid,
            grid_size,
            cycles,
            metrics,
            channels,
            design: None,
            vessel_rao: None,
        })
    }

    /// The parameter columns of the results, in path order: every varied
    /// and every fixed parameter (so the order does not depend on which of
    /// them a run fixes).
    pub fn parameter_columns(&self) -> Vec<ParamColumn<'_>> {
        let mut cols: Vec<ParamColumn<'_>> = self
            .varied
            .iter()
            .enumerate()
            .map(|(i, (p, _, e))| ParamColumn {
                path: p,
                entry: e,
                value: ColumnValue::Varied(i),
            })
            .chain(self.fixed.iter().map(|(p, v, e)| ParamColumn {
                path: p,
                entry: e,
                value: ColumnValue::Fixed(*v),
            }))
            .collect();
        cols.sort_by(|a, b| a.path.cmp(b.path));
        cols
    }

    /// What the user should know before the run: a grid with fewer points
    /// than `cycles` repeats its points (identical rows when nothing else
    /// is drawn).
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if !self.grid.is_empty() && self.cycles > self.grid_size {
            let random = self.varied.iter().any(|(_, d, _)| !d.is_grid());
            w.push(format!(
                "the grid has {} points but `cycles` = {}: each point is run {} ({}); leave `cycles` out for one pass over the grid",
                self.grid_size,
                self.cycles,
                if self.cycles.is_multiple_of(self.grid_size) {
                    format!("{} times", self.cycles / self.grid_size)
                } else {
                    format!("{}-{} times", self.cycles / self.grid_size, self.cycles / self.grid_size + 1)
                },
                if random {
                    "the other varied parameters are drawn anew each time"
                } else {
                    "nothing else is varied, so those rows are identical"
                }
            ));
        }
        w
    }

    /// The wall-clock deadline of a cycle started now, if the scenario has a budget.
    pub fn deadline(&self) -> Option<Instant> {
        let budget = Duration::try_from_secs_f64(self.scenario.wall_time_budget?).ok()?;
        Instant::now().checked_add(budget)
    }

    /// The varied parameter values of cycle `cycle`: the design's row if
    /// the plan has one; else grid axes enumerated in mixed radix (first
    /// axis slowest), the rest drawn from the cycle's stream.
    pub fn sample(&self, cycle: u64) -> Vec<f64> {
        if let Some(rows) = self.design.as_ref().and_then(|d| d.get(cycle as usize)) {
            return rows.clone();
        }
        let mut rng = crate::rng::cycle_stream(self.scenario.seed, cycle);
        let mut values = vec![0.0; self.varied.len()];
        let mut rest = cycle % self.grid_size;
        for axis in self.grid.iter().rev() {
            let n = axis.len() as u64;
            let k = (rest % n) as usize;
            for (&i, pts) in axis.params.iter().zip(&axis.points) {
                values[i] = pts[k];
            }
            rest /= n;
        }
        for (i, (_, d, e)) in self.varied.iter().enumerate() {
            if !d.is_grid() {
                values[i] = d.sample(&mut rng, e.info.min, e.info.max);
            }
        }
        values
    }

    /// The overrides of model `model` (index into [`Self::models`]) for a
    /// cycle that drew `values`: the preset, then `[set]`, then the varied
    /// values (a later assignment of a path wins).
    pub fn overrides(&self, model: usize, values: &[f64]) -> Vec<(String, f64)> {
        let mut o: Vec<(String, f64)> = self.models[model].preset.clone();
        o.extend(self.scenario.set.iter().map(|(k, v)| (k.clone(), *v)));
        o.extend(
            self.varied
                .iter()
                .zip(values)
                .map(|((p, _, _), v)| (p.clone(), *v)),
        );
        o
    }
}
