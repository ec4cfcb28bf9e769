#!/usr/bin/env python3
"""Analyse a cranesim Monte-Carlo results file, of any model or of several.

    cranesim run SCENARIO --out results.parquet --timeseries ts.parquet
    python examples/analysis.py results.parquet [--timeseries ts.parquet] [--outdir DIR]

What it does, in order:
  1. reads the file's units and metadata with pyarrow, and the data with polars;
  2. says which models the file holds and how many cycles each ran; a paired
     file (``models = ["c2", "c22"]``: one row per cycle *and model*) is split
     by its ``model`` column and every step below is done per model;
  3. prints how many cycles ended ok / invalid / diverged / error / timeout;
  4. prints each metric summarised by each sampled parameter (grouped by value
     when a parameter has at most 12 distinct values, else by quantile bins);
  5. prints the Spearman rank correlation of every parameter with every metric;
  6. if the ``duckdb`` module is installed, runs a couple of SQL queries on the file;
  7. writes PNG plots into DIR (default: the results file's folder; with
     several models, one subfolder per model): a pressure metric against the
     parameters, a histogram of an energy metric, the Spearman heat map and,
     with a timeseries file, the pressure channels against time. Which
     metrics and channels are drawn is read from the file (their units), so
     it works for every model; a plot that cannot be drawn is listed with
     the reason.

Exit status: 0 on success, 1 if a file is missing/unreadable/not a cranesim
file or has no ``ok`` cycles, 2 on bad command-line usage. The functions are
importable (the notebook ``analysis.ipynb`` uses them).
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import textwrap
from dataclasses import dataclass, field, replace
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, never a window

import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.transforms as mtransforms  # noqa: E402
import numpy as np  # noqa: E402
import polars as pl  # noqa: E402
import pyarrow as pa  # noqa: E402
import pyarrow.parquet as pq  # noqa: E402

# Columns every results file has that are neither parameters nor metrics.
FIXED_COLUMNS = ("scenario", "cycle", "model", "seed", "status", "message", "undefined_metrics")
STATUSES = ("ok", "invalid", "diverged", "error", "timeout", "sampled")
ALWAYS_LISTED = ("ok", "diverged", "error", "timeout")  # the others only when present
STATUS_COLOURS = {"ok": "tab:blue", "invalid": "tab:brown", "diverged": "tab:red",
                  "error": "tab:orange", "timeout": "tab:purple", "sampled": "tab:gray"}
MAX_DISTINCT_FOR_GROUPING = 12
N_QUANTILE_BINS = 5
TIMESERIES_CYCLES = 3
MAX_CHANNELS = 8  # pressure channels drawn per time-series panel
# Unit conversions applied in plots only: SI base -> (display unit, factor).
PLOT_UNITS = {"Pa": ("bar", 1.0e-5), "J": ("kJ", 1.0e-3)}


class AnalysisError(Exception):
    """A problem with the input files that ends the analysis with a message."""


class PlotSkipped(Exception):
    """A plot that cannot be drawn from this data; the message says why."""


@dataclass
class Results:
    """A results file (or one model's rows of it): the polars data plus what
    pyarrow told us about it.

    ``model`` is the model's name when every row is of one model (None for a
    paired file before :func:`split_by_model`, or a file without model
    information); ``file_models`` are all the models of the file.
    """

    path: Path
    df: pl.DataFrame
    schema: pa.Schema
    units: dict[str, str]
    descriptions: dict[str, str]
    file_metadata: dict[str, str]
    parameters: list[str]
    metrics: list[str]
    notes: list[str] = field(default_factory=list)
    model: str | None = None
    file_models: list[str] = field(default_factory=list)

    @property
    def ok(self) -> pl.DataFrame:
        """Only the cycles with status ``ok``."""
        return self.df.filter(pl.col("status") == "ok")

    @property
    def models(self) -> list[str]:
        """The models of these rows, in the file's order."""
        return models_of(self.df, self.file_metadata)

    @property
    def paired(self) -> bool:
        """Whether the file these rows come from holds several models."""
        return len(self.file_models) > 1


@dataclass
class Timeseries:
    """A timeseries file: polars data plus the units of its channels."""

    path: Path
    df: pl.DataFrame
    units: dict[str, str]


