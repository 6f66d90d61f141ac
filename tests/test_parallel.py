import operator
import sys

import pytest

from tests.extras import require_extra
from toolphys import ConfigError
from toolphys.parallel import as_completed, make_executor


def _square(x):
    return x * x


def _fail(x):
    raise ValueError(f"bad {x}")


@pytest.mark.parametrize("kind", ["serial", "local"])
def test_backends_give_the_same_results(kind):
    with make_executor(kind, workers=2) as ex:
        assert list(ex.map(_square, range(6))) == [0, 1, 4, 9, 16, 25]
        futures = [ex.submit(operator.add, i, 10) for i in range(4)]
        assert sorted(f.result() for f in as_completed(futures)) == [10, 11, 12, 13]


def test_leaving_a_local_pool_on_an_exception_stops_its_running_calls():
    import multiprocessing
    import os
    import time

    with pytest.raises(KeyboardInterrupt), make_executor("local", workers=1) as ex:
        worker = ex.submit(os.getpid).result()
        running = ex.submit(time.sleep, 600)
        queued = ex.submit(time.sleep, 600)
        raise KeyboardInterrupt  # Ctrl-C while the pool is busy
    for call in (running, queued):  # neither returned: cancelled, unfinished or broken off
        assert not (call.done() and not call.cancelled() and call.exception() is None)
    deadline = time.monotonic() + 30
    while worker in {p.pid for p in multiprocessing.active_children()}:  # joins the terminated worker
        assert time.monotonic() < deadline, "the worker still runs its 600 s call"
        time.sleep(0.05)


def test_a_failing_call_is_carried_by_its_future():
    with make_executor("serial") as ex:
        future = ex.submit(_fail, 3)
        with pytest.raises(ValueError, match="bad 3"):
            future.result()


def test_dask_local_cluster_matches_serial():
    require_extra("distributed", "cluster")
    with make_executor("dask", workers=1) as ex:
        futures = [ex.submit(_square, i) for i in range(5)]
        assert sorted(f.result() for f in as_completed(futures)) == [0, 1, 4, 9, 16]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"kind": "mpi"}, "unknown executor 'mpi'; valid: local, dask, serial"),
        ({"kind": "local", "workers": 0}, "workers must be at least 1"),
        ({"kind": "local", "address": "tcp://x:1"}, "only valid with the dask executor"),
    ],
)
def test_bad_executor_settings(kwargs, message):
    with pytest.raises(ConfigError, match=message):
        make_executor(**kwargs)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="prctl(PR_SET_PDEATHSIG) is Linux's")
def test_a_local_pools_workers_end_when_the_job_is_killed():
    """A job killed with SIGKILL runs no clean-up; its pool's worker, busy with a 600 s call,
    still ends instead of running on."""
    import signal
    import subprocess
    import time
    from pathlib import Path

    job = subprocess.Popen([sys.executable, "-c", (
        "import os, time\n"
        "from toolphys.parallel import make_executor\n"
        "with make_executor('local', workers=1) as ex:\n"
        "    print(ex.submit(os.getpid).result(), flush=True)\n"
        "    ex.submit(time.sleep, 600)\n"
        "    time.sleep(600)\n")], stdout=subprocess.PIPE, text=True)
    worker = int(job.stdout.readline())
    job.send_signal(signal.SIGKILL)
    job.wait(timeout=30)

    def running(pid):
        stat = Path(f"/proc/{pid}/stat")
        return stat.exists() and stat.read_text().rsplit(")", 1)[1].split()[0] != "Z"

    deadline = time.monotonic() + 30
    while running(worker):
        assert time.monotonic() < deadline, "the worker outlived its killed job"
        time.sleep(0.05)
