//! Which sampled parameter moves which engineering metric: the Spearman
//! ranking (a table per group: ρ_s per metric and parameter, its 95 %
//! interval on hover, the strongest per metric in bold) and scatter plots
//! of the strongest parameter–metric pairs only ([`MAX_SCATTER`], by
//! |ρ_s|; points coloured by the metric's most influential other
//! parameter, or by group with `--by`). Solver diagnostics and metrics
//! without spread are left out (see [`super::classify`], [`super::spread`]).

use super::classify::is_engineering;
use super::distributions::legend;
use super::html::{figure, table, Cell, Page};
use super::scale::Scale;
use super::spread::{of_metric, Spread};
use super::svg::{group_colour, range_of, viridis, Chart};
use super::Context;
use scenarios::analysis::rank::{ranking, Influence, Spearman};
use scenarios::analysis::results_file::NumericColumn;

/// Most scatter plots drawn: the strongest pairs; the table ranks all.
pub const MAX_SCATTER: usize = 6;
/// Background of a cell of correlation ρ: red for positive, blue for
/// negative, stronger for larger |ρ|.
fn shade(rho: f64) -> String {
    let a = (rho.abs() * 0.65).min(0.65);
    if rho >= 0.0 {
        format!("background:rgba(214,39,40,{a:.2})")
    } else {
        format!("background:rgba(31,119,180,{a:.2})")
    }
}

/// The Spearman ranking of `metric` over `rows`.
fn rank_over(cx: &Context, metric: &NumericColumn, rows: &[usize]) -> Vec<Influence> {
    let y: Vec<f64> = rows.iter().map(|&i| metric.values[i]).collect();
    let xs: Vec<Vec<f64>> = cx
        .file
        .parameters
        .iter()
        .map(|p| rows.iter().map(|&i| p.values[i]).collect())
        .collect();
    let named: Vec<(&str, &[f64])> = cx
        .file
        .parameters
        .iter()
        .zip(&xs)
        .map(|(p, x)| (p.name.as_str(), x.as_slice()))
        .collect();
    ranking(&y, &named)
}

/// A correlation cell: ρ (bold if the strongest), interval on hover.
fn rho_cell(s: Option<Spearman>, strongest: bool) -> Cell {
    match s {
        None => Cell::num("-".into()),
        Some(s) => {
            let text = format!("{:+.2}", s.rho);
            let text = if strongest { format!("<b>{text}</b>") } else { text };
            Cell::html(format!(
                "<span title=\"95 % interval [{:+.3}, {:+.3}], n = {}\">{text}</span>",
                s.low, s.high, s.n
            ))
            .styled(format!("{};text-align:right", shade(s.rho)))
        }
    }
}

/// One parameter–metric pair with its rank correlation in one group.
#[derive(Clone)]
pub struct Pair<'a> {
    /// The group (index into the split) where the correlation was found.
    pub group: usize,
    /// The metric.
    pub metric: &'a NumericColumn,
    /// The sampled parameter's name.
    pub parameter: String,
    /// Spearman's ρ_s with its 95 % interval.
    pub spearman: Spearman,
}

/// The engineering metrics that vary over the ok cycles (those ranked).
fn ranked_metrics<'a>(cx: &Context<'a>) -> Vec<&'a NumericColumn> {
    cx.metrics
        .iter()
        .copied()
        .filter(|m| is_engineering(&m.name) && of_metric(cx, m) == Spread::Varies)
        .collect()
}

