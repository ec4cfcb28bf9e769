//! `cranesim compare A B [--json]`: two results files of the same model.

use crate::text_table::{num, render, strings};
use scenarios::analysis::compare::{Comparison, Method};
use scenarios::analysis::results_file::ResultsFile;
use std::path::Path;

/// Prints the comparison of `a` and `b` (warnings on stderr; `--json`: one
/// object with the warnings in it).
pub fn run(a: &Path, b: &Path, json: bool) -> Result<(), String> {
    let c = Comparison::of(&ResultsFile::read(a)?, &ResultsFile::read(b)?)?;
    for w in &c.warnings {
        eprintln!("warning: {w}");
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&c).expect("serialisable"));
        return Ok(());
    }
    println!("A = {}\nB = {}\nmodel {}", c.a, c.b, c.model);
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
        println!("\nmodel {}", m.model);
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
