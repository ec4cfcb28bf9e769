//! Each group against the first (the reference): per metric the difference
//! of the means with its 95 % interval, cycle by cycle where the design
//! pairs the groups (the models of a paired scenario saw the same draws),
//! Welch's interval otherwise; and forest plots of the engineering
//! metrics' differences: in % of the reference mean where that mean is
//! well away from zero ([`relative_is_meaningful`]), in the metric's own
//! display unit otherwise (one small axis per metric).

use super::html::{figure, fmt, table, Cell, Page};
use super::scale::Scale;
use super::spread::{of_metric, Spread};
use super::svg::{escape, group_colour, Chart};
use super::Context;
use scenarios::analysis::compare::{Difference, Method};
use scenarios::analysis::results_file::NumericColumn;
use scenarios::analysis::stats::{mean, variance};

/// One metric's difference of group g against the reference.
struct Row<'a> {
    metric: &'a NumericColumn,
    scale: Scale,
    /// Means of the reference and of group g over their ok cycles [SI].
    means: (f64, f64),
    difference: Difference,
    /// Whether the difference is shown in % of the reference mean.
    relative: bool,
}

/// Whether a difference reads in % of the reference mean: only when that
/// mean is at least one pooled standard deviation away from zero
/// (|mean| ≥ s_pooled, a coefficient of variation of at most 1). Closer
/// to zero the percentage is the noise of the denominator (a kinetic
/// energy change of ~0.01 J at a cycle's end gives ±10^5 %), so such a
/// metric is shown in its own unit.
pub fn relative_is_meaningful(reference: &[f64], group: &[f64]) -> bool {
    let m = mean(reference);
    if !m.is_finite() || m == 0.0 {
        return false;
    }
    let (na, nb) = (reference.len() as f64, group.len() as f64);
    let pooled = if na + nb > 2.0 {
        let (va, vb) = (variance(reference), variance(group));
        let (va, vb) = (
            if va.is_finite() { va } else { 0.0 },
            if vb.is_finite() { vb } else { 0.0 },
        );
        (((na - 1.0).max(0.0) * va + (nb - 1.0).max(0.0) * vb) / (na + nb - 2.0)).sqrt()
    } else {
        0.0
    };
    m.abs() >= pooled
}

/// The rows of group `g` for `metrics` (those with a difference).
fn rows<'a>(cx: &Context, metrics: &[&'a NumericColumn], g: usize) -> Vec<Row<'a>> {
    let mut out = Vec::new();
    for m in metrics {
        // A constant (every group alike, e.g. a relief that never opened)
        // is named in the distributions instead.
        if of_metric(cx, m) != Spread::Varies {
            continue;
        }
        let Some(d) = cx.split.difference(cx.file, &m.values, g) else {
            continue;
        };
        let values =
            |k: usize| -> Vec<f64> { cx.ok_rows(k, &m.values).iter().map(|&i| m.values[i]).collect() };
        let (a, b) = (values(0), values(g));
        out.push(Row {
            metric: m,
            scale: Scale::of(m),
            means: (mean(&a), mean(&b)),
            difference: d,
            relative: relative_is_meaningful(&a, &b),
        });
    }
    out
}

/// The difference relative to the reference mean [%].
fn percent(v: f64, reference_mean: f64) -> f64 {
    100.0 * v / reference_mean.abs()
}

/// The note on the method (paired or Welch).
fn method_note(page: &mut Page, cx: &Context) {
    let reference = &cx.split.groups[0].label;
    page.note(&match cx.split.method() {
        Method::Paired => format!(
            "Each group minus the reference ({reference}), paired by cycle: every group ran the same cycles on the same draws, so the interval is the paired t interval of the per-cycle differences (over the cycles ok in both)."
        ),
        Method::Welch => format!(
            "Each group minus the reference ({reference}); the groups hold different cycles, so the interval is Welch's for independent samples."
        ),
    });
}

/// The table of `rows` (group `g` against the reference).
fn difference_table(page: &mut Page, cx: &Context, g: usize, rows: &[Row]) {
    let (reference, label) = (&cx.split.groups[0].label, &cx.split.groups[g].label);
    let cells = rows
        .iter()
        .map(|r| {
            let (s, d) = (&r.scale, &r.difference);
            let significant = d.low > 0.0 || d.high < 0.0;
            let diff = Cell::num(fmt(s.show(d.estimate)));
            vec![
                Cell::text(&r.metric.name),
                Cell::text(&s.unit),
                Cell::num(fmt(s.show(r.means.0))),
                Cell::num(fmt(s.show(r.means.1))),
                if significant {
                    diff.styled("font-weight:bold".into())
                } else {
                    diff
                },
                Cell::num(format!("[{}, {}]", fmt(s.show(d.low)), fmt(s.show(d.high)))),
                Cell::num(if r.relative {
                    format!("{:+.2} %", percent(d.estimate, r.means.0))
                } else {
                    "- (mean ≈ 0)".into()
                }),
                Cell::num(d.n.to_string()),
            ]
        })
        .collect();
    let (mean_of, mean_g) = (format!("mean, {reference}"), format!("mean, {label}"));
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
        cells,
    ));
    page.note("Bold: the interval excludes zero. Relative: in % of the reference mean, left out (mean ≈ 0) where that mean is within one pooled standard deviation of zero.");
}

