//! The Sobol' indices of `cranesim sensitivity` (`--sobol FILE`): per
//! metric a bar chart of the first-order (S1) and total (ST) index of each
//! parameter with its 95 % interval, and a table of the ranking by ST
//! beside the Spearman ranking of the results file. Where they disagree,
//! ST − S1 (the share of variance through interactions) or a non-monotone
//! effect (large S1, small |ρ|) is usually why.

use super::html::{figure, table, Cell, Page};
use super::svg::{group_colour, Chart};
use super::Context;
use scenarios::analysis::rank::ranking;
use scenarios::sensitivity::{ChannelIndexRow, IndexRow};

/// Appends the section for the indices `rows`.
pub fn section(page: &mut Page, cx: &Context, rows: &[IndexRow], source: &str) {
    page.section("sobol", "Sobol' indices");
    page.note(&format!(
        "From {source}: first-order S1 (dark: the share of the metric's variance due to the parameter alone) and total ST (light: including its interactions), with 95 % bootstrap intervals. ST − S1 is the share through interactions."
    ));
    let mut models: Vec<&str> = Vec::new();
    for r in rows {
        if !models.contains(&r.model.as_str()) {
            models.push(&r.model);
        }
    }
    let mut table_rows = Vec::new();
    for model in &models {
        let mut figs = String::from("<div class=\"figs\">");
        for m in &cx.metrics {
            let mut of: Vec<&IndexRow> = rows
                .iter()
                .filter(|r| r.model == *model && r.metric == m.name)
                .collect();
            if of.is_empty() {
                continue;
            }
            of.sort_by(|a, b| b.st.0.total_cmp(&a.st.0));
            figs.push_str(&figure(&bars(&of), &format!("{} ({model})", m.name)));
            // Spearman over the results file's rows of this model.
            let ok: Vec<usize> = (0..cx.file.status.len())
                .filter(|&i| {
                    cx.file.model[i] == *model && cx.file.status[i] == "ok" && m.values[i].is_finite()
                })
                .collect();
            let y: Vec<f64> = ok.iter().map(|&i| m.values[i]).collect();
            let xs: Vec<(String, Vec<f64>)> = cx
                .file
                .parameters
                .iter()
                .map(|p| (p.name.clone(), ok.iter().map(|&i| p.values[i]).collect()))
                .collect();
            let named: Vec<(&str, &[f64])> = xs.iter().map(|(n, v)| (n.as_str(), v.as_slice())).collect();
            let spearman = ranking(&y, &named);
            let by_st: Vec<String> = of
                .iter()
                .map(|r| format!("{} {:.2}", r.parameter, r.st.0))
                .collect();
            let by_rho: Vec<String> = spearman
                .iter()
                .filter_map(|i| i.spearman.map(|s| format!("{} {:+.2}", i.parameter, s.rho)))
                .collect();
            let agree =
                of.first().map(|r| r.parameter.as_str()) == spearman.first().map(|i| i.parameter.as_str());
            let interaction = of.first().map_or(f64::NAN, |r| r.st.0 - r.s1.0);
            table_rows.push(vec![
                Cell::text(&format!("{} ({model})", m.name)),
                Cell::text(&by_st.join(", ")),
                Cell::text(&by_rho.join(", ")),
                Cell::text(if agree { "yes" } else { "no" }),
                Cell::num(format!("{interaction:.3}")),
            ]);
        }
        figs.push_str("</div>\n");
        page.push(&figs);
    }
    page.push("<h3>Ranking by total index against the Spearman ranking</h3>\n");
    page.push(&table(
        &[
            "metric",
            "by ST (Sobol')",
            "by |ρ| (Spearman, this file)",
            "same leader",
            "ST − S1 of the leader",
        ],
        table_rows,
    ));
}

/// Horizontal bars of S1 and ST per parameter (largest ST first).
fn bars(of: &[&IndexRow]) -> String {
    let hi = of.iter().map(|r| r.st.2.max(r.s1.2)).fold(1.0f64, f64::max);
    let lo = of.iter().map(|r| r.s1.1.min(r.st.1)).fold(0.0f64, f64::min);
    let n = of.len();
    let mut c = Chart::rows(420.0, 50.0 + 30.0 * n as f64, (lo, hi), n, "Sobol' index", 150.0);
    for (k, r) in of.iter().enumerate() {
        let y = n as f64 - k as f64 - 0.5;
        c.hbar(r.st.0, y + 0.18, 9.0, "#a0cbe8");
        c.hbar(r.s1.0, y - 0.18, 9.0, group_colour(0));
        c.interval(r.st.1, r.st.0, r.st.2, y + 0.18, "#6b9ac4");
        c.interval(r.s1.1, r.s1.0, r.s1.2, y - 0.18, "#2b4a6f");
        let py = c.py(y) + 4.0;
        c.text(146.0, py, "end", &r.parameter);
    }
    c.vline(0.0, "#555");
    c.finish()
}

/// Appends the time-resolved indices: per model and channel, ST(t) (solid)
/// and S1(t) (thin) of each parameter.
pub fn channels_section(page: &mut Page, rows: &[ChannelIndexRow], source: &str) {
    page.section("sobol-channels", "Time-resolved Sobol' indices");
    page.note(&format!(
        "From {source}: at each recorded time, the share of the channel's variance over the design due to each parameter: total ST (solid) and first-order S1 (thin). Gaps: the channel has no spread there (every cycle alike)."
    ));
    let mut keys: Vec<(&str, &str)> = Vec::new();
    for r in rows {
        if !keys.contains(&(r.model.as_str(), r.channel.as_str())) {
            keys.push((&r.model, &r.channel));
        }
    }
    let mut figs = String::from("<div class=\"figs\">");
    for (model, channel) in keys {
        let of: Vec<&ChannelIndexRow> = rows
            .iter()
            .filter(|r| r.model == model && r.channel == channel)
            .collect();
        let mut params: Vec<&str> = Vec::new();
        for r in &of {
            if !params.contains(&r.parameter.as_str()) {
                params.push(&r.parameter);
            }
        }
        let times: Vec<f64> = of
            .iter()
            .filter(|r| r.parameter == params[0])
            .map(|r| r.t)
            .collect();
        let xr = super::svg::range_of([times.as_slice()]);
        let top = of
            .iter()
            .map(|r| r.st)
            .filter(|v| v.is_finite())
            .fold(1.0f64, f64::max);
        let mut c = Chart::new(
            640.0,
            300.0,
            xr,
            (0.0, top * 1.04),
            &format!("{channel} ({model})"),
            "t [s]",
            "Sobol' index",
        );
        let mut legend = Vec::new();
        for (k, p) in params.iter().enumerate() {
            let mine: Vec<&&ChannelIndexRow> = of.iter().filter(|r| r.parameter == *p).collect();
            let t: Vec<f64> = mine.iter().map(|r| r.t).collect();
            let st: Vec<f64> = mine.iter().map(|r| r.st).collect();
            let s1: Vec<f64> = mine.iter().map(|r| r.s1).collect();
            c.line(&t, &st, group_colour(k), 1.8);
            c.line(&t, &s1, group_colour(k), 0.7);
            legend.push(format!(
                "<span><span class=\"swatch\" style=\"background:{}\"></span>{}</span>",
                group_colour(k),
                super::svg::escape(p)
            ));
        }
        figs.push_str(&format!(
            "<figure>{}<figcaption>{}</figcaption></figure>\n",
            c.finish(),
            legend.join(" &nbsp; ")
        ));
    }
    figs.push_str("</div>\n");
    page.push(&figs);
}
