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

/// `cranesim optimize FILE [--out F] [--best F] [--plot F] [--force] [--jobs J]`;
/// returns the exit code: 0, or [`crate::run::TOO_MANY_FAILED_EXIT`] when
/// every evaluation failed (the evaluations file is written all the same).
pub fn run(
    file: &Path,
    out: Option<PathBuf>,
    best: Option<PathBuf>,
    plot: Option<PathBuf>,
    force: bool,
    jobs: Option<usize>,
) -> Result<u8, String> {
    let jobs = match jobs {
        Some(j) => scenarios::limits::check_jobs(j)?,
        None => scenarios::limits::cores(),
    };
    let name = file.to_string_lossy();
    let (text, origin) = match scenarios::builtin::builtin_optimization(&name) {
        Some(t) if !file.exists() => (t.to_string(), format!("built-in:{name}")),
        _ => (
            std::fs::read_to_string(file).map_err(|e| {
                let names: Vec<&str> = scenarios::builtin::BUILTIN_OPTIMIZATIONS
                    .iter()
                    .map(|(n, _)| *n)
                    .collect();
                format!(
                    "{}: {e} (built-in optimisations: {})",
                    file.display(),
                    names.join(", ")
                )
            })?,
            file.display().to_string(),
        ),
    };
    let model_name = scenarios::optimize::model_name(&text, &origin)?;
    let model = crate::models::find(&model_name).map_err(|e| format!("{origin}: {e}"))?;
    let f = scenarios::optimize::parse(&text, &origin, model)?;
    let out = out.unwrap_or_else(|| PathBuf::from(format!("{}.evaluations.parquet", f.name)));
    let best = best.unwrap_or_else(|| PathBuf::from(format!("{}.best.toml", f.name)));
    let plot = plot.unwrap_or_else(|| PathBuf::from(format!("{}.convergence.svg", f.name)));
    let outputs = [
        (out.as_path(), "--out"),
        (best.as_path(), "--best"),
        (plot.as_path(), "--plot"),
    ];
    let input = crate::run::scenario_input(&origin);
    let inputs: Vec<(&Path, &str)> = input
        .as_deref()
        .map(|p| (p, "the optimisation file"))
        .into_iter()
        .collect();
    crate::outputs::check_outputs(&outputs, &inputs)?;
    crate::outputs::check_parquet_name(&out, "--out")?;
    for (p, flag) in outputs {
        crate::outputs::check_overwrite(p, flag, force)?;
    }
    // The Complex-RF's parallel evaluations on `jobs` threads; the
    // evaluation order, and so the result, does not depend on them.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| format!("--jobs {jobs}: cannot start the worker threads: {e}"))?;
    let steps = pool.install(|| f.search(model));
    scenarios::optimize::write_evaluations(&out, &steps, &f, model, &text)?;
    let evaluations: Vec<f64> = steps
        .iter()
        .flat_map(|s| s.result.history.iter().map(|(e, _)| e.f))
        .collect();
    if evaluations.iter().all(|f| !f.is_finite()) {
        eprintln!(
            "error: every one of the {} evaluations failed (a simulation error in some load case, objective +inf); no best design written; the evaluations are in {} (`cranesim simulate {}` with the file's [set] shows the error)",
            evaluations.len(),
            out.display(),
            f.model
        );
        return Ok(crate::run::TOO_MANY_FAILED_EXIT);
    }
    if let Some(ls) = &f.load_search {
        for s in &steps {
            println!(
                "{} = {}: best objective {:.4}, {} evaluations, {}",
                ls.path,
                s.load,
                s.result.best_objective,
                s.result.history.len(),
                if s.feasible {
                    "feasible"
                } else {
                    "no feasible design: the search stops"
                }
            );
        }
    }
    // The result: the lowest load with a feasible best design (without a
    // search, the one run).
    let chosen = steps
        .iter()
        .rev()
        .find(|s| s.feasible)
        .unwrap_or(steps.last().expect("at least one step"));
    let r = &chosen.result;
    let mut toml_text = scenarios::optimize::best_as_toml(r, &f);
    if let Some(ls) = &f.load_search {
        let found = if chosen.feasible {
            format!("works down to {} = {}", ls.path, chosen.load)
        } else {
            format!("no feasible design even at {} = {}", ls.path, chosen.load)
        };
        toml_text = format!("# Minimum-load search (paper III §5.2.2): {found}\n{toml_text}");
    }
    std::fs::write(&best, &toml_text).map_err(|e| format!("{}: {e}", best.display()))?;
    std::fs::write(&plot, convergence_svg(r, &f.name)).map_err(|e| format!("{}: {e}", plot.display()))?;
    print!("{toml_text}");
    println!(
        "evaluations written to {}, best design to {}, convergence plot to {}",
        out.display(),
        best.display(),
        plot.display()
    );
    Ok(0)
}
