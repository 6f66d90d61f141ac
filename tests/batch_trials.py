"""Cheap deterministic trial functions for the batch-runner tests (importable by pool workers)."""

import math
import os
import signal
import time
from pathlib import Path

from toolphys.batch import trial_key


def square_trial(spec):
    """x², sin x and the spec's tag: deterministic in the spec."""
    x = spec["x"]
    return {"x": x, "square": x * x, "sin": math.sin(x), "tag": spec.get("tag", "")}


def failing_trial(spec):
    """Raise for x == 3, otherwise `square_trial`."""
    if spec["x"] == 3:
        raise ValueError(f"x = {spec['x']} is not allowed")
    return square_trial(spec)


def wrapped_interrupt_trial(spec):
    """Raise what a Ctrl-C inside a numba-compiled function raises: a ``SystemError`` caused by
    the ``KeyboardInterrupt``."""
    try:
        raise KeyboardInterrupt
    except KeyboardInterrupt as exc:
        raise SystemError("CPUDispatcher(<function f>) returned a result with an exception set") from exc


def counted_trial(spec):
    """Leave one file per call in ``spec['calls']``, sleep ``spec['sleep']`` s, return x²."""
    calls = Path(spec["calls"])
    calls.mkdir(parents=True, exist_ok=True)
    (calls / f"{trial_key(spec)}.{os.getpid()}.{time.monotonic_ns()}").touch()
    time.sleep(spec.get("sleep", 0.0))
    if spec.get("fail_at") == spec["x"] and not (calls / "healed").exists():
        raise RuntimeError("fails until healed")
    return square_trial(spec)


def suicidal_trial(spec):
    """Kill its own worker process the first time it runs x == spec['die_at']."""
    marker = Path(spec["calls"]) / "died"
    if spec["x"] == spec["die_at"] and not marker.exists():
        marker.parent.mkdir(parents=True, exist_ok=True)
        marker.touch()
        os.kill(os.getpid(), signal.SIGKILL)
    return counted_trial(spec)


def calls_of(calls_dir, spec):
    """How many times ``spec`` was run, from the files `counted_trial` left."""
    return len(list(Path(calls_dir).glob(f"{trial_key(spec)}.*")))


def doomed_trial(spec):
    """Kill its own worker process every time."""
    os.kill(os.getpid(), signal.SIGKILL)
