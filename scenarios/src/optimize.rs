//! `cranesim optimize FILE` (issue 13, work in progress): design
//! optimisation of a model with the Complex-RF method
//! (`engine::optimize::complex_rf`) on the batch machinery (models by name,
//! dotted parameter paths, rayon for the initial complex, deterministic
//! streams, Parquet).
//!
//! An optimisation file (TOML, unknown keys rejected):
//!
//! ```toml
//! name = "psi-for-oscillation"
//! model = "boom"
//! seed = 1
//! max_evaluations = 120
//! [set]                                   # fixed for every evaluation
//! "cycle.move_time" = 8.0
//! [[variable]]                            # continuous: min, max
//! path = "dcv.cv_at"
//! min = 0.5e-6
//! max = 2.0e-6
//! [[variable]]                            # discrete: values
//! path = "cbv.psi"
//! values = [1.0, 1.5, 2.25, 3.0, 4.0, 5.0]
//! [[objective]]                           # sum of weight x metric (/ nominal)
//! metric = "oscillation_p2"
//! normalise = true                        # paper III eq. 32
//! [[constraint]]                          # implicit, by penalty
//! metric = "p_max"
//! max = 250e5
//! [[load_case]]                           # several load cases summed (eq. 34)
//! name = "full"
//! set = { "geometry.mass" = 5000.0 }
//! ```
//!
//! The objective of a design x is, summed over the load cases,
//! `sum_terms weight m(x) / m(nominal)` (`normalise`) or `weight m(x)`, plus
//! for each violated constraint `penalty ((m - limit)/|limit|)^2`. The
//! nominal design is the model's values of the variables after `[set]`.
//! Discrete variables are optimised as a continuous index rounded to the
//! nearest listed value. A design whose run fails is the worst (+inf).

use engine::optimize::{minimize, ComplexRf, Evaluation};
use engine::sim::{Model, ModelStream, RunOptions};
use rayon::prelude::*;
use serde::Deserialize;
use std::collections::BTreeMap;

/// A design variable.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    /// Dotted parameter path.
    pub path: String,
    /// Lower bound (continuous).
    pub min: Option<f64>,
    /// Upper bound (continuous).
    pub max: Option<f64>,
    /// The allowed values (discrete).
    pub values: Option<Vec<f64>>,
}

/// One term of the objective.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Term {
    /// Metric name.
    pub metric: String,
    /// Weight (default 1).
    #[serde(default = "one")]
    pub weight: f64,
    /// Divide by the nominal design's value (paper III eq. 32).
    #[serde(default)]
    pub normalise: bool,
    /// Use 1 − the metric (paper III eq. 33's 1 − ξ̄_cbv, zero when the
    /// CBV is fully open).
    #[serde(default)]
    pub complement: bool,
}

/// A constraint on a metric, by penalty.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Constraint {
    /// Metric name.
    pub metric: String,
    /// Upper limit.
    pub max: Option<f64>,
    /// Lower limit.
    pub min: Option<f64>,
    /// Penalty weight (default 100).
    #[serde(default = "hundred")]
    pub penalty: f64,
}

/// A load case: settings applied on top of `[set]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LoadCase {
    /// Name (for the output columns).
    pub name: String,
    /// Its settings.
    #[serde(default)]
    pub set: BTreeMap<String, f64>,
}

fn one() -> f64 {
    1.0
}
fn hundred() -> f64 {
    100.0
}
fn default_evaluations() -> usize {
    200
}
fn default_seed() -> u64 {
    1
}

