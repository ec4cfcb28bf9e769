//! `cranesim report` (issue 12 item 1): a self-contained HTML report of a
//! results file, opened in headless Chromium (no console message, a
//! screenshot with content), split by a column (`--by cbv.psi`, and `--by
//! model` of a paired run, whose differences are checked against a
//! computation of their own), and refusing bad requests with nothing
//! written. The headline (issue 36 item 4): its counts against the file's
//! status column, a screenshot with it in the first viewport; engineering
//! metrics apart from the solver diagnostics, constant metrics not
//! plotted, at most `MAX_SCATTER` scatter plots, a forest plot without
//! absurd percentages; files with no ok cycle still give a report.
//!
//! `CRANESIM_SCREENSHOTS=DIR` copies the screenshots there (docs/cli.md's).

mod common;

use arrow_array::Array;
use common::browser::{ink, render};
use common::{cranesim, scratch_dir, table};
use std::path::{Path, PathBuf};

fn ok(args: &[&str]) -> String {
    let o = cranesim(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).to_string()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The report loads no resource and runs no script: every `http` in it is
/// the SVG namespace.
fn assert_self_contained(html: &str) {
    for bad in ["<script", "<link", "<img", "<iframe", "url(", "src="] {
        assert!(!html.contains(bad), "the report contains {bad}");
    }
    let http = html.matches("http").count();
    let ns = html.matches("http://www.w3.org/2000/svg").count();
    assert_eq!(http, ns, "a reference other than the SVG namespace");
}

/// Renders `html` in Chromium and asserts a clean load and a page with
/// content: no console message, at least 5 % ink and 50 colours in the
/// screenshot (a blank or text-only page has neither), every SVG in the
/// DOM. Copies the screenshot to $CRANESIM_SCREENSHOTS.
fn assert_renders(html: &Path, dir: &Path, height: u32) -> String {
    let r = render(html, dir, 1400, height);
    assert!(r.console.is_empty(), "console messages: {:#?}", r.console);
    let (ink, colours) = ink(&r.png);
    assert!(
        ink > 0.05 && colours > 50,
        "screenshot nearly blank: ink {ink}, {colours} colours"
    );
    let text = std::fs::read_to_string(html).unwrap();
    assert_eq!(r.dom.matches("<svg").count(), text.matches("<svg").count());
    if let Ok(to) = std::env::var("CRANESIM_SCREENSHOTS") {
        std::fs::copy(&r.png, Path::new(&to).join(r.png.file_name().unwrap())).unwrap();
    }
    text
}

/// The negative control: the checks above catch a console error, an
/// uncaught exception and a blank page.
#[test]
fn the_browser_checks_catch_console_errors_and_blank_pages() {
    let d = scratch_dir("report", "control");
    let bad = d.join("bad.html");
    std::fs::write(
        &bad,
        "<!DOCTYPE html><html><body><p>x</p><script>console.error('planted'); missing();</script></body></html>",
    )
    .unwrap();
    let r = render(&bad, &d, 400, 300);
    assert!(
        r.console.iter().any(|l| l.contains("planted")),
        "{:#?}",
        r.console
    );
    assert!(
        r.console.iter().any(|l| l.contains("missing is not defined")),
        "{:#?}",
        r.console
    );
    let blank = d.join("blank.html");
    std::fs::write(&blank, "<!DOCTYPE html><html><body></body></html>").unwrap();
    let (ink, colours) = ink(&render(&blank, &d, 400, 300).png);
    assert!(ink < 0.01 && colours < 5, "ink {ink}, {colours} colours");
}

/// `boom-robustness` with its time series: every section, the histograms
/// and scatter plots of every metric, the time-series panels, and a
/// sensitivity ranking that names the physics: the holding pressure p2 is
/// the load over the piston area (paper III §3), so `geometry.mass` must
/// be its most influential parameter with ρ near 1.
#[test]
fn boom_robustness_report_opens_in_chromium() {
    let d = scratch_dir("report", "boom");
    let (res, ts, out) = (
        d.join("boom-robustness.parquet"),
        d.join("ts.parquet"),
        d.join("boom-robustness.html"),
    );
    ok(&[
        "run",
        "boom-robustness",
        "--cycles",
        "120",
        "--out",
        s(&res),
        "--timeseries",
        s(&ts),
        "--quiet",
    ]);
    let printed = ok(&["report", s(&res), "--timeseries", s(&ts)]);
    assert!(printed.contains("boom-robustness.html"), "{printed}");
    let html = assert_renders(&out, &d, 3000);
    assert_self_contained(&html);
    for id in ["run", "status", "metrics", "sensitivity", "timeseries"] {
        assert!(html.contains(&format!("id=\"{id}\"")), "no section {id}");
    }
    assert!(!html.contains("id=\"differences\""), "no split, no differences");
    let t = table(&res);
    assert_eq!(t.num_rows(), 120);
    // One histogram per metric that varies over the ok cycles, engineering
    // and diagnostic together; none of a constant or empty one.
    let spreads = metric_spreads(&res);
    let varying = spreads.iter().filter(|m| m.1 == Spread::Varies).count();
    let histograms = block(&html, "id=\"metric-figs\"").matches("<svg").count()
        + block(&html, "id=\"diagnostic-figs\"").matches("<svg").count();
    assert_eq!(histograms, varying, "{spreads:?}");
    // Scatter plots of the strongest pairs only.
    let scatter = section_of(&html, "id=\"scatter\"").matches("<svg").count();
    assert!((1..=MAX_SCATTER).contains(&scatter), "{scatter} scatter plots");
    // The channels: every column but cycle, model, status and t.
    let channels = table(&ts).num_columns() - 4;
    assert_eq!(
        section_of(&html, "id=\"timeseries\"").matches("<svg").count(),
        channels
    );
    diagnostics_apart_and_constants_unplotted(&html, &spreads);
    let row = html
        .lines()
        .find(|l| l.starts_with("<tr><td class=\"l\">p2_hold</td><td") && l.contains("title=\"95 %"))
        .expect("a sensitivity row of p2_hold");
    assert!(row.ends_with("<td class=\"l\">geometry.mass</td></tr>"), "{row}");
    assert!(row.contains("<b>+0.9") || row.contains("<b>+1.00"), "{row}");
    // The plotted cycles: lowest, median and highest supply energy.
    for why in [
        "lowest supply_energy",
        "median supply_energy",
        "highest supply_energy",
    ] {
        assert!(html.contains(why), "no cycle chosen as {why}");
    }
}

/// Runs `scenario` for `cycles` cycles, reports it split `--by` into
/// `html_name`, renders and checks the page; the results path and the HTML.
fn split_report(test: &str, scenario: &str, cycles: &str, by: &str, html_name: &str) -> (PathBuf, String) {
    let d = scratch_dir("report", test);
    let (res, out) = (d.join("r.parquet"), d.join(html_name));
    ok(&["run", scenario, "--cycles", cycles, "--out", s(&res), "--quiet"]);
    ok(&["report", s(&res), "--by", by, "--out", s(&out)]);
    let html = assert_renders(&out, &d, 3000);
    assert_self_contained(&html);
    (res, html)
}

/// `--by cbv.psi`: one group per pilot ratio of the scenario's choice,
/// every table and figure split, Welch differences against ψ = 1.
#[test]
fn split_by_pilot_ratio_opens_in_chromium() {
    let (_, html) = split_report("psi", "boom-robustness", "120", "cbv.psi", "by-cbv-psi.html");
    let groups = ["1", "1.5", "2.25", "3", "4", "5"];
    for g in groups {
        assert!(
            html.contains(&format!("<h3>cbv.psi = {g}</h3>")),
            "no sensitivity table of ψ = {g}"
        );
    }
    assert_eq!(
        section_of(&html, "id=\"differences\"")
            .matches(" − cbv.psi = 1</h3>")
            .count(),
        groups.len() - 1
    );
    assert!(
        html.contains("Welch"),
        "groups of a sampled parameter are independent"
    );
    assert!(!html.contains("paired t interval"));
}

/// `--sobol`: the indices of `cranesim sensitivity` as bar charts and the
/// ranking against Spearman's, and `--sobol-channels` the time-resolved
/// indices of p2, rendered in Chromium; the leader of p2_hold
/// by total index is the payload, as the Spearman ranking says.
#[test]
fn sobol_section_opens_in_chromium() {
    let d = scratch_dir("report", "sobol");
    let (ix, ev, out) = (d.join("ix.parquet"), d.join("ev.parquet"), d.join("sobol.html"));
    let sc = format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"));
    let (ch, ts) = (d.join("ch.parquet"), d.join("ts.parquet"));
    ok(&[
        "sensitivity",
        &sc,
        "--base-samples",
        "32",
        "--out",
        s(&ix),
        "--evaluations",
        s(&ev),
        "--channel",
        "p2",
        "--interval",
        "0.25",
        "--channel-out",
        s(&ch),
        "--timeseries",
        s(&ts),
        "--quiet",
    ]);
    ok(&[
        "report",
        s(&ev),
        "--sobol",
        s(&ix),
        "--sobol-channels",
        s(&ch),
        "--out",
        s(&out),
    ]);
    let html = assert_renders(&out, &d, 2000);
    assert_self_contained(&html);
    assert!(html.contains("id=\"sobol\""));
    assert!(html.contains("id=\"sobol-channels\"") && html.contains("p2 (boom)"));
    let row = html
        .lines()
        .find(|l| l.starts_with("<tr><td class=\"l\">p2_hold (boom)</td>"))
        .expect("a ranking row of p2_hold");
    assert!(row.contains("<td class=\"l\">geometry.mass "), "{row}");
    assert!(row.contains("<td class=\"l\">yes</td>"), "{row}");
    // The headline ranks by the total index when the indices are given.
    let head = block(&html, "<header id=\"headline\">");
    assert!(
        head.contains("ST = ") && head.contains("total Sobol' index"),
        "{head}"
    );
    assert!(!head.contains("Spearman rank correlation"), "{head}");
}

/// t quantiles t_{0.975, df} (standard tables) for the paired interval.
fn t975(df: usize) -> f64 {
    [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
    ][df - 1]
}

/// The numbers of the differences table row of `metric`: (unit, estimate,
/// low, high).
fn difference_row(html: &str, metric: &str) -> (String, f64, f64, f64) {
    let start = html.find("id=\"differences\"").expect("a differences section");
    let row = html[start..]
        .lines()
        .find(|l| l.starts_with(&format!("<tr><td class=\"l\">{metric}</td>")))
        .unwrap_or_else(|| panic!("no differences row of {metric}"));
    let cells: Vec<String> = row
        .split("<td")
        .skip(1)
        .map(|c| {
            let inner = &c[c.find('>').unwrap() + 1..c.find("</td>").unwrap()];
            inner.to_string()
        })
        .collect();
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .unwrap_or_else(|_| panic!("{s:?} in {row}"))
    };
    let (lo, hi) = cells[5]
        .trim_matches(|c| c == '[' || c == ']')
        .split_once(", ")
        .unwrap();
    (cells[1].clone(), num(&cells[4]), num(lo), num(hi))
}

