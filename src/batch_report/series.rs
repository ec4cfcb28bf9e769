//! Selected cycles of a `--timeseries` file: by default the recorded
//! cycles with the lowest, median and highest value of the first metric
//! (with `--by`, each group's median cycle), or those of `--cycles`; one
//! panel per channel, and a table of the plotted cycles with their
//! parameter values (what each line ran).

use super::html::{figure, fmt, table, Cell, Page};
use super::scale::{max_abs, Scale};
use super::svg::{group_colour, range_of, Chart};
use super::Context;
use scenarios::analysis::results_file::file_metadata;
use scenarios::analysis::timeseries_file::{read, recorded, Timeseries};
use std::path::Path;

/// Most channels drawn (one panel each).
const MAX_CHANNELS: usize = 16;

/// The time series to plot and why each cycle was chosen.
pub struct Loaded {
    /// The chosen cycles' samples.
    pub ts: Timeseries,
    /// Per plotted cycle (same order): the reason it was chosen.
    pub why: Vec<String>,
    /// Where it was read from.
    pub path: String,
}

/// Metadata that must agree between results and time series of one run.
const SAME_RUN: [&str; 3] = ["cranesim.scenario", "cranesim.seed", "cranesim.set"];

/// Reads the cycles to plot from `path`. Errors: not a time-series file, a
/// file of another run, a `--cycles` index it did not record.
pub fn load(cx: &Context, path: &Path, cycles: &[u64]) -> Result<Loaded, String> {
    let name = path.display().to_string();
    let theirs = file_metadata(path).map_err(|e| format!("--timeseries {e}"))?;
    for key in SAME_RUN {
        if let (Some(a), Some(b)) = (cx.file.meta(key), theirs.get(key)) {
            if a != b {
                return Err(format!(
                    "--timeseries {name}: not of the same run as {} (their `{key}` differ)",
                    cx.file.path.display()
                ));
            }
        }
    }
    let have = recorded(path)?;
    if have.is_empty() {
        if !cycles.is_empty() {
            return Err(format!(
                "--cycles {}: {name} holds no recorded samples",
                cycles[0]
            ));
        }
        // No rows (e.g. every recorded cycle failed at once): the section
        // says so.
        return Ok(Loaded {
            ts: Timeseries {
                channels: Vec::new(),
                cycles: Vec::new(),
            },
            why: Vec::new(),
            path: name,
        });
    }
    let mut chosen: Vec<((u64, String), String)> = Vec::new();
    if !cycles.is_empty() {
        for c in cycles {
            let of: Vec<&(u64, String)> = have.iter().filter(|(k, _)| k == c).collect();
            if of.is_empty() {
                let (lo, hi) = have
                    .iter()
                    .fold((u64::MAX, 0), |(a, b), (k, _)| (a.min(*k), b.max(*k)));
                return Err(format!(
                    "--cycles {c}: {name} did not record cycle {c} (it holds {} cycles between {lo} and {hi})",
                    have.len()
                ));
            }
            chosen.extend(of.into_iter().map(|k| (k.clone(), "--cycles".to_string())));
        }
    } else {
        chosen = by_lead_metric(cx, &have);
    }
    chosen.dedup_by(|a, b| a.0 == b.0);
    let wanted: Vec<(u64, String)> = chosen.iter().map(|c| c.0.clone()).collect();
    let ts = read(path, &wanted)?;
    let why = ts
        .cycles
        .iter()
        .map(|s| {
            chosen
                .iter()
                .find(|c| c.0 == (s.cycle, s.model.clone()))
                .map_or(String::new(), |c| c.1.clone())
        })
        .collect();
    Ok(Loaded { ts, why, path: name })
}

