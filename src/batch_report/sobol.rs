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
use scenarios::sensitivity::IndexRow;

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
