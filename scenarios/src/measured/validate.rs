//! Splitting a table into experiments and checking/repairing each one.

use super::channel_map::nearest;
use super::read::Table;
use super::sanity;
use super::units::{conversion, units_for, Conversion};
use super::{ChannelMap, ChannelSpec, Experiment, GapPolicy, ModelChannels, OutlierPolicy};

/// Fewest samples of an accepted experiment.
pub const MIN_SAMPLES: usize = 20;
/// A step longer than this times the median step is a gap.
pub const GAP_FACTOR: f64 = 1.5;
/// Relative step jitter above which an experiment is resampled.
pub const MAX_JITTER: f64 = 0.01;
/// Longest time gap bridged by `gaps = "interpolate"` or `"mask"`, in
/// median steps [-]; a longer gap is an error naming its rows. Assumption:
/// the replay is driven by the measured command, so a bridged gap is a
/// stretch of invented command; 100 steps (1 s at 100 Hz) is about one
/// ramp of the duty cycle.
pub const MAX_GAP_STEPS: f64 = 100.0;
/// Longest time gap bridged, in seconds, whatever the sample rate [s]: a
/// gap must stay below both limits (same reason as [`MAX_GAP_STEPS`]).
pub const MAX_GAP_SECONDS: f64 = 1.0;
/// Resampling onto the median step may grow an experiment at most this
/// many times [-]; checked before the grid is allocated (one timestamp at
/// 1e5 s among 2200 samples at 0.01 s asked for 1e7 samples).
pub const MAX_RESAMPLE_GROWTH: f64 = 4.0;

/// A number for messages, without float noise (`0.3`, not
/// `0.30000000000000004`); very large or small magnitudes in exponent
/// form (`1e200`, not 201 digits).
pub(crate) fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    if !(1e-6..1e9).contains(&x.abs()) {
        let s = format!("{x:.6e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exp}");
    }
    let digits = (9 - x.abs().log10().floor() as i32).clamp(0, 15) as u32;
    let p = 10f64.powi(digits as i32);
    format!("{}", (x * p).round() / p)
}

/// `1 gap`, `3 gaps`.
fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Input,
    Output,
}

impl Kind {
    fn as_str(self) -> &'static str {
        match self {
            Kind::Input => "input",
            Kind::Output => "output",
        }
    }
}

/// One mapped channel of the whole file, in SI.
struct Series<'a> {
    kind: Kind,
    spec: &'a ChannelSpec,
    /// The channel's SI unit.
    si: &'a str,
    /// Declared unit to SI.
    conv: Conversion,
    values: Vec<f64>,
}

