//! Hostile measured data through the real binary (issue 7): malformed CSV
//! and Parquet, wrong units, implausible values, outliers, huge
//! timestamps, gaps, holdouts, bad `--set`, bad output paths, a full disk.
//! Each case must end in a clean one-line error naming the cause, or in a
//! checked success; `run_group` prints the `HOSTILE | measured | ...` row.
//!
//! The data come from `cranesim measure` (CSV and Parquet, ~0.1 s), then
//! are perturbed as text; the diagnoses fit the bulk modulus only.

mod common;

use common::hostile::*;
use std::path::Path;
use std::process::Command;

/// Runs `cranesim measure boom ARGS --out OUT` (unlimited: this is setup).
fn measure(out: &Path, args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .arg("measure")
        .arg("boom")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A CSV written by `measure`: the lines before the header (comments), the
/// header's column names and the data rows as cells.
struct Csv {
    comments: Vec<String>,
    columns: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Csv {
    fn read(path: &Path) -> Csv {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let comments: Vec<String> = lines
            .by_ref()
            .take_while(|l| l.starts_with('#'))
            .map(str::to_string)
            .collect();
        let header = text.lines().nth(comments.len()).unwrap();
        Csv {
            comments,
            columns: header.split(',').map(str::to_string).collect(),
            rows: lines
                .map(|l| l.split(',').map(str::to_string).collect())
                .collect(),
        }
    }

    fn col(&self, name: &str) -> usize {
        self.columns.iter().position(|c| c == name).unwrap()
    }

    /// The text with `edit` applied to the rows (header kept).
    fn with(&self, edit: impl Fn(&mut Vec<Vec<String>>, &dyn Fn(&str) -> usize)) -> String {
        let mut rows = self.rows.clone();
        edit(&mut rows, &|c| self.col(c));
        let mut s = self.comments.join("\n");
        s.push('\n');
        s.push_str(&self.columns.join(","));
        s.push('\n');
        for r in rows {
            s.push_str(&r.join(","));
            s.push('\n');
        }
        s
    }

    /// The rows of experiment `name`, by index.
    fn rows_of(&self, name: &str) -> Vec<usize> {
        let e = self.col("experiment");
        (0..self.rows.len())
            .filter(|&i| self.rows[i][e] == name)
            .collect()
    }
}

/// Scales the cell `c` of every row by `k`.
fn scale(rows: &mut [Vec<String>], c: usize, k: f64) {
    for r in rows.iter_mut() {
        r[c] = format!("{}", r[c].parse::<f64>().unwrap() * k);
    }
}

/// A channel map of the measure layout with the units of `x` and `p2`
/// and `options` lines.
fn map(x_unit: &str, p_unit: &str, options: &str) -> String {
    format!(
        "experiment = \"experiment\"\n[inputs]\nu_ref = {{ column = \"u_ref\", unit = \"-\" }}\n[outputs]\nx = {{ column = \"x\", unit = \"{x_unit}\" }}\np2 = {{ column = \"p2\", unit = \"{p_unit}\" }}\n[options]\n{options}\n"
    )
}

/// Success with a verdict.
fn verdict(out: &str, _err: &str) -> Result<(), String> {
    out.contains("verdict:")
        .then_some(())
        .ok_or_else(|| format!("no verdict in: {}", out.lines().last().unwrap_or("")))
}

/// A verdict, and stderr warns with `word`.
fn verdict_warning(out: &str, err: &str, word: &str) -> Result<(), String> {
    verdict(out, err)?;
    err.contains(word)
        .then_some(())
        .ok_or_else(|| format!("no `{word}` warning in: {err}"))
}

fn verdict_masked(out: &str, err: &str) -> Result<(), String> {
    verdict_warning(out, err, "outliers masked")
}

fn verdict_single(out: &str, err: &str) -> Result<(), String> {
    verdict_warning(out, err, "only one experiment")
}

fn verdict_bridged(out: &str, err: &str) -> Result<(), String> {
    verdict_warning(out, err, "bridged by linear interpolation")
}

fn written(out: &str, _err: &str) -> Result<(), String> {
    out.contains("written to")
        .then_some(())
        .ok_or_else(|| format!("not written: {out}"))
}

/// Writes every input file of the group into `base`; returns a function
/// giving the absolute path of one of them.
fn make_inputs(base: &Path) -> impl Fn(&str) -> String + '_ {
    let at = move |name: &str| base.join(name).display().to_string();
    let put = |name: &str, text: &[u8]| std::fs::write(base.join(name), text).unwrap();
    measure(&base.join("m.csv"), &[]);
    measure(&base.join("m.parquet"), &[]);
    let m = Csv::read(&base.join("m.csv"));
    let full = m.rows_of("full-stroke");
    let last = *full.last().unwrap();

    // Malformed files.
    put("empty.csv", b"");
    put("header.csv", m.columns.join(",").as_bytes());
    put("garbage.csv", &[0xff, 0xfe, 0x00, 0x9c, 0x80, 0x01, 0x02]);
    put("garbage.parquet", b"PAR1 this is not parquet at all PAR1");
    let pq = std::fs::read(base.join("m.parquet")).unwrap();
    put("truncated.parquet", &pq[..pq.len() / 2]);
    put("one_column.csv", b"t\n0\n0.01\n0.02\n");
    put(
        "unicode.csv",
        m.with(|_, _| {})
            .replace(
                "t,experiment,u_ref,x,p1,p2,p3",
                "zeit,versuch,Ventil→u,Hub ẋ,p₁,p₂ 🚀,p₃",
            )
            .as_bytes(),
    );
    put("unicode_map.toml", "time = { column = \"zeit\", unit = \"s\" }\nexperiment = \"versuch\"\n[inputs]\nu_ref = { column = \"Ventil→u\", unit = \"-\" }\n[outputs]\nx = { column = \"Hub ẋ\", unit = \"m\" }\np2 = { column = \"p₂ 🚀\", unit = \"Pa\" }\n".as_bytes());
    put("fields.csv", m.with(|r, _| r[100].push("1".into())).as_bytes());
    put(
        "text_cell.csv",
        m.with(|r, c| r[100][c("p2")] = "12 bar".into()).as_bytes(),
    );
    put(
        "dup_header.csv",
        m.with(|_, _| {}).replace("p1,p2,p3", "p1,p2,p2").as_bytes(),
    );
    put(
        "backwards.csv",
        m.with(|r, c| r[200][c("t")] = "0.5".into()).as_bytes(),
    );
    put(
        "dup_time.csv",
        m.with(|r, c| r[200][c("t")] = r[199][c("t")].clone()).as_bytes(),
    );
    put(
        "nan_cell.csv",
        m.with(|r, c| r[300][c("x")] = String::new()).as_bytes(),
    );
    put(
        "inf_time.csv",
        m.with(|r, c| r[300][c("t")] = "inf".into()).as_bytes(),
    );

    // Units and plausibility.
    put("bar.toml", map("m", "bar", "").as_bytes());
    put("mm.toml", map("mm", "Pa", "").as_bytes());
    put("x_in_bar.toml", map("bar", "Pa", "").as_bytes());
    put("BAR.toml", map("m", "BAR", "").as_bytes());
    put(
        "pct_cmd.csv",
        m.with(|r, c| scale(r, c("u_ref"), 100.0)).as_bytes(),
    );
    put(
        "gbar.csv",
        m.with(|r, c| r.iter_mut().for_each(|r| r[c("p2")] = "1e9".into()))
            .as_bytes(),
    );
    put("stroke_mm.csv", m.with(|r, c| scale(r, c("x"), 1e3)).as_bytes());
    put("ms.csv", m.with(|r, c| scale(r, c("t"), 1e3)).as_bytes());
    put(
        "bar_as_pa.csv",
        m.with(|r, c| ["p1", "p2", "p3"].iter().for_each(|p| scale(r, c(p), 1e-5)))
            .as_bytes(),
    );
    put(
        "offset.csv",
        m.with(|r, c| {
            r.iter_mut()
                .for_each(|r| r[c("p2")] = format!("{}", r[c("p2")].parse::<f64>().unwrap() + 3.0e7))
        })
        .as_bytes(),
    );

    // Outliers.
    put(
        "spike200.csv",
        m.with(|r, c| r[1500][c("p2")] = "1e200".into()).as_bytes(),
    );
    put(
        "spike_quiet.csv",
        m.with(|r, c| r[300][c("p2")] = format!("{}", r[300][c("p2")].parse::<f64>().unwrap() + 2.0e7))
            .as_bytes(),
    );
    put(
        "overflow.csv",
        m.with(|r, c| r[300][c("p2")] = "1e308".into()).as_bytes(),
    );
    put("mask.toml", map("m", "Pa", "outliers = \"mask\"").as_bytes());
    put(
        "bogus_outliers.toml",
        map("m", "Pa", "outliers = \"drop\"").as_bytes(),
    );
    put("newline_column.toml", "[inputs]\nu_ref = { column = \"u\\nref\", unit = \"-\" }\n[outputs]\nx = { column = \"x\", unit = \"m\" }\n".as_bytes());

    // Time: huge timestamps, gaps, growth.
    let at_last = |v: &'static str| {
        move |r: &mut Vec<Vec<String>>, c: &dyn Fn(&str) -> usize| r[last][c("t")] = v.into()
    };
    put("t1e5.csv", m.with(at_last("1e5")).as_bytes());
    put("t1e6.csv", m.with(at_last("1e6")).as_bytes());
    put(
        "gap_short.csv",
        m.with(|r, c| {
            for &i in &full[1500..] {
                r[i][c("t")] = format!("{}", r[i][c("t")].parse::<f64>().unwrap() + 0.5);
            }
        })
        .as_bytes(),
    );
    put(
        "huge_t.csv",
        m.with(|r, c| {
            r.iter_mut()
                .for_each(|r| r[c("t")] = format!("{}", 1e300 + r[c("t")].parse::<f64>().unwrap()))
        })
        .as_bytes(),
    );
    put("tiny_t.csv", m.with(|r, c| scale(r, c("t"), 1e-9)).as_bytes());
    put(
        "grow.csv",
        m.with(|r, c| {
            // 1400 samples at 0.01 s, then 800 at 0.5 s: each a gap under the
            // bridging limits, together 2200 -> ~41000 samples.
            for (k, &i) in full.iter().enumerate().skip(1400) {
                r[i][c("t")] = format!("{}", 13.99 + (k - 1399) as f64 * 0.5);
            }
        })
        .as_bytes(),
    );
    put(
        "interpolate.toml",
        map("m", "Pa", "gaps = \"interpolate\"").as_bytes(),
    );

    // An experiment name that is a path.
    let e = m.col("experiment");
    put(
        "evil_name.csv",
        m.with(|r, _| {
            r.iter_mut()
                .filter(|r| r[e] == "high-stroke")
                .for_each(|r| r[e] = "../../evil name".into())
        })
        .as_bytes(),
    );

    // One experiment.
    put(
        "single.csv",
        m.with(|r, c| r.retain(|r| r[c("experiment")] == "full-stroke"))
            .as_bytes(),
    );
    at
}

