//! The `--report DIR` of `cranesim diagnose`: `residuals.parquet` (every
//! experiment and channel: measured, simulated before and after, residuals)
//! and SVG plots per held-out experiment and channel — measured vs
//! simulated before/after over time, and the residual amplitude spectra.

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use engine::identify::spectrum::{detrend_linear, hann_amplitude_spectrum};
use engine::output::{field_with_unit, ParquetFile};
use engine::sim::Model;
use plotters::prelude::*;
use scenarios::diagnose::evaluate::Evaluator;
use scenarios::diagnose::Diagnosis;
use scenarios::measured::Experiment;
use std::path::Path;
use std::sync::Arc;

type Series<'a> = (&'a str, &'a [f64], RGBColor);

fn line_plot(
    path: &Path,
    title: &str,
    x: &[f64],
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
) -> Result<(), String> {
    draw(path, title, x, xlabel, ylabel, series).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Draws the plot of [`line_plot`] (errors without the file name).
fn draw(
    path: &Path,
    title: &str,
    x: &[f64],
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
) -> Result<(), String> {
    let root = SVGBackend::new(path, (960, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (lo, hi) = series
        .iter()
        .flat_map(|(_, y, _)| y.iter())
        .filter(|v| v.is_finite())
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    let pad = 0.05 * (hi - lo).abs().max(1e-12);
    let (x0, x1) = (
        x.first().copied().unwrap_or(0.0),
        x.last().copied().unwrap_or(1.0),
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, (lo - pad)..(hi + pad))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(xlabel)
        .y_desc(ylabel)
        .draw()
        .map_err(|e| e.to_string())?;
    for (name, y, colour) in series {
        let c = *colour;
        chart
            .draw_series(LineSeries::new(
                x.iter().copied().zip(y.iter().copied()),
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
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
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
            if !d.heldout.contains(&e.name) {
                continue;
            }
            let (unit, k) = display(name);
            let sc = |v: &[f64]| v.iter().map(|x| x * k).collect::<Vec<f64>>();
            let (ym, yb, ya) = (sc(y), sc(&before.outputs[c]), sc(&after.outputs[c]));
            line_plot(
                &dir.join(format!("{}_{}.svg", file_part(&e.name), name)),
                &format!("{} {name}: measured vs simulated", e.name),
                &e.time,
                "t [s]",
                &format!("{name} [{unit}]"),
                &[
                    ("measured", &ym, BLACK),
                    ("before", &yb, RED),
                    ("after", &ya, BLUE),
                ],
            )?;
            let dt = e.dt();
            let (sb, sa) = (
                hann_amplitude_spectrum(&detrend_linear(&sc(&rb)), dt, 2),
                hann_amplitude_spectrum(&detrend_linear(&sc(&ra)), dt, 2),
            );
            let kmax = ((15.0 / sb.df) as usize).min(sb.amplitude.len() - 1);
            let f: Vec<f64> = (0..=kmax).map(|j| j as f64 * sb.df).collect();
            line_plot(
                &dir.join(format!("{}_{}_residual_spectrum.svg", file_part(&e.name), name)),
                &format!("{} {name}: residual amplitude spectrum", e.name),
                &f,
                "f [Hz]",
                &format!("amplitude [{unit}]"),
                &[
                    ("before", &sb.amplitude[..=kmax], RED),
                    ("after", &sa.amplitude[..=kmax], BLUE),
                ],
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