/// An optimisation file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OptimizationFile {
    /// Name.
    pub name: String,
    /// Model name.
    pub model: String,
    /// One line of description.
    #[serde(default)]
    pub description: Option<String>,
    /// Seed of the method's stream.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Most evaluations (each runs every load case).
    #[serde(default = "default_evaluations")]
    pub max_evaluations: usize,
    /// Points of the complex (default 2 n, at least 4).
    #[serde(default)]
    pub points: Option<usize>,
    /// Fixed settings.
    #[serde(default)]
    pub set: BTreeMap<String, f64>,
    /// Design variables.
    #[serde(default)]
    pub variable: Vec<Variable>,
    /// Objective terms.
    #[serde(default)]
    pub objective: Vec<Term>,
    /// Constraints.
    #[serde(default)]
    pub constraint: Vec<Constraint>,
    /// Load cases (default: one, with no settings).
    #[serde(default)]
    pub load_case: Vec<LoadCase>,
    /// How a violated constraint counts: `penalty` (default: a quadratic
    /// penalty added) or `unit` (paper III §5.2.1: the load case's error is
    /// 1, i.e. each of its objective terms counts as its weight).
    #[serde(default)]
    pub violation: Violation,
    /// The minimum-load search of paper III §5.2.2 (optional).
    pub load_search: Option<LoadSearch>,
}

/// How a violated constraint enters the objective.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Violation {
    /// A penalty `penalty ((m - limit)/|limit|)^2` is added.
    #[default]
    Penalty,
    /// The load case's error is 1 (paper III §5.2.1).
    Unit,
}

/// Paper III §5.2.2: "the minimum load is identified by running the
/// optimization procedure a number of times, each time reducing the
/// minimum load until it is no longer possible to find a design that works
/// for both maximum and minimum load". The load case `case` gets `path` =
/// `from`, `from − step`, ... down to `to`; the search stops at the first
/// load whose best design violates a constraint.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LoadSearch {
    /// The load case whose load is lowered.
    pub case: String,
    /// Its load parameter (e.g. `geometry.mass`).
    pub path: String,
    /// First (highest) load tried.
    pub from: f64,
    /// Decrement (> 0).
    pub step: f64,
    /// Lowest load tried.
    pub to: f64,
}

/// The `model` key of an optimisation file's text.
pub fn model_name(text: &str, origin: &str) -> Result<String, String> {
    text.parse::<toml::Table>()
        .map_err(|e| format!("{origin}: {}", e.to_string().replace('\n', " ")))?
        .get("model")
        .and_then(|m| m.as_str().map(String::from))
        .ok_or_else(|| format!("{origin}: no `model = \"NAME\"`"))
}

/// Parses and checks an optimisation file against `model`.
pub fn parse(text: &str, origin: &str, model: &dyn Model) -> Result<OptimizationFile, String> {
    let mut f: OptimizationFile =
        toml::from_str(text).map_err(|e| format!("{origin}: {}", e.to_string().replace('\n', " ")))?;
    if f.model != model.name() {
        return Err(format!("{origin}: model `{}` is not `{}`", f.model, model.name()));
    }
    if f.variable.is_empty() {
        return Err(format!("{origin}: no [[variable]]"));
    }
    if f.objective.is_empty() {
        return Err(format!("{origin}: no [[objective]]"));
    }
    let params = model.parameters();
    let known = |p: &str| params.iter().find(|e| e.path == p);
    for v in &f.variable {
        let e = known(&v.path).ok_or_else(|| {
            format!(
                "{origin}: variable `{}` is not a parameter of `{}`",
                v.path, f.model
            )
        })?;
        match (&v.values, v.min, v.max) {
            (Some(vals), None, None) if !vals.is_empty() => {
                if let Some(bad) = vals
                    .iter()
                    .find(|x| !(x.is_finite() && **x >= e.info.min && **x <= e.info.max))
                {
                    return Err(format!(
                        "{origin}: variable `{}`: value {bad} outside [{}, {}]",
                        v.path, e.info.min, e.info.max
                    ));
                }
            }
            (None, Some(lo), Some(hi)) if lo < hi && lo >= e.info.min && hi <= e.info.max => {}
            _ => {
                return Err(format!(
                    "{origin}: variable `{}` needs either `values` or `min` < `max` within [{}, {}]",
                    v.path, e.info.min, e.info.max
                ))
            }
        }
    }
    let metrics: Vec<&str> = model.metrics().iter().map(|m| m.name).collect();
    for m in f
        .objective
        .iter()
        .map(|t| &t.metric)
        .chain(f.constraint.iter().map(|c| &c.metric))
    {
        if !metrics.contains(&m.as_str()) {
            return Err(format!(
                "{origin}: `{m}` is not a metric of `{}` (`cranesim metrics {}`)",
                f.model, f.model
            ));
        }
    }
    if let Some(ls) = &f.load_search {
        if !f.load_case.iter().any(|c| c.name == ls.case) {
            return Err(format!(
                "{origin}: [load_search] `case` = `{}` names no [[load_case]]",
                ls.case
            ));
        }
        let e = known(&ls.path).ok_or_else(|| {
            format!(
                "{origin}: [load_search] `path` = `{}` is not a parameter of `{}`",
                ls.path, f.model
            )
        })?;
        let ok = ls.step > 0.0
            && ls.step.is_finite()
            && ls.to <= ls.from
            && ls.to >= e.info.min
            && ls.from <= e.info.max
            && (ls.from - ls.to) / ls.step <= 1000.0;
        if !ok {
            return Err(format!(
                "{origin}: [load_search] needs `step` > 0 and `to` <= `from` within [{}, {}], at most 1000 steps",
                e.info.min, e.info.max
            ));
        }
    }
    if f.load_case.is_empty() {
        f.load_case.push(LoadCase {
            name: "case".into(),
            set: BTreeMap::new(),
        });
    }
    crate::optimize_check::check(&f, model).map_err(|e| format!("{origin}: {e}"))?;
    Ok(f)
}

