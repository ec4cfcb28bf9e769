//! `cranesim optimize FILE`: the Complex-RF optimisation of
//! `scenarios::optimize`, its evaluations, best design and convergence plot.

use crate::batch_report::svg::{group_colour, range_of, Chart};
use scenarios::optimize::OptimizationResult;
use std::path::{Path, PathBuf};

/// The objective of every evaluation (dots; a failed run is left out) and
/// the best so far (line) against the evaluation count, as an SVG.
fn convergence_svg(r: &OptimizationResult, name: &str) -> String {
    let n: Vec<f64> = (0..r.history.len()).map(|i| i as f64).collect();
    let f: Vec<f64> = r.history.iter().map(|(e, _)| e.f).collect();
    let best: Vec<f64> = f
        .iter()
        .scan(f64::INFINITY, |b, &v| {
            *b = b.min(v);
            Some(if b.is_finite() { *b } else { f64::NAN })
        })
        .collect();
    let mut c = Chart::new(
        720.0,
        360.0,
        range_of([n.as_slice()]),
        range_of([f.as_slice(), best.as_slice()]),
        &format!("{name}: convergence"),
        "evaluation",
        "objective",
    );
    c.points(&n, &f, group_colour(0), 4.0);
    c.line(&n, &best, group_colour(1), 2.0);
    c.text(70.0, 40.0, "start", "dots: each evaluation; line: best so far");
    c.finish()
}

/// `cranesim optimize FILE [--out F] [--best F] [--plot F] [--force]`.
pub fn run(
    file: &Path,
    out: Option<PathBuf>,
    best: Option<PathBuf>,
    plot: Option<PathBuf>,
    force: bool,
) -> Result<(), String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let origin = file.display().to_string();
    let model_name = scenarios::optimize::model_name(&text, &origin)?;
    let model = crate::models::find(&model_name).map_err(|e| format!("{origin}: {e}"))?;
    let f = scenarios::optimize::parse(&text, &origin, model)?;
    let out = out.unwrap_or_else(|| PathBuf::from(format!("{}.evaluations.parquet", f.name)));
    let best = best.unwrap_or_else(|| PathBuf::from(format!("{}.best.toml", f.name)));
    let plot = plot.unwrap_or_else(|| PathBuf::from(format!("{}.convergence.svg", f.name)));
    for p in [&out, &best, &plot] {
        if p.exists() && !force {
            return Err(format!(
                "{}: the file exists; pass --force to overwrite it",
                p.display()
            ));
        }
    }
    let r = f.run(model);
    scenarios::optimize::write_evaluations(&out, &r, &f, model, &text)?;
    let toml_text = scenarios::optimize::best_as_toml(&r, &f);
    std::fs::write(&best, &toml_text).map_err(|e| format!("{}: {e}", best.display()))?;
    std::fs::write(&plot, convergence_svg(&r, &f.name)).map_err(|e| format!("{}: {e}", plot.display()))?;
    print!("{toml_text}");
    println!(
        "evaluations written to {}, best design to {}, convergence plot to {}",
        out.display(),
        best.display(),
        plot.display()
    );
    Ok(())
}
