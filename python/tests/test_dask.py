"""examples/dask/run_shards.py on a real Dask cluster on localhost (issue 14
item 4): a `dask scheduler` and two `dask worker` processes started here;
one worker is killed (SIGKILL) in the middle of a shard after it saved part
of it. The merged table must equal the single-machine `cranesim run`, row
for row.

Run by tests/python_package.rs with CRANESIM_BIN set; needs
`pip install ./python "dask[distributed]"` (scripts/test does it).
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("CRANESIM_BIN", "cranesim")
DRIVER = ROOT / "examples" / "dask" / "run_shards.py"
# 4 shards of 64 boom cycles, checkpoints every 0.1 s: a kill lands inside
# a shard after its first checkpoint whatever the machine's speed. With 32
# cycles and 0.3 s, a fast moment of the CI machine (64 cycles/s per core,
# 0.5 s a shard) left a window too short for the 20 Hz poll below, and the
# test timed out waiting for it.
SCENARIO, CYCLES, SHARDS, CHECKPOINT_S = "boom-robustness", 256, 4, 0.1


def _data(table):
    return pa.Table.from_arrays(table.columns, names=table.column_names)


def _wait_for(what, predicate, timeout=60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two single-thread workers without nannies (a killed
    worker stays dead), all on 127.0.0.1; stopped at the end."""
    sched_file = tmp_path / "scheduler.json"
    logs = tmp_path / "logs"
    logs.mkdir()
    procs = {}

    def start(name, args):
        log = open(logs / f"{name}.log", "w")
        procs[name] = subprocess.Popen(
            [sys.executable, "-m", *args], stdout=log, stderr=subprocess.STDOUT, start_new_session=True
        )

    start(
        "scheduler",
        [
            "distributed.cli.dask_scheduler",
            "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
            "--scheduler-file", str(sched_file),
        ],
    )
    _wait_for("the scheduler file", lambda: sched_file.exists() and sched_file.stat().st_size > 0)
    for name in ("w1", "w2"):
        start(
            name,
            [
                "distributed.cli.dask_worker",
                "--scheduler-file", str(sched_file), "--name", name,
                "--nthreads", "1", "--no-nanny", "--no-dashboard", "--host", "127.0.0.1",
            ],
        )
    from dask.distributed import Client

    client = Client(scheduler_file=str(sched_file), timeout=30)
    client.wait_for_workers(2, timeout=60)
    try:
        yield client, procs, logs
    finally:
        client.close()
        for p in procs.values():
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in procs.values():
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)


def test_shards_on_dask_with_a_killed_worker_equal_the_single_machine_run(tmp_path, cluster):
    client, procs, logs = cluster
    ref = tmp_path / "ref.parquet"
    subprocess.run(
        [BIN, "run", SCENARIO, "--cycles", str(CYCLES), "--jobs", "2", "--quiet", "--out", str(ref)], check=True
    )
    outdir = tmp_path / "dask"
    address = client.scheduler.address
    driver = subprocess.Popen(
        [
            sys.executable, str(DRIVER), SCENARIO, "--cycles", str(CYCLES), "--shards", str(SHARDS),
            "--outdir", str(outdir), "--scheduler", address, "--checkpoint-interval", str(CHECKPOINT_S), "--json",
        ],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )

    def w1_mid_shard():
        """The shard w1 is running, once it has saved a part of it."""
        info = client.scheduler_info()["workers"]
        addr = next((a for a, w in info.items() if w.get("name") == "w1"), None)
        for key in client.processing().get(addr, ()) if addr else ():
            k = int(str(key).split("-")[2])
            parts = outdir / f"results.shard-{k}-of-{SHARDS}.parquet.parts"
            if parts.is_dir() and any(parts.glob("*.parquet")):
                return k
        return None

    killed = _wait_for("w1 to save part of a shard", w1_mid_shard)
    os.kill(procs["w1"].pid, signal.SIGKILL)
    procs["w1"].wait(timeout=10)
    t_kill = time.monotonic()
    out, err = driver.communicate(timeout=300)
    print(f"killed w1 in shard {killed}; the driver finished {time.monotonic() - t_kill:.1f} s later")
    assert driver.returncode == 0, err + (logs / "w2.log").read_text()
    summary = json.loads(out)
    assert summary["rows"] == CYCLES
    # Every task that finished ran on the surviving worker or before the kill;
    # the killed shard was finished by w2 (w1 is dead).
    assert len(summary["task_wall_s"]) == SHARDS
    merged = pq.read_table(summary["results"])
    want = pq.read_table(ref)
    assert merged.num_rows == want.num_rows
    assert _data(merged).equals(_data(want)), "the merged Dask table differs from the single-machine run"
    assert not (outdir / f"results.shard-{killed}-of-{SHARDS}.parquet.parts").exists()