/// Per load case, metric name to value (empty: the run failed).
pub type CaseMetrics = Vec<BTreeMap<String, f64>>;

/// The result of an optimisation.
pub struct OptimizationResult {
    /// Every evaluation (design values in the variables' units).
    pub history: Vec<(Evaluation, Vec<f64>)>,
    /// Per evaluation (same order), per load case, the metric values the
    /// objective and constraints read (empty for a failed run).
    pub metrics: Vec<CaseMetrics>,
    /// Best design (path, value).
    pub best: Vec<(String, f64)>,
    /// Best objective.
    pub best_objective: f64,
    /// Whether the method converged.
    pub converged: bool,
}

impl OptimizationFile {
    /// Design values of the internal coordinates `u` (discrete: index rounded).
    fn design(&self, u: &[f64]) -> Vec<f64> {
        self.variable
            .iter()
            .zip(u)
            .map(|(v, &x)| match &v.values {
                Some(vals) => vals[(x.round().max(0.0) as usize).min(vals.len() - 1)],
                None => x,
            })
            .collect()
    }

    /// Bounds of the internal coordinates.
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.variable
            .iter()
            .map(|v| match &v.values {
                Some(vals) => (-0.49, vals.len() as f64 - 0.51),
                None => (v.min.unwrap_or(0.0), v.max.unwrap_or(1.0)),
            })
            .unzip()
    }

    /// Metric values per load case of a design (NaN on a failed run).
    /// The load cases run in parallel: the method's reflections are
    /// sequential, so this is what keeps a second core busy after the
    /// initial complex (the results do not depend on it).
    fn evaluate(&self, model: &dyn Model, design: &[f64]) -> Vec<BTreeMap<String, f64>> {
        self.load_case
            .par_iter()
            .map(|case| {
                let mut ov: Vec<(String, f64)> = self.set.iter().map(|(k, v)| (k.clone(), *v)).collect();
                ov.extend(case.set.iter().map(|(k, v)| (k.clone(), *v)));
                ov.extend(
                    self.variable
                        .iter()
                        .zip(design)
                        .map(|(v, &x)| (v.path.clone(), x)),
                );
                match model.simulate(&ov, &RunOptions::recording(None)) {
                    Ok(out) => out
                        .metrics
                        .iter()
                        .map(|m| (m.name.to_string(), m.value))
                        .collect(),
                    Err(_) => BTreeMap::new(),
                }
            })
            .collect()
    }

    /// The objective of metric values `m` against the nominal `nominal`.
    fn objective(&self, m: &[BTreeMap<String, f64>], nominal: &[BTreeMap<String, f64>]) -> f64 {
        let mut total = 0.0;
        for (case, nom) in m.iter().zip(nominal) {
            if self.violation == Violation::Unit && !self.case_feasible(case) {
                // Paper III §5.2.1: the error of a violating design is 1.
                total += self.objective.iter().map(|t| t.weight).sum::<f64>();
                continue;
            }
            for t in &self.objective {
                let raw = *case.get(&t.metric).unwrap_or(&f64::NAN);
                let v = if t.complement { 1.0 - raw } else { raw };
                let scale = if t.normalise {
                    *nom.get(&t.metric).unwrap_or(&f64::NAN)
                } else {
                    1.0
                };
                total += t.weight * v / scale;
            }
            if self.violation == Violation::Unit {
                continue;
            }
            for c in &self.constraint {
                let v = *case.get(&c.metric).unwrap_or(&f64::NAN);
                for (limit, over) in [
                    (c.max, v - c.max.unwrap_or(0.0)),
                    (c.min, c.min.unwrap_or(0.0) - v),
                ] {
                    if let Some(l) = limit {
                        if over > 0.0 {
                            total += c.penalty * (over / l.abs().max(f64::MIN_POSITIVE)).powi(2);
                        }
                    }
                }
            }
        }
        total
    }

    /// Whether metric values `m` (per load case) satisfy every constraint
    /// in every case (a failed run does not).
    pub fn feasible(&self, m: &[BTreeMap<String, f64>]) -> bool {
        m.len() == self.load_case.len() && m.iter().all(|case| self.case_feasible(case))
    }

    /// Whether one load case's metrics (empty: the run failed) satisfy
    /// every constraint.
    fn case_feasible(&self, case: &BTreeMap<String, f64>) -> bool {
        !case.is_empty()
            && self.constraint.iter().all(|c| {
                case.get(&c.metric).is_some_and(|v| {
                    v.is_finite() && c.max.is_none_or(|l| *v <= l) && c.min.is_none_or(|l| *v >= l)
                })
            })
    }

    /// Runs the optimisation of `model`.
    pub fn run(&self, model: &dyn Model) -> OptimizationResult {
        // The nominal design: the model's values of the variables after [set].
        let mut defaults = model.parameters();
        let mut prm_values: BTreeMap<String, f64> = defaults.drain(..).map(|e| (e.path, e.value)).collect();
        prm_values.extend(self.set.clone());
        let nominal_design: Vec<f64> = self.variable.iter().map(|v| prm_values[&v.path]).collect();
        let nominal = self.evaluate(model, &nominal_design);
        let (lo, hi) = self.bounds();
        let opts = ComplexRf {
            points: self.points,
            max_evaluations: self.max_evaluations,
            // Unit violation: a design violating in every case scores the
            // sum of the weights over the cases (see `objective`).
            penalty: (self.violation == Violation::Unit)
                .then(|| self.load_case.len() as f64 * self.objective.iter().map(|t| t.weight).sum::<f64>()),
            ..ComplexRf::default()
        };
        let mut stream = ModelStream::new(self.seed, 0);
        // Each design's metrics, kept for the evaluations file (a design
        // always gives the same metrics, so its first evaluation stands).
        let seen: std::sync::Mutex<Vec<(Vec<f64>, CaseMetrics)>> = Default::default();
        let objective_of = |u: &[f64]| {
            let design = self.design(u);
            let m = self.evaluate(model, &design);
            let f = self.objective(&m, &nominal);
            seen.lock().expect("not poisoned").push((design, m));
            f
        };
        let outcome = minimize(
            &opts,
            &lo,
            &hi,
            |us| us.par_iter().map(|u| objective_of(u)).collect(),
            objective_of,
            || stream.uniform(),
        );
        let best = self
            .variable
            .iter()
            .map(|v| v.path.clone())
            .zip(self.design(&outcome.best))
            .collect();
        let history: Vec<(Evaluation, Vec<f64>)> = outcome
            .history
            .iter()
            .map(|e| (e.clone(), self.design(&e.x)))
            .collect();
        let seen = seen.into_inner().expect("not poisoned");
        let metrics = history
            .iter()
            .map(|(_, d)| {
                seen.iter()
                    .find(|(x, _)| x == d)
                    .map(|(_, m)| m.clone())
                    .unwrap_or_default()
            })
            .collect();
        OptimizationResult {
            history,
            metrics,
            best,
            best_objective: outcome.best_f,
            converged: outcome.converged,
        }
    }
}