/// `--by model` of the paired harvester comparison: C2 and C22 ran the
/// same draws, so the difference is paired by cycle; the report's interval
/// of the pump energy matches the paired t interval computed here from
/// the file (to the 4 digits it prints).
#[test]
fn paired_models_report_their_paired_differences() {
    let (res, html) = split_report(
        "paired",
        "harvester-compare",
        "12",
        "model",
        "harvester-compare.html",
    );
    assert!(
        html.contains("paired t interval"),
        "the models saw the same draws"
    );
    let t = table(&res);
    let col = |n: &str| t.column_by_name(n).unwrap().clone();
    let model = col("model");
    let model = model.as_any().downcast_ref::<arrow_array::StringArray>().unwrap();
    let status = col("status");
    let status = status
        .as_any()
        .downcast_ref::<arrow_array::StringArray>()
        .unwrap();
    let cycle = col("cycle");
    let cycle = cycle.as_any().downcast_ref::<arrow_array::UInt64Array>().unwrap();
    let e = col("pump_energy");
    let e = e.as_any().downcast_ref::<arrow_array::Float64Array>().unwrap();
    let of = |m: &str, c: u64| {
        (0..t.num_rows()).find(|&i| model.value(i) == m && cycle.value(i) == c && status.value(i) == "ok")
    };
    let diffs: Vec<f64> = (0..12u64)
        .filter_map(|c| Some(e.value(of("c22", c)?) - e.value(of("c2", c)?)))
        .collect();
    let n = diffs.len();
    assert!(n >= 6, "only {n} pairs ok");
    let mean = diffs.iter().sum::<f64>() / n as f64;
    let sd = (diffs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    let half = t975(n - 1) * sd / (n as f64).sqrt();
    let (unit, est, lo, hi) = difference_row(&html, "pump_energy");
    let k = match unit.as_str() {
        "J" => 1.0,
        "kJ" => 1e3,
        "MJ" => 1e6,
        u => panic!("unit {u}"),
    };
    // 4 significant digits printed; the tabulated t has 4 as well.
    let close = |a: f64, b: f64| (a - b).abs() <= 2e-3 * b.abs().max(half);
    assert!(close(est * k, mean), "{est} {unit} vs {mean} J");
    assert!(
        close(lo * k, mean - half) && close(hi * k, mean + half),
        "[{lo}, {hi}] {unit} vs {mean} ± {half} J"
    );
    forest_is_sane(&html, &t);
}

/// The forest plot of the paired harvester file: kinetic_energy_change,
/// whose C2 mean is within one pooled sd of zero (checked here from the
/// file), is drawn in its own unit and left out of the percent axis, whose
/// ticks stay within ±1000 %; pump_energy stays on the percent axis.
fn forest_is_sane(html: &str, t: &arrow_array::RecordBatch) {
    let of = |model: &str| metric_of(t, "kinetic_energy_change", Some(model));
    let (a, b) = (of("c2"), of("c22"));
    let (ma, va, vb) = (mean(&a), var(&a), var(&b));
    let (na, nb) = (a.len() as f64, b.len() as f64);
    let pooled = (((na - 1.0) * va + (nb - 1.0) * vb) / (na + nb - 2.0)).sqrt();
    assert!(
        ma.abs() < pooled,
        "the data no longer exercise the rule: mean {ma}, sd {pooled}"
    );
    let percent = block(html, "data-axis=\"percent\"");
    let units = block(html, "data-axis=\"units\"");
    assert!(percent.contains(">pump_energy</text>"), "{percent}");
    assert!(!percent.contains(">kinetic_energy_change</text>"));
    let ticks = tick_labels(percent);
    assert!(ticks.len() >= 3, "{ticks:?}");
    assert!(ticks.iter().all(|v| v.abs() <= 1000.0), "percent ticks {ticks:?}");
    let svg = units
        .split("<svg")
        .find(|f| f.contains(">kinetic_energy_change</text>"))
        .expect("kinetic_energy_change in units");
    assert!(
        ["[J]", "[mJ]", "[kJ]", "[µJ]"]
            .iter()
            .any(|u| svg.contains(&format!("difference {u}"))),
        "{svg}"
    );
    let row = html[html.find("id=\"differences\"").unwrap()..]
        .lines()
        .find(|l| l.starts_with("<tr><td class=\"l\">kinetic_energy_change</td>"))
        .unwrap();
    assert!(row.contains("(mean ≈ 0)") && !row.contains(" %<"), "{row}");
}

/// Bad requests: a clear error naming the flag, exit 1, nothing written.
#[test]
fn report_refuses_bad_requests_and_writes_nothing() {
    let d = scratch_dir("report", "errors");
    let sc = format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"));
    let (res, ts) = (d.join("r.parquet"), d.join("ts.parquet"));
    ok(&[
        "run",
        &sc,
        "--cycles",
        "20",
        "--out",
        s(&res),
        "--timeseries",
        s(&ts),
        "--quiet",
    ]);
    let other = d.join("other.parquet");
    let other_ts = d.join("other_ts.parquet");
    ok(&[
        "run",
        &sc,
        "--cycles",
        "8",
        "--seed",
        "99",
        "--out",
        s(&other),
        "--timeseries",
        s(&other_ts),
        "--quiet",
    ]);
    let out = d.join("x.html");
    let out_s = s(&out).to_string();
    let not_parquet = d.join("notes.parquet");
    std::fs::write(&not_parquet, "not parquet").unwrap();
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (
            vec!["--by", "nonexistent"],
            &["--by nonexistent", "model", "cbv.psi"],
        ),
        (
            vec!["--by", "geometry.mass"],
            &["--by geometry.mass", "distinct values", "at most 12"],
        ),
        (vec!["--metric", "energy"], &["--metric energy", "supply_energy"]),
        (vec!["--cycles", "1"], &["--cycles needs --timeseries"]),
        (
            vec!["--timeseries", s(&ts), "--cycles", "6"],
            &["--cycles 6", "did not record cycle 6"],
        ),
        (vec!["--timeseries", s(&other_ts)], &["not of the same run"]),
        (
            vec!["--timeseries", s(&not_parquet)],
            &["not a readable Parquet file"],
        ),
        (vec!["--max-points", "0"], &["--max-points"]),
        (
            vec!["--sobol", s(&not_parquet)],
            &["--sobol", "not a readable Parquet file"],
        ),
        (
            vec!["--sobol", s(&res)],
            &["--sobol", "no `metric` column", "cranesim sensitivity"],
        ),
    ];
    for (extra, words) in cases {
        let mut args = vec!["report", s(&res), "--out", &out_s];
        args.extend(&extra);
        let o = cranesim(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {err}");
        for w in words {
            assert!(err.contains(w), "{extra:?}: `{w}` not in {err}");
        }
        assert!(!out.exists(), "{extra:?} wrote a report");
    }
    // A misspelt --by column gets the nearest one, and the list offers
    // only columns a split accepts: not the continuous geometry.mass,
    // which --by refuses (issue 36 item 8).
    let o = cranesim(&["report", s(&res), "--out", &out_s, "--by", "cbv.psii"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("did you mean `cbv.psi`?"), "{err}");
    assert!(
        !err.contains("geometry.mass"),
        "a continuous column offered: {err}"
    );
    // Wrong output names and an existing output.
    let o = cranesim(&["report", s(&res), "--out", s(&d.join("x.parquet"))]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("the report is HTML"));
    let o = cranesim(&["report", s(&not_parquet), "--out", &out_s]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a readable Parquet file"));
    ok(&["report", s(&res), "--out", &out_s]);
    let before = std::fs::read(&out).unwrap();
    let o = cranesim(&["report", s(&res), "--out", &out_s, "--by", "cbv.psi"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("pass --force"));
    assert_eq!(
        std::fs::read(&out).unwrap(),
        before,
        "the existing report was changed"
    );
    ok(&["report", s(&res), "--out", &out_s, "--by", "cbv.psi", "--force"]);
    assert_ne!(std::fs::read(&out).unwrap(), before);
}

/// Most scatter plots the report draws (its `influence::MAX_SCATTER`).
const MAX_SCATTER: usize = 6;

/// A metric's values over the ok cycles, as the report classes them.
#[derive(Debug, PartialEq)]
enum Spread {
    Empty,
    Constant,
    Varies,
}

/// Column `name` of `t` (f64) over the ok rows (of `model`), finite only.
fn metric_of(t: &arrow_array::RecordBatch, name: &str, model: Option<&str>) -> Vec<f64> {
    let strings = |n: &str| {
        t.column_by_name(n)
            .unwrap()
            .as_any()
            .downcast_ref::<arrow_array::StringArray>()
            .unwrap()
            .clone()
    };
    let (status, models) = (strings("status"), strings("model"));
    let v = t.column_by_name(name).unwrap();
    let v = v.as_any().downcast_ref::<arrow_array::Float64Array>().unwrap();
    (0..t.num_rows())
        .filter(|&i| status.value(i) == "ok" && model.is_none_or(|m| models.value(i) == m))
        .filter(|&i| v.is_valid(i) && v.value(i).is_finite())
        .map(|i| v.value(i))
        .collect()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn var(v: &[f64]) -> f64 {
    let m = mean(v);
    v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0)
}

/// Each metric of the file with its spread over the ok cycles (constant:
/// a width of at most 10^-9 of the magnitude, as a rounding jitter).
fn metric_spreads(res: &Path) -> Vec<(String, Spread)> {
    let t = table(res);
    let names: Vec<String> =
        serde_json::from_str(&common::file_metadata(res, "cranesim.metrics").unwrap()).unwrap();
    names
        .into_iter()
        .map(|name| {
            let v = metric_of(&t, &name, None);
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let spread = if v.is_empty() {
                Spread::Empty
            } else if hi - lo <= 1e-9 * lo.abs().max(hi.abs()) {
                Spread::Constant
            } else {
                Spread::Varies
            };
            (name, spread)
        })
        .collect()
}

/// The element that starts with `marker`'s tag: from the `<` before
/// `marker` to the matching close of a `<div>`/`<header>` (nested divs
/// counted).
fn block<'a>(html: &'a str, marker: &str) -> &'a str {
    let at = html.find(marker).unwrap_or_else(|| panic!("no {marker}"));
    let start = if marker.starts_with('<') {
        at
    } else {
        html[..at].rfind('<').unwrap()
    };
    let tag: String = html[start + 1..]
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric())
        .collect();
    let (open, close) = (format!("<{tag}"), format!("</{tag}>"));
    let mut depth = 0usize;
    let mut i = start;
    loop {
        let next_open = html[i..].find(&open).map(|k| k + i);
        let next_close = html[i..].find(&close).map(|k| k + i).expect("closed");
        match next_open {
            Some(o) if o < next_close => {
                depth += 1;
                i = o + open.len();
            }
            _ => {
                depth -= 1;
                i = next_close + close.len();
                if depth == 0 {
                    return &html[start..i];
                }
            }
        }
    }
}

/// From `marker` to the next section heading (`<h2`) or the end.
fn section_of<'a>(html: &'a str, marker: &str) -> &'a str {
    let at = html.find(marker).unwrap_or_else(|| panic!("no {marker}"));
    let end = html[at..].find("<h2").map_or(html.len(), |k| k + at);
    &html[at..end]
}

