//! Each group against the first (the reference): per metric the difference
//! of the means with its 95 % interval, cycle by cycle where the design
//! pairs the groups (the models of a paired scenario saw the same draws),
//! Welch's interval otherwise; and a forest plot of the differences
//! relative to the reference mean, so metrics of different units share an
//! axis.

use super::html::{figure, fmt, table, Cell, Page};
use super::scale::{max_abs, Scale};
use super::svg::{escape, group_colour, Chart};
use super::Context;
use scenarios::analysis::compare::Method;
use scenarios::analysis::stats::mean;

/// Appends the section.
pub fn section(page: &mut Page, cx: &Context) {
    let split = cx.split;
    page.section("differences", "Differences between groups");
    let reference = &split.groups[0].label;
    page.note(&match split.method() {
        Method::Paired => format!(
            "Each group minus the reference ({reference}), paired by cycle: every group ran the same cycles on the same draws, so the interval is the paired t interval of the per-cycle differences (over the cycles ok in both)."
        ),
        Method::Welch => format!(
            "Each group minus the reference ({reference}); the groups hold different cycles, so the interval is Welch's for independent samples."
        ),
    });
    for g in 1..split.groups.len() {
        let label = &split.groups[g].label;
        page.push(&format!("<h3>{} − {}</h3>\n", escape(label), escape(reference)));
        let mut rows = Vec::new();
        // (metric, relative difference, low, high) in % of the reference mean.
        let mut forest: Vec<(String, f64, f64, f64)> = Vec::new();
        for m in &cx.metrics {
            let Some(d) = split.difference(cx.file, &m.values, g) else {
                continue;
            };
            let s = Scale::for_values(&m.unit, max_abs(&m.values));
            let group_mean = |k: usize| {
                mean(
                    &cx.ok_rows(k, &m.values)
                        .iter()
                        .map(|&i| m.values[i])
                        .collect::<Vec<_>>(),
                )
            };
            let (ma, mb) = (group_mean(0), group_mean(g));
            let rel = |v: f64| 100.0 * v / ma.abs();
            let relative = ma.abs() > 0.0 && ma.is_finite();
            if relative {
                forest.push((m.name.clone(), rel(d.estimate), rel(d.low), rel(d.high)));
            }
            let significant = d.low > 0.0 || d.high < 0.0;
            let diff = Cell::num(fmt(d.estimate * s.factor));
            rows.push(vec![
                Cell::text(&m.name),
                Cell::text(&s.unit),
                Cell::num(fmt(ma * s.factor)),
                Cell::num(fmt(mb * s.factor)),
                if significant {
                    diff.styled("font-weight:bold".into())
                } else {
                    diff
                },
                Cell::num(format!("[{}, {}]", fmt(d.low * s.factor), fmt(d.high * s.factor))),
                Cell::num(if relative {
                    format!("{:+.2} %", rel(d.estimate))
                } else {
                    "-".into()
                }),
                Cell::num(d.n.to_string()),
            ]);
        }
        let mean_of = format!("mean, {}", reference);
        let mean_g = format!("mean, {label}");
        page.push(&table(
            &[
                "metric",
                "unit",
                &mean_of,
                &mean_g,
                "difference",
                "95 % interval",
                "relative",
                "n",
            ],
            rows,
        ));
        page.note("Bold: the interval excludes zero.");
        if !forest.is_empty() {
            page.push(&figure(
                &forest_plot(&forest, g),
                &format!("{label} − {reference}, in % of the reference mean, with 95 % intervals"),
            ));
        }
    }
}

/// One row per metric: the relative difference and its interval [%].
fn forest_plot(rows: &[(String, f64, f64, f64)], g: usize) -> String {
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    let lo = rows.iter().map(|r| finite(r.2)).fold(0.0f64, f64::min);
    let hi = rows.iter().map(|r| finite(r.3)).fold(0.0f64, f64::max);
    let pad = 0.06 * (hi - lo).max(1e-9);
    let h = 50.0 + 18.0 * rows.len() as f64;
    let n = rows.len() as f64;
    let mut c = Chart::rows(
        760.0,
        h,
        (lo - pad, hi + pad),
        rows.len(),
        "difference [% of the reference mean]",
        210.0,
    );
    c.vline(0.0, "#555");
    for (k, (name, est, low, high)) in rows.iter().enumerate() {
        let y = n - k as f64 - 0.5;
        c.interval(*low, *est, *high, y, group_colour(g));
        let py = c.py(y) + 4.0;
        c.text(204.0, py, "end", name);
    }
    c.finish()
}
