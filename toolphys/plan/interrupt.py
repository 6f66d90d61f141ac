"""Ctrl-C during a CasADi solve.

CasADi polls Python's signal handlers while IPOPT iterates; on a ``KeyboardInterrupt`` it stops
the solve, returns it as failed (``return_status == "NonIpopt_Exception_Thrown"``) and clears the
exception. A search or a job would then record the strategy being planned as infeasible and go on
planning the next one, so Ctrl-C never stopped it. `solve_interruptibly` notes a SIGINT that
arrives during the call and raises it again once CasADi has returned.
"""

from __future__ import annotations

import signal
import threading

__all__ = ["solve_interruptibly"]


def solve_interruptibly(solver, **arguments):
    """``solver(**arguments)`` (a ``casadi.Function``); a SIGINT during the call still raises.

    In the main thread with a Python SIGINT handler installed (Python's default raises
    ``KeyboardInterrupt``), the handler is wrapped for the call: a signal stops the solve at
    once, and after the solver returns the original handler is called again with it, so the
    caller sees its ``KeyboardInterrupt`` (or whatever that handler does). Elsewhere (other
    threads, SIGINT ignored) the solver is called as it is.
    """
    previous = signal.getsignal(signal.SIGINT)
    if threading.current_thread() is not threading.main_thread() or not callable(previous):
        return solver(**arguments)
    arrived = []

    def note(signum, frame):
        arrived.append((signum, frame))
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, note)
    try:
        result = solver(**arguments)
    finally:
        signal.signal(signal.SIGINT, previous)
    if arrived:
        previous(*arrived[0])
    return result
