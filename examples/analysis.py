#!/usr/bin/env python3
"""Analyse a cranesim Monte-Carlo results file.

    cranesim run SCENARIO --out results.parquet --timeseries ts.parquet
    python examples/analysis.py results.parquet [--timeseries ts.parquet] [--outdir DIR]

What it does, in order:
  1. reads the file's units and metadata with pyarrow, and the data with polars;
  2. prints how many cycles ended ok / diverged / error / timeout;
  3. prints each metric summarised by each sampled parameter (grouped by value
     when a parameter has at most 12 distinct values, else by quantile bins);
  4. prints the Spearman rank correlation of every parameter with every metric;
  5. if the ``duckdb`` module is installed, runs a couple of SQL queries on the file;
  6. writes PNG plots into DIR (default: the results file's folder).

Exit status: 0 on success, 1 if a file is missing/unreadable or has no ``ok``
cycles, 2 on bad command-line usage. The functions are importable (the
notebook ``analysis.ipynb`` uses them).
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, never a window

import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.transforms as mtransforms  # noqa: E402
import numpy as np  # noqa: E402
import polars as pl  # noqa: E402
import pyarrow as pa  # noqa: E402
import pyarrow.parquet as pq  # noqa: E402

FIXED_COLUMNS = ("scenario", "cycle", "seed", "status", "message")
STATUSES = ("ok", "diverged", "error", "timeout")
STATUS_COLOURS = {"ok": "tab:blue", "diverged": "tab:red", "error": "tab:orange",
                  "timeout": "tab:purple"}
MAX_DISTINCT_FOR_GROUPING = 12
N_QUANTILE_BINS = 5
TIMESERIES_CYCLES = 3
# Unit conversions applied in plots only: SI base -> (display unit, factor).
PLOT_UNITS = {"Pa": ("bar", 1.0e-5), "J": ("kJ", 1.0e-3)}


class AnalysisError(Exception):
    """A problem with the input files that ends the analysis with a message."""


@dataclass
class Results:
    """A results file: the polars data plus what pyarrow told us about it."""

    path: Path
    df: pl.DataFrame
    schema: pa.Schema
    units: dict[str, str]
    descriptions: dict[str, str]
    file_metadata: dict[str, str]
    parameters: list[str]
    metrics: list[str]
    notes: list[str] = field(default_factory=list)

    @property
    def ok(self) -> pl.DataFrame:
        """Only the cycles with status ``ok``."""
        return self.df.filter(pl.col("status") == "ok")


@dataclass
class Timeseries:
    """A timeseries file: polars data plus the units of its channels."""

    path: Path
    df: pl.DataFrame
    units: dict[str, str]


# --------------------------------------------------------------------------- loading

def read_schema(path: Path) -> pa.Schema:
    """Read a Parquet schema with pyarrow, raising AnalysisError if impossible."""
    if not path.is_file():
        raise AnalysisError(f"file not found: {path}")
    try:
        return pq.read_schema(path)
    except (pa.ArrowException, OSError) as exc:
        raise AnalysisError(f"cannot read {path} as Parquet: {exc}") from exc


def field_metadata(schema: pa.Schema, key: str) -> dict[str, str]:
    """Map column name -> the field-level metadata value ``key`` (if present)."""
    out = {}
    for f in schema:
        meta = f.metadata or {}
        value = meta.get(key.encode())
        if value is not None:
            out[f.name] = value.decode("utf-8", "replace")
    return out


def file_metadata(schema: pa.Schema) -> dict[str, str]:
    """The file-level key-value metadata, decoded (pandas/arrow internals dropped)."""
    meta = schema.metadata or {}
    return {k.decode("utf-8", "replace"): v.decode("utf-8", "replace")
            for k, v in meta.items() if k not in (b"ARROW:schema", b"pandas")}


def _json_list(meta: dict[str, str], key: str, notes: list[str]) -> list[str] | None:
    """Parse a JSON array of column names from file metadata, or None."""
    if key not in meta:
        return None
    try:
        value = json.loads(meta[key])
    except json.JSONDecodeError:
        notes.append(f"file metadata {key} is not valid JSON; ignored")
        return None
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        notes.append(f"file metadata {key} is not a JSON array of strings; ignored")
        return None
    return value


def discover_columns(schema: pa.Schema, meta: dict[str, str]) -> tuple[list[str], list[str], list[str]]:
    """Split the Float64 columns into (parameters, metrics, notes).

    Uses the file metadata keys ``cranesim.parameters`` and ``cranesim.metrics``;
    listed names that are missing or not Float64 are skipped with a note. If a
    key is absent, its columns are "every other Float64 column" (so with neither
    key present, everything outside the fixed columns is a metric).
    """
    notes: list[str] = []
    # Parameters fixed by [set] / --set are constant columns (cranesim.fixed): never metrics.
    constant = _json_list(meta, "cranesim.fixed", notes) or []
    floats = [f.name for f in schema
              if pa.types.is_float64(f.type) and f.name not in FIXED_COLUMNS and f.name not in constant]
    listed_p = _json_list(meta, "cranesim.parameters", notes)
    listed_m = _json_list(meta, "cranesim.metrics", notes)

    def keep(listed: list[str], what: str) -> list[str]:
        kept = [c for c in listed if c in floats]
        for c in listed:
            if c not in floats:
                notes.append(f"{what} column {c!r} listed in metadata but not a Float64 column; skipped")
        return kept

    params = keep(listed_p, "parameter") if listed_p is not None else None
    metrics = keep(listed_m, "metric") if listed_m is not None else None
    if params is None and metrics is None:
        notes.append("no cranesim.parameters/cranesim.metrics in file metadata: "
                     "treating every Float64 column as a metric (no parameter tables)")
        return [], floats, notes
    if params is None:
        params = [c for c in floats if c not in metrics]
        notes.append("no cranesim.parameters in file metadata: using the non-metric Float64 columns")
    if metrics is None:
        metrics = [c for c in floats if c not in params]
        notes.append("no cranesim.metrics in file metadata: using the non-parameter Float64 columns")
    return params, metrics, notes


def load_results(path: str | Path) -> Results:
    """Load a results file: metadata via pyarrow, data via polars."""
    path = Path(path)
    schema = read_schema(path)
    missing = [c for c in ("cycle", "status") if c not in schema.names]
    if missing:
        raise AnalysisError(f"{path} is not a cranesim results file (no column {', '.join(missing)})")
    meta = file_metadata(schema)
    params, metrics, notes = discover_columns(schema, meta)
    df = pl.read_parquet(path)
    return Results(path=path, df=df, schema=schema,
                   units=field_metadata(schema, "unit"),
                   descriptions=field_metadata(schema, "description"),
                   file_metadata=meta, parameters=params, metrics=metrics, notes=notes)


def load_timeseries(path: str | Path) -> Timeseries:
    """Load a timeseries file (``cycle``, ``t`` and channel columns)."""
    path = Path(path)
    schema = read_schema(path)
    missing = [c for c in ("cycle", "t") if c not in schema.names]
    if missing:
        raise AnalysisError(f"{path} is not a cranesim timeseries file (no column {', '.join(missing)})")
    return Timeseries(path=path, df=pl.read_parquet(path), units=field_metadata(schema, "unit"))


def require_ok_cycles(res: Results) -> None:
    """Raise AnalysisError if the results contain no ``ok`` cycle."""
    if res.ok.height == 0:
        raise AnalysisError(f"{res.path} has no 'ok' cycles ({res.df.height} cycles in total): "
                            "nothing to analyse; see the message column for why they failed")


# --------------------------------------------------------------------------- tables

def label(name: str, units: dict[str, str]) -> str:
    """``name [unit]`` for table headers (SI, as stored)."""
    unit = units.get(name)
    return f"{name} [{unit}]" if unit else name


def describe_columns(res: Results) -> pl.DataFrame:
    """One row per column: role, type, unit and description (from pyarrow)."""
    def role(name: str) -> str:
        if name in res.parameters:
            return "parameter"
        if name in res.metrics:
            return "metric"
        return "fixed" if name in FIXED_COLUMNS else "other"
    return pl.DataFrame({
        "column": res.schema.names,
        "role": [role(n) for n in res.schema.names],
        "type": [str(f.type) for f in res.schema],
        "unit": [res.units.get(n, "") for n in res.schema.names],
        "description": [res.descriptions.get(n, "") for n in res.schema.names],
    })


def status_counts(df: pl.DataFrame) -> pl.DataFrame:
    """Count of cycles per status (all four statuses listed, even if zero)."""
    counts = df.group_by("status").len(name="cycles")
    known = pl.DataFrame({"status": list(STATUSES)})
    out = known.join(counts, on="status", how="full", coalesce=True).with_columns(
        pl.col("cycles").fill_null(0))
    total = max(df.height, 1)
    order = {s: i for i, s in enumerate(STATUSES)}
    return (out.with_columns((100.0 * pl.col("cycles") / total).round(1).alias("percent"),
                             pl.col("status").replace_strict(order, default=len(order)).alias("_o"))
            .sort("_o", "status").drop("_o"))


def failure_messages(df: pl.DataFrame, limit: int = 10) -> pl.DataFrame:
    """The most common failure messages with their statuses."""
    return (df.filter(pl.col("status") != "ok")
            .group_by("status", "message").len(name="cycles")
            .sort("cycles", descending=True).head(limit))


def add_group_column(df: pl.DataFrame, param: str, max_distinct: int = MAX_DISTINCT_FOR_GROUPING,
                     n_bins: int = N_QUANTILE_BINS) -> tuple[pl.DataFrame, str]:
    """Add columns ``group`` (a label) and ``group_order`` for ``param``.

    A parameter with at most ``max_distinct`` distinct values is grouped by
    value; otherwise by ``n_bins`` quantile bins (edges from all cycles, so the
    failure counts per bin are comparable). Returns (frame, "value"|"quantile").
    """
    col = pl.col(param)
    distinct = df.select(col.drop_nulls().n_unique()).item()
    if distinct <= max_distinct:
        return (df.with_columns(col.cast(pl.Float64).alias("group_order"),
                                col.map_elements(lambda v: f"{v:.6g}", return_dtype=pl.Utf8)
                                .alias("group")), "value")
    qs = [i / n_bins for i in range(n_bins + 1)]
    edges = df.select([col.quantile(q, "linear").alias(str(i)) for i, q in enumerate(qs)]).row(0)
    edges = sorted(set(edges))
    inner = edges[1:-1]
    index = pl.sum_horizontal([(col > e).cast(pl.Int32) for e in inner]) if inner else pl.lit(0)
    labels = [f"[{lo:.4g}, {hi:.4g}]" for lo, hi in zip(edges[:-1], edges[1:])] or [f"{edges[0]:.4g}"]
    return (df.with_columns(index.alias("group_order"))
            .with_columns(pl.col("group_order").replace_strict(
                dict(enumerate(labels)), return_dtype=pl.Utf8).alias("group")), "quantile")


def summary_by_parameter(res: Results, param: str) -> tuple[pl.DataFrame, str]:
    """Each metric by groups of ``param``: cycles, failed, mean, std, count.

    ``cycles``/``failed`` count all cycles in the group; mean/std/count are
    over the non-null metric values (failed cycles have null metrics).
    Returns (long table, grouping kind).
    """
    grouped, kind = add_group_column(res.df, param)
    per_group = grouped.group_by("group_order", "group").agg(
        pl.len().alias("cycles"),
        (pl.col("status") != "ok").sum().alias("failed"),
        *[pl.struct(mean=pl.col(m).mean(), std=pl.col(m).std(), count=pl.col(m).count()).alias(m)
          for m in res.metrics],
    )
    long = per_group.unpivot(index=["group_order", "group", "cycles", "failed"],
                             on=res.metrics, variable_name="metric", value_name="s")
    order = {m: i for i, m in enumerate(res.metrics)}
    return (long.unnest("s")
            .with_columns(pl.col("metric").replace_strict(order, return_dtype=pl.Int32).alias("_m"),
                          pl.col("metric").map_elements(lambda m: label(m, res.units),
                                                        return_dtype=pl.Utf8))
            .sort("_m", "group_order").drop("_m", "group_order")
            .rename({"group": param})), kind


def spearman_table(res: Results) -> pl.DataFrame:
    """Spearman rank correlation of every parameter (columns) with every metric (rows).

    Computed with polars over the ``ok`` cycles, dropping nulls pairwise. A
    constant parameter or metric gives NaN. Column ``n`` is the number of
    cycles with a value of the metric.
    """
    ok = res.ok
    rows = []
    for m in res.metrics:
        row = {"metric": label(m, res.units), "n": ok.select(pl.col(m).count()).item()}
        for p in res.parameters:
            pair = ok.select(p, m).drop_nulls().fill_nan(None).drop_nulls()
            rho = pair.select(pl.corr(p, m, method="spearman")).item() if pair.height >= 3 else None
            row[p] = None if rho is None else round(rho, 3)
        rows.append(row)
    schema = {"metric": pl.Utf8, "n": pl.UInt32, **{p: pl.Float64 for p in res.parameters}}
    return pl.DataFrame(rows, schema=schema, orient="row")


def strongest_sensitivities(spearman: pl.DataFrame, parameters: list[str], top: int = 10) -> pl.DataFrame:
    """The ``top`` (parameter, metric) pairs with the largest |rho|."""
    if not parameters:
        return pl.DataFrame(schema={"metric": pl.Utf8, "parameter": pl.Utf8, "rho": pl.Float64})
    return (spearman.unpivot(index="metric", on=parameters, variable_name="parameter", value_name="rho")
            .drop_nulls("rho").filter(pl.col("rho").is_not_nan())
            .sort(pl.col("rho").abs(), descending=True).head(top))


# --------------------------------------------------------------------------- duckdb

def duckdb_queries(res: Results) -> dict[str, object] | None:
    """Run example SQL on the file with DuckDB; None if duckdb is not installed.

    Returns {title: polars DataFrame}. Shows per-status counts and the cycles
    with the worst oscillation (with their seed, to rerun them).
    """
    try:
        import duckdb
    except ImportError:
        return None
    path = str(res.path)
    out = {}
    con = duckdb.connect()

    def sql(query: str) -> pl.DataFrame:
        """Run one query with the file path as parameter; result as polars."""
        return con.sql(query, params=[path]).pl()

    try:
        out["cycles per status (SQL)"] = sql(
            "SELECT status, count(*) AS cycles FROM read_parquet($1) GROUP BY status ORDER BY cycles DESC")
        worst = next((m for m in ("oscillation_p2", "p_max", *res.metrics) if m in res.metrics), None)
        if worst:
            cols = ", ".join(f'"{c}"' for c in ["cycle", "seed", *res.parameters, worst])
            out[f"5 cycles with the largest {worst} (SQL)"] = sql(
                f"SELECT {cols} FROM read_parquet($1) WHERE status = 'ok' "
                f'ORDER BY "{worst}" DESC LIMIT 5')
        out["file metadata keys (SQL)"] = sql(
            "SELECT decode(key) AS key, length(decode(value)) AS chars FROM parquet_kv_metadata($1) "
            "WHERE decode(key) NOT LIKE 'ARROW:%'")
    finally:
        con.close()
    return out


# --------------------------------------------------------------------------- plots

def plot_unit(unit: str | None) -> tuple[str, float]:
    """Display unit and factor for plotting: Pa -> bar, J -> kJ, also in products.

    Handles units built from ``*``, ``/``, ``^N`` and parentheses, e.g.
    ``Pa^2*s`` -> (``bar^2*s``, 1e-10) and ``m^3/(s*Pa^0.5)`` ->
    (``m^3/(s*bar^0.5)``, 10^2.5): a factor inside ``/( ... )`` is in the
    denominator. Anything else is kept as it is (factor 1).
    """
    if not unit:
        return "", 1.0
    factor = 1.0
    out = []
    group = [1]  # sign of the exponent of the enclosing parenthesised group
    sign = 1     # sign of the next factor within its group
    for tok in re.findall(r"[^*/()]+|[*/()]", unit):
        if tok == "(":
            group.append(group[-1] * sign)
            sign = 1
        elif tok == ")":
            if len(group) > 1:
                group.pop()
            sign = 1
        elif tok in "*/":
            sign = 1 if tok == "*" else -1
        else:
            base, _, exp = tok.partition("^")
            try:
                power = float(exp) if exp else 1.0
            except ValueError:
                power = 1.0
            if base in PLOT_UNITS:
                new, f = PLOT_UNITS[base]
                factor *= f ** (group[-1] * sign * power)
                tok = new + (f"^{exp}" if exp else "")
        out.append(tok)
    return "".join(out), factor


def axis_label(name: str, units: dict[str, str]) -> tuple[str, float]:
    """Axis label ``name [display unit]`` and the factor to apply to the data."""
    unit, factor = plot_unit(units.get(name))
    return (f"{name} [{unit}]" if unit else name), factor


def plot_metric_vs_parameters(res: Results, metric: str, outdir: Path,
                              colour_by: str | None = None) -> Path | None:
    """Scatter ``metric`` against each sampled parameter; ok cycles coloured
    by the parameter ``colour_by`` (a colour bar), or blue without one.

    Failed cycles have no metric value; they are drawn as crosses along the
    bottom of each panel at their parameter value.
    """
    if metric not in res.metrics or not res.parameters:
        return None
    n = len(res.parameters)
    ncols = min(n, 2)
    nrows = (n + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(6.0 * ncols, 4.2 * nrows), squeeze=False)
    ylab, yf = axis_label(metric, res.units)
    for ax, p in zip(axes.flat, res.parameters):
        xlab, xf = axis_label(p, res.units)
        bottom = mtransforms.blended_transform_factory(ax.transData, ax.transAxes)
        for status, sub in res.df.partition_by("status", as_dict=True).items():
            status = status[0]
            colour = STATUS_COLOURS.get(status, "tab:gray")
            x = (sub[p] * xf).to_numpy()
            if status == "ok" and colour_by in sub.columns:
                cf = axis_label(colour_by, res.units)[1]
                sc = ax.scatter(x, (sub[metric] * yf).to_numpy(), s=14, alpha=0.8,
                                c=(sub[colour_by] * cf).to_numpy(), cmap="viridis",
                                label=f"ok ({sub.height})")
                fig.colorbar(sc, ax=ax, label=axis_label(colour_by, res.units)[0])
            elif status == "ok":
                ax.scatter(x, (sub[metric] * yf).to_numpy(), s=14, alpha=0.7, c=colour,
                           label=f"ok ({sub.height})")
            else:
                ax.scatter(x, [0.03] * sub.height, marker="x", s=40, c=colour, transform=bottom,
                           clip_on=False, label=f"{status} ({sub.height}, no value)")
        ax.set_xlabel(xlab)
        ax.set_ylabel(ylab)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    colour = f", colour: {colour_by}" if colour_by in res.df.columns else ""
    fig.suptitle(f"{metric} against the sampled parameters{colour}  ({res.path.name})")
    fig.tight_layout()
    return save(fig, outdir / f"{metric}_vs_parameters.png")


def plot_histogram(res: Results, metric: str, outdir: Path, bins: int = 30) -> Path | None:
    """Histogram of ``metric`` over the ok cycles."""
    if metric not in res.metrics:
        return None
    xlab, xf = axis_label(metric, res.units)
    values = res.ok.select(pl.col(metric) * xf).drop_nulls().to_series().to_numpy()
    if values.size == 0:
        return None
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.hist(values, bins=bins, color="tab:blue", alpha=0.8, edgecolor="white")
    ax.axvline(values.mean(), color="k", ls="--", lw=1, label=f"mean {values.mean():.4g} {plot_unit(res.units.get(metric))[0]}".rstrip())
    ax.set_xlabel(xlab)
    ax.set_ylabel("cycles")
    ax.set_title(f"{metric}: {values.size} ok cycles  ({res.path.name})")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return save(fig, outdir / f"{metric}_histogram.png")


def plot_spearman(spearman: pl.DataFrame, parameters: list[str], outdir: Path) -> Path | None:
    """Heat map of the Spearman table (metrics x parameters)."""
    if not parameters or spearman.height == 0:
        return None
    data = spearman.select(parameters).to_numpy().astype(float)
    fig, ax = plt.subplots(figsize=(1.6 * len(parameters) + 4.5, 0.42 * spearman.height + 1.8))
    im = ax.imshow(data, cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
    ax.set_xticks(range(len(parameters)), parameters, rotation=30, ha="right")
    ax.set_yticks(range(spearman.height), spearman["metric"].to_list())
    for (i, j), v in np.ndenumerate(data):
        if v == v:  # not NaN
            ax.text(j, i, f"{v:+.2f}", ha="center", va="center", fontsize=8,
                    color="white" if abs(v) > 0.6 else "black")
    fig.colorbar(im, ax=ax, label="Spearman rho")
    ax.set_title("Sensitivity: Spearman rank correlation (ok cycles)")
    fig.tight_layout()
    return save(fig, outdir / "spearman.png")


def cycle_title(res: Results | None, cycle: int) -> str:
    """``cycle 3: cbv.psi = 1.5, geometry.mass = 4200 kg`` (the sampled values)."""
    if res is None or not res.parameters or "cycle" not in res.df.columns:
        return f"cycle {cycle}"
    row = res.df.filter(pl.col("cycle") == cycle)
    if row.height == 0:
        return f"cycle {cycle}"
    parts = []
    for p in res.parameters:
        unit, f = plot_unit(res.units.get(p))
        parts.append(f"{p} = {row[p][0] * f:.4g}{(' ' + unit) if unit and unit != '-' else ''}")
    return f"cycle {cycle}: " + ", ".join(parts)


def plot_pressures(ts: Timeseries, outdir: Path, cycles: int = TIMESERIES_CYCLES,
                   channels: tuple[str, ...] = ("p2", "p3"), res: Results | None = None) -> Path | None:
    """p2 and p3 (bar) against time, one panel per cycle, for the first
    cycles, each titled with its sampled parameter values."""
    present = [c for c in channels if c in ts.df.columns]
    if not present:
        return None
    first = ts.df.select(pl.col("cycle").unique().sort().head(cycles)).to_series().to_list()
    fig, axes = plt.subplots(len(first), 1, figsize=(9, 2.6 * len(first) + 0.6), sharex=True,
                             squeeze=False)
    tlab, tf = axis_label("t", ts.units)
    for ax, c in zip(axes[:, 0], first):
        sub = ts.df.filter(pl.col("cycle") == c).sort("t")
        for ch in present:
            lab, f = axis_label(ch, ts.units)
            ax.plot((sub["t"] * tf).to_numpy(), (sub[ch] * f).to_numpy(), lw=1.1, label=lab)
        unit = plot_unit(ts.units.get(present[0]))[0]
        ax.set_ylabel(f"pressure [{unit}]" if unit else "pressure")
        ax.set_title(cycle_title(res, c), fontsize=9, loc="left")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel(tlab if tlab != "t" else "t [s]")
    fig.suptitle(f"{' and '.join(present)} against time  ({ts.path.name})")
    fig.tight_layout()
    return save(fig, outdir / "pressures_vs_time.png")


def save(fig, path: Path) -> Path:
    """Save a figure as PNG and close it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def most_influential(spearman: pl.DataFrame, parameters: list[str], metric: str) -> str | None:
    """The parameter with the largest |Spearman rho| on ``metric``."""
    if not parameters or spearman.height == 0:
        return None
    rows = spearman.filter(pl.col("metric").str.starts_with(metric + " [") | (pl.col("metric") == metric))
    if rows.height == 0:
        return None
    rhos = {p: abs(rows[p][0]) for p in parameters if rows[p][0] is not None and rows[p][0] == rows[p][0]}
    return max(rhos, key=rhos.get) if rhos else None