@dataclass
class Plots:
    """What :func:`make_plots` did: the files written, and for each plot it
    meant to draw but could not, ``(file name, reason)``."""

    written: list[Path] = field(default_factory=list)
    skipped: list[tuple[str, str]] = field(default_factory=list)


# --------------------------------------------------------------------------- loading

def read_schema(path: Path) -> pa.Schema:
    """Read a Parquet schema with pyarrow, raising AnalysisError if impossible."""
    if not path.exists():
        raise AnalysisError(f"file not found: {path}")
    if path.is_dir():
        raise AnalysisError(f"{path} is a directory, not a Parquet file "
                            "(an interrupted run's OUT.parts/? `cranesim run ... --resume` finishes it)")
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
    """Parse a JSON array of strings from file metadata, or None."""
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


def models_of(df: pl.DataFrame, meta: dict[str, str]) -> list[str]:
    """The models of the rows: the ``model`` column's values in order of
    appearance; without that column, the file metadata's (``cranesim.models``
    or ``cranesim.model``), or none."""
    if "model" in df.columns:
        return df.get_column("model").drop_nulls().unique(maintain_order=True).to_list()
    listed = _json_list(meta, "cranesim.models", [])
    if listed:
        return listed
    return [meta["cranesim.model"]] if meta.get("cranesim.model") else []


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
    if "t" in schema.names:
        # A time-series file has cycle and status too (the cycle's status on
        # each of its rows), and a time column t that a results file has not.
        raise AnalysisError(f"{path} is not a cranesim results file: it has a time column t "
                            "(a time-series file? pass it with --timeseries)")
    if missing:
        raise AnalysisError(f"{path} is not a cranesim results file: it has no column "
                            f"{', '.join(missing)}")
    meta = file_metadata(schema)
    params, metrics, notes = discover_columns(schema, meta)
    df = pl.read_parquet(path)
    models = models_of(df, meta)
    return Results(path=path, df=df, schema=schema,
                   units=field_metadata(schema, "unit"),
                   descriptions=field_metadata(schema, "description"),
                   file_metadata=meta, parameters=params, metrics=metrics, notes=notes,
                   model=models[0] if len(models) == 1 else None, file_models=models)


def load_timeseries(path: str | Path) -> Timeseries:
    """Load a timeseries file (``cycle``, ``t``, with ``model`` and channel columns)."""
    path = Path(path)
    schema = read_schema(path)
    missing = [c for c in ("cycle", "t") if c not in schema.names]
    if missing:
        hint = " (a results file? pass it as the first argument)" if "status" in schema.names else ""
        # (A results file has status but no t; a time-series file has both.)
        raise AnalysisError(f"{path} is not a cranesim timeseries file: it has no column "
                            f"{', '.join(missing)}{hint}")
    return Timeseries(path=path, df=pl.read_parquet(path), units=field_metadata(schema, "unit"))


def split_by_model(res: Results) -> list[Results]:
    """One :class:`Results` per model, in the file's order.

    A paired file (``models = ["c2", "c22"]``) has one row per cycle and
    model; mixing the models' rows would pool two cranes in one table, so
    every table and plot is made per model. Each part keeps the metrics its
    model has a value of (the file's metric columns are the union over the
    models, null where a model lacks one; a metric can also be undefined
    for every cycle of a scenario, e.g. a tracking error in open loop); its
    ``notes`` name the metrics left out. A file of one model (or without
    model information) gives one part.
    """
    split = len(res.models) > 1 and "model" in res.df.columns
    groups = [(m, res.df.filter(pl.col("model") == m)) for m in res.models] if split \
        else [(res.model, res.df)]
    parts = []
    for m, df in groups:
        has = [c for c in res.metrics if df.get_column(c).null_count() < df.height]
        lacking = [c for c in res.metrics if c not in has]
        whose = f" of {m}" if split else ""
        notes = [f"no value in any row{whose}, left out: {', '.join(lacking)}"] if lacking else []
        parts.append(replace(res, df=df, metrics=has, notes=notes, model=m))
    return parts


def fixed_parameters(res: Results) -> list[str]:
    """The parameter columns set to one value (``[set]`` / ``--set``;
    file metadata ``cranesim.fixed``) that the file has: with the sampled
    ones, they are what a rerun of a cycle needs."""
    return [c for c in _json_list(res.file_metadata, "cranesim.fixed", []) or [] if c in res.df.columns]


