//! The channel-map TOML: which file column is which model channel, in which unit.

use super::units;
use super::{ChannelMap, ChannelSpec, GapPolicy, ModelChannels, OutlierPolicy};
use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;

/// Default shortest accepted experiment, s.
pub const DEFAULT_MIN_DURATION: f64 = 2.0;
/// Default time column when the map does not name one.
pub const DEFAULT_TIME_COLUMN: &str = "t";
/// Default experiment column of the derived map.
pub const DEFAULT_EXPERIMENT_COLUMN: &str = "experiment";

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    time: Option<Spanned<RawSpec>>,
    experiment: Option<Spanned<String>>,
    #[serde(default)]
    inputs: BTreeMap<String, Spanned<RawSpec>>,
    #[serde(default)]
    outputs: BTreeMap<String, Spanned<RawSpec>>,
    options: Option<RawOptions>,
    #[serde(default)]
    settings: BTreeMap<String, Spanned<RawSpec>>,
    #[serde(default)]
    experiments: BTreeMap<String, BTreeMap<String, Spanned<f64>>>,
}

#[derive(Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a table like { column = \"p_piston\", unit = \"bar\" }"
)]
struct RawSpec {
    column: Spanned<String>,
    unit: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOptions {
    gaps: Option<Spanned<String>>,
    outliers: Option<Spanned<String>>,
    min_duration: Option<Spanned<f64>>,
}

/// 1-based line and column of byte `offset` in `text`.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

fn at(text: &str, origin: &str, span: std::ops::Range<usize>, msg: impl std::fmt::Display) -> String {
    let (l, c) = line_col(text, span.start);
    format!("channel map {origin}:{l}:{c}: {msg}")
}

impl GapPolicy {
    /// The policy named `s` in the channel map.
    pub fn parse(s: &str) -> Option<GapPolicy> {
        match s {
            "error" => Some(GapPolicy::Error),
            "interpolate" => Some(GapPolicy::Interpolate),
            "mask" => Some(GapPolicy::Mask),
            _ => None,
        }
    }

    /// The name used in the channel map.
    pub fn as_str(&self) -> &'static str {
        match self {
            GapPolicy::Error => "error",
            GapPolicy::Interpolate => "interpolate",
            GapPolicy::Mask => "mask",
        }
    }
}

impl OutlierPolicy {
    /// The policy named `s` in the channel map.
    pub fn parse(s: &str) -> Option<OutlierPolicy> {
        match s {
            "error" => Some(OutlierPolicy::Error),
            "mask" => Some(OutlierPolicy::Mask),
            _ => None,
        }
    }
}

/// Parses a channel-map TOML (`origin` names it in messages, e.g. its path).
///
/// Unknown keys are rejected; every error is one line `channel map
/// ORIGIN:LINE:COLUMN: what is wrong and what is allowed`. Channel names and
/// unit/quantity agreement are checked against the model by
/// [`check_channel_map`] (done by `load_measured`).
pub fn parse_channel_map(text: &str, origin: &str) -> Result<ChannelMap, String> {
    parse(text, origin).map_err(super::one_line)
}

