//! What was run: file, scenario, models, seed, cycles, version, command;
//! the sampled parameters with their distributions and the range drawn;
//! the fixed ones; the scenario text. Parameter values in the display
//! units of the rest of the report ([`Scale::of`]: bar, MPa, kJ, ...),
//! the distributions' numbers converted alike.

use super::html::{fmt, table, Cell, Page};
use super::scale::Scale;
use super::svg::escape;
use super::Context;
use scenarios::distribution::Distribution;
use scenarios::scenario::Scenario;

/// `d` in words, its values shown in scale `s`, e.g. `uniform on [1500,
/// 5000]` (the log-sd of a lognormal stays as is: it has no unit).
fn describe(d: &Distribution, s: &Scale) -> String {
    let fmt = |v: f64| fmt(s.show(v));
    let bounds = |min: &Option<f64>, max: &Option<f64>| match (min, max) {
        (None, None) => String::new(),
        (lo, hi) => format!(
            ", truncated to [{}, {}]",
            lo.map_or("-inf".into(), fmt),
            hi.map_or("inf".into(), fmt)
        ),
    };
    let list = |v: &[f64]| v.iter().map(|x| fmt(*x)).collect::<Vec<_>>().join(", ");
    let plain = |v: &[f64]| {
        v.iter()
            .map(|x| super::html::fmt(*x))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match d {
        Distribution::Fixed { value } => format!("fixed {}", fmt(*value)),
        Distribution::Uniform { min, max } => format!("uniform on [{}, {}]", fmt(*min), fmt(*max)),
        Distribution::Normal { mean, sd, min, max } => {
            format!("normal, mean {}, sd {}{}", fmt(*mean), fmt(*sd), bounds(min, max))
        }
        Distribution::Lognormal {
            median,
            sigma,
            min,
            max,
        } => format!(
            "lognormal, median {}, log-sd {}{}",
            fmt(*median),
            super::html::fmt(*sigma),
            bounds(min, max)
        ),
        Distribution::Triangular { min, mode, max } => {
            format!(
                "triangular on [{}, {}], mode {}",
                fmt(*min),
                fmt(*max),
                fmt(*mode)
            )
        }
        Distribution::Choice { values, weights } => match weights {
            Some(w) => format!("choice of {{{}}}, weights {{{}}}", list(values), plain(w)),
            None => format!("choice of {{{}}}, equally likely", list(values)),
        },
        Distribution::Grid {
            values,
            min,
            max,
            steps,
            axis,
        } => {
            let points = match (values, min, max, steps) {
                (Some(v), ..) => format!("{{{}}}", list(v)),
                (None, Some(a), Some(b), Some(n)) => format!("{n} points on [{}, {}]", fmt(*a), fmt(*b)),
                _ => "-".into(),
            };
            let axis = axis
                .as_ref()
                .map(|a| format!(" (axis `{a}`)"))
                .unwrap_or_default();
            format!("grid {points}{axis}")
        }
    }
}

/// Appends the section.
pub fn section(page: &mut Page, cx: &Context, scenario: Option<&Scenario>) {
    let f = cx.file;
    page.section("run", "What was run");
    let meta = |k: &str| f.meta(&format!("cranesim.{k}")).unwrap_or("-").to_string();
    let mut facts = vec![
        ("results file", f.path.display().to_string()),
        ("scenario", scenario.map_or("-".into(), |s| s.name.clone())),
        ("from", meta("scenario_origin")),
        (
            "description",
            scenario.map_or("-".into(), |s| s.description.clone()),
        ),
        ("model(s)", f.model_label()),
        ("preset", meta("preset")),
        ("seed", meta("seed")),
        ("cycles", meta("cycles")),
        ("cycles in this file", meta("shard")),
        ("rows", f.status.len().to_string()),
        ("cranesim version", meta("version")),
        ("command", meta("command")),
    ];
    if let Some(c) = &cx.split.column {
        facts.push(("split by", c.clone()));
    }
    let rows = facts
        .into_iter()
        .map(|(k, v)| vec![Cell::text(k), Cell::text(&v)])
        .collect();
    page.push(&table(&["", ""], rows));

    page.push("<h3>Sampled parameters</h3>\n");
    if f.parameters.is_empty() {
        page.note("No parameter was sampled: every cycle ran the same parameters.");
    } else {
        let rows = f
            .parameters
            .iter()
            .map(|p| {
                let scale = Scale::of(p);
                let d = scenario
                    .and_then(|s| s.vary.get(&p.name))
                    .map_or("- (the file's scenario text is unreadable)".into(), |d| {
                        describe(d, &scale)
                    });
                let drawn = scenarios::analysis::stats::sorted_finite(&p.values);
                let range = match (drawn.first(), drawn.last()) {
                    (Some(a), Some(b)) => format!("[{}, {}]", fmt(scale.show(*a)), fmt(scale.show(*b))),
                    _ => "-".into(),
                };
                vec![
                    Cell::text(&p.name),
                    Cell::text(&scale.unit),
                    Cell::text(&d),
                    Cell::num(range),
                ]
            })
            .collect();
        page.push(&table(
            &["parameter", "unit", "distribution", "drawn range"],
            rows,
        ));
    }
    if !f.fixed.is_empty() {
        page.push("<h3>Fixed parameters ([set], --set)</h3>\n");
        let rows = f
            .fixed
            .iter()
            .map(|p| {
                let v = p.values.first().copied().unwrap_or(f64::NAN);
                let scale = Scale::of(p);
                vec![
                    Cell::text(&p.name),
                    Cell::text(&scale.unit),
                    Cell::num(fmt(scale.show(v))),
                ]
            })
            .collect();
        page.push(&table(&["parameter", "unit", "value"], rows));
    }
    if let Some(text) = f.meta("cranesim.scenario") {
        page.push(&format!(
            "<details><summary>Scenario file</summary><pre>{}</pre></details>\n",
            escape(text)
        ));
    }
}
