"""cranesim in Python: the models, one cycle, a Monte-Carlo batch and shard
merging, run in this process by the same code as the ``cranesim`` command
line (so the same numbers and the same one-line error messages).

    >>> import cranesim
    >>> [name for name, _ in cranesim.models()]
    ['boom', 'knuckle', 'ahc', 'c2', 'c22']
    >>> sim = cranesim.simulate("boom", set={"geometry.mass": 3000})
    >>> sim.metrics.num_rows, "supply_energy" in sim.metrics.column_names
    (1, True)
    >>> sim.metrics.to_pylist()[0]["supply_energy"] > 0     # J, from the supply
    True
    >>> p2 = sim.timeseries.column("p2")                     # piston chamber pressure
    >>> sim.timeseries.schema.field("p2").metadata[b"unit"]
    b'Pa'
    >>> sim.timeseries.column("t").to_pylist()[:3]           # one sample per 0.01 s
    [0.0, 0.01, 0.02]
    >>> table = cranesim.run("boom-robustness", cycles=8, jobs=2)
    >>> table.num_rows, table.column("model").unique().to_pylist()
    (8, ['boom'])

The channels and metrics differ by model: ``sim.timeseries.column_names``
and :func:`metrics` list them (``cranesim simulate MODEL --json`` and
``cranesim metrics MODEL`` on the command line). Tables are
``pyarrow.Table``; ``polars.from_arrow(table)`` takes them without a copy.
Each field's unit is in its metadata (``b"unit"``). Errors are
:class:`CranesimError` (a ``ValueError``) with the CLI's message. The GIL
is released while a cycle or a batch runs.

The examples in this module's docstrings are doctests
(``python/tests/test_cranesim.py`` runs them).
"""

from __future__ import annotations

import json
import os
import tempfile
import warnings
from typing import Iterable, Mapping, NamedTuple, Optional, Tuple, Union

import pyarrow as pa
import pyarrow.parquet as pq

from . import _cranesim
from ._cranesim import CranesimError, __version__

__all__ = [
    "CranesimError",
    "Simulation",
    "__version__",
    "merge",
    "metrics",
    "models",
    "params",
    "run",
    "simulate",
]

PathLike = Union[str, "os.PathLike[str]"]


class Simulation(NamedTuple):
    """One simulated cycle."""

    metrics: pa.Table
    """One row, a float64 column per metric (null where it does not apply)
    and ``undefined_metrics``, why those are null (``name: reason; ...``)."""
    timeseries: pa.Table
    """``t`` [s] and a float64 column per recorded channel."""


def models() -> list[tuple[str, str]]:
    """The models, as (name, description), as ``cranesim list`` shows them."""
    return _cranesim.models()


def params(model: str) -> list[dict]:
    """The parameters of ``model``: one dict per dotted path with ``path``,
    ``unit``, ``default``, ``min``, ``max``, ``source``, ``description``
    (``cranesim params MODEL --json``'s ``parameters``).

    >>> import cranesim
    >>> psi = {p["path"]: p for p in cranesim.params("boom")}["cbv.psi"]
    >>> sorted(psi)
    ['default', 'description', 'max', 'min', 'path', 'source', 'unit']
    >>> psi["min"] <= psi["default"] <= psi["max"]
    True
    """
    return json.loads(_cranesim.params_json(model))["parameters"]


def presets(model: str) -> list[dict]:
    """The presets of ``model`` (``name``, ``description``, ``values``).

    >>> import cranesim
    >>> [p["name"] for p in cranesim.presets("ahc")]
    ['nominal', 'uncompensated', 'calm']
    >>> cranesim.presets("boom")          # a model without presets
    []
    """
    return json.loads(_cranesim.params_json(model))["presets"]


def metrics(model: str) -> list[dict]:
    """The metrics of ``model`` (``name``, ``unit``, ``description``).

    >>> import cranesim
    >>> units = {m["name"]: m["unit"] for m in cranesim.metrics("c2")}
    >>> units["pump_energy"], units["max_pressure"]
    ('J', 'Pa')
    """
    return json.loads(_cranesim.metrics_json(model))["metrics"]


def simulate(
    model: str,
    set: Optional[Mapping[str, float]] = None,
    preset: Optional[str] = None,
    set_file: Optional[PathLike] = None,
    record_interval: float = 0.01,
    rao_table: Optional[PathLike] = None,
) -> Simulation:
    """One cycle of ``model``, as ``cranesim simulate MODEL [--preset P]
    [--set-file F] [--set path=value]... [--rao-table T] --out ts.parquet``:
    the defaults, then the preset, then the file's ``[set]``, then ``set``.
    Channels are recorded every ``record_interval`` seconds. ``rao_table``: a
    CSV of the vessel's RAOs replacing the parametric ones (knuckle, ahc).

    >>> import cranesim
    >>> sim = cranesim.simulate("c2", set={"payload.mass": 500}, record_interval=0.05)
    >>> sim.timeseries.column("t").to_pylist()[:2]
    [0.0, 0.05]
    >>> try:
    ...     cranesim.simulate("crane9")
    ... except cranesim.CranesimError as e:
    ...     print(e)
    unknown model `crane9`; known models: boom, knuckle, ahc, c2, c22
    """
    m, ts = _cranesim.simulate(
        model,
        {str(k): float(v) for k, v in (set or {}).items()},
        preset,
        None if set_file is None else os.fspath(set_file),
        float(record_interval),
        None if rao_table is None else os.fspath(rao_table),
    )
    return Simulation(pa.table(m), pa.table(ts))


