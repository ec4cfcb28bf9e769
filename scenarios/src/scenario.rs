//! Scenario files (TOML; unknown keys rejected).
//!
//! ```toml
//! name = "boom-robustness"
//! model = "boom"
//! description = "..."
//! cycles = 500                 # optional when grid axes are given (default: one pass over the grid)
//! seed = 1
//! metrics = ["supply_energy"]  # optional, default: all metrics of the model
//! wall_time_budget = 30.0      # s per cycle, optional
//!
//! [set]                        # fixed overrides, e.g. duty-cycle settings
//! "cycle.move_time" = 8.0
//!
//! [vary."cbv.psi"]             # one table per varied parameter (dotted path)
//! dist = "choice"
//! values = [1.0, 1.5, 2.25, 3.0, 4.0, 5.0]
//!
//! [timeseries]                 # optional: channels kept by --timeseries
//! channels = ["x", "p2", "p3"]
//! interval = 0.05              # s
//! cycles = 10                  # only the first K cycles (default: all)
//! ```

use crate::distribution::Distribution;
use crate::limits::{MAX_CYCLES, MAX_WALL_TIME_BUDGET};
use engine::params::{nearest, ParamEntry};
use engine::sim::{ChannelInfo, Model};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// A parsed scenario file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Scenario name (also the default output file stem).
    pub name: String,
    /// Model name (`cranesim list`).
    pub model: String,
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

/// A scenario checked against its model.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The scenario as written.
    pub scenario: Scenario,
    /// Its source text (stored in the Parquet metadata).
    pub text: String,
    /// Declarations of the varied parameters, in column order.
    pub varied: Vec<(String, Distribution, ParamEntry)>,
    /// Grid axes (indices into `varied`) in enumeration order, with their points.
    pub grid: Vec<(usize, Vec<f64>)>,
    /// Number of grid combinations (1 without grid).
    pub grid_size: u64,
    /// Total number of cycles.
    pub cycles: u64,
    /// Metric names kept, in column order, with units and descriptions.
    pub metrics: Vec<(String, &'static str, &'static str)>,
    /// Channels kept for time series.
    pub channels: Vec<ChannelInfo>,
}