/// [`parse_channel_map`] before the message is put on one line.
fn parse(text: &str, origin: &str) -> Result<ChannelMap, String> {
    let raw: RawMap = toml::from_str(text).map_err(|e| {
        let msg = e.message().trim().replace('\n', " ");
        match e.span() {
            Some(span) => at(text, origin, span, msg),
            None => format!("channel map {origin}: {msg}"),
        }
    })?;

    let spec = |kind: &str, name: &str, s: &Spanned<RawSpec>| -> Result<ChannelSpec, String> {
        let r = s.get_ref();
        let column = r.column.get_ref().trim().to_string();
        if column.is_empty() {
            return Err(at(
                text,
                origin,
                r.column.span(),
                format!("{kind} `{name}`: column name is empty"),
            ));
        }
        let unit = r.unit.get_ref().trim().to_string();
        if !units::is_known_unit(&unit) {
            return Err(at(
                text,
                origin,
                r.unit.span(),
                format!(
                    "{kind} `{name}` (column `{column}`): {}",
                    units::unknown_unit_message(&unit)
                ),
            ));
        }
        Ok(ChannelSpec {
            name: name.to_string(),
            column,
            unit,
        })
    };

    let time = match &raw.time {
        Some(s) => {
            let t = spec("time", "time", s)?;
            if let Err(e) = units::conversion(&t.unit, "s") {
                return Err(at(
                    text,
                    origin,
                    s.get_ref().unit.span(),
                    format!("time (column `{}`): {e}", t.column),
                ));
            }
            t
        }
        None => ChannelSpec {
            name: "time".into(),
            column: DEFAULT_TIME_COLUMN.into(),
            unit: "s".into(),
        },
    };

    let experiment = match &raw.experiment {
        Some(e) => {
            let c = e.get_ref().trim().to_string();
            if c.is_empty() {
                return Err(at(
                    text,
                    origin,
                    e.span(),
                    "experiment: column name is empty (omit the key for a file with one experiment)",
                ));
            }
            if c == time.column {
                return Err(at(
                    text,
                    origin,
                    e.span(),
                    format!("experiment column `{c}` is also the time column"),
                ));
            }
            Some(c)
        }
        None => None,
    };

    let mut inputs = Vec::new();
    for (name, s) in &raw.inputs {
        inputs.push(spec("input", name, s)?);
    }
    let mut outputs = Vec::new();
    for (name, s) in &raw.outputs {
        outputs.push(spec("output", name, s)?);
    }
    // Two channels read from one column: one of them is mislabelled, and
    // the diagnosis would see a sensor offset or a cause that is not there.
    let mut read: Vec<(String, &str, &String)> = vec![(time.column.clone(), "time", &time.name)];
    for (kind, table) in [("input", &raw.inputs), ("output", &raw.outputs)] {
        for (name, s) in table {
            let column = s.get_ref().column.get_ref().trim().to_string();
            if let Some((_, other_kind, other)) = read.iter().find(|(c, _, _)| *c == column) {
                return Err(at(
                    text,
                    origin,
                    s.get_ref().column.span(),
                    format!(
                        "{kind} `{name}` reads column `{column}`, which {other_kind} `{other}` reads too; each channel needs its own column"
                    ),
                ));
            }
            read.push((column, kind, name));
        }
    }
    // No [inputs] or [outputs] table: the columns named like the model's
    // channels, in SI, as without a map (issue 11 item 3), filled in by
    // [`complete_from_columns`] once the file's columns are known.

    let mut settings = Vec::new();
    for (path, s) in &raw.settings {
        let c = spec("setting", path, s)?;
        settings.push(super::SettingSpec {
            path: c.name,
            column: c.column,
            unit: c.unit,
        });
    }
    let mut experiment_settings = Vec::new();
    for (name, table) in &raw.experiments {
        let mut values = Vec::new();
        for (path, v) in table {
            if !v.get_ref().is_finite() {
                return Err(at(
                    text,
                    origin,
                    v.span(),
                    format!(
                        "experiments.\"{name}\".\"{path}\" = {} is not a finite number",
                        v.get_ref()
                    ),
                ));
            }
            values.push((path.clone(), *v.get_ref()));
        }
        experiment_settings.push((name.clone(), values));
    }

    let mut gaps = GapPolicy::Error;
    let mut outliers = OutlierPolicy::Error;
    let mut min_duration = DEFAULT_MIN_DURATION;
    if let Some(o) = &raw.options {
        if let Some(g) = &o.gaps {
            gaps = GapPolicy::parse(g.get_ref().trim()).ok_or_else(|| {
                at(
                    text,
                    origin,
                    g.span(),
                    format!("options.gaps = \"{}\" is not a gap policy; allowed: \"error\" (default), \"interpolate\", \"mask\"", g.get_ref()),
                )
            })?;
        }
        if let Some(g) = &o.outliers {
            outliers = OutlierPolicy::parse(g.get_ref().trim()).ok_or_else(|| {
                at(
                    text,
                    origin,
                    g.span(),
                    format!("options.outliers = \"{}\" is not an outlier policy; allowed: \"error\" (default: refuse isolated spikes and implausible values), \"mask\" (exclude them from the residuals)", g.get_ref()),
                )
            })?;
        }
        if let Some(d) = &o.min_duration {
            let v = *d.get_ref();
            if !(v.is_finite() && v >= 0.0) {
                return Err(at(
                    text,
                    origin,
                    d.span(),
                    format!("options.min_duration = {v} must be a duration in s >= 0 (default {DEFAULT_MIN_DURATION})"),
                ));
            }
            min_duration = v;
        }
    }

    Ok(ChannelMap {
        time,
        experiment,
        inputs,
        outputs,
        gaps,
        outliers,
        min_duration,
        settings,
        experiment_settings,
    })
}

