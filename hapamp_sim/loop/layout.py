"""What the loop logs and how far the surface extends: shared by simulate.py, model.py and
scenario.py's checks (light imports only: the blocks' declarations, so the scenario checks stay light)."""
from __future__ import annotations

from ..blocks import actuators, axis, laws, operator, plant
from .jit import jitable

#: The log's rows by family, in row order: each block declares its signals (name, unit, description), the
#: layout only orders the families. The kernel writes each row through `R_*` constants taken from
#: SIGNAL_INDEX at import (simulate.py), so this module is compiled in (see `record`) and keys the cache.
FAMILIES = (
    ("plant truth", plant.TRUTH_SIGNALS),
    ("axes", axis.SIGNALS),
    ("contact", plant.CONTACT_SIGNALS),
    ("operator", operator.SIGNALS),
    ("current references", axis.CURRENT_SIGNALS),
    ("actuators", actuators.SIGNALS),
    ("platform and surface", plant.PLATFORM_SIGNALS),
    ("laws", laws.SIGNALS),
)

#: Logged signals: (name, unit, description), in the order of the log's rows (scenario.py sizes the
#: log from them; tests check each row against its physical meaning).
SIGNALS = tuple(sig for _, declared in FAMILIES for sig in declared)
#: signal name -> row of the log
SIGNAL_INDEX = {name: i for i, (name, _, _) in enumerate(SIGNALS)}
if len(SIGNAL_INDEX) != len(SIGNALS):
    raise ImportError("two blocks declare a logged signal of the same name")


@jitable
def record(log, signal, row, value):
    """Write one logged value: log[signal, row] = value (signal: a row from SIGNAL_INDEX)."""
    log[signal, row] = value


#: m of surface beyond the platform's travel on each side (the hfield and the drawn profile).
SURFACE_MARGIN = 5e-3


def surface_margin(kind: str, wavelength: float) -> float:
    """Surface beyond the travel on each side (m): SURFACE_MARGIN, or a whole wavelength if longer.

    A flat surface is padded by its (unused) wavelength too: its contact depends on the hfield's
    extent, and runnable flat scenarios must keep their results bit for bit."""
    return max(SURFACE_MARGIN, wavelength)