/// One optimisation of a minimum-load search.
pub struct SearchStep {
    /// The minimum load tried (NaN without a search).
    pub load: f64,
    /// The optimisation at that load.
    pub result: OptimizationResult,
    /// Whether its best design satisfies every constraint in every case.
    pub feasible: bool,
}

impl OptimizationResult {
    /// The index of the best evaluation.
    pub fn best_index(&self) -> Option<usize> {
        (0..self.history.len()).min_by(|&a, &b| self.history[a].0.f.total_cmp(&self.history[b].0.f))
    }
}

impl OptimizationFile {
    /// Runs the optimisation, or with `[load_search]` one per load from
    /// `from` down until the best design is infeasible (or `to` is passed);
    /// the steps in order.
    pub fn search(&self, model: &dyn Model) -> Vec<SearchStep> {
        let step = |f: &OptimizationFile, load: f64| {
            let result = f.run(model);
            let feasible = result
                .best_index()
                .is_some_and(|i| f.feasible(&result.metrics[i]));
            SearchStep {
                load,
                result,
                feasible,
            }
        };
        let Some(ls) = &self.load_search else {
            return vec![step(self, f64::NAN)];
        };
        let mut steps = Vec::new();
        let mut k = 0u32;
        loop {
            let load = ls.from - ls.step * k as f64;
            if load < ls.to - 1e-9 * ls.step.abs() {
                break;
            }
            let mut f = self.clone();
            for c in f.load_case.iter_mut().filter(|c| c.name == ls.case) {
                c.set.insert(ls.path.clone(), load);
            }
            let s = step(&f, load);
            let stop = !s.feasible;
            steps.push(s);
            if stop {
                break;
            }
            k += 1;
        }
        steps
    }
}

