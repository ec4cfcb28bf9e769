#!/usr/bin/env python3
"""SYNTHETIC DATA -- not simulator output.

Writes a ``results.parquet`` (and optionally ``ts.parquet``) with exactly the
schema that ``cranesim run SCENARIO --out results.parquet --timeseries
ts.parquet`` produces, filled with made-up numbers. It exists so that
``analysis.py`` and the notebook can be tried (and tested in CI) without
running the simulator, and so that users can read the file layout in one
place:

results.parquet, one row per Monte-Carlo cycle:
    scenario (utf8), cycle (uint64), seed (uint64),
    status (utf8: ok | invalid | diverged | error | timeout), message (utf8, null if ok),
    one Float64 column per sampled parameter, named by dotted path,
    one nullable Float64 column per metric (null for failed cycles).
    Field metadata: ``unit`` and ``description`` on every field.
    File metadata: cranesim.scenario (TOML text), cranesim.version,
    cranesim.command, cranesim.seed, cranesim.parameters (JSON list),
    cranesim.metrics (JSON list).

ts.parquet, one row per recorded sample:
    cycle (uint64), t (Float64, s), x [m], p2 [Pa], p3 [Pa], u_ref [-].

The numbers follow simple invented trends (e.g. oscillation grows with
mass and falls with cbv.psi) so that the sensitivity table has something
to find. Nothing here is physics; do not draw conclusions from it.

Usage:
    python examples/make_synthetic.py [--out results.parquet]
        [--timeseries ts.parquet] [--cycles 200] [--seed 1]
        [--no-column-lists]
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

SCENARIO_NAME = "boom_mc_synthetic"

SCENARIO_TOML = """\
# SYNTHETIC example scenario (for make_synthetic.py)
model = "boom"
cycles = {cycles}
seed = {seed}

[vary]
"geometry.mass" = {{ uniform = [800.0, 1200.0] }}
"cbv.psi" = {{ choice = [2.0, 3.0, 4.0, 6.0, 8.0] }}
"fluid.bulk_modulus" = {{ uniform = [1.0e9, 1.8e9] }}
"cylinder.friction.fs" = {{ normal = [500.0, 100.0] }}
"""

# name -> (unit, description)
PARAMETERS = {
    "geometry.mass": ("kg", "payload mass at the boom tip"),
    "cbv.psi": ("-", "counterbalance valve pilot ratio"),
    "fluid.bulk_modulus": ("Pa", "effective bulk modulus of the oil"),
    "cylinder.friction.fs": ("N", "static (stiction) friction force of the cylinder"),
}

METRICS = {
    "supply_energy": ("J", "energy delivered by the supply over the cycle"),
    "mean_supply_power": ("W", "mean supply power over the cycle"),
    "oscillation_p2": ("Pa^2*s", "integral of squared high-pass p2 (pressure oscillation)"),
    "oscillation_p3": ("Pa^2*s", "integral of squared high-pass p3 (pressure oscillation)"),
    "loss_cbv": ("J", "energy dissipated in the counterbalance valve"),
    "loss_compensator": ("J", "energy dissipated in the pressure compensator"),
    "friction_loss": ("J", "energy dissipated by cylinder friction"),
    "tracking_final": ("m", "position error at the end of the cycle"),
    "tracking_rms": ("m", "RMS position tracking error"),
    "cavitation_time": ("s", "time with any chamber below vapour pressure"),
    "p_max": ("Pa", "maximum pressure in any chamber"),
    "energy_residual_relative": ("-", "energy balance residual / supply energy"),
}

FIXED = {
    "scenario": (pa.utf8(), "-", "scenario name"),
    "cycle": (pa.uint64(), "-", "Monte-Carlo cycle index"),
    "seed": (pa.uint64(), "-", "RNG seed of this cycle (rerun with it to reproduce)"),
    "status": (pa.utf8(), "-", "ok | invalid | diverged | error | timeout"),
    "message": (pa.utf8(), "-", "failure message, null when ok"),
}

CHANNELS = {
    "x": ("m", "cylinder position"),
    "p2": ("Pa", "piston-side chamber pressure"),
    "p3": ("Pa", "rod-side chamber pressure"),
    "u_ref": ("-", "valve spool reference"),
}

FAILURES = [  # (cycle index, status, message)
    (7, "diverged", "step size underflow at t=3.412 s (cbv spool)"),
    (42, "diverged", "NaN in hydraulic state at t=5.020 s"),
    (77, "error", "parameter cbv.psi out of range after sampling"),
    (123, "timeout", "wall-clock limit of 60 s exceeded"),
]


def field(name: str, dtype: pa.DataType, unit: str, description: str) -> pa.Field:
    """A pyarrow field carrying cranesim's ``unit``/``description`` metadata."""
    return pa.field(
        name, dtype, nullable=True,
        metadata={b"unit": unit.encode(), b"description": description.encode()},
    )


