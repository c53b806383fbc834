"""A per-point time limit that works in any thread (process pools, Dask workers).

`signal.alarm` only reaches the main thread, and Dask runs tasks in worker threads. A
timer thread instead raises `PointTimeout` asynchronously in the solving thread
(`PyThreadState_SetAsyncExc`). Python delivers it at the next bytecode, so a solver
looping in Python (shooting, root finding, `solve_ivp` right-hand sides) stops at once;
a solver inside one long C call (an IPOPT solve) stops when that call returns, which
IPOPT's own iteration limit bounds.
"""

from __future__ import annotations

import ctypes
import threading
from contextlib import contextmanager


class PointTimeout(BaseException):
    """Raised in the solving thread when its time limit is over.

    A BaseException, so that a solver's `except Exception` cannot swallow it."""


def _raise_in(thread_id: int, exc: type[BaseException] | None) -> None:
    ctypes.pythonapi.PyThreadState_SetAsyncExc(
        ctypes.c_ulong(thread_id), ctypes.py_object(exc) if exc else None
    )


@contextmanager
def time_limit(seconds: float | None):
    """Run the block with a limit of `seconds` (None: no limit); past it the block is
    interrupted with `PointTimeout`."""
    if seconds is None:
        yield
        return
    target = threading.get_ident()
    lock = threading.Lock()
    state = {"active": True, "fired": False}

    def fire() -> None:
        with lock:
            if state["active"]:
                state["fired"] = True
                _raise_in(target, PointTimeout)

    timer = threading.Timer(seconds, fire)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        with lock:
            state["active"] = False
            if state["fired"]:
                # Fired after the block ended but before it was delivered: withdraw it.
                _raise_in(target, None)
        timer.cancel()
