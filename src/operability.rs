//! `cranesim operability RESULTS --metric M --limit L`: the operability
//! map of a sea-state study (issue 10 item 9). The ok cycles are binned
//! over two columns (default Hs and Tp); each cell gets the share of its
//! cycles whose metric is within the limit the user sets (e.g.
//! `payload_heave_rms <= 0.5` m, `landing_peak_force <= 60e3` N). The map
//! is an SVG (cells shaded by that share, the cycles as dots, red beyond the
//! limit) and a text table (or JSON) of the same cells. `--out MAP.png`
//! writes the map as a PNG instead (the same drawing, rasterised).

use crate::text_table::render;
use plotters::coord::Shift;
use plotters::prelude::*;
use scenarios::analysis::results_file::ResultsFile;
use std::path::{Path, PathBuf};

/// The command's arguments.
#[derive(clap::Args, Debug)]
pub struct OperabilityArgs {
    /// Results file of `cranesim run`.
    pub file: PathBuf,
    /// The metric judged against the limit (`cranesim metrics MODEL`).
    #[arg(long)]
    pub metric: String,
    /// The limit, in the metric's unit: a cycle is operable when its metric is at most this (at least, with --at-least).
    #[arg(long, allow_negative_numbers = true)]
    pub limit: f64,
    /// Operable when the metric is at least the limit (e.g. a margin).
    #[arg(long)]
    pub at_least: bool,
    /// Column along the map's x axis (a varied or fixed parameter, or a metric).
    #[arg(long, default_value = "sea.hs")]
    pub x: String,
    /// Column along the map's y axis.
    #[arg(long, default_value = "sea.tp")]
    pub y: String,
    /// Cells along x and y, e.g. 7x7.
    #[arg(long, default_value = "7x7")]
    pub bins: String,
    /// Keep only the rows where a column has this value (repeatable), e.g. `--where ahc.mode=1`.
    #[arg(long = "where", value_name = "COLUMN=VALUE")]
    pub filters: Vec<String>,
    /// The map: an SVG, or a PNG when the name ends in `.png` (default: RESULTS with `.operability.svg`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the cells as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// One cell of the map.
#[derive(Clone, Debug)]
pub struct Cell {
    /// Its x range [x0, x1).
    pub x: [f64; 2],
    /// Its y range [y0, y1).
    pub y: [f64; 2],
    /// Cycles in it.
    pub count: usize,
    /// Share of them within the limit (NaN, null in JSON, when empty).
    pub operable: f64,
}

/// The map.
#[derive(Debug)]
pub struct Map {
    /// The metric and its unit.
    pub metric: String,
    /// Its unit.
    pub unit: String,
    /// The limit.
    pub limit: f64,
    /// `<=` or `>=`.
    pub sense: &'static str,
    /// The axes' columns.
    pub x: String,
    /// The y column.
    pub y: String,
    /// The axes' units.
    pub x_unit: String,
    /// The y column's unit.
    pub y_unit: String,
    /// The ok cycles mapped (after the filters).
    pub cycles: usize,
    /// Their share within the limit.
    pub operable: f64,
    /// Cells, x fastest.
    pub cells: Vec<Cell>,
    /// The map written (SVG or PNG).
    pub image: String,
}

/// A column's values by name: a varied or fixed parameter, or a metric.
fn column<'a>(r: &'a ResultsFile, name: &str) -> Result<(&'a [f64], &'a str), String> {
    r.parameters
        .iter()
        .chain(&r.fixed)
        .chain(&r.metrics)
        .find(|c| c.name == name)
        .map(|c| (&c.values[..], &c.unit[..]))
        .ok_or_else(|| {
            let names: Vec<&str> = r
                .parameters
                .iter()
                .chain(&r.fixed)
                .chain(&r.metrics)
                .map(|c| &c.name[..])
                .collect();
            format!(
                "{} has no column `{name}`; it has {}",
                r.path.display(),
                names.join(", ")
            )
        })
}

/// `NxM` with both at least 1 and at most 100.
fn parse_bins(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--bins `{s}`: give NxM with N and M in 1..=100, e.g. 7x7");
    let (a, b) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let n: usize = a.trim().parse().map_err(|_| bad())?;
    let m: usize = b.trim().parse().map_err(|_| bad())?;
    if !(1..=100).contains(&n) || !(1..=100).contains(&m) {
        return Err(bad());
    }
    Ok((n, m))
}

/// A mapped cycle: x, y and whether it is within the limit.
pub type Point = (f64, f64, bool);

