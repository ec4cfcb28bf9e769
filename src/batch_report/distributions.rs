//! Each metric's distribution over the ok cycles: a histogram (groups
//! overlaid on shared bins, as fractions of each group's values so groups
//! of different sizes compare) and a table of count, mean, sd and the
//! 5/50/95 % quantiles, in display units. Engineering metrics here,
//! solver diagnostics in [`super::diagnostics`] (both through [`body`]);
//! metrics constant over the ok cycles or without values are named in one
//! line, not plotted.

use super::html::{figure, fmt, table, Cell, Page};
use super::scale::Scale;
use super::spread::{of_metric, Spread};
use super::svg::{group_colour, range_of, Chart};
use super::Context;
use scenarios::analysis::results_file::NumericColumn;
use scenarios::analysis::stats::Describe;

/// Bins of a histogram of n values: √n, between 6 and 40.
fn bin_count(n: usize) -> usize {
    ((n as f64).sqrt().ceil() as usize).clamp(6, 40)
}

/// Fraction of `v` in each of the `bins` equal bins of [lo, hi].
fn fractions(v: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<f64> {
    let mut h = vec![0.0; bins];
    for x in v {
        let k = (((x - lo) / (hi - lo)) * bins as f64).floor();
        h[(k.max(0.0) as usize).min(bins - 1)] += 1.0;
    }
    let n = v.len().max(1) as f64;
    h.iter().map(|c| c / n).collect()
}

/// The legend of the groups (colour swatches), empty without a split.
pub fn legend(cx: &Context) -> String {
    if !cx.is_split() {
        return String::new();
    }
    let items: Vec<String> = cx
        .split
        .groups
        .iter()
        .enumerate()
        .map(|(k, g)| {
            format!(
                "<span><span class=\"swatch\" style=\"background:{}\"></span>{}</span>",
                group_colour(k),
                super::svg::escape(&g.label)
            )
        })
        .collect();
    format!("<p>{}</p>\n", items.join(" &nbsp; "))
}

/// Appends the section of the engineering metrics.
pub fn section(page: &mut Page, cx: &Context) {
    page.section("metrics", "Metric distributions");
    let metrics = cx.metrics_of_kind(true);
    body(page, cx, &metrics, "metric-figs");
}

/// Histograms (in a `<div id="{id}">`) and the statistics table of
/// `metrics` over the ok cycles; constant and empty ones named in a line.
pub fn body(page: &mut Page, cx: &Context, metrics: &[&NumericColumn], id: &str) {
    if !cx.file.status.iter().any(|s| s == "ok") {
        page.note("No cycle finished ok: nothing to plot.");
        return;
    }
    page.note("Over the cycles with status ok; values in display units (the file holds SI).");
    page.push(&legend(cx));
    let mut figs = format!("<div class=\"figs\" id=\"{id}\">");
    let mut rows = Vec::new();
    let mut empty = Vec::new();
    let mut constant = Vec::new();
    for m in metrics {
        let s = Scale::of(m);
        match of_metric(cx, m) {
            Spread::Empty => {
                empty.push(m.name.as_str());
                continue;
            }
            Spread::Constant(v) => {
                constant.push(format!("{} = {}", m.name, s.text(v)));
                continue;
            }
            Spread::Varies => {}
        }
        let groups: Vec<Vec<f64>> = (0..cx.split.groups.len())
            .map(|g| cx.ok_rows(g, &m.values).iter().map(|&i| m.values[i]).collect())
            .collect();
        let total: usize = groups.iter().map(Vec::len).sum();
        let shown: Vec<Vec<f64>> = groups
            .iter()
            .map(|v| v.iter().map(|x| s.show(*x)).collect())
            .collect();
        let (lo, hi) = range_of(shown.iter().map(Vec::as_slice));
        let bins = bin_count(total / groups.len());
        let hist: Vec<Vec<f64>> = shown.iter().map(|v| fractions(v, lo, hi, bins)).collect();
        let top = hist.iter().flatten().fold(0.0f64, |a, &b| a.max(b)) * 1.08;
        let mut c = Chart::new(
            340.0,
            210.0,
            (lo, hi),
            (0.0, top.max(1e-9)),
            &m.name,
            &s.label(&m.name),
            "fraction",
        );
        let edges: Vec<f64> = (0..=bins)
            .map(|k| lo + (hi - lo) * k as f64 / bins as f64)
            .collect();
        for (g, h) in hist.iter().enumerate() {
            if !shown[g].is_empty() {
                // Overlaid groups in outline, so each stays visible.
                c.steps(
                    &edges,
                    h,
                    group_colour(g),
                    if cx.is_split() { 0.04 } else { 0.25 },
                );
            }
        }
        figs.push_str(&figure(&c.finish(), &format!("{} ok values", total)));
        for (g, v) in shown.iter().enumerate() {
            let d = Describe::of(v);
            rows.push(vec![
                Cell::text(&m.name),
                Cell::text(&s.unit),
                Cell::text(&cx.split.groups[g].label),
                Cell::num(d.count.to_string()),
                Cell::num(fmt(d.mean)),
                Cell::num(fmt(d.sd)),
                Cell::num(fmt(d.q05)),
                Cell::num(fmt(d.q50)),
                Cell::num(fmt(d.q95)),
            ]);
        }
    }
    figs.push_str("</div>\n");
    if rows.is_empty() {
        page.note("No metric here varies over the ok cycles: nothing to plot.");
    } else {
        page.push(&figs);
    }
    if !constant.is_empty() {
        page.push(&format!(
            "<p class=\"note\" id=\"{id}-constant\">Constant over the ok cycles (not plotted): {}.</p>\n",
            super::svg::escape(&constant.join(", "))
        ));
    }
    if !empty.is_empty() {
        page.push(&format!(
            "<p class=\"note\" id=\"{id}-empty\">No ok values (not applicable to the model, or no cycle finished ok): {}.</p>\n",
            super::svg::escape(&empty.join(", "))
        ));
    }
    if !rows.is_empty() {
        page.push(&table(
            &[
                "metric", "unit", "group", "count", "mean", "sd", "q05", "q50", "q95",
            ],
            rows,
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::fractions;

    #[test]
    fn fractions_sum_to_one_and_the_top_edge_is_inside() {
        let h = fractions(&[0.0, 0.5, 1.0, 1.0], 0.0, 1.0, 4);
        assert_eq!(h, vec![0.25, 0.0, 0.25, 0.5]);
        assert_eq!(h.iter().sum::<f64>(), 1.0);
    }
}