/// The numeric tick labels of the x axes in `svg` (centred text).
fn tick_labels(svg: &str) -> Vec<f64> {
    svg.split("text-anchor=\"middle\">")
        .skip(1)
        .filter_map(|t| t[..t.find('<')?].trim().parse::<f64>().ok())
        .collect()
}

/// The titles of the histograms in `figs` (their bold `<text>`).
fn histogram_titles(figs: &str) -> Vec<String> {
    figs.split("font-weight=\"bold\">")
        .skip(1)
        .map(|t| t[..t.find('<').unwrap()].to_string())
        .collect()
}

/// The solver diagnostics are plotted in their section and not among the
/// engineering histograms; a constant metric is in neither, but named in
/// the line of constants.
fn diagnostics_apart_and_constants_unplotted(html: &str, spreads: &[(String, Spread)]) {
    let engineering = histogram_titles(block(html, "id=\"metric-figs\""));
    let diagnostic = histogram_titles(block(html, "id=\"diagnostic-figs\""));
    for d in ["mechanical_coupling_error", "energy_residual"] {
        assert!(diagnostic.iter().any(|t| t == d), "{d} not in {diagnostic:?}");
        assert!(!engineering.iter().any(|t| t == d), "{d} among {engineering:?}");
    }
    assert!(engineering.iter().any(|t| t == "p2_hold"));
    let head = html.find("id=\"diagnostics\"").unwrap();
    assert!(html.find("id=\"metrics\"").unwrap() < head, "engineering first");
    let constants: Vec<&str> = spreads
        .iter()
        .filter(|m| m.1 == Spread::Constant)
        .map(|m| m.0.as_str())
        .collect();
    assert!(
        !constants.is_empty(),
        "the boom has constant metrics (loss_leakage, the feed-forward gains)"
    );
    let line = block(html, "id=\"metric-figs-constant\"");
    for c in constants {
        assert!(
            !engineering.iter().chain(&diagnostic).any(|t| t == c),
            "{c} plotted"
        );
        assert!(line.contains(&format!("{c} = ")), "{c} not named: {line}");
    }
}

