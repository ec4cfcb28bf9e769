//! `cranesim compare A B [--json]`: two results files of the same model.

use crate::text_table::{num, render, strings};
use scenarios::analysis::compare::{Comparison, Method};
use scenarios::analysis::results_file::ResultsFile;
use std::path::Path;

/// Whether `a` and `b` are one file: the same path once resolved, or two
/// copies with the same bytes.
fn same_file(a: &Path, b: &Path) -> bool {
    if let (Ok(x), Ok(y)) = (a.canonicalize(), b.canonicalize()) {
        if x == y {
            return true;
        }
    }
    let size = |p: &Path| std::fs::metadata(p).map(|m| m.len()).ok();
    size(a).is_some() && size(a) == size(b) && std::fs::read(a).ok() == std::fs::read(b).ok()
}

/// Prints the comparison of `a` and `b` (warnings on stderr; `--json`: one
/// object with the warnings in it).
pub fn run(a: &Path, b: &Path, json: bool) -> Result<(), String> {
    let mut c = Comparison::of(&ResultsFile::read(a)?, &ResultsFile::read(b)?)?;
    if same_file(a, b) {
        c.warnings.insert(
            0,
            format!(
                "A and B are the same file ({}): every difference is 0 by construction",
                a.display()
            ),
        );
    }
    for w in &c.warnings {
        eprintln!("warning: {w}");
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&c).expect("serialisable"));
        return Ok(());
    }
    println!("A = {}\nB = {}\nmodel {}", c.a, c.b, c.model);
    // One table per model; its heading only when there are several (a
    // paired file), else the line above already names the model.
    let headed = c.models.len() > 1;
    println!(
        "differences B - A with {:.0} % confidence intervals, {}: {}",
        c.level * 100.0,
        match c.method {
            Method::Paired => "paired by cycle",
            Method::Welch => "Welch (unpaired)",
        },
        c.method_reason
    );
    let header = strings(&[
        "metric", "unit", "A n", "A mean", "A sd", "A q50", "B n", "B mean", "B sd", "B q50", "B - A",
        "95 % CI", "n",
    ]);
    for m in &c.models {
        if headed {
            println!("\nmodel {}", m.model);
        } else {
            println!();
        }
        let rows: Vec<Vec<String>> = m
            .metrics
            .iter()
            .map(|x| {
                let d = &x.difference;
                vec![
                    x.name.clone(),
                    x.unit.clone(),
                    x.a.count.to_string(),
                    num(x.a.mean),
                    num(x.a.sd),
                    num(x.a.q50),
                    x.b.count.to_string(),
                    num(x.b.mean),
                    num(x.b.sd),
                    num(x.b.q50),
                    num(d.estimate),
                    format!("[{}, {}]", num(d.low), num(d.high)),
                    d.n.to_string(),
                ]
            })
            .collect();
        print!("{}", render(&header, &rows, 2));
    }
    Ok(())
}