def sample_parameters(rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
    """Draw the sampled parameters as described in SCENARIO_TOML."""
    return {
        "geometry.mass": rng.uniform(800.0, 1200.0, n),
        "cbv.psi": rng.choice([2.0, 3.0, 4.0, 6.0, 8.0], n),
        "fluid.bulk_modulus": rng.uniform(1.0e9, 1.8e9, n),
        "cylinder.friction.fs": rng.normal(500.0, 100.0, n),
    }


def fake_metrics(rng: np.random.Generator, p: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Invented metric values with plausible magnitudes and some trends."""
    n = len(p["geometry.mass"])
    m = p["geometry.mass"] / 1000.0
    psi = p["cbv.psi"]
    beta = p["fluid.bulk_modulus"] / 1.4e9
    fs = p["cylinder.friction.fs"] / 500.0
    noise = lambda s: rng.lognormal(0.0, s, n)  # noqa: E731
    loss_cbv = 9.0e3 * m * (1.0 + 0.05 * psi) * noise(0.05)
    loss_comp = 6.0e3 * m * noise(0.05)
    friction = 2.0e3 * fs * noise(0.08)
    supply = 40.0e3 * m + loss_cbv + loss_comp + friction
    return {
        "supply_energy": supply,
        "mean_supply_power": supply / 12.0,
        "oscillation_p2": 4.0e10 * m**2 / np.sqrt(psi) / beta * noise(0.15),
        "oscillation_p3": 1.5e10 * m / psi / beta * noise(0.2),
        "loss_cbv": loss_cbv,
        "loss_compensator": loss_comp,
        "friction_loss": friction,
        "tracking_final": 1.0e-3 * fs * noise(0.3),
        "tracking_rms": 4.0e-3 * m * fs * noise(0.2),
        "cavitation_time": np.clip(rng.normal(0.02 * psi - 0.05, 0.03, n), 0.0, None),
        "p_max": 180.0e5 * m * (1.0 + 0.02 * psi) * noise(0.03),
        "energy_residual_relative": rng.normal(0.0, 2.0e-4, n),
    }


def make_results(n: int, seed: int, column_lists: bool) -> pa.Table:
    """Build the results table (one row per cycle) with all metadata."""
    rng = np.random.default_rng(seed)
    params = sample_parameters(rng, n)
    metrics = fake_metrics(rng, params)
    status = np.array(["ok"] * n, dtype=object)
    message = np.array([None] * n, dtype=object)
    for cycle, st, msg in FAILURES:
        if cycle < n:
            status[cycle], message[cycle] = st, msg
    failed = status != "ok"

    fields, arrays = [], []
    columns = {
        "scenario": [SCENARIO_NAME] * n,
        "cycle": np.arange(n, dtype=np.uint64),
        "seed": (seed * 1_000_003 + np.arange(n, dtype=np.uint64) * 7919).astype(np.uint64),
        "status": status.tolist(),
        "message": message.tolist(),
    }
    for name, (dtype, unit, desc) in FIXED.items():
        fields.append(field(name, dtype, unit, desc))
        arrays.append(pa.array(columns[name], type=dtype))
    for name, (unit, desc) in PARAMETERS.items():
        fields.append(field(name, pa.float64(), unit, desc))
        arrays.append(pa.array(params[name], type=pa.float64()))
    for name, (unit, desc) in METRICS.items():
        fields.append(field(name, pa.float64(), unit, desc))
        arrays.append(pa.array(metrics[name], type=pa.float64(), mask=failed))

    meta = {
        "cranesim.scenario": SCENARIO_TOML.format(cycles=n, seed=seed),
        "cranesim.version": "0.0.0-synthetic",
        "cranesim.command": f"python examples/make_synthetic.py --cycles {n} --seed {seed}",
        "cranesim.seed": str(seed),
    }
    if column_lists:
        meta["cranesim.parameters"] = json.dumps(list(PARAMETERS))
        meta["cranesim.metrics"] = json.dumps(list(METRICS))
    schema = pa.schema(fields, metadata={k.encode(): v.encode() for k, v in meta.items()})
    return pa.Table.from_arrays(arrays, schema=schema)


def make_timeseries(results: pa.Table, cycles: int = 5, dt: float = 0.01,
                    duration: float = 12.0) -> pa.Table:
    """Build a timeseries table for the first ``cycles`` cycles."""
    mass = results.column("geometry.mass").to_numpy()
    psi = results.column("cbv.psi").to_numpy()
    t = np.arange(0.0, duration + dt / 2, dt)
    parts = {k: [] for k in ("cycle", "t", *CHANNELS)}
    for c in range(min(cycles, results.num_rows)):
        m = mass[c] / 1000.0
        u = np.where((t > 1.0) & (t < 5.0), 0.8, 0.0) - np.where((t > 7.0) & (t < 11.0), 0.8, 0.0)
        x = 0.25 * np.clip(np.cumsum(u) * dt / 4.0, 0.0, None)
        ring = np.exp(-0.8 * (t % 6.0)) * np.sin(2 * np.pi * 2.5 * t) * (1.5 / np.sqrt(psi[c]))
        p2 = (95.0e5 * m + 25.0e5 * np.abs(u) + 12.0e5 * m * ring).clip(1.0e5, None)
        p3 = (20.0e5 + 40.0e5 * (u < 0) + 6.0e5 * ring).clip(0.5e5, None)
        parts["cycle"].append(np.full(t.size, c, dtype=np.uint64))
        parts["t"].append(t)
        parts["x"].append(x)
        parts["p2"].append(p2)
        parts["p3"].append(p3)
        parts["u_ref"].append(u)
    fields = [field("cycle", pa.uint64(), "-", "Monte-Carlo cycle index"),
              field("t", pa.float64(), "s", "simulation time")]
    fields += [field(k, pa.float64(), u, d) for k, (u, d) in CHANNELS.items()]
    arrays = [pa.array(np.concatenate(parts[f.name]), type=f.type) for f in fields]
    meta = {b"cranesim.version": b"0.0.0-synthetic",
            b"cranesim.command": b"python examples/make_synthetic.py"}
    return pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata=meta))


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results.parquet", help="results file to write")
    ap.add_argument("--timeseries", help="also write a timeseries file here")
    ap.add_argument("--cycles", type=int, default=200, help="number of cycles (default 200)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-column-lists", action="store_true",
                    help="omit cranesim.parameters / cranesim.metrics (tests the fallback)")
    ap.add_argument("--all-failed", action="store_true",
                    help="mark every cycle as diverged (tests the no-ok-cycles error)")
    args = ap.parse_args(argv)

    table = make_results(args.cycles, args.seed, not args.no_column_lists)
    if args.all_failed:
        n = table.num_rows
        idx = table.schema.get_field_index("status")
        table = table.set_column(idx, table.schema.field(idx), pa.array(["diverged"] * n))
        for name in METRICS:
            i = table.schema.get_field_index(name)
            table = table.set_column(i, table.schema.field(i), pa.nulls(n, pa.float64()))
    pq.write_table(table, args.out)
    print(f"wrote {args.out}: {table.num_rows} cycles (SYNTHETIC)")
    if args.timeseries:
        ts = make_timeseries(table)
        pq.write_table(ts, args.timeseries)
        print(f"wrote {args.timeseries}: {ts.num_rows} samples (SYNTHETIC)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
