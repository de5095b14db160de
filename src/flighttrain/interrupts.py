"""Ctrl-C around one run: before integration has begun it stops the command (nothing is
computed yet, so nothing is lost); once it has begun it never loses what was computed.

The driver (sim.driver.integrate) catches SIGINT itself while it integrates: it stops at
the next output time and returns the samples so far, marked incomplete. `guard()` covers
the moments around that: the start-up (a KeyboardInterrupt, as Python's own handler
would raise) and, once integration has begun, building the dataset and writing the files,
where a Ctrl-C is only recorded (`Guard.pending`): the work goes on to its end and the
caller marks the run incomplete. Signals are the main thread's only; elsewhere (a sweep
worker) the guard does nothing.
"""

import contextlib
import signal
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from types import FrameType


@dataclass
class Guard:
    """The state of one guarded run."""

    began: bool = False  #: integration has begun: a Ctrl-C is recorded, not raised
    pending: bool = False  #: a Ctrl-C arrived after integration had begun

    def handler(self, signum: int, frame: FrameType | None) -> None:
        if not self.began:
            raise KeyboardInterrupt
        self.pending = True


_current: Guard | None = None


@contextlib.contextmanager
def guard() -> Iterator[Guard]:
    """Install the run's SIGINT handler for the block; a guard already open (the CLI's,
    around the API's) is shared, so that one Ctrl-C is seen by both."""
    global _current
    if _current is not None:
        yield _current
        return
    g = Guard()
    if threading.current_thread() is not threading.main_thread():
        yield g
        return
    previous = signal.signal(signal.SIGINT, g.handler)
    _current = g
    try:
        yield g
    finally:
        _current = None
        signal.signal(signal.SIGINT, previous)