/// The counts of the headline: status (ok, failed, invalid, ...) → count.
fn headline_counts(html: &str) -> Vec<(String, u64)> {
    block(html, "<header id=\"headline\">")
        .split("data-status=\"")
        .skip(1)
        .map(|t| {
            let status = t[..t.find('"').unwrap()].to_string();
            let b = &t[t.find("<b>").unwrap() + 3..];
            (status, b[..b.find("</b>").unwrap()].parse().unwrap())
        })
        .collect()
}

/// The file's status column counted as the headline groups it.
fn file_counts(res: &Path) -> Vec<(String, u64)> {
    let t = table(res);
    let status = t.column_by_name("status").unwrap();
    let status = status
        .as_any()
        .downcast_ref::<arrow_array::StringArray>()
        .unwrap();
    let n = |pred: &dyn Fn(&str) -> bool| (0..t.num_rows()).filter(|&i| pred(status.value(i))).count() as u64;
    let mut out = vec![
        ("ok".to_string(), n(&|s| s == "ok")),
        (
            "failed".to_string(),
            n(&|s| ["diverged", "error", "timeout"].contains(&s)),
        ),
        ("invalid".to_string(), n(&|s| s == "invalid")),
    ];
    if n(&|s| s == "sampled") > 0 {
        out.push(("sampled".to_string(), n(&|s| s == "sampled")));
    }
    out
}

