"""The Python package against the command line (issue 14 item 5): the same
numbers (bit for bit), the same error messages, the GIL released.

Run by tests/python_package.rs with CRANESIM_BIN set to the binary cargo
built; needs `pip install ./python` (scripts/test does it).
"""

import ast
import doctest
import io
import json
import os
import subprocess
import threading
import time
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import cranesim

BIN = os.environ.get("CRANESIM_BIN", "cranesim")
SOURCE = Path(__file__).resolve().parents[1] / "cranesim" / "__init__.py"
DOCTEST_FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def cli(*args, ok=True):
    p = subprocess.run([BIN, *args], capture_output=True, text=True)
    if ok:
        assert p.returncode == 0, p.stderr
    return p


def test_models_and_params_match_the_cli():
    listed = cli("list").stdout
    for name, description in cranesim.models():
        assert name in listed and description in listed
    for model in ("boom", "ahc"):
        want = json.loads(cli("params", model, "--json").stdout)
        assert cranesim.params(model) == want["parameters"]
        assert cranesim.presets(model) == want["presets"]
        assert cranesim.metrics(model) == json.loads(cli("metrics", model, "--json").stdout)["metrics"]


def test_simulate_gives_the_cli_numbers(tmp_path):
    set_ = {"geometry.mass": 3500.0, "cbv.psi": 4.0}
    ts_file = tmp_path / "ts.parquet"
    args = [f"--set={k}={v}" for k, v in set_.items()]
    want = json.loads(cli("simulate", "boom", *args, "--json", "--out", str(ts_file)).stdout)
    sim = cranesim.simulate("boom", set=set_)
    row = sim.metrics.to_pylist()[0]
    units = want["units"]
    assert _reasons(row.pop("undefined_metrics")) == want["undefined_metrics"]
    assert want["model"] == "boom"
    assert row == want["metrics"]  # floats equal bit for bit (JSON round-trips f64)
    for name, unit in units.items():
        assert sim.metrics.schema.field(name).metadata[b"unit"] == unit.encode()
    assert sim.timeseries.equals(pq.read_table(ts_file))


def test_simulate_with_a_preset_and_an_absent_metric():
    # The preset first, then `set`; a metric that does not apply (no swing
    # set, so no sway decay time) is null on both sides, not NaN.
    want = json.loads(
        cli("simulate", "ahc", "--preset", "uncompensated", "--set", "cycle.duration=15", "--json").stdout
    )
    got = cranesim.simulate("ahc", preset="uncompensated", set={"cycle.duration": 15}).metrics.to_pylist()[0]
    reasons = _reasons(got.pop("undefined_metrics"))
    assert reasons == want["undefined_metrics"]
    assert got == want["metrics"]
    assert got["sway_decay_time"] is None and "sway_decay_time" in reasons


def _reasons(text):
    """The `undefined_metrics` text `name: reason; ...` as a dict."""
    return dict(item.split(": ", 1) for item in text.split("; ")) if text else {}


def _data(table):
    """The table's columns and values, without the file's metadata (which
    records the command that wrote it)."""
    return pa.Table.from_arrays(table.columns, names=table.column_names)


def test_run_and_shards_give_the_cli_table(tmp_path):
    whole = tmp_path / "cli.parquet"
    cli("run", "boom-robustness", "--cycles", "6", "--jobs", "2", "--quiet", "--out", str(whole))
    want = pq.read_table(whole)
    got = cranesim.run("boom-robustness", cycles=6, jobs=2)
    assert _data(got).equals(_data(want))
    # Sharded in Python, merged in Python: the unsharded CLI table.
    shards = [
        tmp_path / f"s{k}.parquet" for k in (1, 2, 3)
    ]
    for k, path in enumerate(shards, start=1):
        part = cranesim.run("boom-robustness", cycles=6, shard=(k, 3), jobs=1, out=path)
        assert part.num_rows == 2
    merged = tmp_path / "merged.parquet"
    assert cranesim.merge(merged, shards) == 6
    assert _data(pq.read_table(merged)).equals(_data(want))
    # resume="auto" on a finished file leaves it as it is.
    again = cranesim.run("boom-robustness", cycles=6, shard=(1, 3), jobs=1, out=shards[0], resume="auto")
    assert again.equals(pq.read_table(shards[0]))


def _cli_error(*args):
    p = cli(*args, ok=False)
    assert p.returncode != 0
    return p.stderr.strip().removeprefix("error: ")


def test_errors_are_the_cli_messages(tmp_path):
    cases = [
        (lambda: cranesim.simulate("crane9"), ("simulate", "crane9")),
        (lambda: cranesim.simulate("boom", set={"cbv.psi": -1}), ("simulate", "boom", "--set", "cbv.psi=-1")),
        (lambda: cranesim.simulate("boom", preset="nope"), ("simulate", "boom", "--preset", "nope")),
        (lambda: cranesim.params("crane9"), ("params", "crane9")),
        (
            lambda: cranesim.run("boom-robustness", cycles=4, shard=(5, 4)),
            ("run", "boom-robustness", "--cycles", "4", "--shard", "5/4"),
        ),
        (lambda: cranesim.run("no-such-scenario"), ("run", "no-such-scenario")),
        (
            lambda: cranesim.merge(tmp_path / "m.parquet", [tmp_path / "absent.parquet"]),
            ("merge", str(tmp_path / "m.parquet"), str(tmp_path / "absent.parquet")),
        ),
    ]
    for call, args in cases:
        with pytest.raises(cranesim.CranesimError) as e:
            call()
        assert isinstance(e.value, ValueError)
        assert str(e.value) == _cli_error(*args), args


