//! `cranesim report RESULTS.parquet [--out report.html] [--by COLUMN]
//! [--timeseries TS.parquet] [--metric NAME]... [--cycles LIST]`: one
//! self-contained HTML file of a results file (issue 12 item 1).
//!
//! Sections, one file each: [`headline`] (first: ok / failed / invalid
//! counts, the model's key metrics ([`key_metrics`]), the strongest
//! influences), [`provenance`] (what was run: scenario, seed, version,
//! command, parameters and their distributions), [`outcomes`] (status
//! counts and the failures' reasons), [`distributions`] (each engineering
//! metric's histogram and statistics), [`influence`] (Spearman ranking and
//! scatter plots of the strongest pairs), [`sobol`] (the indices of
//! `cranesim sensitivity`, with `--sobol`), [`differences`] (each group
//! against the first, paired by cycle where the design pairs them),
//! [`diagnostics`] (the solver's checks, apart from the results) and
//! [`series`] (selected cycles of a `--timeseries` file). Which metric is
//! a diagnostic is decided in [`classify`]; constant and empty metrics are
//! named, not plotted ([`spread`]). With `--by` every figure and table is
//! split by that column's values. Figures are inline SVG ([`svg`]), axes
//! and tables in one set of display units ([`scale`]); the page has no
//! script and loads nothing ([`html`]). A file with no ok cycle, or a time
//! series without samples, gives a report that says so.

mod classify;
mod diagnostics;
mod differences;
mod distributions;
mod headline;
mod html;
mod influence;
mod key_metrics;
mod outcomes;
mod provenance;
mod scale;
mod series;
mod sobol;
mod spread;
pub(crate) mod svg;

use scenarios::analysis::groups::Split;
use scenarios::analysis::results_file::{NumericColumn, ResultsFile};
use std::path::{Path, PathBuf};

/// Most values (rows × columns) a report reads: 2·10^8 values are 1.6 GB;
/// beyond that, sample the file first (DuckDB `USING SAMPLE`).
const MAX_VALUES: u64 = 200_000_000;

/// Arguments of `cranesim report`.
#[derive(clap::Args)]
pub struct ReportArgs {
    /// Results file of `cranesim run` (or `cranesim merge`).
    pub results: PathBuf,
    /// The HTML file to write (default: RESULTS with the extension .html).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Split every figure and table by this column (`model`, `status`, or a parameter such as `cbv.psi`).
    #[arg(long, value_name = "COLUMN")]
    pub by: Option<String>,
    /// Time-series file of the same run (`cranesim run --timeseries`): plots selected cycles.
    #[arg(long, value_name = "FILE")]
    pub timeseries: Option<PathBuf>,
    /// Only these metrics (repeatable; default: all). The first one also picks the plotted cycles.
    #[arg(long = "metric", value_name = "NAME")]
    pub metrics: Vec<String>,
    /// Sobol' indices of the same scenario (`cranesim sensitivity --out FILE`): bar charts and the ranking against Spearman's.
    #[arg(long, value_name = "FILE")]
    pub sobol: Option<PathBuf>,
    /// Time-resolved Sobol' indices (`cranesim sensitivity --channel NAME --channel-out FILE`): index against time.
    #[arg(long, value_name = "FILE")]
    pub sobol_channels: Option<PathBuf>,
    /// Plot these recorded cycles (comma-separated indices; default: lowest, median and highest of the first metric).
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "LIST",
        allow_negative_numbers = true
    )]
    pub cycles: Vec<u64>,
    /// Most points per scatter plot (evenly spaced rows beyond that).
    #[arg(long, default_value_t = 1500, allow_negative_numbers = true)]
    pub max_points: usize,
    /// Overwrite an existing --out file.
    #[arg(long)]
    pub force: bool,
}

/// What every section reads: the file, the split, the chosen metrics.
pub struct Context<'a> {
    /// The results file.
    pub file: &'a ResultsFile,
    /// The `--by` split (one group of every row without `--by`).
    pub split: &'a Split,
    /// The metrics reported, in file order.
    pub metrics: Vec<&'a NumericColumn>,
    /// Most points per scatter plot.
    pub max_points: usize,
}

impl<'a> Context<'a> {
    /// The reported metrics that are engineering results, or (`false`) the
    /// solver diagnostics ([`classify::is_engineering`]), in file order.
    pub fn metrics_of_kind(&self, engineering: bool) -> Vec<&'a NumericColumn> {
        self.metrics
            .iter()
            .copied()
            .filter(|m| classify::is_engineering(&m.name) == engineering)
            .collect()
    }

    /// The rows of group `g` that are ok with a finite `values`.
    pub fn ok_rows(&self, g: usize, values: &[f64]) -> Vec<usize> {
        self.split.groups[g]
            .rows
            .iter()
            .copied()
            .filter(|&i| self.file.status[i] == "ok" && values[i].is_finite())
            .collect()
    }

    /// Whether there is more than one group.
    pub fn is_split(&self) -> bool {
        self.split.groups.len() > 1
    }
}

/// The output path: `--out`, or RESULTS with `.html`; refused unless it
/// ends in .html or .htm, or when it exists without `--force`.
fn output_path(args: &ReportArgs) -> Result<PathBuf, String> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.results.with_extension("html"));
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("html" | "htm")) {
        return Err(format!(
            "--out {}: the report is HTML; name it {}",
            out.display(),
            out.with_extension("html").display()
        ));
    }
    if out == args.results {
        return Err("--out must name a different file than the results".into());
    }
    engine::output::check_output_file(&out, "--out")?;
    crate::outputs::check_overwrite(&out, "--out", args.force)?;
    Ok(out)
}

