"""What the loop logs: the blocks' declared signals in row order, shared by simulate.py and scenario.py's
checks (light imports only: the blocks' declarations). How far the surface extends is the surface's own
(blocks/surface.py: margin)."""
from __future__ import annotations

from ..blocks import actuators, axis, laws, operator, plant
from ..jit import compiled_in

#: The log's rows by family, in row order: each block declares its signals (name, unit, description), the
#: layout only orders the families. The kernel writes each row through `R_*` constants taken from
#: SIGNAL_INDEX at import (simulate.py), so the row order is compiled in: `compiled_in` keys the cache on it.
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


compiled_in(__name__)  # the kernel reads the rows computed here (no jitable function of its own)