/// A boom scenario of short cycles whose payload range reaches masses the
/// physics guard rejects: some cycles ok, some invalid. `extra` is
/// prepended (e.g. a wall-time budget).
fn mixed_scenario(dir: &Path, extra: &str) -> PathBuf {
    let sc = dir.join("mixed.toml");
    let base =
        std::fs::read_to_string(format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let text = format!(
        "{extra}\n{}",
        base.replace("cycles = 24", "cycles = 16")
            .replace("min = 2000.0\nmax = 5000.0", "min = 2000.0\nmax = 14000.0")
    );
    std::fs::write(&sc, text).unwrap();
    sc
}

/// The headline's counts are the file's: a file with ok and invalid
/// cycles, one whose cycles all failed (its time series empty), and one
/// of drawn parameters only; the last two still give a report, saying so.
#[test]
fn headline_counts_are_the_files_and_empty_files_still_report() {
    let d = scratch_dir("report", "counts");
    let mixed = mixed_scenario(&d, "");
    let res = d.join("mixed.parquet");
    ok(&["run", s(&mixed), "--out", s(&res), "--quiet"]);
    let out = d.join("mixed.html");
    ok(&["report", s(&res), "--out", s(&out)]);
    let html = std::fs::read_to_string(&out).unwrap();
    let counts = file_counts(&res);
    assert_eq!(headline_counts(&html), counts);
    assert!(
        counts[0].1 > 0 && counts[2].1 > 0,
        "the scenario no longer mixes ok and invalid: {counts:?}"
    );

    // Every cycle out of its (tiny) wall-time budget: all failed, and the
    // time series holds no row.
    let failing = mixed_scenario(&d, "wall_time_budget = 0.000001");
    let (res, ts, out) = (
        d.join("failed.parquet"),
        d.join("failed_ts.parquet"),
        d.join("failed.html"),
    );
    let o = cranesim(&[
        "run",
        s(&failing),
        "--out",
        s(&res),
        "--timeseries",
        s(&ts),
        "--quiet",
    ]);
    assert!(res.exists(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(table(&ts).num_rows(), 0, "the time series should be empty");
    ok(&["report", s(&res), "--timeseries", s(&ts), "--out", s(&out)]);
    let html = std::fs::read_to_string(&out).unwrap();
    let counts = file_counts(&res);
    assert_eq!(headline_counts(&html), counts);
    assert_eq!(counts[1].1, 16, "{counts:?}");
    assert!(html.contains("No cycle finished ok"));
    assert!(html.contains("id=\"timeseries-empty\""));
    assert_eq!(html.matches("<svg").count(), 0);

    // Parameters drawn only.
    let (res, out) = (d.join("sampled.parquet"), d.join("sampled.html"));
    ok(&["run", s(&mixed), "--sample-only", "--out", s(&res), "--quiet"]);
    ok(&["report", s(&res), "--out", s(&out), "--by", "cbv.psi"]);
    let html = std::fs::read_to_string(&out).unwrap();
    assert_eq!(headline_counts(&html), file_counts(&res));
    assert!(html.contains("No cycle was simulated"));
}

/// The pixels of a PNG as RGB, with its size.
fn rgb(png_path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::fs::File::open(png_path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        c => panic!("colour type {c:?}"),
    };
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let px = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width, info.height, px)
}

/// A screenshot of the top of the page in headless Chromium shows the
/// headline: the PNG has the window's size, the DOM's body starts with
/// the headline element, and the first viewport holds the ok and invalid
/// badges (their exact fill colours, #2e7d32 and #b26a00, over an area
/// of a badge) in its top quarter; a page with the headline moved to the
/// end (the control) does not.
#[test]
fn headline_screenshot_shows_the_counts_in_the_first_viewport() {
    let d = scratch_dir("report", "headline");
    let mixed = mixed_scenario(&d, "");
    let (res, out) = (d.join("mixed.parquet"), d.join("headline.html"));
    ok(&["run", s(&mixed), "--out", s(&res), "--quiet"]);
    ok(&["report", s(&res), "--out", s(&out)]);
    let (w, h) = (1280, 800);
    let r = render(&out, &d, w, h);
    assert!(r.console.is_empty(), "{:#?}", r.console);
    let body = &r.dom[r.dom.find("<body>").expect("a body") + 6..];
    assert!(
        body.trim_start().starts_with("<header id=\"headline\">"),
        "{}",
        &body[..200.min(body.len())]
    );
    let badge_pixels = |png: &Path| {
        let (pw, ph, px) = rgb(png);
        assert_eq!((pw, ph), (w, h), "screenshot size");
        let top = &px[..(pw * ph / 4) as usize];
        let count = |c: [u8; 3]| top.iter().filter(|p| **p == c).count();
        (count([0x2e, 0x7d, 0x32]), count([0xb2, 0x6a, 0x00]))
    };
    let (green, amber) = badge_pixels(&r.png);
    assert!(
        green > 300 && amber > 300,
        "badges in the first viewport: {green} ok px, {amber} invalid px"
    );
    if let Ok(to) = std::env::var("CRANESIM_SCREENSHOTS") {
        std::fs::copy(&r.png, Path::new(&to).join("headline.png")).unwrap();
    }
    // Control: the same page with its headline after everything else.
    let html = std::fs::read_to_string(&out).unwrap();
    let head = block(&html, "<header id=\"headline\">").to_string();
    let moved = html
        .replace(&head, "")
        .replace("</body>", &format!("{head}</body>"));
    let control = d.join("control.html");
    std::fs::write(&control, moved).unwrap();
    let (green, amber) = badge_pixels(&render(&control, &d, w, h).png);
    assert!(
        green < 50 && amber < 50,
        "control: {green} ok px, {amber} invalid px"
    );
}
