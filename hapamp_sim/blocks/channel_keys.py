"""What the channel's effects share (blocks/channel.py, blocks/netem.py): whole control periods, the delay
key, the error naming an item's field. Light at import."""
from __future__ import annotations

import math
import numbers

from .declare import EFFECTS, Effect, Param

#: a delay within this relative distance of a whole number of control periods counts as that number
PERIOD_RTOL = 1e-9


class ItemError(ValueError):
    """A chain item's field whose value makes no effect parameters: field (its name), the message."""

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


def whole_periods(delay, period: float) -> int:
    """A delay (s) as a whole number of control periods, or ValueError naming the two nearest valid delays."""
    if isinstance(delay, bool) or not isinstance(delay, numbers.Real) or not math.isfinite(delay) or delay < 0:
        raise ValueError(f"must be a finite number of seconds >= 0, got {delay!r}")
    n = delay / period
    k = round(n)
    if abs(n - k) <= PERIOD_RTOL * max(1.0, abs(n)):
        return int(k)
    lo = math.floor(n)
    raise ValueError(f"{delay:.9g} s is not a whole number of control periods ({period:.9g} s): the nearest are "
                     f"{lo * period:.9g} s ({lo} periods) and {(lo + 1) * period:.9g} s ({lo + 1} periods)")


DELAY_KEY = Param("delay", "float", 0.0, "s", "delay, jitter: the constant (jitter: the base) delay, a whole "
                  "number of control periods", ge=0.0, le=60.0)


def effect_of(e) -> Effect:
    """The declaration of an effect parameter tuple."""
    for decl in EFFECTS.values():
        if type(e) is decl.type:
            return decl
    raise KeyError(f"no channel effect has the parameter class {type(e).__name__}")