def test_hostile_arguments_are_refused_or_taken_as_meant(tmp_path):
    """Issue 38: ``resume`` not a bool nor "auto" is refused (``"maybe"``
    was taken as True); ``merge(out, "one.parquet")`` takes the string as
    one path (it iterated its characters); ``out=`` the scenario file is
    refused with the command line's message, the file left intact."""
    for bad in ("maybe", "yes", 1, None):
        with pytest.raises(TypeError, match="resume="):
            cranesim.run("boom-robustness", cycles=2, out=tmp_path / "r.parquet", resume=bad)
    assert not (tmp_path / "r.parquet").exists()
    whole = tmp_path / "whole.parquet"
    cranesim.run("boom-robustness", cycles=2, out=whole)
    assert cranesim.merge(tmp_path / "m.parquet", str(whole)) == 2
    assert cranesim.merge(tmp_path / "m2.parquet", whole) == 2
    scenario = tmp_path / "s.toml"
    scenario.write_text(cli("show", "boom-robustness").stdout)
    before = scenario.read_bytes()
    with pytest.raises(cranesim.CranesimError) as e:
        cranesim.run(scenario, cycles=2, out=scenario, force=True)
    assert str(e.value) == _cli_error("run", str(scenario), "--cycles", "2", "--out", str(scenario), "--force")
    assert "the output is also the scenario file" in str(e.value)
    assert scenario.read_bytes() == before


def test_the_gil_is_released_while_simulating():
    """A Python thread counts while another simulates: with the GIL held
    through the cycle the counter would stand still."""
    counts = []
    done = threading.Event()

    def count():
        n = 0
        while not done.is_set():
            n += 1
            if n % 1000 == 0:
                counts.append((time.perf_counter(), n))

    t = threading.Thread(target=count, daemon=True)
    t.start()
    try:
        time.sleep(0.05)
        start = time.perf_counter()
        # The longest hold the parameter allows (1000 s, ~1 s of wall time on
        # a fast day): a 60 s hold once ran in 0.099 s, under the threshold.
        cranesim.simulate("boom", set={"cycle.hold_time": 1000})
        end = time.perf_counter()
    finally:
        done.set()
        t.join()
    during = [n for (when, n) in counts if start < when < end]
    assert end - start > 0.1, "the cycle is too short to tell"
    assert len(during) > 10, f"the counter advanced {len(during)} times during a {end - start:.2f} s cycle"


def test_an_rao_table_gives_the_cli_numbers(tmp_path):
    rows = ["omega,heading,heave_amp,heave_phase,roll_amp,roll_phase,pitch_amp,pitch_phase"]
    rows += [f"{0.1 * i:.1f},{h},1,0,0.5,30,0.2,90" for i in range(1, 61) for h in range(0, 360, 90)]
    table = tmp_path / "rao.csv"
    table.write_text("\n".join(rows) + "\n")
    sets = ["sea.hs=1", "cycle.extend_time=2", "cycle.retract_time=2", "cycle.hold_time=0",
            "cycle.start_time=1", "cycle.rest_time=1"]
    want = json.loads(cli("simulate", "knuckle", "--rao-table", str(table), "--json",
                          *[a for s in sets for a in ("--set", s)]).stdout)
    got = cranesim.simulate("knuckle", {k: float(v) for k, v in (s.split("=") for s in sets)},
                            rao_table=table)
    row = got.metrics.to_pylist()[0]
    assert row["payload_heave_rms"] == want["payload_heave_rms"] > 0
    with pytest.raises(cranesim.CranesimError, match="no vessel"):
        cranesim.simulate("boom", {}, rao_table=table)


def _doctest_source(path, globs):
    """Run the doctests of every docstring in the file ``path`` (module,
    functions, classes) with the globals ``globs``; (failed, attempted, report)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    nodes = [tree] + [n for n in ast.walk(tree)
                      if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))]
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=DOCTEST_FLAGS)
    report = io.StringIO()
    for node in nodes:
        text = ast.get_docstring(node, clean=False)
        if not text or ">>>" not in text:
            continue
        name = "cranesim" + ("" if node is tree else f".{node.name}")
        lineno = 0 if node is tree else node.body[0].lineno - 1
        runner.run(parser.get_doctest(text, dict(globs), name, str(path), lineno), out=report.write)
    failed, attempted = runner.summarize(verbose=False)
    return failed, attempted, report.getvalue()


def test_the_docstring_examples_run(capsys):
    """The examples in the package's docstrings are doctests and pass
    (ELLIPSIS and NORMALIZE_WHITESPACE on). ``doctest.testmod`` on the
    installed package when it is this checkout's python/cranesim (``pip
    install ./python`` copies it); otherwise this checkout's docstrings run
    against the installed engine, so an edited example is checked before the
    package is reinstalled."""
    installed = Path(cranesim.__file__)
    if installed.read_text() == SOURCE.read_text():
        failed, attempted = doctest.testmod(cranesim, optionflags=DOCTEST_FLAGS)
        report = capsys.readouterr().out
    else:
        failed, attempted, report = _doctest_source(SOURCE, vars(cranesim))
    # The module, params, presets, metrics, simulate, run and merge have examples.
    assert attempted >= 25, f"only {attempted} doctest examples found in {SOURCE}"
    assert failed == 0, report