/// Writes every evaluation to `path` (Parquet): `evaluation`, `iteration`,
/// each variable (its unit from the model), `objective`, the metrics the
/// objective and constraints read per load case, and `feasible`; the file
/// text in the metadata `cranesim.optimization`.
pub fn write_evaluations(
    path: &std::path::Path,
    steps: &[SearchStep],
    f: &OptimizationFile,
    model: &dyn Model,
    text: &str,
) -> Result<(), String> {
    let loads: Vec<f64> = steps
        .iter()
        .flat_map(|s| std::iter::repeat_n(s.load, s.result.history.len()))
        .collect();
    let r = &OptimizationResult {
        history: steps.iter().flat_map(|s| s.result.history.clone()).collect(),
        metrics: steps.iter().flat_map(|s| s.result.metrics.clone()).collect(),
        best: Vec::new(),
        best_objective: f64::NAN,
        converged: false,
    };
    use arrow_array::{ArrayRef, Float64Array, RecordBatch, UInt64Array};
    use arrow_schema::{DataType, Field, Schema};
    use std::sync::Arc;
    let params = model.parameters();
    let mut fields = vec![
        Field::new("evaluation", DataType::UInt64, false),
        Field::new("iteration", DataType::UInt64, false),
    ];
    for v in &f.variable {
        let unit = params
            .iter()
            .find(|e| e.path == v.path)
            .map_or("", |e| e.info.unit);
        fields.push(engine::output::field_with_unit(
            &v.path,
            unit,
            "design variable",
            false,
        ));
    }
    fields.push(engine::output::field_with_unit(
        "objective",
        "-",
        "objective (+inf: the run failed)",
        false,
    ));
    // The metrics the objective and constraints read, per load case
    // (`metric@case` with several cases), null for a failed run.
    let mut read: Vec<&str> = Vec::new();
    for m in f
        .objective
        .iter()
        .map(|t| &t.metric)
        .chain(f.constraint.iter().map(|c| &c.metric))
    {
        if !read.contains(&m.as_str()) {
            read.push(m);
        }
    }
    let units: BTreeMap<&str, &str> = model.metrics().iter().map(|m| (m.name, m.unit)).collect();
    let mut metric_cols: Vec<(usize, &str)> = Vec::new();
    for (c, case) in f.load_case.iter().enumerate() {
        for m in &read {
            let name = if f.load_case.len() > 1 {
                format!("{m}@{}", case.name)
            } else {
                m.to_string()
            };
            fields.push(engine::output::field_with_unit(
                &name,
                units.get(m).copied().unwrap_or(""),
                &format!("metric {m} of load case {}", case.name),
                true,
            ));
            metric_cols.push((c, m));
        }
    }
    fields.push(Field::new("feasible", DataType::Boolean, false));
    if let Some(ls) = &f.load_search {
        fields.push(engine::output::field_with_unit(
            "search_load",
            params
                .iter()
                .find(|e| e.path == ls.path)
                .map_or("", |e| e.info.unit),
            &format!(
                "{} of load case {} in this step of the minimum-load search",
                ls.path, ls.case
            ),
            false,
        ));
    }
    let schema = Arc::new(Schema::new(fields));
    let mut cols: Vec<ArrayRef> = vec![
        Arc::new(UInt64Array::from_iter_values(0..r.history.len() as u64)),
        Arc::new(UInt64Array::from_iter_values(
            r.history.iter().map(|(e, _)| e.iteration as u64),
        )),
    ];
    for i in 0..f.variable.len() {
        cols.push(Arc::new(Float64Array::from_iter_values(
            r.history.iter().map(|(_, d)| d[i]),
        )));
    }
    cols.push(Arc::new(Float64Array::from_iter_values(
        r.history.iter().map(|(e, _)| e.f),
    )));
    for (c, m) in &metric_cols {
        cols.push(Arc::new(Float64Array::from(
            r.metrics
                .iter()
                .map(|cases| {
                    cases
                        .get(*c)
                        .and_then(|x| x.get(*m))
                        .copied()
                        .filter(|v| v.is_finite())
                })
                .collect::<Vec<_>>(),
        )));
    }
    cols.push(Arc::new(arrow_array::BooleanArray::from(
        r.metrics
            .iter()
            .map(|cases| f.feasible(cases))
            .collect::<Vec<_>>(),
    )));
    if f.load_search.is_some() {
        cols.push(Arc::new(Float64Array::from(loads)));
    }
    let batch = RecordBatch::try_new(schema.clone(), cols).map_err(|e| e.to_string())?;
    let meta = vec![
        (
            "cranesim.version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        ("cranesim.optimization".to_string(), text.to_string()),
        ("cranesim.model".to_string(), f.model.clone()),
    ];
    let mut out = engine::output::ParquetFile::create(path, &schema, &meta)?;
    out.write(&batch)?;
    out.finish()
}

/// The best design as a `[set]` table.
pub fn best_as_toml(r: &OptimizationResult, f: &OptimizationFile) -> String {
    let mut s = format!(
        "# Best design of `{}` (model {}): objective {:.6e}, {} evaluations{}\n[set]\n",
        f.name,
        f.model,
        r.best_objective,
        r.history.len(),
        if r.converged {
            ", converged"
        } else {
            ", not converged"
        }
    );
    for (p, v) in &r.best {
        s += &format!("\"{p}\" = {v:e}\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = r#"
name = "psi"
model = "boom"
max_evaluations = 40
[[variable]]
path = "cbv.psi"
values = [1.0, 1.5, 2.25, 3.0, 4.0, 5.0]
[[objective]]
metric = "oscillation_p2"
normalise = true
"#;

    /// The lowering oscillation grows with the pilot ratio (paper III §4.4,
    /// tested in the boom): minimising it picks the smallest ratio, 1.
    #[test]
    fn picks_the_pilot_ratio_with_the_least_oscillation() {
        let model = crate::models::find("boom").unwrap();
        let f = parse(FILE, "t.toml", model).unwrap();
        let r = f.run(model);
        assert_eq!(
            r.best,
            vec![("cbv.psi".to_string(), 1.0)],
            "{}",
            best_as_toml(&r, &f)
        );
        assert!(
            r.best_objective < 0.5,
            "normalised by psi = 3: {}",
            r.best_objective
        );
        // Deterministic for the seed.
        let again = f.run(model);
        assert_eq!(again.best, r.best);
        assert_eq!(again.history.len(), r.history.len());
    }

    #[test]
    fn bad_files_are_refused_in_one_line() {
        let model = crate::models::find("boom").unwrap();
        for (text, want) in [
            (FILE.replace("cbv.psi", "cbv.pzi"), "not a parameter"),
            (FILE.replace("oscillation_p2", "nosuch"), "not a metric"),
            (
                FILE.replace("values = [1.0, 1.5, 2.25, 3.0, 4.0, 5.0]", "min = 3.0\nmax = 2.0"),
                "needs either",
            ),
            (format!("{FILE}\nbogus = 1\n"), "bogus"),
            (
                FILE.replace("model = \"boom\"", "model = \"c2\""),
                "is not `boom`",
            ),
        ] {
            let e = parse(&text, "t.toml", model).unwrap_err();
            assert!(e.contains(want) && !e.contains('\n'), "{e}");
        }
    }

    fn case(pairs: &[(&str, f64)]) -> BTreeMap<String, f64> {
        pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
    }

    /// Paper III §5.2.1 and eq. 33-34 on hand-made metric values: a case
    /// violating a constraint has error 1 (its terms count their weights),
    /// a feasible one 0.5 O/O_nom + 0.5 (1 - xi) per term weights; the
    /// default `penalty` mode adds 100 ((m - limit)/limit)^2 instead.
    #[test]
    fn unit_violation_and_complement_follow_eq_33_and_34() {
        let model = crate::models::find("boom").unwrap();
        let text = format!(
            "violation = \"unit\"\n{FILE}[[constraint]]\nmetric = \"p3_lowering\"\nmax = 180e5\n\n[[objective]]\nmetric = \"cbv_opening_lowering\"\ncomplement = true\nweight = 0.5\n"
        );
        let text = text.replace("normalise = true", "normalise = true\nweight = 0.5");
        let f = parse(&text, "t.toml", model).unwrap();
        let nominal = vec![case(&[
            ("oscillation_p2", 4.0),
            ("cbv_opening_lowering", 0.2),
            ("p3_lowering", 1e7),
        ])];
        let ok = vec![case(&[
            ("oscillation_p2", 2.0),
            ("cbv_opening_lowering", 0.6),
            ("p3_lowering", 1.7e7),
        ])];
        let e = f.objective(&ok, &nominal);
        assert!((e - (0.5 * 2.0 / 4.0 + 0.5 * (1.0 - 0.6))).abs() < 1e-12, "{e}");
        let violated = vec![case(&[
            ("oscillation_p2", 0.1),
            ("cbv_opening_lowering", 1.0),
            ("p3_lowering", 1.9e7),
        ])];
        assert_eq!(f.objective(&violated, &nominal), 1.0);
        assert!(!f.feasible(&violated) && f.feasible(&ok));
        let mut g = f.clone();
        g.violation = Violation::Penalty;
        let p = g.objective(&violated, &nominal);
        let want = 0.5 * 0.1 / 4.0 + 0.0 + 100.0 * (0.1e7 / 1.8e7f64).powi(2);
        assert!((p - want).abs() < 1e-12, "{p} vs {want}");
    }

    #[test]
    fn bad_load_searches_are_refused() {
        let model = crate::models::find("boom").unwrap();
        let base = format!(
            "{FILE}[[load_case]]\nname = \"min\"\nset = {{ \"geometry.mass\" = 4000.0 }}\n[load_search]\n"
        );
        for (search, want) in [
            (
                "case = \"low\"\npath = \"geometry.mass\"\nfrom = 4000.0\nstep = 500.0\nto = 500.0",
                "names no [[load_case]]",
            ),
            (
                "case = \"min\"\npath = \"geometry.maas\"\nfrom = 4000.0\nstep = 500.0\nto = 500.0",
                "not a parameter",
            ),
            (
                "case = \"min\"\npath = \"geometry.mass\"\nfrom = 4000.0\nstep = 0.0\nto = 500.0",
                "`step` > 0",
            ),
            (
                "case = \"min\"\npath = \"geometry.mass\"\nfrom = 400.0\nstep = 50.0\nto = 500.0",
                "`to` <= `from`",
            ),
        ] {
            let e = parse(&format!("{base}{search}\n"), "t.toml", model).unwrap_err();
            assert!(e.contains(want) && !e.contains('\n'), "{e}");
        }
    }
}
