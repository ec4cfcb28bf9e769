//! The headline at the top of the page: how many cycles finished ok,
//! failed (diverged, error, timeout) or were invalid (finished beyond the
//! physics guard); the metrics that matter for the model
//! ([`super::key_metrics`]) with their median and 5–95 % range (and,
//! under `--by`, each group's difference from the first); and the
//! strongest influences, parameter → metric, by Spearman's ρ_s or, with
//! `--sobol`, by the total Sobol' index ST.

use super::classify::is_engineering;
use super::differences::relative_is_meaningful;
use super::html::{table, Cell, Page};
use super::influence::Pair;
use super::scale::Scale;
use super::svg::escape;
use super::Context;
use scenarios::analysis::results_file::NumericColumn;
use scenarios::analysis::stats::{mean, quantile, sorted_finite};
use scenarios::sensitivity::IndexRow;
use std::fmt::Write;

/// Statuses counted as failed: the cycle did not finish.
pub const FAILED: [&str; 3] = ["diverged", "error", "timeout"];

/// Influences listed.
const INFLUENCES: usize = 5;

/// The counts: ok, failed, invalid, then any other status (e.g. sampled).
fn counts(cx: &Context) -> Vec<(String, usize, String)> {
    let f = cx.file;
    let n = |s: &str| f.status.iter().filter(|x| *x == s).count();
    let failed_parts: Vec<String> = FAILED
        .iter()
        .filter(|s| n(s) > 0)
        .map(|s| format!("{} {s}", n(s)))
        .collect();
    let mut out = vec![
        ("ok".to_string(), n("ok"), "finished".to_string()),
        (
            "failed".to_string(),
            FAILED.iter().map(|s| n(s)).sum(),
            if failed_parts.is_empty() {
                "diverged, error or timeout".to_string()
            } else {
                failed_parts.join(", ")
            },
        ),
        (
            "invalid".to_string(),
            n("invalid"),
            "finished beyond the physics guard".to_string(),
        ),
    ];
    let mut others: Vec<&str> = Vec::new();
    for s in &f.status {
        if !["ok", "invalid"].contains(&s.as_str())
            && !FAILED.contains(&s.as_str())
            && !others.contains(&s.as_str())
        {
            others.push(s);
        }
    }
    for s in others {
        let why = if s == "sampled" {
            "parameters drawn only, not run"
        } else {
            ""
        };
        out.push((s.to_string(), n(s), why.to_string()));
    }
    out
}

/// `median [q05, q95]` of the ok values of metric `m` in group `g`.
fn median_range(
    cx: &Context,
    m: &scenarios::analysis::results_file::NumericColumn,
    g: usize,
    s: &Scale,
) -> String {
    let v = sorted_finite(
        &cx.ok_rows(g, &m.values)
            .iter()
            .map(|&i| m.values[i])
            .collect::<Vec<_>>(),
    );
    if v.is_empty() {
        return "-".into();
    }
    let q = |p: f64| crate::text_table::num(s.show(quantile(&v, p)));
    format!("{} [{}, {}]", q(0.5), q(0.05), q(0.95))
}

/// The difference of the means of metric `m`, group `g` minus the
/// reference, with its 95 % interval (paired or Welch, as the differences
/// section) and, where the reference mean is well away from zero, in %.
fn difference(cx: &Context, m: &NumericColumn, g: usize, s: &Scale) -> String {
    let Some(d) = cx.split.difference(cx.file, &m.values, g) else {
        return "-".into();
    };
    let num = |v: f64| crate::text_table::num(s.show(v));
    let values = |k: usize| -> Vec<f64> { cx.ok_rows(k, &m.values).iter().map(|&i| m.values[i]).collect() };
    let (a, b) = (values(0), values(g));
    let relative = if relative_is_meaningful(&a, &b) {
        format!(" ({:+.1} %)", 100.0 * d.estimate / mean(&a).abs())
    } else {
        String::new()
    };
    format!(
        "{}{} [{}, {}]{relative}",
        if d.estimate > 0.0 { "+" } else { "" },
        num(d.estimate),
        num(d.low),
        num(d.high)
    )
}

