"""The Dask driver on a LocalCluster of 2 worker processes (loopback only): a sharded sweep and
a sharded Monte Carlo give the rows of the local unsharded run, byte for byte, even when a
worker process is killed (SIGKILL) while it runs a shard."""

from __future__ import annotations

import collections
import os
import pathlib
import signal
import subprocess
import threading
import time

import psutil
import pytest
from distributed import Client

from ema_studies import driver

REPO = pathlib.Path(__file__).resolve().parents[2]
EXE = os.environ.get("EMA_SIZE", str(REPO / "target" / "release" / "ema-size"))

# 20 x 10 x 6 = 1200 conditions: 4 shards of 300 runs, about 0.5 s each on one thread
SWEEP = ["--temperature=-55degC:70degC:20", "--voltage", "250:280:10", "--load-fraction=-1:1:6"]
MONTE_CARLO = ["--samples", "1200", "--seed", "11"]


@pytest.fixture(scope="module")
def exe() -> str:
    if not pathlib.Path(EXE).is_file():
        pytest.fail(f"no ema-size binary at {EXE}: cargo build --release -p ema-size", pytrace=False)
    return EXE


@pytest.fixture(scope="module")
def fmu(exe, tmp_path_factory) -> pathlib.Path:
    path = tmp_path_factory.mktemp("target") / "EMA.fmu"
    subprocess.run([exe, "export", "-o", str(path)], check=True, capture_output=True)
    return path


@pytest.fixture
def client():
    # a cluster of its own for each test: whether Dask's nanny brings the killed worker back
    # is Dask's business, not the driver's (it did not, within 180 s, in one run of three on
    # the 2-core machine), and the next test must not depend on it
    cluster = driver.local_cluster(2)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def files(folder: pathlib.Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


def running(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


class Killer(threading.Thread):
    """Kills (SIGKILL) the first worker process seen running an ema-size shard for at least
    0.1 s, once."""

    def __init__(self, client):
        super().__init__(daemon=True)
        self.pids = list(client.run(os.getpid).values())
        self.killed: int | None = None
        self.orphans: list[int] = []  # the shard processes running in the killed worker
        self.survivors: list[int] = []  # those still running 0.2 s after the kill
        self.done = threading.Event()

    def run(self):
        deadline = time.monotonic() + 60
        while self.killed is None and not self.done.is_set() and time.monotonic() < deadline:
            for pid in self.pids:
                try:
                    busy = [c for c in psutil.Process(pid).children()
                            if c.name() == "ema-size" and time.time() - c.create_time() > 0.1]
                except psutil.NoSuchProcess:
                    continue
                if busy:
                    self.orphans = [c.pid for c in busy]
                    os.kill(pid, signal.SIGKILL)
                    self.killed = pid
                    # a shard runs for 0.5 s or more: one still running 0.2 s after its
                    # worker died would be an orphan
                    time.sleep(0.2)
                    self.survivors = [p for p in self.orphans if running(p)]
                    return
            time.sleep(0.01)


def run_with_a_kill(client, study, target, args, tmp_path):
    log = tmp_path / "attempts.log"
    killer = Killer(client)
    killer.start()
    try:
        run = driver.run_study(study, target, args, shards=4, out=tmp_path / "dask", client=client,
                               exe=EXE, log=str(log), quiet=True)
    finally:
        killer.done.set()
        killer.join()
    assert killer.killed is not None, "no worker was caught running a shard"
    starts = collections.Counter(line.split()[1] for line in log.read_text().splitlines())
    assert set(starts) == {f"{k}/4" for k in range(1, 5)}
    assert max(starts.values()) >= 2, f"the killed shard was not run again: {starts}"
    # the killed worker's simulation died with it (no orphan left running)
    assert killer.orphans and not killer.survivors
    return run


@pytest.mark.parametrize("study, args, csv", [("sweep", SWEEP, "sweep.csv"),
                                              ("montecarlo", MONTE_CARLO, "montecarlo.csv")])
def test_a_sharded_study_survives_a_killed_worker(client, exe, fmu, tmp_path, study, args, csv):
    local = tmp_path / "local"
    subprocess.run([exe, study, str(fmu), *args, "--out", str(local)], check=True,
                   capture_output=True)
    run = run_with_a_kill(client, study, fmu, args, tmp_path)
    assert "merged 4 shards (1200 runs)" in run.merge_stdout
    ours, theirs = files(local), files(run.out)
    assert sorted(ours) == sorted(theirs)
    assert all(ours[n] == theirs[n] for n in ours), "merged files differ from the local run"
    assert len(ours[csv].splitlines()) == 1 + 1200


def test_a_failing_shard_is_reported_with_ema_size_s_message(client, fmu, tmp_path):
    with pytest.raises(driver.ShardFailed, match="--voltage"):
        driver.run_study("sweep", fmu, ["--voltage", "250:280:x"], shards=2,
                         out=tmp_path / "bad", client=client, exe=EXE, retries=0, quiet=True)