def mixed(res: Results) -> bool:
    """Whether the rows are of several models (a paired file not yet split)."""
    return "model" in res.df.columns and res.df.get_column("model").n_unique() > 1


def cycles_per_model(res: Results) -> dict[str, int]:
    """Number of cycles of each model (``{"": n}`` without model information)."""
    if "model" not in res.df.columns or not res.models:
        return {res.model or "": res.df.get_column("cycle").n_unique()}
    counts = (res.df.group_by("model", maintain_order=True)
              .agg(pl.col("cycle").n_unique().alias("n")))
    return dict(zip(counts["model"].to_list(), counts["n"].to_list()))


def describe_cycles(res: Results) -> str:
    """``20 cycles per model, 2 models: c2, c22`` or ``32 cycles, model boom``."""
    counts = cycles_per_model(res)
    models = [m for m in counts if m]
    if len(counts) == 1:
        n = next(iter(counts.values()))
        return f"{n} cycles" + (f", model {models[0]}" if models else "")
    if len(set(counts.values())) == 1:
        n = next(iter(counts.values()))
        return f"{n} cycles per model, {len(models)} models: {', '.join(models)}"
    return f"{len(models)} models: " + ", ".join(f"{m} {n} cycles" for m, n in counts.items())


def require_ok_cycles(res: Results) -> None:
    """Raise AnalysisError if the results contain no ``ok`` cycle."""
    if res.ok.height == 0:
        whose = f" of {res.model}" if res.model and res.paired else ""
        raise AnalysisError(f"{res.path} has no 'ok' cycles{whose} ({res.df.height} rows in total): "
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
    """Count of rows per status (and per model, if the rows are of several).

    ``ok``, ``diverged``, ``error`` and ``timeout`` are always listed (zero
    if absent), ``invalid`` and ``sampled`` when present; ``percent`` is of
    the model's rows.
    """
    by_model = "model" in df.columns and df.get_column("model").n_unique() > 1
    keys = ["model", "status"] if by_model else ["status"]
    counts = df.group_by(keys).len(name="cycles")
    present = set(df.get_column("status").unique().to_list())
    statuses = [s for s in STATUSES if s in ALWAYS_LISTED or s in present]
    statuses += sorted(s for s in present if s not in STATUSES and s is not None)
    grid = pl.DataFrame({"status": statuses})
    if by_model:
        models = df.get_column("model").unique(maintain_order=True)
        grid = pl.DataFrame({"model": models}).join(grid, how="cross")
    out = grid.join(counts, on=keys, how="left").with_columns(pl.col("cycles").fill_null(0))
    total = pl.col("cycles").sum().over("model") if by_model else pl.col("cycles").sum()
    return out.with_columns((100.0 * pl.col("cycles") / pl.max_horizontal(total, 1)).round(1)
                            .alias("percent"))


def failure_messages(df: pl.DataFrame, limit: int = 10) -> pl.DataFrame:
    """The most common failure messages with their statuses (and models)."""
    keys = [k for k in ("model", "status", "message") if k in df.columns]
    return (df.filter(pl.col("status") != "ok")
            .group_by(keys).len(name="cycles")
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
    over the ok cycles' metric values. Pass one model's :class:`Results`
    (:func:`split_by_model`): a paired file's rows would pool the models.
    Returns (long table, grouping kind).
    """
    grouped, kind = add_group_column(res.df, param)
    ok = pl.col("status") == "ok"
    per_group = grouped.group_by("group_order", "group").agg(
        pl.len().alias("cycles"),
        (~ok).sum().alias("failed"),
        *[pl.struct(mean=pl.col(m).filter(ok).mean(), std=pl.col(m).filter(ok).std(),
                    count=pl.col(m).filter(ok).count()).alias(m)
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
    cycles with a value of the metric. Pass one model's :class:`Results`
    (:func:`split_by_model`); a paired file's rows are refused, since
    pooling two cranes ranks the difference between the models, not the
    parameters' effect.
    """
    if mixed(res):
        raise ValueError(f"spearman_table: {res.path.name} holds {len(res.models)} models "
                         f"({', '.join(res.models)}); pass one of split_by_model(res)")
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


# --------------------------------------------------------------------------- which metrics to plot

def unit_bases(unit: str | None) -> set[str]:
    """The base units a unit is built of: ``Pa^2*s`` -> {"Pa", "s"}."""
    return {tok.partition("^")[0] for tok in re.findall(r"[^*/()]+", unit or "")}


def varying(res: Results, metric: str) -> bool:
    """Whether ``metric`` takes at least two values over the ok cycles."""
    values = res.ok.get_column(metric).drop_nulls().fill_nan(None).drop_nulls()
    return values.n_unique() >= 2


def default_plot_metrics(res: Results) -> tuple[str | None, str | None]:
    """(scatter metric, histogram metric) to plot when none is asked for.

    Chosen from the file by unit, so any model works: the scatter shows the
    first metric (in the file's order) measured in pressure (``Pa``, e.g.
    ``oscillation_p2`` in Pa^2*s or ``max_pressure``), the histogram the
    first in energy (``J``, e.g. ``supply_energy`` or ``pump_energy``).
    Only metrics that vary over the ok cycles count (a pressure held at the
    relief setting says nothing against the parameters); without such a
    metric, the first one that varies, and with none varying, the first with
    a value (or None).
    """
    with_values = [m for m in res.metrics if res.ok.get_column(m).drop_nulls().len() > 0]
    pool = [m for m in with_values if varying(res, m)] or with_values

    def first(pred) -> str | None:
        return next((m for m in pool if pred(res.units.get(m))), pool[0] if pool else None)

    return first(lambda u: "Pa" in unit_bases(u)), first(lambda u: u == "J")


def pressure_channels(ts: Timeseries, limit: int = MAX_CHANNELS) -> list[str]:
    """The time-series channels in Pa that have values, in file order (at most ``limit``)."""
    return [c for c in ts.df.columns
            if c not in ("cycle", "model", "t") and ts.units.get(c) == "Pa"
            and ts.df.get_column(c).null_count() < ts.df.height][:limit]


# --------------------------------------------------------------------------- duckdb

def duckdb_queries(res: Results) -> dict[str, object] | None:
    """Run example SQL on the file with DuckDB; None if duckdb is not installed.

    Returns {title: polars DataFrame}: rows per model and status, and for
    each model the 5 ok cycles with the largest value of its plotted
    pressure metric (with their seed, to rerun them).
    """
    try:
        import duckdb
    except ImportError:
        return None
    path = str(res.path)
    out = {}
    con = duckdb.connect()

    def sql(query: str, *params) -> pl.DataFrame:
        """Run one query with the file path as $1; result as polars."""
        return con.sql(query, params=[path, *params]).pl()

    try:
        if "model" in res.df.columns:
            out["rows per model and status (SQL)"] = sql(
                "SELECT model, status, count(*) AS cycles FROM read_parquet($1) "
                "GROUP BY model, status ORDER BY model, cycles DESC")
        else:
            out["cycles per status (SQL)"] = sql(
                "SELECT status, count(*) AS cycles FROM read_parquet($1) GROUP BY status ORDER BY cycles DESC")
        for part in split_by_model(res):
            worst, _ = default_plot_metrics(part)
            if not worst:
                continue
            cols = ", ".join(f'"{c}"' for c in ["cycle", "seed", *part.parameters, worst])
            if part.paired and "model" in part.df.columns:
                out[f"{part.model}: 5 cycles with the largest {worst} (SQL)"] = sql(
                    f"SELECT {cols} FROM read_parquet($1) WHERE status = 'ok' AND model = $2 "
                    f'ORDER BY "{worst}" DESC LIMIT 5', part.model)
            else:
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


def wrapped(text: str, fig, fontsize: float = 11.0) -> str:
    """``text`` broken into lines that fit the figure's width."""
    chars = max(20, int(fig.get_figwidth() * 72 / (0.6 * fontsize)))
    return textwrap.fill(text, chars)


def model_prefix(res: Results) -> str:
    """``c22: `` for one model of a paired file, else empty."""
    return f"{res.model}: " if res.model and res.paired else ""


def plot_metric_vs_parameters(res: Results, metric: str, outdir: Path,
                              colour_by: str | None = None) -> Path:
    """Scatter ``metric`` against each sampled parameter; ok cycles coloured
    by the parameter ``colour_by`` (a colour bar), or blue without one.

    Failed cycles have no metric value; they are drawn as crosses along the
    bottom of each panel at their parameter value. Raises PlotSkipped if
    there is nothing to draw.
    """
    if not res.parameters:
        raise PlotSkipped("no sampled parameters in the file")
    if metric not in res.metrics:
        raise PlotSkipped(f"{model_prefix(res)}no value of {metric}")
    n = len(res.parameters)
    ncols = min(n, 2)
    nrows = (n + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(6.0 * ncols, 4.2 * nrows + 0.4), squeeze=False,
                             layout="constrained")
    ylab, yf = axis_label(metric, res.units)
    for ax, p in zip(axes.flat, res.parameters):
        xlab, xf = axis_label(p, res.units)
        bottom = mtransforms.blended_transform_factory(ax.transData, ax.transAxes)
        for (status,), sub in res.df.partition_by("status", as_dict=True).items():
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
        ax.legend(fontsize=8, loc="best")
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    colour = f", colour: {colour_by}" if colour_by in res.df.columns else ""
    fig.suptitle(wrapped(f"{model_prefix(res)}{metric} against the sampled parameters{colour}  "
                         f"({res.path.name})", fig))
    return save(fig, outdir / f"{metric}_vs_parameters.png")


def plot_histogram(res: Results, metric: str, outdir: Path, bins: int = 30) -> Path:
    """Histogram of ``metric`` over the ok cycles (PlotSkipped if it has no value)."""
    if metric not in res.metrics:
        raise PlotSkipped(f"{model_prefix(res)}no value of {metric}")
    xlab, xf = axis_label(metric, res.units)
    values = res.ok.select(pl.col(metric) * xf).drop_nulls().to_series().to_numpy()
    values = values[np.isfinite(values)]
    if values.size == 0:
        raise PlotSkipped(f"{model_prefix(res)}no ok cycle has a finite {metric}")
    fig, ax = plt.subplots(figsize=(7, 4.4), layout="constrained")
    ax.hist(values, bins=bins, color="tab:blue", alpha=0.8, edgecolor="white")
    unit = plot_unit(res.units.get(metric))[0]
    ax.axvline(values.mean(), color="k", ls="--", lw=1,
               label=f"mean {values.mean():.4g} {unit if unit != '-' else ''}".rstrip())
    ax.set_xlabel(xlab)
    ax.set_ylabel("cycles")
    ax.set_title(wrapped(f"{model_prefix(res)}{metric}: {values.size} ok cycles  ({res.path.name})",
                         fig, 10), fontsize=10)
    ax.legend()
    ax.grid(alpha=0.3)
    return save(fig, outdir / f"{metric}_histogram.png")


def plot_spearman(spearman: pl.DataFrame, parameters: list[str], outdir: Path,
                  title: str = "") -> Path:
    """Heat map of the Spearman table (metrics x parameters); metrics whose
    rho is undefined for every parameter (constant, or too few cycles) are
    left out and counted in the title."""
    if not parameters:
        raise PlotSkipped("no sampled parameters in the file")
    finite = pl.any_horizontal([pl.col(p).is_not_null() & pl.col(p).is_not_nan() for p in parameters])
    shown = spearman.filter(finite)
    if shown.height == 0:
        raise PlotSkipped(f"no rank correlation is defined ({spearman['n'].max() or 0} ok cycles "
                          "at most per metric, at least 3 needed, and the values must vary)")
    data = shown.select(parameters).to_numpy().astype(float)
    fig, ax = plt.subplots(figsize=(1.1 * len(parameters) + 6.0, 0.36 * shown.height + 2.4),
                           layout="constrained")
    im = ax.imshow(data, cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
    ax.set_xticks(range(len(parameters)), parameters, rotation=30, ha="right")
    ax.set_yticks(range(shown.height), shown["metric"].to_list())
    for (i, j), v in np.ndenumerate(data):
        if v == v:  # not NaN
            ax.text(j, i, f"{v:+.2f}", ha="center", va="center", fontsize=8,
                    color="white" if abs(v) > 0.6 else "black")
    fig.colorbar(im, ax=ax, label="Spearman rho")
    left_out = spearman.height - shown.height
    text = f"{title}Spearman rank correlation (ok cycles)"
    if left_out:
        text += f"; {left_out} metrics without a defined rho not shown"
    ax.set_title(wrapped(text, fig, 10), fontsize=10)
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
                   channels: list[str] | None = None, res: Results | None = None) -> Path:
    """Pressure channels (bar) against time, one panel per cycle, for the
    first cycles, each titled with its sampled parameter values.

    ``channels`` default: every channel in Pa (:func:`pressure_channels`).
    With ``res`` of one model of a paired file, only that model's samples.
    """
    df = ts.df
    if res is not None and res.model and "model" in df.columns:
        df = df.filter(pl.col("model") == res.model)
        if df.height == 0:
            raise PlotSkipped(f"{ts.path.name} has no samples of model {res.model}")
    view = Timeseries(ts.path, df, ts.units)
    present = [c for c in channels if c in df.columns] if channels else pressure_channels(view)
    if not present:
        raise PlotSkipped(f"{ts.path.name} has no pressure channel (unit Pa) with values")
    first = df.select(pl.col("cycle").unique().sort().head(cycles)).to_series().to_list()
    fig, axes = plt.subplots(len(first), 1, figsize=(10, 2.8 * len(first) + 0.8), sharex=True,
                             squeeze=False, layout="constrained")
    tlab, tf = axis_label("t", ts.units)
    for ax, c in zip(axes[:, 0], first):
        sub = df.filter(pl.col("cycle") == c).sort("t")
        for ch in present:
            lab, f = axis_label(ch, ts.units)
            ax.plot((sub["t"] * tf).to_numpy(), (sub[ch] * f).to_numpy(), lw=1.1, label=lab)
        unit = plot_unit(ts.units.get(present[0]))[0]
        ax.set_ylabel(f"pressure [{unit}]" if unit else "pressure")
        ax.set_title(wrapped(cycle_title(res, c), fig, 9), fontsize=9, loc="left")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[-1, 0].set_xlabel(tlab if tlab != "t" else "t [s]")
    prefix = model_prefix(res) if res is not None else ""
    fig.suptitle(wrapped(f"{prefix}pressures against time  ({ts.path.name})", fig))
    return save(fig, outdir / "pressures_vs_time.png")


def save(fig, path: Path) -> Path:
    """Save a figure as PNG (trimmed to what is drawn, so nothing is cut) and close it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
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


def plot_dir(res: Results, outdir: Path) -> Path:
    """Where one model's plots go: ``outdir/MODEL`` for a paired file, else ``outdir``."""
    return outdir / res.model if res.model and res.paired else outdir


def make_plots(res: Results, spearman: pl.DataFrame, outdir: Path,
               ts: Timeseries | None = None, metrics: list[str] | None = None,
               colour_by: str | None = None) -> Plots:
    """Draw the plots of one model's results (:func:`split_by_model`) into
    :func:`plot_dir`; return the files written and the plots skipped, with why.

    ``metrics`` (default: :func:`default_plot_metrics`, a pressure metric
    against the parameters and a histogram of an energy metric): each gets
    both plots. ``colour_by`` colours the scatter (default: the parameter
    most correlated with the metric). Then the Spearman heat map and, with
    ``ts``, the pressure channels against time.
    """
    if mixed(res):
        raise ValueError(f"make_plots: {res.path.name} holds {len(res.models)} models; "
                         "pass one of split_by_model(res)")
    outdir = plot_dir(res, Path(outdir))
    if metrics:
        scatter, hist = list(metrics), list(metrics)
    else:
        s, h = default_plot_metrics(res)
        scatter, hist = [s] if s else [], [h] if h else []
    plots = Plots()
    if not scatter:
        plots.skipped.append(("*_vs_parameters.png, *_histogram.png",
                              f"{model_prefix(res)}no metric has a value in an ok cycle"))
    jobs = [(f"{m}_vs_parameters.png", lambda m=m: plot_metric_vs_parameters(
                res, m, outdir, colour_by or most_influential(spearman, res.parameters, m)))
            for m in scatter]
    jobs += [(f"{m}_histogram.png", lambda m=m: plot_histogram(res, m, outdir)) for m in hist]
    jobs.append(("spearman.png", lambda: plot_spearman(spearman, res.parameters, outdir,
                                                       model_prefix(res))))
    if ts is not None:
        jobs.append(("pressures_vs_time.png", lambda: plot_pressures(ts, outdir, res=res)))
    for name, draw in jobs:
        try:
            plots.written.append(draw())
        except PlotSkipped as why:
            plt.close("all")
            plots.skipped.append((name, str(why)))
    return plots


# --------------------------------------------------------------------------- report

def print_table(title: str, df: pl.DataFrame) -> None:
    """Print a polars frame in full under a heading."""
    print(f"\n== {title}")
    with pl.Config(tbl_rows=-1, tbl_cols=-1, tbl_width_chars=200, fmt_str_lengths=80,
                   tbl_hide_dataframe_shape=True, fmt_float="mixed"):
        print(df)


def print_header(res: Results, details: bool = True) -> None:
    """Print what pyarrow read: file metadata, the models and their cycles,
    (with ``details``) the scenario, and the column roles."""
    meta = res.file_metadata
    print(f"results: {res.path}  ({res.df.height} rows: {describe_cycles(res)}; "
          f"{len(res.schema)} columns)")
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


def analyse_model(res: Results, outdir: Path, ts: Timeseries | None, metrics: list[str] | None,
                  colour_by: str | None, details: bool) -> Plots:
    """Tables and plots of one model's rows (printed); returns its plots."""
    if res.paired:
        print(f"\n\n######## model {res.model}: {res.df.get_column('cycle').n_unique()} cycles")
    for note in res.notes:
        print(f"  note: {note}")
    who = f" of {res.model}" if res.paired else ""
    if details:
        for p in res.parameters:
            table, kind = summary_by_parameter(res, p)
            how = "by value" if kind == "value" else f"by {N_QUANTILE_BINS} quantile bins"
            print_table(f"metrics{who} by {label(p, res.units)}, {how} "
                        "(mean/std/count over ok cycles)", table)
    spearman = spearman_table(res)
    if res.parameters:
        if details:
            print_table(f"sensitivity{who}: Spearman rank correlation, ok cycles "
                        "(rows metric, columns parameter)", spearman)
        print_table(f"strongest sensitivities{who} (Spearman rank correlation, {res.ok.height} ok cycles)",
                    strongest_sensitivities(spearman, res.parameters))
    return make_plots(res, spearman, outdir, ts, metrics, colour_by)


def run(results: str | Path, timeseries: str | Path | None = None,
        outdir: str | Path | None = None, metrics: list[str] | None = None,
        colour_by: str | None = None, details: bool = False) -> Plots:
    """The analysis, printed to stdout (a summary; every table with
    ``details``), per model for a paired file; returns the plots written
    and skipped, over all models."""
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
    print_table("cycles by status" + (" and model" if len(res.models) > 1 else ""), status_counts(res.df))
    if res.ok.height < res.df.height:
        print_table("failure messages", failure_messages(res.df))
    parts = split_by_model(res)
    usable = [p for p in parts if p.ok.height > 0]
    if not usable:
        require_ok_cycles(res)
    unusable = [p for p in parts if p.ok.height == 0]
    for p in unusable:
        print(f"\nnote: model {p.model} has no ok cycle: no tables or plots of it")

    out = Path(outdir) if outdir else res.path.resolve().parent
    plots = Plots()
    for part in usable:
        made = analyse_model(part, out, ts, metrics, colour_by, details)
        plots.written += made.written
        plots.skipped += [(str(plot_dir(part, out) / name), why) for name, why in made.skipped]
    plots.skipped += [(f"{plot_dir(p, out)}/*", f"model {p.model} has no ok cycle") for p in unusable]

    if details:
        queries = duckdb_queries(res)
        if queries is None:
            print("\n== DuckDB: module not installed, skipped (pip install duckdb)")
        else:
            for title, df in queries.items():
                print_table(title, df)
    else:
        print("\n(--details: every column, per-parameter summaries, the full Spearman table, DuckDB queries)")

    print("\n== plots")
    for f in plots.written:
        print(f"  {f}")
    for name, why in plots.skipped:
        print(f"  not written: {name}: {why}")
    if ts is None:
        print("  (no --timeseries: no pressure-against-time plot)")
    return plots


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; returns the exit status."""
    ap = argparse.ArgumentParser(description="Analyse a cranesim results.parquet of any model, or a "
                                 "paired file per model (status counts, summaries, Spearman "
                                 "sensitivities, plots).")
    ap.add_argument("results", help="results.parquet written by `cranesim run ... --out`")
    ap.add_argument("--timeseries", help="ts.parquet written by `cranesim run ... --timeseries`")
    ap.add_argument("--outdir", help="where to write the PNG plots (default: next to RESULTS; "
                    "one subfolder per model for a paired file)")
    ap.add_argument("--metric", action="append", help="a metric to plot against the parameters and as a "
                    "histogram (repeatable; default: the first pressure metric and the first "
                    "energy metric of each model)")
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