/// Builds the map of `r` and its cycles (no file written).
pub fn map(r: &ResultsFile, a: &OperabilityArgs) -> Result<(Map, Vec<Point>), String> {
    if !a.limit.is_finite() {
        return Err(format!("--limit {}: must be a finite number", a.limit));
    }
    let (nx, ny) = parse_bins(&a.bins)?;
    let (metric, unit) = column(r, &a.metric)?;
    let (xs, x_unit) = column(r, &a.x)?;
    let (ys, y_unit) = column(r, &a.y)?;
    let mut keep: Vec<usize> = (0..r.status.len()).filter(|&i| r.status[i] == "ok").collect();
    for f in &a.filters {
        let (name, value) = f
            .split_once('=')
            .ok_or_else(|| format!("--where `{f}`: give COLUMN=VALUE, e.g. ahc.mode=1"))?;
        let value: f64 = value
            .trim()
            .parse()
            .map_err(|_| format!("--where `{f}`: `{value}` is not a number"))?;
        let (col, _) = column(r, name.trim())?;
        keep.retain(|&i| (col[i] - value).abs() <= 1e-9 * value.abs().max(1.0));
    }
    keep.retain(|&i| xs[i].is_finite() && ys[i].is_finite() && metric[i].is_finite());
    if keep.is_empty() {
        return Err(format!(
            "{}: no ok cycle with finite {}, {} and {} (after the --where filters)",
            r.path.display(),
            a.x,
            a.y,
            a.metric
        ));
    }
    let range = |v: &[f64]| {
        let (lo, hi) = keep
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &i| (l.min(v[i]), h.max(v[i])));
        if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, hi + 0.5)
        }
    };
    let ((x0, x1), (y0, y1)) = (range(xs), range(ys));
    let bin = |v: f64, lo: f64, hi: f64, n: usize| (((v - lo) / (hi - lo) * n as f64) as usize).min(n - 1);
    let within = |v: f64| if a.at_least { v >= a.limit } else { v <= a.limit };
    let mut counts = vec![(0usize, 0usize); nx * ny];
    for &i in &keep {
        let c = &mut counts[bin(ys[i], y0, y1, ny) * nx + bin(xs[i], x0, x1, nx)];
        c.0 += 1;
        c.1 += within(metric[i]) as usize;
    }
    let (dx, dy) = ((x1 - x0) / nx as f64, (y1 - y0) / ny as f64);
    let cells = counts
        .iter()
        .enumerate()
        .map(|(k, &(n, ok))| {
            let (ix, iy) = (k % nx, k / nx);
            Cell {
                x: [x0 + ix as f64 * dx, x0 + (ix + 1) as f64 * dx],
                y: [y0 + iy as f64 * dy, y0 + (iy + 1) as f64 * dy],
                count: n,
                operable: if n > 0 { ok as f64 / n as f64 } else { f64::NAN },
            }
        })
        .collect();
    let operable = keep.iter().filter(|&&i| within(metric[i])).count() as f64 / keep.len() as f64;
    let svg = a
        .out
        .clone()
        .unwrap_or_else(|| r.path.with_extension("operability.svg"));
    let points = keep.iter().map(|&i| (xs[i], ys[i], within(metric[i]))).collect();
    let map = Map {
        metric: a.metric.clone(),
        unit: unit.to_string(),
        limit: a.limit,
        sense: if a.at_least { ">=" } else { "<=" },
        x: a.x.clone(),
        y: a.y.clone(),
        x_unit: x_unit.to_string(),
        y_unit: y_unit.to_string(),
        cycles: keep.len(),
        operable,
        cells,
        image: svg.display().to_string(),
    };
    Ok((map, points))
}

/// Size of the map [px].
const MAP_SIZE: (u32, u32) = (820, 640);

/// The image format of the map at `path`, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Svg,
    Png,
}

fn format_of(path: &Path) -> Result<Format, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("svg") => Ok(Format::Svg),
        Some("png") => Ok(Format::Png),
        _ => Err(format!(
            "--out {}: the map is written as an SVG or a PNG; name it *.svg or *.png",
            path.display()
        )),
    }
}

/// Draws `m` with the cycles `points` (x, y, within) to `path`, an SVG or
/// a PNG by its extension.
fn draw(m: &Map, points: &[Point], path: &Path) -> Result<(), String> {
    crate::fonts::register();
    match format_of(path)? {
        Format::Svg => draw_on(SVGBackend::new(path, MAP_SIZE).into_drawing_area(), m, points),
        Format::Png => draw_on(BitMapBackend::new(path, MAP_SIZE).into_drawing_area(), m, points),
    }
}

