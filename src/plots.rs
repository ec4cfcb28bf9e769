//! The `--report DIR` of `cranesim diagnose`: `residuals.parquet` (every
//! experiment and channel: measured, simulated before and after, residuals)
//! and SVG plots per experiment (estimation and held out alike) and
//! channel: measured (on top) vs simulated before/after over time with the
//! residuals below, and the residual amplitude spectra on a log axis.

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use engine::identify::spectrum::{detrend_linear, hann_amplitude_spectrum};
use engine::output::{field_with_unit, ParquetFile};
use engine::sim::Model;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::prelude::*;
use scenarios::diagnose::evaluate::Evaluator;
use scenarios::diagnose::Diagnosis;
use scenarios::measured::Experiment;
use std::path::Path;
use std::sync::Arc;

type Series<'a> = (&'a str, &'a [f64], RGBColor);

/// One panel of a plot: its y label, its series (drawn in order, so the
/// last is on top) and whether the y axis is logarithmic.
struct Panel<'a> {
    ylabel: String,
    series: Vec<Series<'a>>,
    log_y: bool,
}

/// Writes the panels stacked in one SVG (the first 60 % of the height when
/// there are two), sharing the x axis.
fn plot(path: &Path, title: &str, x: &[f64], xlabel: &str, panels: &[Panel]) -> Result<(), String> {
    draw(path, title, x, xlabel, panels).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Draws the plot of [`plot`] (errors without the file name).
fn draw(path: &Path, title: &str, x: &[f64], xlabel: &str, panels: &[Panel]) -> Result<(), String> {
    crate::fonts::register();
    let height = if panels.len() > 1 { 640 } else { 420 };
    let root = SVGBackend::new(path, (960, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root
        .titled(title, ("sans-serif", 18))
        .map_err(|e| e.to_string())?;
    let areas = match panels.len() {
        2 => {
            let (a, b) = root.split_vertically(((height - 30) as f64 * 0.6) as u32);
            vec![a, b]
        }
        _ => vec![root],
    };
    let (x0, x1) = (
        x.first().copied().unwrap_or(0.0),
        x.last().copied().unwrap_or(1.0),
    );
    for (area, panel) in areas.iter().zip(panels) {
        let finite = || {
            panel
                .series
                .iter()
                .flat_map(|(_, y, _)| y.iter().copied())
                .filter(|v| v.is_finite())
        };
        let (lo, hi) = finite().fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
        let mut chart = ChartBuilder::on(area);
        chart.margin(12).x_label_area_size(36).y_label_area_size(80);
        if panel.log_y {
            // Five decades below the highest value: the floor of what is shown.
            let top = hi.max(f64::MIN_POSITIVE) * 2.0;
            let bottom = (top * 1e-5).max(
                finite()
                    .filter(|v| *v > 0.0)
                    .fold(f64::MAX, f64::min)
                    .min(top * 0.5),
            );
            let mut c = chart
                .build_cartesian_2d(x0..x1, (bottom..top).log_scale())
                .map_err(|e| e.to_string())?;
            axes_and_lines(&mut c, (xlabel, &panel.ylabel), x, &panel.series, |v| {
                v.max(bottom)
            })?;
        } else {
            let pad = 0.05 * (hi - lo).abs().max(1e-12);
            let mut c = chart
                .build_cartesian_2d(x0..x1, (lo - pad)..(hi + pad))
                .map_err(|e| e.to_string())?;
            axes_and_lines(&mut c, (xlabel, &panel.ylabel), x, &panel.series, |v| v)?;
        }
    }
    areas
        .into_iter()
        .next()
        .map(|a| a.present().map_err(|e| e.to_string()))
        .unwrap_or(Ok(()))
}

/// Draws the axes (`labels`: x and y) of `chart`, then `series` over `x`
/// (values through `shown`, e.g. a log axis's floor) and their legend.
fn axes_and_lines<'b, DB, X, Y>(
    chart: &mut ChartContext<'b, DB, Cartesian2d<X, Y>>,
    labels: (&str, &str),
    x: &[f64],
    series: &[Series],
    shown: impl Fn(f64) -> f64,
) -> Result<(), String>
where
    DB: DrawingBackend + 'b,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .draw()
        .map_err(|e| e.to_string())?;
    for (name, y, colour) in series {
        let c = *colour;
        chart
            .draw_series(LineSeries::new(
                x.iter().copied().zip(y.iter().map(|v| shown(*v))),
                c.stroke_width(1),
            ))
            .map_err(|e| e.to_string())?
            .label(*name)
            .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 18, b)], c));
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()
        .map_err(|e| e.to_string())
        .map(|_| ())
}

/// Unit label and scale for plotting an SI channel (bar for pressures).
/// `name` as a safe part of a file name: characters other than ASCII
/// letters, digits, `-`, `_` and `.` become `_` (an experiment named
/// `../x` or `a/b` stays inside the report directory), at most 80 long.
fn file_part(name: &str) -> String {
    let s: String = name
        .chars()
        .take(80)
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.trim_matches('.').is_empty() {
        format!("_{s}")
    } else {
        s
    }
}

fn display(name: &str) -> (&'static str, f64) {
    if name.starts_with('p') {
        ("bar", 1e-5)
    } else {
        ("m", 1.0)
    }
}

