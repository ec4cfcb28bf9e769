#!/usr/bin/env python3
"""Execute examples/analysis.ipynb headless (nbclient, kernel python3).

    python examples/run_notebook.py RESULTS.parquet [TS.parquet] [--outdir DIR]
        [--executed OUT.ipynb] [--timeout SECONDS]

The paths reach the notebook through the environment variables
CRANESIM_RESULTS, CRANESIM_TIMESERIES and CRANESIM_OUTDIR. Exits 0 when every
cell ran, 1 on a cell error (the failing cell and traceback are printed) or a
missing input file, 2 on bad usage. Whatever a cell wrote to stderr (a
Python warning, say) is repeated on this script's stderr, named by the
cell's id, so a warning cannot hide in the executed notebook. The kernel
talks to this process over local IPC sockets (TCP on Windows). The notebook
file itself is not modified; pass --executed to keep a copy with outputs for
inspection.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError
from traitlets.config import Config

HERE = Path(__file__).resolve().parent
NOTEBOOK = HERE / "analysis.ipynb"


def execute(notebook: Path, env: dict[str, str], timeout: int) -> nbformat.NotebookNode:
    """Run every cell of ``notebook`` in a fresh python3 kernel; raise on error."""
    nb = nbformat.read(notebook, as_version=4)
    os.environ.update(env)  # the kernel inherits this process's environment
    config = Config()
    with tempfile.TemporaryDirectory(prefix="cranesim-kernel-") as sockets:
        if os.name != "nt":
            # Local IPC sockets rather than TCP on localhost: no port is opened,
            # and ipykernel does not warn about unencrypted TCP. The socket
            # path is absolute: the kernel runs in the notebook's folder.
            config.KernelManager.transport = "ipc"
            config.KernelManager.ip = str(Path(sockets) / "kernel")
        client = NotebookClient(nb, timeout=timeout, kernel_name="python3", config=config,
                                resources={"metadata": {"path": str(notebook.parent)}})
        client.execute()
    return nb


def cell_stderr(nb: nbformat.NotebookNode) -> list[tuple[str, str]]:
    """(cell id, text) of everything the executed cells wrote to stderr."""
    out = []
    for i, cell in enumerate(nb.cells):
        for o in cell.get("outputs", []):
            if o.get("output_type") == "stream" and o.get("name") == "stderr":
                out.append((cell.get("id", f"#{i}"), o.get("text", "")))
    return out


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; returns the exit status."""
    ap = argparse.ArgumentParser(description="Execute analysis.ipynb headless.")
    ap.add_argument("results", help="results.parquet from `cranesim run ... --out`")
    ap.add_argument("timeseries", nargs="?", help="ts.parquet from `cranesim run ... --timeseries`")
    ap.add_argument("--outdir", help="where the notebook writes its PNGs (default: next to RESULTS)")
    ap.add_argument("--notebook", type=Path, default=NOTEBOOK, help="notebook to run")
    ap.add_argument("--executed", type=Path, help="also save the executed notebook (with outputs) here")
    ap.add_argument("--timeout", type=int, default=600, help="per-cell timeout in seconds (default 600)")
    args = ap.parse_args(argv)

    results = Path(args.results).resolve()
    if not results.is_file():
        print(f"error: results file not found: {args.results}", file=sys.stderr)
        return 1
    env = {"CRANESIM_RESULTS": str(results), "MPLBACKEND": "Agg",
           "CRANESIM_EXAMPLES_DIR": str(HERE)}
    if args.timeseries:
        ts = Path(args.timeseries).resolve()
        if not ts.is_file():
            print(f"error: timeseries file not found: {args.timeseries}", file=sys.stderr)
            return 1
        env["CRANESIM_TIMESERIES"] = str(ts)
    else:  # make sure a stray ts.parquet next to the notebook is not picked up
        env["CRANESIM_TIMESERIES"] = str(results.parent / "__no_timeseries__.parquet")
    env["CRANESIM_OUTDIR"] = str(Path(args.outdir).resolve() if args.outdir else results.parent)

    start = time.monotonic()
    try:
        nb = execute(args.notebook, env, args.timeout)
    except CellExecutionError as exc:
        plain = re.sub(r"\x1b\[[0-9;]*m", "", str(exc))  # drop the traceback's colour codes
        print(f"error: a cell of {args.notebook} failed:\n{plain}", file=sys.stderr)
        return 1
    except (CellTimeoutError, DeadKernelError) as exc:
        print(f"error: {args.notebook}: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    elapsed = time.monotonic() - start
    for cell_id, text in cell_stderr(nb):
        print(f"cell {cell_id} wrote to stderr:\n{text.rstrip()}", file=sys.stderr)
    if args.executed:
        nbformat.write(nb, args.executed)
        print(f"executed notebook written to {args.executed}")
    n = sum(1 for c in nb.cells if c.cell_type == "code")
    print(f"notebook {args.notebook.name}: {n} code cells ran without error in {elapsed:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
