#!/usr/bin/env python3
"""A cranesim batch on a Dask cluster: one task per shard, then the merge.

    python examples/dask/run_shards.py SCENARIO --shards N --outdir DIR \\
        [--scheduler tcp://HOST:8786] [--cycles C] [--seed S] \\
        [--jobs-per-task J] [--set path=value]... [--retries R] \\
        [--checkpoint-interval SECONDS] [--json]

Without ``--scheduler`` it starts a ``LocalCluster`` (one worker process per
core, one thread each). Each task runs ``cranesim.run(SCENARIO,
shard=(k, N), out=DIR/results.shard-k-of-N.parquet, resume="auto")`` in the
worker's process (the Python package; the GIL is released while it
simulates). When a worker dies the scheduler gives its task to another
worker, which resumes the parts the dead one saved (``resume="auto"``; a
task whose code raised is retried ``--retries`` times). The driver then
merges the shard files into ``DIR/results.parquet`` with ``cranesim.merge``,
which checks they are the complete, disjoint slices of one run: the table
equals the one ``cranesim run SCENARIO`` writes on one machine.

The workers need the ``cranesim`` Python package (``pip install ./python``)
and ``DIR`` on a file system they share with the driver.
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import sys
import time
from pathlib import Path


def shard_path(outdir: str, k: int, n: int) -> str:
    """The file of shard k of n, named as ``--shard auto`` names it."""
    return os.path.join(outdir, f"results.shard-{k}-of-{n}.parquet")


def run_shard(scenario: str, k: int, n: int, outdir: str, options: dict) -> dict:
    """One Dask task: shard k of n into its own file (resuming what an
    earlier attempt of the same shard saved). Returns where and how long."""
    import cranesim

    out = shard_path(outdir, k, n)
    start = time.perf_counter()
    table = cranesim.run(scenario, shard=(k, n), out=out, resume="auto", **options)
    return {
        "shard": k,
        "file": out,
        "rows": table.num_rows,
        "wall_s": time.perf_counter() - start,
        "host": socket.gethostname(),
        "pid": os.getpid(),
    }


def parse_set(items: list[str]) -> dict[str, float]:
    out = {}
    for item in items:
        path, sep, value = item.partition("=")
        if not sep:
            sys.exit(f"error: --set `{item}`: expected path=value")
        try:
            out[path.strip()] = float(value)
        except ValueError:
            sys.exit(f"error: --set {path.strip()}: `{value}` is not a number")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario", help="built-in scenario name or scenario file")
    ap.add_argument("--shards", type=int, required=True, help="number of shard tasks N")
    ap.add_argument("--outdir", required=True, help="directory for the shard files and results.parquet")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--cycles", type=int, help="cycles of the batch (default: the scenario's)")
    ap.add_argument("--seed", type=int, help="seed (default: the scenario's)")
    ap.add_argument("--jobs-per-task", type=int, default=1, help="threads of each task (default 1)")
    ap.add_argument("--set", action="append", default=[], metavar="PATH=VALUE", help="fix a parameter")
    ap.add_argument(
        "--checkpoint-interval", type=float, metavar="SECONDS", help="save a task's finished cycles at least this often"
    )
    ap.add_argument("--retries", type=int, default=2, help="re-runs of a task whose code raised (default 2)")
    ap.add_argument("--json", action="store_true", help="print the summary as JSON")
    args = ap.parse_args(argv)
    if args.shards < 1:
        sys.exit("error: --shards must be at least 1")

    from dask.distributed import Client, LocalCluster, as_completed

    import cranesim

    os.makedirs(args.outdir, exist_ok=True)
    outdir = str(Path(args.outdir).resolve())
    options = {"jobs": args.jobs_per_task, "set": parse_set(args.set)}
    if args.cycles is not None:
        options["cycles"] = args.cycles
    if args.seed is not None:
        options["seed"] = args.seed
    if args.checkpoint_interval is not None:
        options["checkpoint_interval"] = args.checkpoint_interval

    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1)
        client = Client(cluster)
    start = time.perf_counter()
    try:
        n = args.shards
        futures = [
            client.submit(
                run_shard,
                args.scenario,
                k,
                n,
                outdir,
                options,
                key=f"cranesim-shard-{k}-of-{n}",
                pure=False,
                retries=args.retries,
            )
            for k in range(1, n + 1)
        ]
        tasks = []
        for done in as_completed(futures):
            info = done.result()
            tasks.append(info)
            if not args.json:
                print(
                    f"shard {info['shard']}/{n}: {info['rows']} rows in {info['wall_s']:.2f} s "
                    f"on {info['host']} pid {info['pid']} ({len(tasks)}/{n} done)",
                    file=sys.stderr,
                )
        shards_wall = time.perf_counter() - start
        merged = os.path.join(outdir, "results.parquet")
        t0 = time.perf_counter()
        rows = cranesim.merge(merged, [shard_path(outdir, k, n) for k in range(1, n + 1)], force=True)
        merge_wall = time.perf_counter() - t0
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    tasks.sort(key=lambda t: t["shard"])
    summary = {
        "results": merged,
        "rows": rows,
        "shards": n,
        "wall_s": shards_wall + merge_wall,
        "shards_wall_s": shards_wall,
        "merge_wall_s": merge_wall,
        "task_wall_s": [t["wall_s"] for t in tasks],
        "workers": sorted({f"{t['host']}:{t['pid']}" for t in tasks}),
    }
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"merged {n} shards, {rows} rows, into {merged} in {summary['wall_s']:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
