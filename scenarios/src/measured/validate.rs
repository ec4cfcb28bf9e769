//! Splitting a table into experiments and checking/repairing each one.

use super::channel_map::nearest;
use super::read::Table;
use super::units::conversion;
use super::{ChannelMap, ChannelSpec, Experiment, GapPolicy, ModelChannels};

/// Fewest samples of an accepted experiment.
pub const MIN_SAMPLES: usize = 20;
/// A step longer than this times the median step is a gap.
pub const GAP_FACTOR: f64 = 1.5;
/// Relative step jitter above which an experiment is resampled.
pub const MAX_JITTER: f64 = 0.01;

/// A number for messages, without float noise (`0.3`, not `0.30000000000000004`).
pub(crate) fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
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
    values: Vec<f64>,
}

fn missing_column(file: &str, table: &Table, column: &str, what: &str) -> String {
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
                (Some(a), Some(b)) => v[a] + (v[b] - v[a]) * (t[j] - t[a]) / (t[b] - t[a]),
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
                v[a] + (v[b] - v[a]) * w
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
            values,
        });
    }

    let runs = split(table, map, file, stem)?;
    let mut out = Vec::new();
    for (name, range) in runs {
        out.push(one(
            table, map, file, &name, range, &time_raw, time_conv, &series, warnings,
        )?);
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn one(
    table: &Table,
    map: &ChannelMap,
    file: &str,
    name: &str,
    range: std::ops::Range<usize>,
    time_raw: &[f64],
    time_conv: super::Conversion,
    series: &[Series],
    warnings: &mut Vec<String>,
) -> Result<Experiment, String> {
    let ctx = format!("{file}: experiment {name}");
    let start = range.start;
    let row = |i: usize| table.row_label(start + i);
    let tc = &map.time.column;
    let tu = &map.time.unit;
    let raw = &time_raw[range.clone()];
    let n = raw.len();

    // Time: present, strictly increasing.
    let bad: Vec<usize> = (0..n).filter(|&i| raw[i].is_nan()).collect();
    if let Some(&i) = bad.first() {
        return Err(format!(
            "{ctx}: time column `{tc}` is empty or not a number at {}, {} in this experiment; every sample needs a time",
            row(i),
            plural(bad.len(), "such row")
        ));
    }
    for i in 1..n {
        if raw[i] <= raw[i - 1] {
            let what = if raw[i] == raw[i - 1] {
                format!(
                    "duplicate time at {}: t = {} {tu}, the same as at {}",
                    row(i),
                    num(raw[i]),
                    row(i - 1)
                )
            } else {
                format!(
                    "time goes backwards at {}: t = {} {tu} after t = {} {tu} at {}",
                    row(i),
                    num(raw[i]),
                    num(raw[i - 1]),
                    row(i - 1)
                )
            };
            let hint = if map.experiment.is_none() {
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

    // Length.
    if n < MIN_SAMPLES {
        return Err(format!(
            "{ctx}: only {n} samples, from {} to {}; at least {MIN_SAMPLES} are needed per experiment",
            row(0),
            row(n - 1)
        ));
    }
    let duration = t[n - 1] - t[0];
    if duration < map.min_duration {
        return Err(format!(
            "{ctx}: lasts only {} s ({n} samples), from t = {} s at {} to t = {} s at {}; min_duration is {} s — check the time unit (`{tu}`) or lower options.min_duration in the channel map",
            num(duration),
            num(t[0]),
            row(0),
            num(t[n - 1]),
            row(n - 1),
            num(map.min_duration)
        ));
    }

    // Steps and gaps.
    let steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mut sorted = steps.clone();
    sorted.sort_by(f64::total_cmp);
    let m = sorted.len();
    let med = if m % 2 == 1 {
        sorted[m / 2]
    } else {
        0.5 * (sorted[m / 2 - 1] + sorted[m / 2])
    };
    let gaps: Vec<usize> = (0..steps.len())
        .filter(|&i| steps[i] > GAP_FACTOR * med)
        .collect();

    // Channels of this experiment: drop outputs without data, reject inputs without data.
    let mut chans: Vec<(Kind, &ChannelSpec, Vec<f64>)> = Vec::new();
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
                    "{ctx}: input {what}; an experiment cannot be simulated without its inputs — fix the file or leave the experiment out"
                ));
            }
            empty_outputs.push(what);
            continue;
        }
        chans.push((s.kind, s.spec, v));
    }
    if !chans.iter().any(|(k, _, _)| *k == Kind::Output) {
        return Err(format!(
            "{ctx}: no usable output channel ({}); at least one mapped output must hold data to compare with the model",
            empty_outputs.join("; ")
        ));
    }
    for w in &empty_outputs {
        warnings.push(format!(
            "experiment {name}: output {w}; left out of this experiment"
        ));
    }

    let mut mask = vec![true; n];
    match map.gaps {
        GapPolicy::Error => {
            for (kind, s, v) in &chans {
                let bad: Vec<usize> = (0..n).filter(|&i| v[i].is_nan()).collect();
                if let Some(&i) = bad.first() {
                    return Err(format!(
                        "{ctx}: {} {} (column `{}`) has {} missing (NaN/empty) samples, first at {}, t = {} s; fix the file or set options.gaps = \"interpolate\" or \"mask\" in the channel map",
                        kind.as_str(),
                        s.name,
                        s.column,
                        bad.len(),
                        row(i),
                        num(t[i])
                    ));
                }
            }
            if let Some(&i) = gaps.first() {
                return Err(format!(
                    "{ctx}: time gap in column `{tc}` at {}: t jumps from {} s at {} to {} s, a step of {} s > {GAP_FACTOR} × the median step {} s ({} in this experiment); fix the file or set options.gaps = \"interpolate\" or \"mask\" in the channel map",
                    row(i + 1),
                    num(t[i]),
                    row(i),
                    num(t[i + 1]),
                    num(steps[i]),
                    num(med),
                    plural(gaps.len(), "gap")
                ));
            }
        }
        policy => {
            for (kind, s, v) in chans.iter_mut() {
                let filled = fill_nan(&t, v);
                let Some(&first) = filled.first() else { continue };
                let at = format!("first at {}, t = {} s", row(first), num(t[first]));
                let count = plural(filled.len(), "NaN sample");
                let label = match kind {
                    Kind::Input => format!("input {}", s.name),
                    Kind::Output => s.name.clone(),
                };
                let done = if policy == GapPolicy::Interpolate {
                    "interpolated".to_string()
                } else {
                    for &i in &filled {
                        mask[i] = false;
                    }
                    if *kind == Kind::Input {
                        "interpolated and masked (an input cannot be left out)".to_string()
                    } else {
                        "masked (excluded from residuals)".to_string()
                    }
                };
                warnings.push(format!("experiment {name}: {count} in {label} {done}; {at}"));
            }
        }
    }

    // Uniform sampling: resample across gaps (Interpolate/Mask) and jitter.
    let jitter = (0..steps.len())
        .filter(|i| !gaps.contains(i))
        .map(|i| (steps[i] - med).abs() / med)
        .fold(0.0, f64::max);
    let mut time = t.clone();
    let mut values: Vec<Vec<f64>> = chans.iter().map(|(_, _, v)| v.clone()).collect();
    if !gaps.is_empty() || jitter > MAX_JITTER {
        let k = ((t[n - 1] - t[0]) / med + 1e-6).floor() as usize;
        let grid: Vec<f64> = (0..=k).map(|j| t[0] + j as f64 * med).collect();
        values = values.iter().map(|v| resample(&t, v, &grid)).collect();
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
                let in_gap = gaps.binary_search(&i).is_ok() && map.gaps == GapPolicy::Mask;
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
                row(at)
            );
            let done = if map.gaps == GapPolicy::Mask {
                format!("{what} masked ({masked} samples excluded from residuals)")
            } else {
                format!("{what} bridged by linear interpolation")
            };
            warnings.push(format!("experiment {name}: {done}; {resampled}"));
        }
        time = grid;
        mask = new_mask;
    }

    let mut inputs = Vec::new();
    let mut outputs = Vec::new();
    for ((kind, s, _), v) in chans.iter().zip(values) {
        match kind {
            Kind::Input => inputs.push((s.name.clone(), v)),
            Kind::Output => outputs.push((s.name.clone(), v)),
        }
    }
    Ok(Experiment {
        name: name.to_string(),
        time,
        inputs,
        outputs,
        mask,
    })
}
