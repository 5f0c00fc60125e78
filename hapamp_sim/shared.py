"""A process-wide setting held for as long as any caller is inside it (BLAS on one thread, MuJoCo's timers off).

`Held(apply, undo)`: the first caller in runs apply() and keeps what it returns; the last one out runs
undo(that). Nested and concurrent holders (api.run's thread beside the loop, a batch worker's threads) are
counted under a lock, so the caller's own setting is back exactly when the last holder leaves.
"""
from __future__ import annotations

import threading
from contextlib import contextmanager
from typing import Any, Callable


class Held:
    """Reference-counted apply/undo of a process-wide setting; `held()` is the context manager."""

    def __init__(self, apply: Callable[[], Any], undo: Callable[[Any], None]):
        self._apply, self._undo = apply, undo
        self._lock = threading.Lock()
        self._depth = 0
        self._token: Any = None

    @property
    def depth(self) -> int:
        """Holders inside now."""
        return self._depth

    @contextmanager
    def held(self):
        with self._lock:
            if self._depth == 0:
                self._token = self._apply()
            self._depth += 1
        try:
            yield
        finally:
            with self._lock:
                self._depth -= 1
                if self._depth == 0:
                    token, self._token = self._token, None
                    self._undo(token)
