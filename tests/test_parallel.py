import operator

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
