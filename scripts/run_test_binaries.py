#!/usr/bin/env python3
"""Runs the workspace's test binaries two at a time (issue 36 item 2: CI time).

`cargo test` runs its test binaries one after the other. Most of ours keep
both cores busy (the diagnosis suites, 98 % of 2 cores), but a third of
them wait on Chromium, Python, Slurm or a child process for much of their
time (slurm_cluster used 6 s of CPU in 18 s, report_cli 30 of 46 core-s),
and a binary whose last test runs alone leaves a core idle. Two binaries at
a time fill those gaps; the slowest start first so that the short ones fill
the end.

Reads the JSON messages of `cargo test --no-run --message-format=json` on
standard input, runs every test executable from its package's directory (as
cargo does; no test reads cargo's run-time variables), prints each binary's
whole output when it ends, in one block, and a summary; exits 1 if any
binary failed. Arguments after the script's name go to every binary (e.g.
`--ignored`).
"""

import json
import os
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

# The binaries that take longest on 2 cores (CI log, 2026-12-25): started
# first, longest first. Anything not named here follows in cargo's order.
SLOWEST_FIRST = [
    "diagnose_model_form",
    "diagnose_independent_plant",
    "diagnose",
    "knuckle_diagnose",
    "hostile_batch",
    "optimize_cli",
    "batch",
    "notebook",
]

# Two binaries at a time on any machine: each already runs its tests on
# every core, so more would only crowd the timing-sensitive tests (signal
# and hang limits of the hostile-input suites).
WORKERS = 2


def jobs_from_cargo(lines):
    jobs = []
    for line in lines:
        line = line.strip()
        if not line.startswith("{"):
            continue
        m = json.loads(line)
        if m.get("reason") != "compiler-artifact" or not m.get("executable"):
            continue
        if not m.get("profile", {}).get("test"):
            continue
        target = m["target"]
        jobs.append(
            {
                "name": target["name"],
                "kind": target["kind"][0],
                "src": target["src_path"],
                "exe": m["executable"],
                "cwd": os.path.dirname(m["manifest_path"]),
            }
        )
    rank = {n: i for i, n in enumerate(SLOWEST_FIRST)}
    # Integration tests are ranked by name; unit tests (kind lib/bin) share
    # their crate's name with an integration test of another package
    # (`diagnose`), so only kind "test" takes the rank.
    jobs.sort(key=lambda j: rank.get(j["name"], len(rank)) if j["kind"] == "test" else len(rank))
    return jobs


def main():
    args = sys.argv[1:]
    jobs = jobs_from_cargo(sys.stdin)
    if not jobs:
        print("scripts/test: no test binaries in cargo's messages", file=sys.stderr)
        return 1
    lock = threading.Lock()
    failed = []
    done = [0]
    start = time.monotonic()

    def run(job):
        t0 = time.monotonic()
        p = subprocess.run(
            [job["exe"], *args],
            cwd=job["cwd"],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
        )
        took = time.monotonic() - t0
        rel = os.path.relpath(job["src"], job["cwd"])
        with lock:
            done[0] += 1
            verdict = "ok" if p.returncode == 0 else f"FAILED (exit {p.returncode})"
            print(f"     Running {rel} ({os.path.relpath(job['exe'])})", flush=True)
            sys.stdout.buffer.write(p.stdout)
            print(
                f"scripts/test: [{done[0]}/{len(jobs)}] {job['name']} ({job['kind']}) {verdict} in {took:.1f} s"
                f" ({time.monotonic() - start:.0f} s since the first)\n",
                flush=True,
            )
            if p.returncode != 0:
                failed.append(f"{rel} ({job['name']})")

    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        list(pool.map(run, jobs))
    total = time.monotonic() - start
    if failed:
        print(f"scripts/test: {len(failed)} of {len(jobs)} test binaries failed in {total:.0f} s:", flush=True)
        for f in failed:
            print(f"  {f}", flush=True)
        return 1
    print(f"scripts/test: all {len(jobs)} test binaries passed in {total:.0f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