/// Every parameter–metric pair whose 95 % interval excludes 0, strongest
/// |ρ_s| first; a pair strong in several groups is listed once, with its
/// strongest group.
pub fn strongest<'a>(cx: &Context<'a>) -> Vec<Pair<'a>> {
    let mut out: Vec<Pair<'a>> = Vec::new();
    for m in ranked_metrics(cx) {
        for g in 0..cx.split.groups.len() {
            let ok = cx.ok_rows(g, &m.values);
            for i in rank_over(cx, m, &ok) {
                let Some(s) = i.spearman else { continue };
                if !(s.low > 0.0 || s.high < 0.0) {
                    continue;
                }
                match out
                    .iter_mut()
                    .find(|p| p.metric.name == m.name && p.parameter == i.parameter)
                {
                    Some(p) if p.spearman.rho.abs() >= s.rho.abs() => {}
                    Some(p) => {
                        p.group = g;
                        p.spearman = s;
                    }
                    None => out.push(Pair {
                        group: g,
                        metric: m,
                        parameter: i.parameter,
                        spearman: s,
                    }),
                }
            }
        }
    }
    out.sort_by(|a, b| b.spearman.rho.abs().total_cmp(&a.spearman.rho.abs()));
    out
}

/// Appends the section; `pairs` from [`strongest`].
pub fn section(page: &mut Page, cx: &Context, pairs: &[Pair]) {
    page.section("sensitivity", "Sensitivity");
    let params = &cx.file.parameters;
    if params.is_empty() {
        page.note("No parameter was sampled, so there is nothing to rank.");
        return;
    }
    let metrics = ranked_metrics(cx);
    if metrics.is_empty() {
        page.note("No engineering metric varies over the ok cycles, so there is nothing to rank.");
        return;
    }
    page.note("Spearman's rank correlation ρ of each engineering metric with each sampled parameter over the ok cycles: +1 the metric rises with the parameter, −1 it falls, 0 no monotone relation (non-monotone effects and interactions need the Sobol indices of a sensitivity study). Hover a cell for its 95 % interval (Fisher z, se √(1.06/(n−3))); bold and named on the right: the strongest, when its interval excludes 0. Constant metrics and solver diagnostics are not ranked.");
    let mut header: Vec<&str> = vec!["metric"];
    header.extend(params.iter().map(|p| p.name.as_str()));
    header.push("most influential");
    // Most influential other parameter per metric, for the scatter colours.
    let mut leaders: Vec<(String, Vec<String>)> = Vec::new();
    for (g, group) in cx.split.groups.iter().enumerate() {
        if cx.is_split() {
            page.push(&format!("<h3>{}</h3>\n", super::svg::escape(&group.label)));
        }
        let mut rows = Vec::new();
        for m in &metrics {
            let ok = cx.ok_rows(g, &m.values);
            let r = rank_over(cx, m, &ok);
            // The strongest counts as influential only if its interval excludes 0.
            let top = r
                .first()
                .filter(|i| i.spearman.is_some_and(|s| s.low > 0.0 || s.high < 0.0))
                .map(|i| i.parameter.clone());
            let mut row = vec![Cell::text(&m.name)];
            for p in params {
                let s = r.iter().find(|i| i.parameter == p.name).and_then(|i| i.spearman);
                row.push(rho_cell(s, top.as_deref() == Some(p.name.as_str())));
            }
            row.push(Cell::text(
                top.as_deref().unwrap_or("none (every interval includes 0)"),
            ));
            rows.push(row);
            if g == 0 {
                leaders.push((
                    m.name.clone(),
                    r.into_iter()
                        .filter(|i| i.spearman.is_some())
                        .map(|i| i.parameter)
                        .collect(),
                ));
            }
        }
        page.push(&table(&header, rows));
    }
    scatter(page, cx, pairs, &leaders);
}

/// Every `step`-th of `rows` so at most `max` remain.
fn thin(rows: Vec<usize>, max: usize) -> Vec<usize> {
    if rows.len() <= max {
        return rows;
    }
    let step = rows.len().div_ceil(max);
    rows.into_iter().step_by(step).collect()
}

