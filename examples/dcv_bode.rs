//! Paper II check (issue 9 item 7): the simulated stepped-sine frequency
//! response of the DCV model at paper II's 5 % amplitude, +50 % offset
//! (seed 000 §4), the second-order fit (paper II eq. 1), written as
//! `dcv_bode.parquet` and `dcv_bode.svg` into the directory given as the
//! argument (default: the current directory).
//!
//! Run: `cargo run --release --example dcv_bode [DIR]`

use engine::hydraulics::dcv::DirectionalValve;
use engine::hydraulics::frequency_response::{
    fit_second_order, phase_crossing_hz, stepped_sine, StepSineTest,
};
use engine::output::bode::{bode_columns, write_bode};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

fn main() -> Result<(), String> {
    let dir = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("."), PathBuf::from);
    engine::output::check_output_dir(&dir, "DIR")?;
    let valve = DirectionalValve::default();
    let test = StepSineTest::default();
    let points = stepped_sine(&test, &valve);
    let f: Vec<f64> = points.iter().map(|p| p.frequency_hz).collect();
    let h: Vec<_> = points.iter().map(|p| p.spool).collect();
    let fit = fit_second_order(&f, &h).ok_or("second-order fit failed")?;
    let bandwidth = phase_crossing_hz(&f, &h, -90.0);
    println!(
        "model wn {} rad/s zeta {}; {} frequencies {:.1}..{:.1} Hz; fit wn {:.5} rad/s, zeta {:.5}, K {:.5}; -90 deg at {:.4} Hz",
        valve.spool.natural_frequency,
        valve.spool.damping_ratio,
        f.len(),
        f[0],
        f[f.len() - 1],
        fit.natural_frequency,
        fit.damping_ratio,
        fit.gain,
        bandwidth.unwrap_or(f64::NAN)
    );
    let meta = vec![
        ("amplitude".to_string(), test.amplitude.to_string()),
        ("offset".to_string(), test.offset.to_string()),
        (
            "source".to_string(),
            "seed 000 paper II §4-5, simulated".to_string(),
        ),
    ];
    let parquet = dir.join("dcv_bode.parquet");
    write_bode(&parquet, &points, &fit, &meta)?;
    let svg = dir.join("dcv_bode.svg");
    plot(&svg, &bode_columns(&points, &fit)).map_err(|e| format!("cannot write {}: {e}", svg.display()))?;
    println!("wrote {} and {}", parquet.display(), svg.display());
    Ok(())
}

/// Bode plot: gain and phase over log frequency, simulated points and fit.
fn plot(path: &Path, cols: &[(&str, &str, Vec<f64>)]) -> Result<(), Box<dyn std::error::Error>> {
    let col = |n: &str| &cols.iter().find(|c| c.0 == n).expect("column").2;
    let f = col("frequency_hz");
    cranesim::fonts::register();
    let root = SVGBackend::new(path, (900, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((2, 1));
    let rows = [
        (
            "gain_db",
            "fit_gain_db",
            "gain [dB]",
            "DCV spool position / command (paper II)",
        ),
        ("phase_deg", "fit_phase_deg", "phase [deg]", ""),
    ];
    for (area, (meas, model, ylabel, title)) in panels.iter().zip(rows) {
        let (y, ym) = (col(meas), col(model));
        let lo = y.iter().chain(ym).fold(f64::MAX, |a, &b| a.min(b));
        let hi = y.iter().chain(ym).fold(f64::MIN, |a, &b| a.max(b));
        let pad = 0.05 * (hi - lo).max(1e-9);
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d((f[0]..f[f.len() - 1]).log_scale(), (lo - pad)..(hi + pad))?;
        chart.configure_mesh().x_desc("f [Hz]").y_desc(ylabel).draw()?;
        chart
            .draw_series(
                f.iter()
                    .zip(y)
                    .map(|(&x, &y)| Circle::new((x, y), 2, BLUE.filled())),
            )?
            .label("simulated stepped sine")
            .legend(|(x, y)| Circle::new((x, y), 3, BLUE.filled()));
        chart
            .draw_series(LineSeries::new(
                f.iter().copied().zip(ym.iter().copied()),
                RED.stroke_width(2),
            ))?
            .label("fitted 2nd order")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()?;
    }
    root.present()?;
    Ok(())
}