#[test]
fn hostile_measured_data() {
    let root = scratch("measured");
    let base = root.join("base");
    std::fs::create_dir_all(&base).unwrap();
    let f = make_inputs(&base);
    let with = |mut v: Vec<String>, more: &[&str]| {
        v.extend(more.iter().map(|s| s.to_string()));
        v
    };
    let diag = [
        "diagnose",
        "--model",
        "boom",
        "--cause",
        "bulk_modulus",
        "--measured",
    ];
    let d =
        |file: &str, more: &[&str]| with(diag.iter().chain(&[file]).map(|s| s.to_string()).collect(), more);
    let (m_csv, m_pq) = (f("m.csv"), f("m.parquet"));
    let err = |name: &str, args: Vec<String>, words: &[&'static str]| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        Case::error(name, &a, words)
    };
    let ok = |name: &str, args: Vec<String>, check: fn(&str, &str) -> Result<(), String>| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        Case::ok(name, &a, check)
    };
    let out = |p: &str| vec!["measure".to_string(), "boom".into(), "--out".into(), p.into()];
    let cases = vec![
        // Files.
        err(
            "missing file",
            d("/nonexistent/m.csv", &[]),
            &["m.csv", "not found"],
        ),
        err(
            "directory as data",
            d(&base.display().to_string(), &[]),
            &["is a directory"],
        ),
        err(
            "unknown extension",
            d(&f("bar.toml"), &[]),
            &["unknown measured data format", ".toml"],
        ),
        err("empty CSV", d(&f("empty.csv"), &[]), &["empty.csv", "no header"]),
        err(
            "header only",
            d(&f("header.csv"), &[]),
            &["header.csv", "no data rows"],
        ),
        err(
            "binary garbage CSV",
            d(&f("garbage.csv"), &[]),
            &["garbage.csv", "not UTF-8"],
        ),
        err(
            "binary garbage Parquet",
            d(&f("garbage.parquet"), &[]),
            &["garbage.parquet", "Parquet"],
        ),
        err(
            "truncated Parquet",
            d(&f("truncated.parquet"), &[]),
            &["truncated.parquet", "Parquet"],
        ),
        err(
            "one column",
            d(&f("one_column.csv"), &[]),
            &["one_column.csv", "no column is named like a model input"],
        ),
        err(
            "unicode headers, no map",
            d(&f("unicode.csv"), &[]),
            &["unicode.csv", "no time column", "zeit"],
        ),
        ok(
            "unicode headers with a map",
            d(&f("unicode.csv"), &["--map", &f("unicode_map.toml")]),
            verdict,
        ),
        err(
            "row with an extra field",
            d(&f("fields.csv"), &[]),
            &["fields.csv", "line 110", "8 fields", "7 columns"],
        ),
        err(
            "text in a number cell",
            d(&f("text_cell.csv"), &[]),
            &["column `p2`", "12 bar", "row 101"],
        ),
        err(
            "duplicate header",
            d(&f("dup_header.csv"), &[]),
            &["column `p2` appears twice"],
        ),
        err(
            "time backwards",
            d(&f("backwards.csv"), &[]),
            &["experiment full-stroke", "goes backwards", "row 201"],
        ),
        err(
            "duplicate time",
            d(&f("dup_time.csv"), &[]),
            &["duplicate time", "row 200"],
        ),
        err(
            "missing cell",
            d(&f("nan_cell.csv"), &[]),
            &["output x", "missing", "row 301", "options.gaps"],
        ),
        err(
            "infinite time",
            d(&f("inf_time.csv"), &[]),
            &["time column `t`", "not a number", "row 301"],
        ),
        // Units and plausibility.
        err(
            "Pa declared as bar",
            d(&m_csv, &["--map", &f("bar.toml")]),
            &[
                "column `p2`",
                "unit `bar`",
                "experiment full-stroke",
                "row 1",
                "plausible",
                "look like Pa, not bar",
            ],
        ),
        err(
            "m declared as mm",
            d(&m_csv, &["--map", &f("mm.toml")]),
            &[
                "probable unit error",
                "column `x`",
                "unit `mm`",
                "look like m, not mm",
            ],
        ),
        err(
            "stroke in mm as m",
            d(&f("stroke_mm.csv"), &[]),
            &[
                "column `x`",
                "unit `m`",
                "row 1",
                "plausible: [-0.1, 1.1] m",
                "look like mm",
            ],
        ),
        err(
            "pressure of 1e9 bar",
            d(&f("gbar.csv"), &["--map", &f("bar.toml")]),
            &["column `p2`", "1e9 bar", "implausible", "plausible"],
        ),
        err(
            "command in percent",
            d(&f("pct_cmd.csv"), &[]),
            &["input u_ref", "look like %"],
        ),
        err(
            "time in ms as s",
            d(&f("ms.csv"), &[]),
            &["median sample step 10 s", "ms"],
        ),
        err(
            "bar declared as Pa",
            d(&f("bar_as_pa.csv"), &[]),
            &[
                "probable unit error",
                "column `p1`",
                "unit `Pa`",
                "look like bar, not Pa",
            ],
        ),
        err(
            "offset of 300 bar",
            d(&f("offset.csv"), &[]),
            &["probable unit or offset error", "column `p2`"],
        ),
        err(
            "length unit for a stroke",
            d(&m_csv, &["--map", &f("x_in_bar.toml")]),
            &["unit mismatch", "`bar`"],
        ),
        err(
            "unit in capitals",
            d(&m_csv, &["--map", &f("BAR.toml")]),
            &["did you mean `bar`"],
        ),
        // Outliers.
        err(
            "one sample of 1e200",
            d(&f("spike200.csv"), &[]),
            &["column `p2`", "1e200", "row 1501", "options.outliers"],
        ),
        ok(
            "1e200 masked",
            d(&f("spike200.csv"), &["--map", &f("mask.toml")]),
            verdict_masked,
        ),
        err(
            "spike of 200 bar",
            d(&f("spike_quiet.csv"), &[]),
            &["column `p2`", "1 spike", "row 301"],
        ),
        ok(
            "spike masked",
            d(&f("spike_quiet.csv"), &["--map", &f("mask.toml")]),
            verdict_masked,
        ),
        err(
            "1e308 in p2",
            d(&f("overflow.csv"), &[]),
            &["column `p2`", "row 301", "implausible"],
        ),
        err(
            "bad outlier policy",
            d(&m_csv, &["--map", &f("bogus_outliers.toml")]),
            &["bogus_outliers.toml", "options.outliers"],
        ),
        err(
            "line break in a column name",
            d(&m_csv, &["--map", &f("newline_column.toml")]),
            &["u\\nref", "not found"],
        ),
        // Time.
        err(
            "last timestamp 1e5 s",
            d(&f("t1e5.csv"), &["--map", &f("interpolate.toml")]),
            &["time gap", "too long to bridge", "row 2200"],
        ),
        err(
            "last timestamp 1e6 s",
            d(&f("t1e6.csv"), &["--map", &f("interpolate.toml")]),
            &["time gap", "too long to bridge", "row 2200"],
        ),
        ok(
            "gap of 0.5 s bridged",
            d(&f("gap_short.csv"), &["--map", &f("interpolate.toml")]),
            verdict_bridged,
        ),
        err(
            "timestamps near 1e300",
            d(&f("huge_t.csv"), &[]),
            &["column `t`", "duplicate time", "row 2"],
        ),
        err(
            "time in ns as s",
            d(&f("tiny_t.csv"), &[]),
            &["lasts only", "min_duration"],
        ),
        err(
            "resampling growth",
            d(&f("grow.csv"), &["--map", &f("interpolate.toml")]),
            &["would grow the experiment", "more than 4 ×"],
        ),
        // Holdout.
        err(
            "holdout unknown",
            d(&m_csv, &["--holdout", "nosuch"]),
            &["--holdout `nosuch`", "no such experiment", "full-stroke"],
        ),
        err(
            "holdout every experiment",
            d(
                &m_csv,
                &[
                    "--holdout",
                    "full-stroke",
                    "--holdout",
                    "low-stroke",
                    "--holdout",
                    "high-stroke",
                ],
            ),
            &["every experiment is held out", "zero estimation samples"],
        ),
        err(
            "holdout twice",
            d(&m_csv, &["--holdout", "low-stroke", "--holdout", "low-stroke"]),
            &["`low-stroke` is given twice"],
        ),
        err(
            "holdout of the only experiment",
            d(&f("single.csv"), &["--holdout", "full-stroke"]),
            &["only one experiment", "leaves none to fit"],
        ),
        ok("a single experiment", d(&f("single.csv"), &[]), verdict_single),
        // Settings.
        err(
            "--set unknown path",
            d(&m_csv, &["--set", "nosuch.path=1"]),
            &["unknown parameter path `nosuch.path`"],
        ),
        err(
            "--set typo",
            d(&m_csv, &["--set", "cbv.pssi=1"]),
            &["did you mean `cbv.psi`"],
        ),
        err(
            "--set out of range",
            d(&m_csv, &["--set", "cbv.psi=11"]),
            &["cbv.psi", "11", "allowed range [1, 10]"],
        ),
        err(
            "--set not a number",
            d(&m_csv, &["--set", "cbv.psi=abc"]),
            &["cbv.psi", "not a number"],
        ),
        err(
            "--cause unknown",
            with(
                vec![
                    "diagnose".into(),
                    "--model".into(),
                    "boom".into(),
                    "--measured".into(),
                    m_csv.clone(),
                ],
                &["--cause", "nosuch"],
            ),
            &["--cause `nosuch`", "unknown"],
        ),
        err(
            "--map missing",
            d(&m_csv, &["--map", "/nonexistent.toml"]),
            &["/nonexistent.toml", "not found"],
        ),
        // Output paths (fixtures made by `prepare` in each case directory).
        err(
            "--report is a file",
            d(&m_pq, &["--report", "a_file"]),
            &["--report", "a_file", "existing file"],
        ),
        err(
            "--report parent missing",
            d(&m_pq, &["--report", "missing/rep"]),
            &["--report", "missing", "does not exist"],
        ),
        err(
            "--report parent is a file",
            d(&m_pq, &["--report", "a_file/rep"]),
            &["--report", "a_file", "is a file"],
        ),
        err(
            "--report on a full disk",
            d(&m_pq, &["--report", "full_rep"]),
            &["residuals.parquet", "no space left"],
        ),
        ok("--report written", d(&m_pq, &["--report", "rep"]), verdict),
        ok(
            "--report with a path as experiment name",
            d(&f("evil_name.csv"), &["--report", "rep"]),
            verdict,
        ),
        err(
            "--out is a directory",
            out("a_dir"),
            &["--out", "a_dir", "existing directory"],
        ),
        err(
            "--out parent missing",
            out("missing/m.parquet"),
            &["--out", "missing", "does not exist"],
        ),
        err(
            "--out parent is a file",
            out("a_file/m.parquet"),
            &["--out", "a_file", "is a file"],
        ),
        err(
            "--out unknown format",
            out("m.txt"),
            &["--out", "unknown format", ".txt"],
        ),
        err(
            "--out on a full disk (Parquet)",
            out("full.parquet"),
            &["full.parquet", "no space left"],
        ),
        err(
            "--out on a full disk (CSV)",
            out("full.csv"),
            &["full.csv", "no space left"],
        ),
        ok("--out CSV", out("m.csv"), written),
        err(
            "--sample-dt 0",
            with(out("m.parquet"), &["--sample-dt", "0"]),
            &["--sample-dt", "positive"],
        ),
        err(
            "--sample-dt finer than the plant",
            with(out("m.parquet"), &["--sample-dt", "1e-9"]),
            &["--sample-dt", "finer than the plant step"],
        ),
        err(
            "--sample-dt coarser than the model",
            with(out("m.parquet"), &["--sample-dt", "100"]),
            &["--sample-dt", "coarser than the 0.1 s"],
        ),
        err(
            "--noise negative",
            with(out("m.parquet"), &["--noise", "p=-1"]),
            &["--noise", ">= 0"],
        ),
    ];
    let prepare = |dir: &Path| {
        std::fs::write(dir.join("a_file"), b"x").unwrap();
        std::fs::create_dir(dir.join("a_dir")).unwrap();
        // A full disk: the temporary files the writers create are links to /dev/full.
        std::fs::create_dir(dir.join("full_rep")).unwrap();
        for link in [
            "full_rep/residuals.parquet.partial",
            "full.parquet.partial",
            "full.csv.partial",
        ] {
            std::os::unix::fs::symlink("/dev/full", dir.join(link)).unwrap();
        }
    };
    let start = std::time::Instant::now();
    run_group("measured", &root, &cases, &prepare);
    println!(
        "hostile measured group: {} cases in {:.1} s",
        cases.len(),
        start.elapsed().as_secs_f64()
    );
    std::fs::remove_dir_all(&root).ok();
}
