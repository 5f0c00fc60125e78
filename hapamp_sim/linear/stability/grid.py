"""`hapamp stability`'s grid: the --grid axes (``KEY[,KEY...]=[log:]START:STOP:N``), their checks and the overrides
of one grid point."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Dict, Sequence, Tuple

from ...errors import HapampError

#: Most grid points one map may have (N1 * N2): 40,000 points take about 4 min on 2 cores.
MAX_POINTS = 40_000


class GridError(HapampError):
    """A bad --grid / --check option (the CLI: exit 2, one line naming the option)."""


@dataclass(frozen=True)
class Axis:
    """One --grid axis: the keys it sets (all to the same value), its values, log spacing, the text given."""

    keys: Tuple[str, ...]
    values: Tuple[float, ...]
    log: bool
    text: str

    @property
    def label(self) -> str:
        return ",".join(self.keys)


def parse_grid(text: str) -> Axis:
    """KEY[,KEY...]=[log:]START:STOP:N -> Axis; GridError naming --grid and what is wrong."""
    import numpy as np
    from ...config.schema import KEY_BY_PATH
    from ...config.yamlio import did_you_mean

    opt = f"--grid {text!r}" if len(text) < 120 else f"--grid {text[:100]!r}..."
    if "=" not in text:
        raise GridError(f"{opt}: expected KEY=START:STOP:N or KEY=log:START:STOP:N")
    lhs, rhs = text.split("=", 1)
    keys = tuple(k.strip() for k in lhs.split(","))
    for k in keys:
        if not k:
            raise GridError(f"{opt}: an empty key")
        spec = KEY_BY_PATH.get(k)
        if spec is None:
            raise GridError(f"{opt}: {k!r} is not a scenario key{did_you_mean(k)}")
        if spec.type not in ("float", "int"):
            raise GridError(f"{opt}: {k} is not numeric (it is a {spec.type} key)")
    if len(set(keys)) != len(keys):
        raise GridError(f"{opt}: a key is repeated")
    parts = rhs.strip().split(":")
    log = parts[0].strip().lower() == "log"
    if log:
        parts = parts[1:]
    if len(parts) != 3:
        raise GridError(f"{opt}: expected START:STOP:N after '=' (log:START:STOP:N for log spacing)")
    try:
        start, stop = float(parts[0]), float(parts[1])
    except ValueError:
        raise GridError(f"{opt}: START and STOP must be numbers, got {parts[0]!r} and {parts[1]!r}") from None
    try:
        n = int(parts[2])
    except ValueError:
        raise GridError(f"{opt}: N must be an integer, got {parts[2]!r}") from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise GridError(f"{opt}: START and STOP must be finite")
    if n < 2:
        raise GridError(f"{opt}: N must be at least 2, got {n}")
    if n > MAX_POINTS:
        raise GridError(f"{opt}: N = {n} is above the limit of {MAX_POINTS} points")
    if start == stop:
        raise GridError(f"{opt}: START and STOP are equal")
    if log:
        if start <= 0 or stop <= 0:
            raise GridError(f"{opt}: log spacing needs START > 0 and STOP > 0")
        vals = np.geomspace(start, stop, n)
    else:
        vals = np.linspace(start, stop, n)
    if any(KEY_BY_PATH[k].type == "int" for k in keys):
        vals = np.round(vals)
        if len(set(vals.tolist())) < n:
            raise GridError(f"{opt}: an integer key, and N = {n} values between {start:g} and {stop:g} repeat "
                            "after rounding")
    return Axis(keys, tuple(float(v) for v in vals), log, text)


def check_grids(axes: Sequence[Axis]) -> None:
    """Two axes, no key on both, N1 * N2 within MAX_POINTS (GridError naming --grid)."""
    if len(axes) != 2:
        raise GridError(f"--grid: give exactly two (a 2-D map), got {len(axes)}")
    both = set(axes[0].keys) & set(axes[1].keys)
    if both:
        raise GridError(f"--grid: {sorted(both)[0]} is on both axes")
    n = len(axes[0].values) * len(axes[1].values)
    if n > MAX_POINTS:
        raise GridError(f"--grid: {len(axes[0].values)} x {len(axes[1].values)} = {n} points is above the limit "
                        f"of {MAX_POINTS}")


def _int_or_float(key: str, v: float):
    from ...config.schema import KEY_BY_PATH
    return int(v) if KEY_BY_PATH[key].type == "int" else float(v)


def overrides_at(axes: Sequence[Axis], i: int, j: int) -> Dict[str, Any]:
    """The scenario overrides of grid point (i, j)."""
    out: Dict[str, Any] = {}
    for ax, k in ((axes[0], i), (axes[1], j)):
        for key in ax.keys:
            out[key] = _int_or_float(key, ax.values[k])
    return out