pub(crate) fn missing_column(file: &str, table: &Table, column: &str, what: &str) -> String {
    let names = table.column_names();
    let hint = nearest(column, names.iter().map(String::as_str))
        .map(|c| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default();
    format!(
        "{file}: column `{column}` ({what}) not found{hint}; available columns: {}",
        names
            .iter()
            .map(|c| format!("`{c}`"))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The contiguous row ranges of the experiments, with their names.
fn split(
    table: &Table,
    map: &ChannelMap,
    file: &str,
    stem: &str,
) -> Result<Vec<(String, std::ops::Range<usize>)>, String> {
    let Some(col) = &map.experiment else {
        return Ok(vec![(stem.to_string(), 0..table.nrows)]);
    };
    let keys = table.keys(col).map_err(|e| format!("{file}: {e}"))?;
    let mut runs: Vec<(String, std::ops::Range<usize>)> = Vec::new();
    for (i, k) in keys.iter().enumerate() {
        let Some(k) = k.as_deref().map(str::trim).filter(|k| !k.is_empty()) else {
            return Err(format!(
                "{file}: experiment column `{col}` is empty at {}; every row needs its experiment",
                table.row_label(i)
            ));
        };
        match runs.last_mut() {
            Some((name, r)) if name == k => r.end = i + 1,
            _ => {
                if let Some((_, r)) = runs.iter().find(|(n, _)| n == k) {
                    return Err(format!(
                        "{file}: experiment {k} (column `{col}`) appears again at {} after other experiments (its rows {}–{}); the rows of one experiment must be contiguous — sort the file by experiment, then time",
                        table.row_label(i),
                        r.start + 1,
                        r.end
                    ));
                }
                runs.push((k.to_string(), i..i + 1));
            }
        }
    }
    Ok(runs)
}

/// Linear interpolation over the NaN runs of `v` (runs at the ends are held
/// at the nearest value). Returns the indices that were filled.
fn fill_nan(t: &[f64], v: &mut [f64]) -> Vec<usize> {
    let filled: Vec<usize> = (0..v.len()).filter(|&i| v[i].is_nan()).collect();
    let mut i = 0;
    while i < v.len() {
        if !v[i].is_nan() {
            i += 1;
            continue;
        }
        let start = i;
        while i < v.len() && v[i].is_nan() {
            i += 1;
        }
        let before = start.checked_sub(1);
        let after = (i < v.len()).then_some(i);
        for j in start..i {
            v[j] = match (before, after) {
                (Some(a), Some(b)) => {
                    // Convex form: no overflow between values near ±f64::MAX.
                    let w = (t[j] - t[a]) / (t[b] - t[a]);
                    v[a] * (1.0 - w) + v[b] * w
                }
                (Some(a), None) => v[a],
                (None, Some(b)) => v[b],
                (None, None) => f64::NAN,
            };
        }
    }
    filled
}

/// `v` sampled at `t` linearly interpolated onto `grid` (both increasing).
fn resample(t: &[f64], v: &[f64], grid: &[f64]) -> Vec<f64> {
    let mut k = 0;
    grid.iter()
        .map(|&g| {
            while k + 2 < t.len() && t[k + 1] <= g {
                k += 1;
            }
            let (a, b) = (k, (k + 1).min(t.len() - 1));
            if a == b || t[b] == t[a] {
                v[a]
            } else {
                let w = ((g - t[a]) / (t[b] - t[a])).clamp(0.0, 1.0);
                v[a] * (1.0 - w) + v[b] * w
            }
        })
        .collect()
}

/// Splits the table into experiments and validates/repairs each.
pub(crate) fn experiments(
    table: &Table,
    map: &ChannelMap,
    model: &ModelChannels,
    file: &str,
    stem: &str,
    warnings: &mut Vec<String>,
) -> Result<Vec<Experiment>, String> {
    // Columns named in the map exist and are numeric.
    if table.column(&map.time.column).is_none() {
        return Err(missing_column(file, table, &map.time.column, "time"));
    }
    if let Some(e) = &map.experiment {
        if table.column(e).is_none() {
            return Err(missing_column(file, table, e, "experiment"));
        }
    }
    let mut ordered: Vec<(Kind, &ChannelSpec, &str)> = Vec::new();
    for (kind, specs, known) in [
        (Kind::Input, &map.inputs, &model.inputs),
        (Kind::Output, &map.outputs, &model.outputs),
    ] {
        for (name, si) in known {
            if let Some(s) = specs.iter().find(|s| &s.name == name) {
                ordered.push((kind, s, si));
            }
        }
    }
    for (kind, s, _) in &ordered {
        if table.column(&s.column).is_none() {
            return Err(missing_column(
                file,
                table,
                &s.column,
                &format!("{} {}", kind.as_str(), s.name),
            ));
        }
    }
    if table.nrows == 0 {
        return Err(format!("{file}: no data rows (only the header); at least {MIN_SAMPLES} samples per experiment are needed"));
    }

    let time_conv = conversion(&map.time.unit, "s")
        .map_err(|e| format!("{file}: time column `{}`: {e}", map.time.column))?;
    let time_raw = table
        .numeric(&map.time.column, "time")
        .map_err(|e| format!("{file}: {e}"))?;
    let mut series = Vec::new();
    for (kind, s, si) in &ordered {
        let mut values = table
            .numeric(&s.column, &format!("{} {}", kind.as_str(), s.name))
            .map_err(|e| format!("{file}: {e}"))?;
        let c = conversion(&s.unit, si).map_err(|e| {
            format!(
                "{file}: {} `{}` (column `{}`): {e}",
                kind.as_str(),
                s.name,
                s.column
            )
        })?;
        c.apply_all(&mut values);
        series.push(Series {
            kind: *kind,
            spec: s,
            si,
            conv: c,
            values,
        });
    }

    let runs = split(table, map, file, stem)?;
    let settings = super::settings::per_experiment(table, map, model, file, &runs)?;
    let mut out = Vec::new();
    for ((name, range), settings) in runs.into_iter().zip(settings) {
        let ctx = Ctx {
            table,
            map,
            model,
            at: format!("{file}: experiment {name}"),
            name: &name,
            start: range.start,
        };
        let mut e = ctx.experiment(range, &time_raw, time_conv, &series, warnings)?;
        e.settings = settings;
        out.push(e);
    }
    Ok(out)
}

/// One channel of one experiment being checked: its series (SI) and spec.
struct Chan<'a> {
    kind: Kind,
    spec: &'a ChannelSpec,
    si: &'a str,
    conv: Conversion,
    values: Vec<f64>,
}

impl Chan<'_> {
    /// `output p2 (column `p_piston`, unit `bar`)`.
    fn label(&self) -> String {
        format!(
            "{} {} (column `{}`, unit `{}`)",
            self.kind.as_str(),
            self.spec.name,
            self.spec.column,
            self.spec.unit
        )
    }

    /// `v` [SI] in the declared unit, with both units: `2e12 bar = 2e17 Pa`.
    fn value(&self, v: f64) -> String {
        let raw = (v - self.conv.offset) / self.conv.factor;
        if self.spec.unit == self.si {
            format!("{} {}", num(raw), self.si)
        } else {
            format!("{} {} = {} {}", num(raw), self.spec.unit, num(v), self.si)
        }
    }

    /// The channel's values as stored in the file (declared unit).
    fn raw(&self) -> Vec<f64> {
        self.values
            .iter()
            .map(|v| (v - self.conv.offset) / self.conv.factor)
            .collect()
    }
}

/// Where an experiment sits in the file, for messages.
struct Ctx<'a> {
    table: &'a Table,
    map: &'a ChannelMap,
    model: &'a ModelChannels,
    /// `FILE: experiment NAME`.
    at: String,
    name: &'a str,
    /// First table row of the experiment.
    start: usize,
}