/// The number of full-factorial grid combinations, checked against
/// [`MAX_CYCLES`] (the product of the axes' lengths overflowed u64 before).
fn grid_size(
    varied: &[(String, Distribution, ParamEntry)],
    grid: &[(usize, Vec<f64>)],
) -> Result<u64, String> {
    let mut size: u64 = 1;
    for (i, pts) in grid {
        size = size
            .checked_mul(pts.len() as u64)
            .filter(|s| *s <= MAX_CYCLES)
            .ok_or_else(|| {
                let axes: Vec<String> = grid
                    .iter()
                    .map(|(j, p)| format!("`{}` {}", varied[*j].0, p.len()))
                    .collect();
                format!(
                    "the grid axes ({}) multiply past the maximum of {MAX_CYCLES} cycles (at axis `{}`); use fewer points",
                    axes.join(" x "),
                    varied[*i].0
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

impl Plan {
    /// Checks `scenario` against `model` (paths, ranges, metrics, channels)
    /// and expands its grid. `metrics_available` are the model's metric names
    /// with units and descriptions.
    pub fn new(
        scenario: Scenario,
        text: String,
        model: &dyn Model,
        metrics_available: &[(String, &'static str, &'static str)],
    ) -> Result<Plan, String> {
        let params = model.parameters();
        let known: Vec<String> = params.iter().map(|e| e.path.clone()).collect();
        let find = |section: &str, path: &str| -> Result<ParamEntry, String> {
            params.iter().find(|e| e.path == path).cloned().ok_or_else(|| {
                let hint = nearest(path, &known).map(|n| format!(" (did you mean `{n}`?)")).unwrap_or_default();
                format!("[{section}] `{path}`: unknown parameter of model `{}`{hint}; `cranesim params {}` lists them", model.name(), model.name())
            })
        };
        for (path, value) in &scenario.set {
            let e = find("set", path)?;
            if !value.is_finite() || *value < e.info.min || *value > e.info.max {
                return Err(format!(
                    "[set] `{path}` = {value} is outside its allowed range [{}, {}] {}",
                    e.info.min, e.info.max, e.info.unit
                ));
            }
        }
        let mut varied = Vec::new();
        for (path, dist) in &scenario.vary {
            let e = find("vary", path)?;
            if scenario.set.contains_key(path) {
                return Err(format!("`{path}` is both in [set] and in [vary]; keep one"));
            }
            dist.validate(e.info.min, e.info.max)
                .map_err(|m| format!("[vary.\"{path}\"] {m}"))?;
            varied.push((path.clone(), dist.clone(), e));
        }
        let grid: Vec<(usize, Vec<f64>)> = varied
            .iter()
            .enumerate()
            .filter(|(_, (_, d, _))| d.is_grid())
            .map(|(i, (_, d, _))| (i, d.grid_points().expect("validated above")))
            .collect();
        let grid_size = grid_size(&varied, &grid)?;
        let cycles = match scenario.cycles {
            Some(c) => crate::limits::check_cycles(c, "`cycles`")?,
            None => grid_size,
        };
        let metrics = match &scenario.metrics {
            None => metrics_available.to_vec(),
            Some(names) => names
                .iter()
                .map(|n| {
                    metrics_available
                        .iter()
                        .find(|m| &m.0 == n)
                        .cloned()
                        .ok_or_else(|| {
                            let k: Vec<String> = metrics_available.iter().map(|m| m.0.clone()).collect();
                            let hint = nearest(n, &k)
                                .map(|x| format!(" (did you mean `{x}`?)"))
                                .unwrap_or_default();
                            format!(
                                "`metrics`: unknown metric `{n}` of model `{}`{hint}",
                                model.name()
                            )
                        })
                })
                .collect::<Result<_, _>>()?,
        };
        if let Some(b) = scenario.wall_time_budget {
            if !(b.is_finite() && b > 0.0 && b <= MAX_WALL_TIME_BUDGET) {
                return Err(format!(
                    "`wall_time_budget` = {b} must be a positive number of seconds, at most {MAX_WALL_TIME_BUDGET:e} (leave it out for no budget)"
                ));
            }
        }
        let all_channels = model.channels();
        let channels = match scenario.timeseries.as_ref().and_then(|t| t.channels.clone()) {
            None => all_channels,
            Some(names) => names
                .iter()
                .map(|n| {
                    all_channels.iter().find(|c| c.name == n).cloned().ok_or_else(|| {
                        let k: Vec<String> = all_channels.iter().map(|c| c.name.to_string()).collect();
                        let hint = nearest(n, &k)
                            .map(|x| format!(" (did you mean `{x}`?)"))
                            .unwrap_or_default();
                        format!("[timeseries] `channels`: unknown channel `{n}`{hint}")
                    })
                })
                .collect::<Result<_, _>>()?,
        };
        if let Some(t) = &scenario.timeseries {
            if !(t.interval.is_finite() && t.interval > 0.0) {
                return Err(format!(
                    "[timeseries] `interval` = {} must be a positive number of seconds",
                    t.interval
                ));
            }
        }
        Ok(Plan {
            scenario,
            text,
            varied,
            grid,
            grid_size,
            cycles,
            metrics,
            channels,
        })
    }

    /// The wall-clock deadline of a cycle started now, if the scenario has a budget.
    pub fn deadline(&self) -> Option<Instant> {
        let budget = Duration::try_from_secs_f64(self.scenario.wall_time_budget?).ok()?;
        Instant::now().checked_add(budget)
    }

    /// The varied parameter values of cycle `cycle`: grid axes enumerated in
    /// mixed radix (first axis slowest), the rest drawn from the cycle's stream.
    pub fn sample(&self, cycle: u64) -> Vec<f64> {
        let mut rng = crate::rng::cycle_stream(self.scenario.seed, cycle);
        let mut values = vec![0.0; self.varied.len()];
        let mut rest = cycle % self.grid_size;
        for (i, pts) in self.grid.iter().rev() {
            let n = pts.len() as u64;
            values[*i] = pts[(rest % n) as usize];
            rest /= n;
        }
        for (i, (_, d, e)) in self.varied.iter().enumerate() {
            if !d.is_grid() {
                values[i] = d.sample(&mut rng, e.info.min, e.info.max);
            }
        }
        values
    }

    /// The overrides for cycle `cycle`: [set] then the varied values.
    pub fn overrides(&self, values: &[f64]) -> Vec<(String, f64)> {
        let mut o: Vec<(String, f64)> = self.scenario.set.iter().map(|(k, v)| (k.clone(), *v)).collect();
        o.extend(
            self.varied
                .iter()
                .zip(values)
                .map(|((p, _, _), v)| (p.clone(), *v)),
        );
        o
    }
}