/// Writes the report files.
pub fn write(
    dir: &Path,
    model: &dyn Model,
    experiments: &[Experiment],
    settings: &[Vec<(String, f64)>],
    d: &Diagnosis,
) -> Result<(), String> {
    let ev = Evaluator::new(model, experiments, settings.to_vec());
    let names: Vec<String> = ev.channels.iter().map(|c| c.0.clone()).collect();
    let mut fields = vec![
        field_with_unit("t", "s", "time", false),
        Field::new("experiment", DataType::Utf8, false),
    ];
    for n in &names {
        let unit = if n.starts_with('p') { "Pa" } else { "m" };
        for (suffix, doc) in [
            ("measured", "measured"),
            ("before", "simulated, nominal model"),
            ("after", "simulated, named causes fitted"),
            ("residual_before", "measured - simulated before"),
            ("residual_after", "measured - simulated after"),
        ] {
            fields.push(field_with_unit(&format!("{n}_{suffix}"), unit, doc, false));
        }
    }
    let schema = Arc::new(Schema::new(fields));
    let meta = vec![("cranesim.verdict".to_string(), d.verdict.clone())];
    let mut file = ParquetFile::create(&dir.join("residuals.parquet"), &schema, &meta)?;
    for (i, e) in experiments.iter().enumerate() {
        let (Some(before), Some(after)) = (ev.replay(i, &[]), ev.replay(i, &d.final_overrides)) else {
            continue;
        };
        let n = e.time.len();
        let mut cols: Vec<ArrayRef> = vec![
            Arc::new(Float64Array::from(e.time.clone())),
            Arc::new(StringArray::from(vec![e.name.as_str(); n])),
        ];
        for (c, name) in names.iter().enumerate() {
            let y = ev.measured(i, c);
            let rb: Vec<f64> = y.iter().zip(&before.outputs[c]).map(|(a, b)| a - b).collect();
            let ra: Vec<f64> = y.iter().zip(&after.outputs[c]).map(|(a, b)| a - b).collect();
            for v in [
                y.to_vec(),
                before.outputs[c].clone(),
                after.outputs[c].clone(),
                rb.clone(),
                ra.clone(),
            ] {
                cols.push(Arc::new(Float64Array::from(v)));
            }
            let role = if d.folds.len() > 1 {
                "held out in its fold"
            } else if d.heldout.contains(&e.name) {
                "held out"
            } else {
                "estimation"
            };
            let (unit, k) = display(name);
            let sc = |v: &[f64]| v.iter().map(|x| x * k).collect::<Vec<f64>>();
            let (ym, yb, ya) = (sc(y), sc(&before.outputs[c]), sc(&after.outputs[c]));
            let (rbs, ras) = (sc(&rb), sc(&ra));
            // The measured trace last, so it is drawn on top; the residuals
            // over time in the panel below.
            plot(
                &dir.join(format!("{}_{}.svg", file_part(&e.name), name)),
                &format!("{} ({role}) {name}: measured vs simulated", e.name),
                &e.time,
                "t [s]",
                &[
                    Panel {
                        ylabel: format!("{name} [{unit}]"),
                        series: vec![
                            ("before", &yb, RED),
                            ("after", &ya, BLUE),
                            ("measured", &ym, BLACK),
                        ],
                        log_y: false,
                    },
                    Panel {
                        ylabel: format!("residual [{unit}]"),
                        series: vec![("measured - before", &rbs, RED), ("measured - after", &ras, BLUE)],
                        log_y: false,
                    },
                ],
            )?;
            let dt = e.dt();
            let (sb, sa) = (
                hann_amplitude_spectrum(&detrend_linear(&rbs), dt, 2),
                hann_amplitude_spectrum(&detrend_linear(&ras), dt, 2),
            );
            let kmax = ((15.0 / sb.df) as usize).min(sb.amplitude.len() - 1);
            let f: Vec<f64> = (0..=kmax).map(|j| j as f64 * sb.df).collect();
            plot(
                &dir.join(format!("{}_{}_residual_spectrum.svg", file_part(&e.name), name)),
                &format!("{} ({role}) {name}: residual amplitude spectrum", e.name),
                &f,
                "f [Hz]",
                &[Panel {
                    ylabel: format!("amplitude [{unit}], log"),
                    series: vec![
                        ("before", &sb.amplitude[..=kmax], RED),
                        ("after", &sa.amplitude[..=kmax], BLUE),
                    ],
                    log_y: true,
                }],
            )?;
        }
        file.write(&RecordBatch::try_new(schema.clone(), cols).map_err(|e| e.to_string())?)?;
    }
    file.finish()
}

#[cfg(test)]
mod tests {
    use super::file_part;

    #[test]
    fn experiment_names_stay_inside_the_report_directory() {
        assert_eq!(file_part("high-stroke"), "high-stroke");
        assert_eq!(file_part("../../etc/passwd"), ".._.._etc_passwd");
        assert_eq!(file_part(".."), "_..");
        assert_eq!(file_part("a/b\nc ü"), "a_b_c__");
        assert_eq!(file_part(&"x".repeat(200)).len(), 80);
    }
}
