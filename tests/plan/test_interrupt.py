"""Ctrl-C during a CasADi solve raises instead of coming back as a failed solve."""

import os
import signal
import threading
import time

import casadi as ca
import numpy as np
import pytest

from toolphys.plan.ik import IPOPT_QUIET
from toolphys.plan.interrupt import solve_interruptibly


@pytest.fixture(autouse=True)
def python_sigint_handler():
    """Python's own SIGINT handler for the test: a process started in the background (CI) may
    inherit SIGINT ignored, in which case Python installs none."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def _rosenbrock_solver(n: int, max_iter: int):
    """IPOPT on the n-dimensional chained Rosenbrock function (seconds at n = 3000, 3000 iterations)."""
    x = ca.SX.sym("x", n)
    f = ca.sum1(100 * (x[1:] - x[:-1] ** 2) ** 2 + (1 - x[:-1]) ** 2)
    return ca.nlpsol("rosenbrock", "ipopt", {"x": x, "f": f}, {**IPOPT_QUIET, "ipopt.max_iter": max_iter, "ipopt.tol": 1e-14})


def _sigint_after(seconds: float) -> threading.Thread:
    def send():
        time.sleep(seconds)
        os.kill(os.getpid(), signal.SIGINT)

    thread = threading.Thread(target=send, daemon=True)
    thread.start()
    return thread


def test_a_ctrl_c_during_a_solve_raises_keyboard_interrupt_and_stops_the_solve():
    n, max_iter = 3000, 3000
    solver = _rosenbrock_solver(n, max_iter)
    x0 = np.full(n, -1.2)
    # CasADi by itself consumes the interrupt: the solve just comes back failed
    sender = _sigint_after(0.3)
    solver(x0=x0)
    sender.join()
    assert solver.stats()["return_status"] == "NonIpopt_Exception_Thrown"
    sender = _sigint_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        solve_interruptibly(solver, x0=x0)
    sender.join()
    assert solver.stats()["iter_count"] < max_iter  # stopped at the signal, not after the solve
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_an_uninterrupted_solve_returns_its_solution_and_restores_the_handler():
    solver = _rosenbrock_solver(10, 500)
    solution = solve_interruptibly(solver, x0=np.full(10, -1.2))
    assert solver.stats()["return_status"] == "Solve_Succeeded"
    assert np.allclose(np.array(solution["x"]).ravel(), 1.0, atol=1e-6)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_handler_of_the_callers_gets_the_signal_once_the_solve_has_stopped():
    n, max_iter = 3000, 3000
    solver = _rosenbrock_solver(n, max_iter)
    received = []

    def handler(signum, frame):
        received.append((signum, solver.stats().get("return_status")))

    previous = signal.signal(signal.SIGINT, handler)
    try:
        sender = _sigint_after(0.3)
        solve_interruptibly(solver, x0=np.full(n, -1.2))  # this handler does not raise
        sender.join()
        assert received == [(signal.SIGINT, "NonIpopt_Exception_Thrown")]
        assert solver.stats()["iter_count"] < max_iter
        assert signal.getsignal(signal.SIGINT) is handler
    finally:
        signal.signal(signal.SIGINT, previous)