/// The strongest [`MAX_SCATTER`] pairs, metric against parameter.
fn scatter(page: &mut Page, cx: &Context, pairs: &[Pair], leaders: &[(String, Vec<String>)]) {
    let shown = &pairs[..pairs.len().min(MAX_SCATTER)];
    page.push("<h3 id=\"scatter\">The strongest pairs, metric against parameter</h3>\n");
    if shown.is_empty() {
        page.note(
            "No parameter–metric pair has a rank correlation whose interval excludes 0: nothing to plot.",
        );
        return;
    }
    page.note(&format!(
        "The {} pairs of largest |ρ| whose interval excludes 0 (of {} such pairs); the table above ranks every pair.",
        shown.len(),
        pairs.len()
    ));
    page.push(&legend(cx));
    let params = &cx.file.parameters;
    let mut thinned = false;
    let mut figs = String::from("<div class=\"figs\">");
    for pair in shown {
        let m = pair.metric;
        let Some(p) = params.iter().find(|q| q.name == pair.parameter) else {
            continue;
        };
        let groups: Vec<Vec<usize>> = (0..cx.split.groups.len())
            .map(|g| {
                thin(
                    cx.ok_rows(g, &m.values),
                    cx.max_points / cx.split.groups.len().max(1) + 1,
                )
            })
            .collect();
        thinned |= (0..groups.len()).any(|g| groups[g].len() < cx.ok_rows(g, &m.values).len());
        let (sx, sy) = (Scale::of(p), Scale::of(m));
        let x = |i: usize| sx.show(p.values[i]);
        let y = |i: usize| sy.show(m.values[i]);
        let all: Vec<usize> = groups.concat();
        let xr = range_of([all.iter().map(|&i| x(i)).collect::<Vec<_>>().as_slice()]);
        let yr = range_of([all.iter().map(|&i| y(i)).collect::<Vec<_>>().as_slice()]);
        let title = format!("ρ = {:+.2}", pair.spearman.rho);
        let mut c = Chart::new(
            320.0,
            220.0,
            xr,
            yr,
            &title,
            &sx.label(&p.name),
            &sy.label(&m.name),
        );
        let caption;
        if cx.is_split() {
            for (g, rows) in groups.iter().enumerate() {
                let (xs, ys): (Vec<f64>, Vec<f64>) = rows.iter().map(|&i| (x(i), y(i))).unzip();
                c.points(&xs, &ys, group_colour(g), 3.5);
            }
            caption = format!("colour: group; ρ in {}", cx.split.groups[pair.group].label);
        } else {
            let colour_by = leaders
                .iter()
                .find(|(n, _)| *n == m.name)
                .and_then(|(_, l)| l.iter().find(|n| **n != p.name))
                .and_then(|n| params.iter().find(|q| &q.name == n));
            match colour_by {
                Some(q) => {
                    let (lo, hi) = range_of([q.values.as_slice()]);
                    // Ten colour buckets: one path each.
                    for b in 0..10 {
                        let (xs, ys): (Vec<f64>, Vec<f64>) = groups[0]
                            .iter()
                            .filter(|&&i| {
                                let t = (q.values[i] - lo) / (hi - lo);
                                ((t * 10.0).floor() as i64).clamp(0, 9) == b
                            })
                            .map(|&i| (x(i), y(i)))
                            .unzip();
                        c.points(&xs, &ys, &viridis((b as f64 + 0.5) / 10.0), 3.5);
                    }
                    caption = format!("colour: {} (dark low, yellow high)", q.name);
                }
                None => {
                    let (xs, ys): (Vec<f64>, Vec<f64>) = groups[0].iter().map(|&i| (x(i), y(i))).unzip();
                    c.points(&xs, &ys, group_colour(0), 3.5);
                    caption = String::new();
                }
            }
        }
        figs.push_str(&figure(&c.finish(), &caption));
    }
    figs.push_str("</div>\n");
    page.push(&figs);
    if thinned {
        page.note(&format!(
            "Scatter plots show at most {} points (every k-th ok cycle); the statistics use all.",
            cx.max_points
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::thin;

    #[test]
    fn thinning_keeps_at_most_max_evenly_spaced_rows() {
        let r = thin((0..1000).collect(), 300);
        assert!(r.len() <= 300 && r.len() >= 250, "{}", r.len());
        assert_eq!(r[1] - r[0], 4);
        assert_eq!(thin(vec![1, 2, 3], 10), vec![1, 2, 3]);
    }
}
