"""Exceptions that the CLI turns into clear messages (no tracebacks)."""
from __future__ import annotations


class HapampError(Exception):
    """Base of every error a user can cause or see; the CLI prints str(err)."""


class ScenarioError(HapampError):
    """Bad scenario input: which file, which dotted key, what is wrong (CLI exit 2)."""

    def __init__(self, file, key, message):
        self.file = str(file) if file is not None else "<scenario>"
        self.key = key
        self.message = message
        where = f"{self.file}: {key}: " if key else f"{self.file}: "
        super().__init__(where + message)


class SimulationError(HapampError):
    """A run that cannot complete: divergence, contact never made (CLI exit 1)."""


class SimulationDiverged(SimulationError):
    """A signal became non-finite or ran away; says when and which signal."""

    def __init__(self, time, signal, value, limit=None):
        self.time = time
        self.signal = signal
        self.value = value
        what = f"{value!r}" + (f" beyond the limit {limit!r}" if limit is not None else "")
        super().__init__(f"simulation diverged at t = {time:.6f} s: {signal} = {what}")