/// Refuses a file too large to hold in memory, before reading it.
fn check_size(path: &Path) -> Result<(), String> {
    let f = std::fs::File::open(path).map_err(|e| format!("{}: cannot open: {e}", path.display()))?;
    let Ok(b) = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(f) else {
        return Ok(()); // ResultsFile::read names the problem.
    };
    let rows = b.metadata().file_metadata().num_rows().max(0) as u64;
    let values = rows.saturating_mul(b.schema().fields().len() as u64);
    if values > MAX_VALUES {
        return Err(format!(
            "{}: {rows} rows × {} columns is more than a report reads ({MAX_VALUES} values); report a sample, e.g. DuckDB `COPY (FROM '{}' USING SAMPLE 100000 ROWS) TO 'sample.parquet'`",
            path.display(),
            b.schema().fields().len(),
            path.display()
        ));
    }
    Ok(())
}

/// The `--metric` columns (all when none is named); an unknown name is an
/// error listing the file's metrics.
fn chosen_metrics<'a>(file: &'a ResultsFile, names: &[String]) -> Result<Vec<&'a NumericColumn>, String> {
    if names.is_empty() {
        return Ok(file.metrics.iter().collect());
    }
    for n in names {
        if !file.metrics.iter().any(|m| &m.name == n) {
            let all: Vec<&str> = file.metrics.iter().map(|m| m.name.as_str()).collect();
            return Err(format!(
                "--metric {n}: not a metric of {}; its metrics are {}",
                file.path.display(),
                all.join(", ")
            ));
        }
    }
    // The first named metric leads (it picks the plotted cycles).
    Ok(names
        .iter()
        .filter_map(|n| file.metrics.iter().find(|m| &m.name == n))
        .collect())
}

/// Writes the report; prints where.
pub fn run(args: ReportArgs) -> Result<(), String> {
    let out = output_path(&args)?;
    if args.max_points == 0 {
        return Err("--max-points must be at least 1".into());
    }
    check_size(&args.results)?;
    let file = ResultsFile::read(&args.results)?;
    let split = match &args.by {
        Some(c) => Split::by(&file, c)?,
        None => Split::whole(&file),
    };
    let cx = Context {
        file: &file,
        split: &split,
        metrics: chosen_metrics(&file, &args.metrics)?,
        max_points: args.max_points,
    };
    // Read the time series before writing anything: a bad file is an error
    // and no report.
    let ts = match &args.timeseries {
        Some(p) => Some(series::load(&cx, p, &args.cycles)?),
        None if !args.cycles.is_empty() => return Err("--cycles needs --timeseries".into()),
        None => None,
    };
    let sobol = match &args.sobol {
        Some(p) => {
            let rows = scenarios::sensitivity::read_indices(p)?;
            if !rows.iter().any(|r| cx.metrics.iter().any(|m| m.name == r.metric)) {
                return Err(format!(
                    "--sobol {}: none of its metrics is among the reported metrics of {}",
                    p.display(),
                    args.results.display()
                ));
            }
            let theirs = scenarios::analysis::results_file::file_metadata(p)?;
            let same = theirs.get("cranesim.scenario").map(String::as_str) == file.meta("cranesim.scenario");
            Some((rows, same))
        }
        None => None,
    };
    let sobol_channels = match &args.sobol_channels {
        Some(p) => Some(scenarios::sensitivity::read_channel_indices(p)?),
        None => None,
    };
    let scenario = file
        .meta("cranesim.scenario")
        .and_then(|t| scenarios::scenario::parse(t, "the file's scenario").ok());
    let title = format!(
        "cranesim report: {}",
        scenario.as_ref().map_or(file.model_label(), |s| s.name.clone())
    );
    let mut page = html::Page::new(&title);
    let pairs = influence::strongest(&cx);
    headline::section(
        &mut page,
        &cx,
        &pairs,
        sobol.as_ref().map(|(rows, _)| rows.as_slice()),
    );
    provenance::section(&mut page, &cx, scenario.as_ref());
    outcomes::section(&mut page, &cx);
    distributions::section(&mut page, &cx);
    influence::section(&mut page, &cx, &pairs);
    if let (Some((rows, same)), Some(p)) = (&sobol, &args.sobol) {
        sobol::section(&mut page, &cx, rows, &p.display().to_string());
        if !same {
            page.note("Note: the indices were computed for another scenario text than this results file's.");
        }
    }
    if let (Some(rows), Some(p)) = (&sobol_channels, &args.sobol_channels) {
        sobol::channels_section(&mut page, rows, &p.display().to_string());
    }
    if cx.is_split() {
        differences::section(&mut page, &cx);
    }
    if let Some(ts) = &ts {
        series::section(&mut page, &cx, ts);
    }
    diagnostics::section(&mut page, &cx);
    let text = page.finish();
    let tmp = out.with_extension("html.partial");
    std::fs::write(&tmp, &text).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, &out).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    println!(
        "report written to {} ({:.1} MB)",
        out.display(),
        text.len() as f64 / 1e6
    );
    Ok(())
}