/// Levenshtein distance of two names (by characters).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        for j in 1..=b.len() {
            let sub = prev[j - 1] + usize::from(a[i - 1] != b[j - 1]);
            cur[j] = sub.min(prev[j] + 1).min(cur[j - 1] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The candidate nearest to `name` if it is plausibly a typo of it.
pub fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_lowercase();
    candidates
        .into_iter()
        .map(|c| (edit_distance(&lower, &c.to_lowercase()), c))
        .filter(|(d, c)| *d <= 2.max(c.chars().count() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn names(list: &[(String, String)]) -> String {
    list.iter()
        .map(|(n, u)| format!("{n} [{u}]"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Checks `map` against what the model accepts: every channel is a model
/// channel of its kind and its unit converts to the channel's SI unit.
pub fn check_channel_map(map: &ChannelMap, model: &ModelChannels) -> Result<(), String> {
    if map.inputs.is_empty() {
        return Err(format!(
            "channel map: no input mapped; model inputs: {}",
            names(&model.inputs)
        ));
    }
    if map.outputs.is_empty() {
        return Err(format!(
            "channel map: no output mapped; model outputs: {}",
            names(&model.outputs)
        ));
    }
    if let Err(e) = units::conversion(&map.time.unit, "s") {
        return Err(format!("channel map: time (column `{}`): {e}", map.time.column));
    }
    for (kind, specs, known, other, other_kind) in [
        ("input", &map.inputs, &model.inputs, &model.outputs, "output"),
        ("output", &map.outputs, &model.outputs, &model.inputs, "input"),
    ] {
        let mut seen: Vec<&str> = Vec::new();
        for s in specs.iter() {
            if seen.contains(&s.name.as_str()) {
                return Err(format!("channel map: {kind} `{}` is mapped twice", s.name));
            }
            seen.push(&s.name);
            let Some((_, si)) = known.iter().find(|(n, _)| *n == s.name) else {
                let section = if kind == "input" { "[inputs]" } else { "[outputs]" };
                let hint = if other.iter().any(|(n, _)| *n == s.name) {
                    format!(" (it is a model {other_kind}: move it to [{other_kind}s])")
                } else if let Some(n) = nearest(&s.name, known.iter().map(|(n, _)| n.as_str())) {
                    format!(" (did you mean `{n}`?)")
                } else {
                    String::new()
                };
                return Err(format!(
                    "channel map {section}: `{}` (column `{}`) is not a model {kind}{hint}; model {kind}s: {}",
                    s.name,
                    s.column,
                    names(known)
                ));
            };
            if let Err(e) = units::conversion(&s.unit, si) {
                return Err(format!(
                    "channel map: {kind} `{}` (column `{}`, unit `{}`): {e}",
                    s.name, s.column, s.unit
                ));
            }
        }
    }
    super::settings::check(map, model).map_err(|e| format!("channel map: {e}"))
}

/// The channels of `known` (name, SI unit) that `columns` carry under
/// their own names, in SI; an error naming the `kind` ("input" or
/// "output") when none does. `context` says why names are needed.
fn named_like(
    known: &[(String, String)],
    columns: &[String],
    kind: &str,
    context: &str,
) -> Result<Vec<ChannelSpec>, String> {
    let got: Vec<ChannelSpec> = known
        .iter()
        .filter(|(n, _)| columns.iter().any(|c| c == n))
        .map(|(n, u)| ChannelSpec {
            name: n.clone(),
            column: n.clone(),
            unit: u.clone(),
        })
        .collect();
    if got.is_empty() {
        let list = columns
            .iter()
            .map(|c| format!("`{c}`"))
            .collect::<Vec<_>>()
            .join(", ");
        return Err(format!(
            "no column is named like a model {kind} ({}); columns: {list}; {context} the columns must carry the model channel names in SI units — give a channel map with an [{kind}s] table",
            names(known)
        ));
    }
    Ok(got)
}

/// Fills in what a channel map leaves out (issue 11 item 3: any section
/// may be omitted and then defaults as without a map): no [inputs] or no
/// [outputs] table takes the columns named like the model's channels, in
/// SI; no `experiment` key takes a column named `experiment` if the file
/// has one (else the file is one experiment).
pub fn complete_from_columns(
    map: &ChannelMap,
    columns: &[String],
    model: &ModelChannels,
) -> Result<ChannelMap, String> {
    let context = "with no such table in the channel map";
    let mut m = map.clone();
    if m.inputs.is_empty() {
        m.inputs = named_like(&model.inputs, columns, "input", context)?;
    }
    if m.outputs.is_empty() {
        m.outputs = named_like(&model.outputs, columns, "output", context)?;
    }
    if m.experiment.is_none() && columns.iter().any(|c| c == DEFAULT_EXPERIMENT_COLUMN) {
        m.experiment = Some(DEFAULT_EXPERIMENT_COLUMN.to_string());
    }
    Ok(m)
}

/// The map derived from column names when no map file is given: time `t`
/// in s, the `experiment` column if present, and every column named like a
/// model channel, in the channel's SI unit (what `cranesim measure` writes).
pub fn default_channel_map(columns: &[String], model: &ModelChannels) -> Result<ChannelMap, String> {
    let has = |c: &str| columns.iter().any(|x| x == c);
    let list = || {
        columns
            .iter()
            .map(|c| format!("`{c}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if !has(DEFAULT_TIME_COLUMN) {
        let hint = columns
            .iter()
            .map(String::as_str)
            .find(|c| {
                let l = c.to_lowercase();
                l == "t" || l.starts_with("time") || l.starts_with("t_") || l.starts_with("zeit")
            })
            .map(|c| format!(" (is `{c}` the time?)"))
            .unwrap_or_default();
        return Err(format!(
            "no time column `t` among the columns {}{hint}; without a channel map the time must be column `t` in s — give a channel map with `time = {{ column = \"...\", unit = \"s\" }}`",
            list()
        ));
    }
    let inputs = named_like(&model.inputs, columns, "input", "without a channel map")?;
    let outputs = named_like(&model.outputs, columns, "output", "without a channel map")?;
    Ok(ChannelMap {
        time: ChannelSpec {
            name: "time".into(),
            column: DEFAULT_TIME_COLUMN.into(),
            unit: "s".into(),
        },
        experiment: has(DEFAULT_EXPERIMENT_COLUMN).then(|| DEFAULT_EXPERIMENT_COLUMN.to_string()),
        inputs,
        outputs,
        gaps: GapPolicy::Error,
        outliers: OutlierPolicy::Error,
        min_duration: DEFAULT_MIN_DURATION,
        settings: Vec::new(),
        experiment_settings: Vec::new(),
    })
}
