"""SIGINT and SIGTERM as one clean stop: an exception in the main thread, never inside a deferred section.

:func:`handled` installs one handler for both signals (main thread only; the
previous handlers come back on exit). The handler raises :class:`Interrupted`
(a KeyboardInterrupt, so every ``finally`` and ``except BaseException``
cleanup runs: a run's staging folder is removed, a batch writes its results
so far), and the CLI exits 128 + the signal number (130 SIGINT, 143 SIGTERM).

Inside :func:`deferred` the handler only records the signal; it is raised when
the outermost deferred section ends. The batch runs its bookkeeping (a finished
case's record, the lazy imports it triggers, the final results) deferred, so a
signal never lands inside an import or half way through a results file.

Python runs signal handlers between bytecodes of the main thread: a signal that
arrives while the compiled kernel (one machine-code call for the whole run,
about a second for the paper scenarios) or a long MuJoCo call runs is acted on
as soon as that call returns.
"""
from __future__ import annotations

import signal
import sys
import threading
from contextlib import contextmanager
from typing import Iterator, Optional

SIGNALS = (signal.SIGINT, signal.SIGTERM)

_depth = 0
_pending: Optional[int] = None
_sessions = 0


class Interrupted(KeyboardInterrupt):
    """Stopped by a signal; exit_code is 128 + its number (130 SIGINT, 143 SIGTERM).

    reported: True once a one-line message has been printed (the CLI then prints nothing more)."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = int(signum)
        self.reported = False

    @property
    def exit_code(self) -> int:
        return 128 + self.signum

    @property
    def name(self) -> str:
        try:
            return signal.Signals(self.signum).name
        except ValueError:
            return f"signal {self.signum}"


def _handler(signum, frame) -> None:
    global _pending
    if _depth:
        if _pending is None:
            _pending = signum
        return
    raise Interrupted(signum)


@contextmanager
def handled() -> Iterator[None]:
    """SIGINT and SIGTERM raise Interrupted while inside (a no-op outside the main thread)."""
    global _pending, _sessions
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if not _sessions:
        _pending = None  # a signal left over from an earlier session is not this one's
    old = {}
    _sessions += 1
    try:
        for s in SIGNALS:
            if signal.getsignal(s) is signal.SIG_IGN:  # ignored by whoever started us (nohup, `cmd &`): keep
                continue
            old[s] = signal.signal(s, _handler)
        yield
    finally:
        _sessions -= 1
        for s, h in old.items():
            signal.signal(s, h if h is not None else signal.SIG_DFL)


@contextmanager
def deferred() -> Iterator[None]:
    """A section no signal interrupts: one that arrives meanwhile is raised when the outermost section ends,
    unless the section itself raised or it is a cleanup run while an Interrupted propagates (then the signal
    is dropped: the command is stopping already). Cleanups (removing a staging folder) run inside one, so a
    second Ctrl-C cannot cut them short."""
    global _depth, _pending
    _depth += 1
    try:
        yield
    except BaseException:
        _depth -= 1
        if _depth == 0:  # the section's own error stops the caller; the held signal must not replace it later
            _pending = None  # (in the next deferred section, turning a real OSError into "interrupted")
        raise
    _depth -= 1
    if _depth == 0 and _pending is not None:
        signum, _pending = _pending, None
        if isinstance(sys.exc_info()[1], KeyboardInterrupt):  # a cleanup while stopping for a signal already
            return  # (a second Ctrl-C during it): the stop under way is the one reported
        raise Interrupted(signum)