/// Draws the map on `root`, any plotters backend.
fn draw_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    m: &Map,
    points: &[Point],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (x0, x1) = (
        m.cells[0].x[0],
        m.cells.iter().map(|c| c.x[1]).fold(f64::MIN, f64::max),
    );
    let (y0, y1) = (
        m.cells[0].y[0],
        m.cells.iter().map(|c| c.y[1]).fold(f64::MIN, f64::max),
    );
    let caption = format!(
        "operable: {} {} {} {} ({:.0} % of {} cycles)",
        m.metric,
        m.sense,
        m.limit,
        m.unit,
        100.0 * m.operable,
        m.cycles
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 18))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(format!("{} [{}]", m.x, m.x_unit))
        .y_desc(format!("{} [{}]", m.y, m.y_unit))
        .draw()
        .map_err(|e| e.to_string())?;
    // Share within the limit: white (none) to green (all); empty cells grey.
    chart
        .draw_series(m.cells.iter().map(|c| {
            let fill = if c.count == 0 {
                RGBColor(235, 235, 235)
            } else {
                let s = c.operable;
                RGBColor(
                    (255.0 - 155.0 * s) as u8,
                    (255.0 - 60.0 * s) as u8,
                    (255.0 - 155.0 * s) as u8,
                )
            };
            Rectangle::new([(c.x[0], c.y[0]), (c.x[1], c.y[1])], fill.filled())
        }))
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(m.cells.iter().filter(|c| c.count > 0).map(|c| {
            Text::new(
                format!("{:.0} % of {}", 100.0 * c.operable, c.count),
                (
                    c.x[0] + 0.05 * (c.x[1] - c.x[0]),
                    c.y[1] - 0.1 * (c.y[1] - c.y[0]),
                ),
                ("sans-serif", 12),
            )
        }))
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(points.iter().map(|&(x, y, ok)| {
            let colour = if ok {
                RGBColor(20, 110, 40)
            } else {
                RGBColor(200, 30, 30)
            };
            Circle::new((x, y), 2, colour.filled())
        }))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// Runs the command.
pub fn run(a: OperabilityArgs) -> Result<(), String> {
    if let Some(out) = &a.out {
        format_of(out)?;
    }
    let r = ResultsFile::read(&a.file)?;
    let (m, points) = map(&r, &a)?;
    let path = PathBuf::from(&m.image);
    draw(&m, &points, &path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    if a.json {
        let finite = |v: f64| {
            if v.is_finite() {
                serde_json::json!(v)
            } else {
                serde_json::Value::Null
            }
        };
        let cells: Vec<serde_json::Value> = m
            .cells
            .iter()
            .map(
                |c| serde_json::json!({"x": c.x, "y": c.y, "count": c.count, "operable": finite(c.operable)}),
            )
            .collect();
        let out = serde_json::json!({
            "metric": m.metric, "unit": m.unit, "limit": m.limit, "sense": m.sense,
            "x": m.x, "y": m.y, "cycles": m.cycles, "operable": m.operable,
            "cells": cells, "image": m.image,
            // The key of the SVG-only map, kept for scripts; null for a PNG.
            "svg": if format_of(&path) == Ok(Format::Svg) { serde_json::json!(m.image) } else { serde_json::Value::Null },
        });
        println!("{}", serde_json::to_string_pretty(&out).expect("serialisable"));
        return Ok(());
    }
    println!(
        "{}: {} ok cycles, {:.1} % operable ({} {} {} {}); map {}",
        a.file.display(),
        m.cycles,
        100.0 * m.operable,
        m.metric,
        m.sense,
        m.limit,
        m.unit,
        m.image
    );
    let nx = m.cells.iter().take_while(|c| c.y[0] == m.cells[0].y[0]).count();
    let mut header = vec![format!("{} \\ {}", m.y, m.x)];
    header.extend(
        m.cells[..nx]
            .iter()
            .map(|c| format!("{:.3}-{:.3}", c.x[0], c.x[1])),
    );
    let rows: Vec<Vec<String>> = m
        .cells
        .chunks(nx)
        .rev()
        .map(|row| {
            let mut v = vec![format!("{:.3}-{:.3}", row[0].y[0], row[0].y[1])];
            v.extend(row.iter().map(|c| {
                if c.count == 0 {
                    "-".into()
                } else {
                    format!("{:.0} % of {}", 100.0 * c.operable, c.count)
                }
            }));
            v
        })
        .collect();
    print!("{}", render(&header, &rows, 0));
    Ok(())
}