def make_plots(res: Results, spearman: pl.DataFrame, outdir: Path,
               ts: Timeseries | None = None, metrics: list[str] | None = None,
               colour_by: str | None = None) -> list[Path]:
    """Draw every plot that the data allows; return the files written.

    ``metrics`` (default: ``oscillation_p2`` against the parameters and a
    histogram of ``supply_energy``, those the file has): each gets both
    plots. ``colour_by`` colours the scatter (default: the parameter most
    correlated with the metric).
    """
    if metrics:
        scatter, hist = list(metrics), list(metrics)
    else:
        scatter, hist = ["oscillation_p2"], ["supply_energy"]
    made = []
    for m in scatter:
        made.append(plot_metric_vs_parameters(res, m, outdir, colour_by or most_influential(spearman, res.parameters, m)))
    for m in hist:
        made.append(plot_histogram(res, m, outdir))
    made.append(plot_spearman(spearman, res.parameters, outdir))
    made.append(plot_pressures(ts, outdir, res=res) if ts is not None else None)
    return [p for p in made if p is not None]


# --------------------------------------------------------------------------- report

def print_table(title: str, df: pl.DataFrame) -> None:
    """Print a polars frame in full under a heading."""
    print(f"\n== {title}")
    with pl.Config(tbl_rows=-1, tbl_cols=-1, tbl_width_chars=200, fmt_str_lengths=80,
                   tbl_hide_dataframe_shape=True, fmt_float="mixed"):
        print(df)