/// The median of the steps (not empty).
fn median_step(steps: &[f64]) -> f64 {
    let mut sorted = steps.to_vec();
    sorted.sort_by(f64::total_cmp);
    let m = sorted.len();
    if m % 2 == 1 {
        sorted[m / 2]
    } else {
        0.5 * (sorted[m / 2 - 1] + sorted[m / 2])
    }
}

/// Up to this many rows are listed in a message about outliers.
const LISTED_ROWS: usize = 5;

impl Ctx<'_> {
    /// The row label of sample `i` of the experiment.
    fn row(&self, i: usize) -> String {
        self.table.row_label(self.start + i)
    }

    /// `row 12 (line 14), t = 0.11 s: 3.5e7 Pa (about 1.5e7 Pa nearby)` for
    /// up to [`LISTED_ROWS`] of `rows`, `and N more`.
    fn list(&self, t: &[f64], c: &Chan, rows: &[usize], nearby: bool) -> String {
        let mut parts: Vec<String> = rows
            .iter()
            .take(LISTED_ROWS)
            .map(|&i| {
                let near = if nearby {
                    format!(" (about {} nearby)", c.value(sanity::nearby(&c.values, i)))
                } else {
                    String::new()
                };
                format!(
                    "{}, t = {} s: {}{near}",
                    self.row(i),
                    num(t[i]),
                    c.value(c.values[i])
                )
            })
            .collect();
        if rows.len() > LISTED_ROWS {
            parts.push(format!("and {} more", rows.len() - LISTED_ROWS));
        }
        parts.join("; ")
    }

    fn experiment(
        &self,
        range: std::ops::Range<usize>,
        time_raw: &[f64],
        time_conv: Conversion,
        series: &[Series],
        warnings: &mut Vec<String>,
    ) -> Result<Experiment, String> {
        let t = self.time(&time_raw[range.clone()], time_conv)?;
        let n = t.len();
        let steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let med = median_step(&steps);
        self.check_step(med)?;
        let gaps: Vec<usize> = (0..steps.len())
            .filter(|&i| steps[i] > GAP_FACTOR * med)
            .collect();
        let mut chans = self.channels(series, range, n, warnings)?;
        let implausible = chans
            .iter()
            .map(|c| self.implausible(&t, c))
            .collect::<Result<Vec<_>, _>>()?;
        let mut mask = vec![true; n];
        self.missing(&t, &steps, med, &gaps, &mut chans, &mut mask, warnings)?;
        for (c, bad) in chans.iter_mut().zip(implausible) {
            self.finite(&t, c, &bad)?;
            self.outliers(&t, c, bad, &mut mask, warnings)?;
        }
        let (time, mut values, mask) = self.uniform(&t, &steps, med, &gaps, &chans, mask, warnings)?;
        let mut inputs = Vec::new();
        let mut outputs = Vec::new();
        for (c, v) in chans.iter().zip(values.drain(..)) {
            match c.kind {
                Kind::Input => inputs.push((c.spec.name.clone(), v)),
                Kind::Output => outputs.push((c.spec.name.clone(), v)),
            }
        }
        Ok(Experiment {
            name: self.name.to_string(),
            time,
            inputs,
            outputs,
            mask,
            settings: Vec::new(),
        })
    }

    /// The time column of the experiment in s: present, strictly
    /// increasing, long enough.
    fn time(&self, raw: &[f64], time_conv: Conversion) -> Result<Vec<f64>, String> {
        let ctx = &self.at;
        let (tc, tu) = (&self.map.time.column, &self.map.time.unit);
        let n = raw.len();
        let bad: Vec<usize> = (0..n).filter(|&i| raw[i].is_nan()).collect();
        if let Some(&i) = bad.first() {
            return Err(format!(
                "{ctx}: time column `{tc}` is empty or not a number at {}, {} in this experiment; every sample needs a time",
                self.row(i),
                plural(bad.len(), "such row")
            ));
        }
        for i in 1..n {
            if raw[i] <= raw[i - 1] {
                let what = if raw[i] == raw[i - 1] {
                    format!(
                        "duplicate time at {}: t = {} {tu}, the same as at {}",
                        self.row(i),
                        num(raw[i]),
                        self.row(i - 1)
                    )
                } else {
                    format!(
                        "time goes backwards at {}: t = {} {tu} after t = {} {tu} at {}",
                        self.row(i),
                        num(raw[i]),
                        num(raw[i - 1]),
                        self.row(i - 1)
                    )
                };
                let hint = if self.map.experiment.is_none() {
                    "; if the file holds several experiments, name the experiment column in the channel map (experiment = \"...\")"
                } else {
                    "; sort the rows of each experiment by time"
                };
                return Err(format!(
                    "{ctx}: column `{tc}`: {what}; time must increase strictly within an experiment{hint}"
                ));
            }
        }
        let t: Vec<f64> = raw.iter().map(|&v| time_conv.apply(v)).collect();
        if n < MIN_SAMPLES {
            return Err(format!(
                "{ctx}: only {n} samples, from {} to {}; at least {MIN_SAMPLES} are needed per experiment",
                self.row(0),
                self.row(n - 1)
            ));
        }
        if let Some(i) = (1..n).find(|&i| !(t[i] - t[i - 1] > 0.0 && (t[i] - t[i - 1]).is_finite())) {
            return Err(format!(
                "{ctx}: column `{tc}`: t = {} {tu} at {} is not representable as a time step after t = {} {tu} (it overflows or rounds to the previous time in s); use times of a sensible size, e.g. seconds from the start of the experiment",
                num(raw[i]),
                self.row(i),
                num(raw[i - 1])
            ));
        }
        let duration = t[n - 1] - t[0];
        if duration < self.map.min_duration {
            return Err(format!(
                "{ctx}: lasts only {} s ({n} samples), from t = {} s at {} to t = {} s at {}; min_duration is {} s — check the time unit (`{tu}`) or lower options.min_duration in the channel map",
                num(duration),
                num(t[0]),
                self.row(0),
                num(t[n - 1]),
                self.row(n - 1),
                num(self.map.min_duration)
            ));
        }
        Ok(t)
    }

    /// The median step is no longer than the model can be compared at.
    fn check_step(&self, med: f64) -> Result<(), String> {
        let Some(max) = self.model.max_step else {
            return Ok(());
        };
        if med <= max {
            return Ok(());
        }
        let (tc, tu) = (&self.map.time.column, &self.map.time.unit);
        let hint = if tu == "s" && med / 1e3 <= max {
            format!("; if column `{tc}` holds ms, declare unit = \"ms\" for the time in the channel map")
        } else {
            format!("; check the time unit (`{tu}`) of column `{tc}`")
        };
        Err(format!(
            "{}: median sample step {} s is longer than the {} s model `{}` can be compared at (its dynamics would not be resolved){hint}",
            self.at,
            num(med),
            num(max),
            self.model.model
        ))
    }

    /// The channels of this experiment: outputs without data dropped,
    /// inputs without data refused.
    fn channels<'s>(
        &self,
        series: &'s [Series],
        range: std::ops::Range<usize>,
        n: usize,
        warnings: &mut Vec<String>,
    ) -> Result<Vec<Chan<'s>>, String> {
        let mut chans = Vec::new();
        let mut empty_outputs = Vec::new();
        for s in series {
            let v = s.values[range.clone()].to_vec();
            let finite = v.iter().filter(|x| !x.is_nan()).count();
            if finite < 2 {
                let what = format!(
                    "{} (column `{}`): {} of {n} samples missing",
                    s.spec.name,
                    s.spec.column,
                    n - finite
                );
                if s.kind == Kind::Input {
                    return Err(format!(
                        "{}: input {what}; an experiment cannot be simulated without its inputs — fix the file or leave the experiment out",
                        self.at
                    ));
                }
                empty_outputs.push(what);
                continue;
            }
            chans.push(Chan {
                kind: s.kind,
                spec: s.spec,
                si: s.si,
                conv: s.conv,
                values: v,
            });
        }
        if !chans.iter().any(|c| c.kind == Kind::Output) {
            return Err(format!(
                "{}: no usable output channel ({}); at least one mapped output must hold data to compare with the model",
                self.at,
                empty_outputs.join("; ")
            ));
        }
        for w in &empty_outputs {
            warnings.push(format!(
                "experiment {}: output {w}; left out of this experiment",
                self.name
            ));
        }
        Ok(chans)
    }

    /// The samples of `c` outside the model's plausible range of the
    /// channel (NaN = missing is not one). Refused unless they are a few
    /// isolated outliers (at most [`sanity::max_isolated`], no unit
    /// would make the values plausible) and the map masks outliers.
    fn implausible(&self, t: &[f64], c: &Chan) -> Result<Vec<usize>, String> {
        let Some(range) = self.model.range(&c.spec.name) else {
            return Ok(Vec::new());
        };
        let n = c.values.len();
        let bad: Vec<usize> = (0..n)
            .filter(|&i| !c.values[i].is_nan() && !range.contains(c.values[i]))
            .collect();
        if bad.is_empty() {
            return Ok(bad);
        }
        let candidates: Vec<(&str, Conversion)> = units_for(c.si)
            .into_iter()
            .filter_map(|u| conversion(u, c.si).ok().map(|k| (u, k)))
            .collect();
        let fits = sanity::fitting_units(&c.raw(), &c.spec.unit, &candidates, range);
        let few = bad.len() <= sanity::max_isolated(n);
        if few && fits.is_empty() && self.map.outliers == OutlierPolicy::Mask {
            return Ok(bad);
        }
        let hint = match fits.split_first() {
            Some((best, rest)) => {
                let or = if rest.is_empty() {
                    String::new()
                } else {
                    format!(" (or {})", rest.join(", "))
                };
                format!(
                    "; the values look like {best}{or}, not {} — declare unit = \"{best}\" for column `{}` in the channel map",
                    c.spec.unit, c.spec.column
                )
            }
            None if few => format!(
                "; fix the file, or if these are isolated outliers set options.outliers = \"mask\" in the channel map to exclude them (at most {} here)",
                sanity::max_isolated(n)
            ),
            None => "; check that the column holds this channel and its unit".to_string(),
        };
        let unit_range = if c.spec.unit == c.si {
            String::new()
        } else {
            let back = |v: f64| num((v - c.conv.offset) / c.conv.factor);
            format!("[{}, {}] {} = ", back(range.lo), back(range.hi), c.spec.unit)
        };
        Err(format!(
            "{}: {}: {} of {n} values implausible for the model, the first at {}; plausible: {unit_range}[{}, {}] {} ({}){hint}",
            self.at,
            c.label(),
            bad.len(),
            self.list(t, c, &bad[..1], false),
            num(range.lo),
            num(range.hi),
            c.si,
            range.basis
        ))
    }

    /// After conversion and the repair of missing samples every value of
    /// `c` but the implausible ones `bad` (masked next) is finite; a value
    /// that overflows f64 in SI (e.g. 1e308 bar = 1e313 Pa) is refused.
    fn finite(&self, t: &[f64], c: &Chan, bad: &[usize]) -> Result<(), String> {
        let Some(i) = (0..t.len()).find(|i| !c.values[*i].is_finite() && !bad.contains(i)) else {
            return Ok(());
        };
        Err(format!(
            "{}: {}: the value at {}, t = {} s, is not a finite number in {} (it overflows when converted from `{}`); fix the file or the unit",
            self.at,
            c.label(),
            self.row(i),
            num(t[i]),
            c.si,
            c.spec.unit
        ))
    }

    /// Missing samples (NaN) by the gap policy: refused, interpolated or
    /// masked; with the Error policy a time gap is refused too.
    #[allow(clippy::too_many_arguments)]
    fn missing(
        &self,
        t: &[f64],
        steps: &[f64],
        med: f64,
        gaps: &[usize],
        chans: &mut [Chan],
        mask: &mut [bool],
        warnings: &mut Vec<String>,
    ) -> Result<(), String> {
        let ctx = &self.at;
        let policy = self.map.gaps;
        if policy == GapPolicy::Error {
            for c in chans.iter() {
                let bad: Vec<usize> = (0..t.len()).filter(|&i| c.values[i].is_nan()).collect();
                if let Some(&i) = bad.first() {
                    return Err(format!(
                        "{ctx}: {} {} (column `{}`) has {} missing (NaN/empty) samples, first at {}, t = {} s; fix the file or set options.gaps = \"interpolate\" or \"mask\" in the channel map",
                        c.kind.as_str(),
                        c.spec.name,
                        c.spec.column,
                        bad.len(),
                        self.row(i),
                        num(t[i])
                    ));
                }
            }
            if let Some(&i) = gaps.first() {
                return Err(format!(
                    "{ctx}: time gap in column `{}` at {}: t jumps from {} s at {} to {} s, a step of {} s > {GAP_FACTOR} × the median step {} s ({} in this experiment); fix the file or set options.gaps = \"interpolate\" or \"mask\" in the channel map",
                    self.map.time.column,
                    self.row(i + 1),
                    num(t[i]),
                    self.row(i),
                    num(t[i + 1]),
                    num(steps[i]),
                    num(med),
                    plural(gaps.len(), "gap")
                ));
            }
            return Ok(());
        }
        for c in chans.iter_mut() {
            let filled = fill_nan(t, &mut c.values);
            let Some(&first) = filled.first() else { continue };
            let at = format!("first at {}, t = {} s", self.row(first), num(t[first]));
            let count = plural(filled.len(), "NaN sample");
            let label = match c.kind {
                Kind::Input => format!("input {}", c.spec.name),
                Kind::Output => c.spec.name.clone(),
            };
            let done = if policy == GapPolicy::Interpolate {
                "interpolated".to_string()
            } else {
                for &i in &filled {
                    mask[i] = false;
                }
                if c.kind == Kind::Input {
                    "interpolated and masked (an input cannot be left out)".to_string()
                } else {
                    "masked (excluded from residuals)".to_string()
                }
            };
            warnings.push(format!(
                "experiment {}: {count} in {label} {done}; {at}",
                self.name
            ));
        }
        Ok(())
    }

    /// Outliers of `c`: the implausible samples `bad` (already accepted for
    /// masking) and the isolated spikes. Refused by the Error outlier
    /// policy; masked (interpolated, excluded from residuals) by Mask.
    fn outliers(
        &self,
        t: &[f64],
        c: &mut Chan,
        bad: Vec<usize>,
        mask: &mut [bool],
        warnings: &mut Vec<String>,
    ) -> Result<(), String> {
        let n = t.len();
        // The implausible values, for the warning, before they are replaced.
        let listed_bad = (!bad.is_empty()).then(|| self.list(t, c, &bad, false));
        for &i in &bad {
            c.values[i] = f64::NAN;
        }
        fill_nan(t, &mut c.values);
        let found = sanity::spikes(&c.values);
        let spikes = if found.len() > sanity::max_isolated(n) {
            warnings.push(format!(
                "experiment {}: {}: {} of {n} samples ({:.1} %) stand out like spikes, too many to be isolated outliers (more than {}, {} % of the experiment): high-frequency content or a noisy sensor; kept as they are",
                self.name,
                c.label(),
                found.len(),
                100.0 * found.len() as f64 / n as f64,
                sanity::max_isolated(n),
                100.0 * sanity::MAX_SPIKE_FRACTION
            ));
            Vec::new()
        } else {
            found
        };
        let listed_spikes = (!spikes.is_empty()).then(|| self.list(t, c, &spikes, true));
        if let Some(list) = &listed_spikes {
            if self.map.outliers == OutlierPolicy::Error {
                return Err(format!(
                    "{}: {}: {} (isolated outliers beyond the range of the samples {} to {} steps around them by more than {} x that range and {} noise sigmas): {list}; fix the file or set options.outliers = \"mask\" in the channel map to exclude such samples from the residuals",
                    self.at,
                    c.label(),
                    plural(spikes.len(), "spike"),
                    sanity::SPIKE_GAP + 1,
                    sanity::SPIKE_REACH,
                    sanity::SPIKE_RANGE_FACTOR,
                    sanity::SPIKE_SIGMAS
                ));
            }
        }
        let mut all: Vec<usize> = bad.iter().chain(&spikes).copied().collect();
        if all.is_empty() {
            return Ok(());
        }
        all.sort_unstable();
        for &i in &spikes {
            c.values[i] = f64::NAN;
        }
        fill_nan(t, &mut c.values);
        for &i in &all {
            mask[i] = false;
        }
        let what: Vec<String> = [
            listed_bad.map(|l| format!("{} implausible: {l}", plural(bad.len(), "value"))),
            listed_spikes.map(|l| format!("{}: {l}", plural(spikes.len(), "spike"))),
        ]
        .into_iter()
        .flatten()
        .collect();
        let how = if c.kind == Kind::Input {
            "interpolated and masked (an input cannot be left out)"
        } else {
            "masked (excluded from residuals, interpolated for the replay)"
        };
        warnings.push(format!(
            "experiment {}: {}: outliers {how}: {}",
            self.name,
            c.label(),
            what.join("; ")
        ));
        Ok(())
    }

    /// A time gap longer than the bridging limit is refused: more than
    /// [`MAX_GAP_STEPS`] median steps or more than [`MAX_GAP_SECONDS`].
    fn check_gap_limit(&self, t: &[f64], steps: &[f64], med: f64, gaps: &[usize]) -> Result<(), String> {
        let limit = (MAX_GAP_STEPS * med).min(MAX_GAP_SECONDS);
        let long: Vec<usize> = gaps.iter().copied().filter(|&i| steps[i] > limit).collect();
        let Some(&i) = long.first() else { return Ok(()) };
        Err(format!(
            "{}: time gap in column `{}` from t = {} s at {} to t = {} s at {}: {} s is too long to bridge (options.gaps = \"{}\" bridges at most {MAX_GAP_STEPS} median steps of {} s and at most {MAX_GAP_SECONDS} s, here {} s; {} that long); split the experiment there (a new value in the experiment column) or fix the time column",
            self.at,
            self.map.time.column,
            num(t[i]),
            self.row(i),
            num(t[i + 1]),
            self.row(i + 1),
            num(steps[i]),
            self.map.gaps.as_str(),
            num(med),
            num(limit),
            plural(long.len(), "gap")
        ))
    }

    /// Uniform sampling: resampled onto the median step across gaps
    /// (Interpolate/Mask) and jitter, the length bounded by
    /// [`MAX_RESAMPLE_GROWTH`] before anything is allocated.
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn uniform(
        &self,
        t: &[f64],
        steps: &[f64],
        med: f64,
        gaps: &[usize],
        chans: &[Chan],
        mask: Vec<bool>,
        warnings: &mut Vec<String>,
    ) -> Result<(Vec<f64>, Vec<Vec<f64>>, Vec<bool>), String> {
        let n = t.len();
        let values: Vec<Vec<f64>> = chans.iter().map(|c| c.values.clone()).collect();
        let jitter = (0..steps.len())
            .filter(|i| !gaps.contains(i))
            .map(|i| (steps[i] - med).abs() / med)
            .fold(0.0, f64::max);
        if gaps.is_empty() && jitter <= MAX_JITTER {
            return Ok((t.to_vec(), values, mask));
        }
        self.check_gap_limit(t, steps, med, gaps)?;
        let intervals = (t[n - 1] - t[0]) / med + 1e-6;
        if intervals.is_nan() || intervals + 1.0 > MAX_RESAMPLE_GROWTH * n as f64 {
            return Err(format!(
                "{}: resampling onto the median step {} s would grow the experiment from {n} to {} samples, more than {MAX_RESAMPLE_GROWTH} × (from {} to {}); the time column `{}` has too many or too long gaps — fix it or split the experiment",
                self.at,
                num(med),
                num(intervals.floor() + 1.0),
                self.row(0),
                self.row(n - 1),
                self.map.time.column
            ));
        }
        let k = intervals.floor() as usize;
        let grid: Vec<f64> = (0..=k).map(|j| t[0] + j as f64 * med).collect();
        let values = values.iter().map(|v| resample(t, v, &grid)).collect();
        let eps = 1e-6 * med;
        let mut new_mask = Vec::with_capacity(grid.len());
        let mut i = 0;
        let mut masked = 0;
        for &g in &grid {
            while i + 2 < n && t[i + 1] <= g + eps {
                i += 1;
            }
            let keep = if (g - t[i]).abs() <= eps {
                mask[i]
            } else if i + 1 < n && (t[i + 1] - g).abs() <= eps {
                mask[i + 1]
            } else {
                let in_gap = gaps.binary_search(&i).is_ok() && self.map.gaps == GapPolicy::Mask;
                masked += usize::from(in_gap);
                mask[i] && mask[(i + 1).min(n - 1)] && !in_gap
            };
            new_mask.push(keep);
        }
        let (largest, at) = gaps
            .iter()
            .map(|&i| (steps[i], i))
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
        let resampled = format!(
            "resampled onto the median step {} s ({n} → {} samples)",
            num(med),
            grid.len()
        );
        let name = self.name;
        if gaps.is_empty() {
            warnings.push(format!(
                "experiment {name}: non-uniform sampling (step jitter up to {:.1} % > {} % of the median step); {resampled} by linear interpolation",
                100.0 * jitter,
                100.0 * MAX_JITTER
            ));
        } else {
            let what = format!(
                "{}, the largest {} s after t = {} s at {}",
                plural(gaps.len(), "time gap"),
                num(largest),
                num(t[at]),
                self.row(at)
            );
            let done = if self.map.gaps == GapPolicy::Mask {
                format!("{what} masked ({masked} samples excluded from residuals)")
            } else {
                format!("{what} bridged by linear interpolation")
            };
            warnings.push(format!("experiment {name}: {done}; {resampled}"));
        }
        Ok((grid, values, new_mask))
    }
}