/// Lowest, median and highest recorded cycle of the first metric (per
/// group with a split: its median); the first three recorded without one.
fn by_lead_metric(cx: &Context, have: &[(u64, String)]) -> Vec<((u64, String), String)> {
    let first = || {
        have.iter()
            .take(3)
            .map(|k| (k.clone(), "first recorded".to_string()))
            .collect()
    };
    let Some(m) = cx.metrics.first() else {
        return first();
    };
    let mut out = Vec::new();
    for g in 0..cx.split.groups.len() {
        let mut rows: Vec<usize> = cx
            .ok_rows(g, &m.values)
            .into_iter()
            .filter(|&i| have.contains(&(cx.file.cycle[i], cx.file.model[i].clone())))
            .collect();
        rows.sort_by(|&a, &b| m.values[a].total_cmp(&m.values[b]));
        let Some(&last) = rows.last() else { continue };
        let key = |i: usize| (cx.file.cycle[i], cx.file.model[i].clone());
        let median = rows[rows.len() / 2];
        if cx.is_split() {
            out.push((
                key(median),
                format!("median {} of {}", m.name, cx.split.groups[g].label),
            ));
        } else {
            out.push((key(rows[0]), format!("lowest {}", m.name)));
            out.push((key(median), format!("median {}", m.name)));
            out.push((key(last), format!("highest {}", m.name)));
        }
    }
    if out.is_empty() {
        first()
    } else {
        out
    }
}

/// Appends the section.
pub fn section(page: &mut Page, cx: &Context, l: &Loaded) {
    page.section("timeseries", "Time series");
    page.note(&format!("From {}.", l.path));
    if l.ts.cycles.is_empty() {
        page.push("<p class=\"note\" id=\"timeseries-empty\">The time-series file holds no samples (no recorded cycle got to its first sample): nothing to plot.</p>\n");
        return;
    }
    let f = cx.file;
    let mut header: Vec<String> = vec!["line".into(), "cycle".into(), "model".into(), "chosen as".into()];
    // Values in display units, as the figures.
    let mut shown: Vec<&scenarios::analysis::results_file::NumericColumn> =
        cx.metrics.first().into_iter().copied().collect();
    shown.extend(&f.parameters);
    let scales: Vec<Scale> = shown.iter().map(|c| Scale::of(c)).collect();
    header.extend(shown.iter().zip(&scales).map(|(c, s)| s.label(&c.name)));
    let mut rows = Vec::new();
    for (k, s) in l.ts.cycles.iter().enumerate() {
        let row = (0..f.cycle.len()).find(|&i| f.cycle[i] == s.cycle && f.model[i] == s.model);
        let mut r = vec![
            Cell::html(format!(
                "<span class=\"swatch\" style=\"background:{}\"></span>",
                group_colour(k)
            )),
            Cell::num(s.cycle.to_string()),
            Cell::text(&s.model),
            Cell::text(&l.why[k]),
        ];
        r.extend(
            shown
                .iter()
                .zip(&scales)
                .map(|(c, s)| Cell::num(row.map_or("-".into(), |i| fmt(c.values[i] * s.factor)))),
        );
        rows.push(r);
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    page.push(&table(&header, rows));
    let mut figs = String::from("<div class=\"figs\">");
    for (c, (name, unit)) in l.ts.channels.iter().enumerate().take(MAX_CHANNELS) {
        let all: Vec<f64> =
            l.ts.cycles
                .iter()
                .flat_map(|s| s.values[c].iter().copied())
                .collect();
        if !all.iter().any(|v| v.is_finite()) {
            continue;
        }
        let s = Scale::for_values(unit, max_abs(&all));
        let shown: Vec<Vec<f64>> =
            l.ts.cycles
                .iter()
                .map(|x| x.values[c].iter().map(|v| v * s.factor).collect())
                .collect();
        let yr = range_of(shown.iter().map(Vec::as_slice));
        let xr = range_of(l.ts.cycles.iter().map(|x| x.t.as_slice()));
        let mut chart = Chart::new(440.0, 230.0, xr, yr, name, "t [s]", &s.label(name));
        for (k, x) in l.ts.cycles.iter().enumerate() {
            chart.line(&x.t, &shown[k], group_colour(k), 1.4);
        }
        figs.push_str(&figure(&chart.finish(), ""));
    }
    figs.push_str("</div>\n");
    page.push(&figs);
    if l.ts.channels.len() > MAX_CHANNELS {
        page.note(&format!(
            "First {MAX_CHANNELS} of {} channels shown: {}",
            l.ts.channels.len(),
            l.ts.channels[MAX_CHANNELS..]
                .iter()
                .map(|c| c.0.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
}