/// Appends the section of the engineering metrics, with forest plots.
pub fn section(page: &mut Page, cx: &Context) {
    page.section("differences", "Differences between groups");
    method_note(page, cx);
    let metrics = cx.metrics_of_kind(true);
    let reference = &cx.split.groups[0].label;
    for g in 1..cx.split.groups.len() {
        let label = &cx.split.groups[g].label;
        page.push(&format!("<h3>{} − {}</h3>\n", escape(label), escape(reference)));
        let rows = rows(cx, &metrics, g);
        if rows.is_empty() {
            page.note("No metric varies with ok values in both groups: no difference to show.");
            continue;
        }
        difference_table(page, cx, g, &rows);
        let relative: Vec<&Row> = rows.iter().filter(|r| r.relative).collect();
        if !relative.is_empty() {
            page.push(&format!(
                "<div class=\"forest\" data-axis=\"percent\">{}</div>\n",
                figure(
                    &forest_percent(&relative, g),
                    &format!("{label} − {reference}, in % of the reference mean, with 95 % intervals"),
                )
            ));
        }
        let absolute: Vec<&Row> = rows.iter().filter(|r| !r.relative).collect();
        if !absolute.is_empty() {
            let mut figs = String::from("<div class=\"figs forest\" data-axis=\"units\">");
            for r in &absolute {
                figs.push_str(&forest_units(r, g));
            }
            figs.push_str("</div>\n");
            page.push(&format!(
                "<p class=\"note\">In the metric's own unit (its reference mean is within one pooled standard deviation of zero, so a percentage would mislead): {}.</p>\n",
                escape(&absolute.iter().map(|r| r.metric.name.as_str()).collect::<Vec<_>>().join(", "))
            ));
            page.push(&figs);
        }
    }
}

/// The differences of `metrics` (the diagnostics), tables only.
pub fn tables(page: &mut Page, cx: &Context, metrics: &[&NumericColumn]) {
    method_note(page, cx);
    let reference = &cx.split.groups[0].label;
    for g in 1..cx.split.groups.len() {
        let rows = rows(cx, metrics, g);
        if rows.is_empty() {
            continue;
        }
        page.push(&format!(
            "<h3>{} − {}</h3>\n",
            escape(&cx.split.groups[g].label),
            escape(reference)
        ));
        difference_table(page, cx, g, &rows);
    }
}

/// One row per metric: the relative difference and its interval [%].
fn forest_percent(rows: &[&Row], g: usize) -> String {
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    let pct = |r: &Row, v: f64| finite(percent(v, r.means.0));
    let lo = rows
        .iter()
        .map(|r| pct(r, r.difference.low))
        .fold(0.0f64, f64::min);
    let hi = rows
        .iter()
        .map(|r| pct(r, r.difference.high))
        .fold(0.0f64, f64::max);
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
    for (k, r) in rows.iter().enumerate() {
        let y = n - k as f64 - 0.5;
        let d = &r.difference;
        c.interval(
            pct(r, d.low),
            pct(r, d.estimate),
            pct(r, d.high),
            y,
            group_colour(g),
        );
        let py = c.py(y) + 4.0;
        c.text(204.0, py, "end", &r.metric.name);
    }
    c.finish()
}

/// One metric's difference and its interval on an axis of its display unit.
fn forest_units(r: &Row, g: usize) -> String {
    let (s, d) = (&r.scale, &r.difference);
    let v = [s.show(d.low), s.show(d.estimate), s.show(d.high)];
    let lo = v.iter().copied().filter(|x| x.is_finite()).fold(0.0f64, f64::min);
    let hi = v.iter().copied().filter(|x| x.is_finite()).fold(0.0f64, f64::max);
    let pad = 0.08 * (hi - lo).max(1e-12);
    let xlabel = if s.is_dimensionless() {
        "difference".to_string()
    } else {
        format!("difference [{}]", s.unit)
    };
    let mut c = Chart::rows(430.0, 78.0, (lo - pad, hi + pad), 1, &xlabel, 170.0);
    c.vline(0.0, "#555");
    c.interval(v[0], v[1], v[2], 0.5, group_colour(g));
    let py = c.py(0.5) + 4.0;
    c.text(164.0, py, "end", &r.metric.name);
    figure(&c.finish(), "")
}

#[cfg(test)]
mod tests {
    use super::relative_is_meaningful;

    #[test]
    fn a_mean_near_zero_against_its_spread_is_not_a_base_for_percent() {
        // kinetic_energy_change at a cycle's end: mean ~0.013 J, sd ~0.02 J.
        assert!(!relative_is_meaningful(
            &[0.001, 0.006, 0.05, 0.0],
            &[0.002, 0.01, 0.03, 0.0]
        ));
        // pump energy: mean 66 kJ, sd 20 kJ.
        assert!(relative_is_meaningful(&[45e3, 63e3, 94e3], &[60e3, 75e3, 110e3]));
        assert!(!relative_is_meaningful(&[0.0, 0.0], &[1.0, 2.0]));
        // A constant reference away from zero: relative.
        assert!(relative_is_meaningful(&[5.0, 5.0], &[5.0, 5.0]));
    }
}