/// Appends the headline; `pairs` from [`super::influence::strongest`],
/// `sobol` the `--sobol` indices.
pub fn section(page: &mut Page, cx: &Context, pairs: &[Pair], sobol: Option<&[IndexRow]>) {
    let f = cx.file;
    let mut h = String::from("<div class=\"counts\">");
    for (status, n, why) in counts(cx) {
        let _ = write!(
            h,
            "<span class=\"badge {status}\" data-status=\"{status}\" title=\"{}\"><b>{n}</b> {status}</span>",
            escape(&why)
        );
    }
    let models = f.models().len();
    let rows = f.status.len();
    let _ = writeln!(
        h,
        "<span class=\"of\">of {rows} {}{}</span></div>",
        if rows == 1 { "row" } else { "rows" },
        if models > 1 {
            format!(" (one per cycle and model, {models} models)")
        } else {
            String::new()
        }
    );
    let failed: Vec<String> = counts(cx)
        .into_iter()
        .filter(|(s, n, _)| s == "failed" && *n > 0)
        .map(|(_, _, why)| why)
        .collect();
    if !failed.is_empty() {
        let _ = writeln!(
            h,
            "<p class=\"note\">Failed: {}; see <a href=\"#status\">Outcomes</a> for why.</p>",
            escape(&failed[0])
        );
    }
    let ok = f.status.iter().any(|s| s == "ok");
    if !ok {
        if f.status.iter().all(|s| s == "sampled") {
            h.push_str("<p class=\"warn\">No cycle was simulated: the file holds the drawn parameters only (<code>cranesim run --sample-only</code>).</p>\n");
        } else {
            h.push_str("<p class=\"warn\">No cycle finished ok: there is no distribution, ranking or difference to show. <a href=\"#status\">Outcomes</a> lists why the cycles did not finish.</p>\n");
        }
        page.headline(&h);
        return;
    }
    h.push_str("<div class=\"cols\"><div>");
    key_metrics(&mut h, cx);
    h.push_str("</div><div>");
    influences(&mut h, cx, pairs, sobol);
    h.push_str("</div></div>\n");
    page.headline(&h);
}

/// The key metrics' table.
fn key_metrics(h: &mut String, cx: &Context) {
    let chosen = super::key_metrics::choose(cx);
    h.push_str("<h3>Key metrics</h3>\n");
    if chosen.is_empty() {
        h.push_str("<p class=\"note\">No metric has ok values.</p>\n");
        return;
    }
    let labels: Vec<String> = cx
        .split
        .groups
        .iter()
        .map(|g| {
            if cx.is_split() {
                format!("{}: median [5 %, 95 %]", g.label)
            } else {
                "median [5 %, 95 %]".to_string()
            }
        })
        .collect();
    // Under --by, each group's difference of the means from the first.
    let reference = &cx.split.groups[0].label;
    let differences: Vec<String> = cx.split.groups[1..]
        .iter()
        .map(|g| format!("{} − {reference}", g.label))
        .collect();
    let mut header = vec!["", "metric", "unit"];
    header.extend(labels.iter().map(String::as_str));
    header.extend(differences.iter().map(String::as_str));
    let rows = chosen
        .iter()
        .map(|(aspect, m)| {
            let s = Scale::of(m);
            let mut r = vec![Cell::text(aspect), Cell::text(&m.name), Cell::text(&s.unit)];
            r.extend((0..cx.split.groups.len()).map(|g| Cell::num(median_range(cx, m, g, &s))));
            r.extend((1..cx.split.groups.len()).map(|g| Cell::num(difference(cx, m, g, &s))));
            r
        })
        .collect();
    h.push_str(&table(&header, rows));
}

/// The strongest influences' list.
fn influences(h: &mut String, cx: &Context, pairs: &[Pair], sobol: Option<&[IndexRow]>) {
    h.push_str("<h3>Strongest influences</h3>\n");
    if cx.file.parameters.is_empty() {
        h.push_str("<p class=\"note\">No parameter was sampled.</p>\n");
        return;
    }
    let mut items: Vec<String> = Vec::new();
    if let Some(rows) = sobol {
        let mut of: Vec<&IndexRow> = rows
            .iter()
            .filter(|r| {
                is_engineering(&r.metric)
                    && cx.metrics.iter().any(|m| m.name == r.metric)
                    && r.st.0.is_finite()
            })
            .collect();
        of.sort_by(|a, b| b.st.0.total_cmp(&a.st.0));
        for r in of.into_iter().take(INFLUENCES) {
            items.push(format!(
                "<li><b>{}</b> → {}: ST = {:.2} [{:.2}, {:.2}] <span class=\"note\">(total Sobol' index{})</span></li>",
                escape(&r.parameter),
                escape(&r.metric),
                r.st.0,
                r.st.1,
                r.st.2,
                if cx.file.models().len() > 1 { format!(", {}", escape(&r.model)) } else { String::new() }
            ));
        }
    }
    if items.is_empty() {
        for p in pairs.iter().take(INFLUENCES) {
            let s = p.spearman;
            items.push(format!(
                "<li><b>{}</b> → {}: ρ = {:+.2} [{:+.2}, {:+.2}] <span class=\"note\">(Spearman rank correlation, n = {}{})</span></li>",
                escape(&p.parameter),
                escape(&p.metric.name),
                s.rho,
                s.low,
                s.high,
                s.n,
                if cx.is_split() { format!(", {}", escape(&cx.split.groups[p.group].label)) } else { String::new() }
            ));
        }
    }
    if items.is_empty() {
        h.push_str("<p class=\"note\">No parameter–metric pair has a rank correlation whose 95 % interval excludes 0.</p>\n");
    } else {
        let _ = writeln!(h, "<ol class=\"influences\">{}</ol>", items.join(""));
    }
}