def run(
    scenario: PathLike,
    cycles: Optional[int] = None,
    shard: Optional[Tuple[int, int]] = None,
    jobs: Optional[int] = None,
    *,
    seed: Optional[int] = None,
    out: Optional[PathLike] = None,
    timeseries: Optional[PathLike] = None,
    set: Optional[Mapping[str, float]] = None,
    preset: Optional[str] = None,
    set_file: Optional[PathLike] = None,
    resume: Union[bool, str] = False,
    force: bool = False,
    max_failed: float = 0.5,
    checkpoint_interval: Optional[float] = None,
    progress: bool = False,
    rao_table: Optional[PathLike] = None,
) -> pa.Table:
    """A Monte-Carlo batch, as ``cranesim run SCENARIO [--cycles N] [--shard
    K/N] [--jobs J] ...``; returns the results table (one row per cycle and
    model). ``scenario`` is a built-in name or a scenario file. With ``out``
    the table is also written there as Parquet (and ``resume=True`` continues
    an interrupted run of the same arguments, ``resume="auto"`` when an
    earlier attempt left parts or the finished file: a task re-run after its
    worker died); without it a temporary file
    is used and removed. ``shard=(k, n)`` runs the k-th (1-based) of n
    disjoint slices. ``checkpoint_interval`` [s]: save finished cycles
    at least this often (``--checkpoint-interval``). ``progress`` draws the progress bar on stderr. More
    failed rows than ``max_failed`` (a fraction) give a ``RuntimeWarning``;
    the table is returned all the same. ``rao_table``: a CSV of the vessel's
    RAOs (``--rao-table``), replacing the scenario's ``rao_table``.

    A paired scenario (``models = [...]``) gives one row per cycle and model:

    >>> import cranesim
    >>> table = cranesim.run("harvester-compare", cycles=2)
    >>> table.num_rows, table.column("model").to_pylist()
    (4, ['c2', 'c22', 'c2', 'c22'])
    """
    if shard is not None:
        k, n = shard
        shard = (int(k), int(n))
    args = dict(
        cycles=cycles,
        seed=seed,
        jobs=jobs,
        shard=shard,
        set={str(k): float(v) for k, v in (set or {}).items()},
        preset=preset,
        set_file=None if set_file is None else os.fspath(set_file),
        timeseries=None if timeseries is None else os.fspath(timeseries),
        resume=_resume_mode(resume),
        force=force,
        max_failed=float(max_failed),
        progress=progress,
        rao_table=None if rao_table is None else os.fspath(rao_table),
    )
    if checkpoint_interval is not None:
        args["checkpoint_interval"] = float(checkpoint_interval)
    scenario = os.fspath(scenario)
    if out is not None:
        return _run_into(scenario, os.fspath(out), args)
    with tempfile.TemporaryDirectory(prefix="cranesim-run-") as tmp:
        return _run_into(scenario, os.path.join(tmp, "results.parquet"), args)


def _resume_mode(resume) -> str:
    """``resume`` as the extension takes it: ``True``/``False`` or
    ``"auto"``; anything else (``"maybe"``, ``1``, ``None``) is refused
    rather than taken by its truthiness."""
    if resume is True or resume is False:
        return "yes" if resume else "no"
    if resume == "auto":
        return "auto"
    raise TypeError(f"resume={resume!r}: True, False or \"auto\"")


def _run_into(scenario: str, out: str, args: dict) -> pa.Table:
    code, path = _cranesim.run(scenario, out, **args)
    if code != 0:
        warnings.warn(
            f"more rows of {path} failed than max_failed={args['max_failed']} allows "
            f"(`cranesim summarize {path}` lists the reasons)",
            RuntimeWarning,
            stacklevel=3,
        )
    # Read into memory, so the table outlives a temporary file.
    return pq.read_table(path, memory_map=False)


def merge(out: PathLike, shards: Iterable[PathLike], force: bool = False) -> int:
    """``cranesim merge OUT SHARD...``: checks that the shard files are the
    complete, disjoint slices of one run and writes the table the unsharded
    run writes; returns the number of rows. ``shards`` is an iterable of
    paths, or one path (a file or a directory of shards).

    >>> import cranesim, os, shutil, tempfile
    >>> d = tempfile.mkdtemp()
    >>> shards = [os.path.join(d, f"shard{k}.parquet") for k in (1, 2)]
    >>> for k, path in enumerate(shards, start=1):
    ...     _ = cranesim.run("boom-robustness", cycles=4, shard=(k, 2), out=path)
    >>> cranesim.merge(os.path.join(d, "all.parquet"), shards)
    4
    >>> shutil.rmtree(d)
    """
    if isinstance(shards, (str, bytes, os.PathLike)):
        # One path, not an iterable of its characters.
        shards = [shards]
    return _cranesim.merge(os.fspath(out), [os.fspath(s) for s in shards], force)