def print_header(res: Results, details: bool = True) -> None:
    """Print what pyarrow read: file metadata, (with ``details``) the
    scenario, and the column roles."""
    meta = res.file_metadata
    print(f"results: {res.path}  ({res.df.height} cycles, {len(res.schema)} columns)")
    for key in ("cranesim.version", "cranesim.command", "cranesim.seed"):
        print(f"  {key}: {meta.get(key, '(missing)')}")
    scenario = meta.get("cranesim.scenario")
    if scenario and details:
        print("  cranesim.scenario:")
        for line in scenario.rstrip().splitlines():
            print(f"    | {line}")
    print(f"  parameters ({len(res.parameters)}): {', '.join(res.parameters) or '-'}")
    print(f"  metrics ({len(res.metrics)}): {', '.join(res.metrics) or '-'}")
    for note in res.notes:
        print(f"  note: {note}")


def run(results: str | Path, timeseries: str | Path | None = None,
        outdir: str | Path | None = None, metrics: list[str] | None = None,
        colour_by: str | None = None, details: bool = False) -> list[Path]:
    """The analysis, printed to stdout (a summary; every table with
    ``details``); returns the PNG files written."""
    res = load_results(results)
    ts = load_timeseries(timeseries) if timeseries else None
    for m in metrics or []:
        if m not in res.metrics:
            raise AnalysisError(f"--metric {m}: not a metric of {res.path.name}; its metrics: {', '.join(res.metrics)}")
    if colour_by is not None and colour_by not in res.parameters:
        raise AnalysisError(f"--colour-by {colour_by}: not a sampled parameter of {res.path.name}; "
                            f"its parameters: {', '.join(res.parameters) or '-'}")
    print_header(res, details)
    if details:
        print_table("columns (units from the Parquet field metadata, via pyarrow)", describe_columns(res))
    print_table("cycles by status", status_counts(res.df))
    if res.ok.height < res.df.height:
        print_table("failure messages", failure_messages(res.df))
    require_ok_cycles(res)

    if details:
        for p in res.parameters:
            table, kind = summary_by_parameter(res, p)
            how = "by value" if kind == "value" else f"by {N_QUANTILE_BINS} quantile bins"
            print_table(f"metrics by {label(p, res.units)}, {how} (mean/std/count over ok cycles)", table)

    spearman = spearman_table(res)
    if res.parameters:
        if details:
            print_table("sensitivity: Spearman rank correlation, ok cycles (rows metric, columns parameter)",
                        spearman)
        print_table("strongest sensitivities (Spearman rank correlation, ok cycles)",
                    strongest_sensitivities(spearman, res.parameters))

    if details:
        queries = duckdb_queries(res)
        if queries is None:
            print("\n== DuckDB: module not installed, skipped (pip install duckdb)")
        else:
            for title, df in queries.items():
                print_table(title, df)
    else:
        print("\n(--details: every column, per-parameter summaries, the full Spearman table, DuckDB queries)")

    out = Path(outdir) if outdir else res.path.resolve().parent
    files = make_plots(res, spearman, out, ts, metrics, colour_by)
    print("\n== plots")
    for f in files:
        print(f"  {f}")
    return files


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; returns the exit status."""
    ap = argparse.ArgumentParser(description="Analyse a cranesim results.parquet "
                                 "(status counts, summaries, Spearman sensitivities, plots).")
    ap.add_argument("results", help="results.parquet written by `cranesim run ... --out`")
    ap.add_argument("--timeseries", help="ts.parquet written by `cranesim run ... --timeseries`")
    ap.add_argument("--outdir", help="where to write the PNG plots (default: next to RESULTS)")
    ap.add_argument("--metric", action="append", help="a metric to plot against the parameters and as a "
                    "histogram (repeatable; default: oscillation_p2 and supply_energy)")
    ap.add_argument("--colour-by", help="colour the scatter plots by this sampled parameter "
                    "(default: the one most correlated with the metric)")
    ap.add_argument("--details", action="store_true", help="print every table, not only the summary")
    args = ap.parse_args(argv)
    try:
        run(args.results, args.timeseries, args.outdir, args.metric, args.colour_by, args.details)
    except AnalysisError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
