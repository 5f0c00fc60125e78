"""The overlays a surface of any kind may carry: roughness and defects (their keys and heights).

Added to any kind's true heights (a sinusoid or multisine then lowers to TABULATED, surface_lowering.overlaid;
the base kind's characteristic period is kept):
- roughness: the random kind's generator (surface_shapes.random_profile, stream ROUGHNESS_STREAM) with the
  surface.roughness.* keys (rms_height 0: none);
- defects, each at position c (its centre; a step's start), width w, height H > 0 (a pit's or
  scratch's depth); each must lie on the travelled surface [0, v (duration - platform.start_time)]:
  bump / pit  z = +-H (1 + cos(2 pi (p - c) / w)) / 2 for |p - c| < w / 2 (raised cosine, full width w,
              peak H, area H w / 2);
  scratch     z = -H (1 - 2 |p - c| / w) for |p - c| < w / 2 (a V-groove: depth H, area H w / 2);
  step        z = H (1 - cos(pi (p - c) / w)) / 2 over c <= p < c + w, H beyond (a half-cosine rise of
              length w starting at c: the surface beyond `position` raised by H).

Light: numpy is imported inside the functions.
"""
from __future__ import annotations

import math
from typing import Any, Dict, Mapping, Optional, Tuple

from .surface_input import MAX_PROFILE_HEIGHT, SurfaceInputError, _opt, _seed, _sub

DEFECT_KINDS = ("bump", "pit", "step", "scratch")


def roughness_of(d: Mapping) -> Optional[Dict[str, Any]]:
    """The roughness overlay's keys with their defaults, or None when rms_height is 0 (none)."""
    r = _sub(d["surface"], "roughness")
    rms = float(_opt(r, "rms_height", 0.0))
    if rms == 0.0:
        return None
    return {"rms_height": rms, "hurst": float(_opt(r, "hurst", 0.8)),
            "short_cutoff": float(_opt(r, "short_cutoff", 1e-4)), "long_cutoff": float(_opt(r, "long_cutoff", 1e-2)),
            "length": float(_opt(r, "length", 0.2)), "seed": _seed(d, r)}


def defects_of(d: Mapping) -> Tuple[Dict[str, Any], ...]:
    """The defects overlay: a tuple of {kind, position, width, height} (empty: none)."""
    v = d["surface"].get("defects") or ()
    return tuple(dict(x) for x in v)


def has_overlays(d: Mapping) -> bool:
    return roughness_of(d) is not None or bool(defects_of(d))


def defect_heights(p, defects) -> Any:
    """Sum of the defects' heights (m) at positions p (m); see the module docstring."""
    import numpy as np
    p = np.asarray(p, dtype=float)
    z = np.zeros(p.shape)
    for df in defects:
        c, w, hgt = float(df["position"]), float(df["width"]), float(df["height"])
        r = p - c
        inside = np.abs(r) < 0.5 * w
        k = df["kind"]
        if k in ("bump", "pit"):
            sign = 1.0 if k == "bump" else -1.0
            z[inside] += sign * hgt * 0.5 * (1.0 + np.cos(2.0 * math.pi * r[inside] / w))
        elif k == "scratch":
            z[inside] -= hgt * (1.0 - 2.0 * np.abs(r[inside]) / w)
        elif k == "step":
            rise = (r >= 0.0) & (r < w)
            z[rise] += hgt * 0.5 * (1.0 - np.cos(math.pi * r[rise] / w))
            z[r >= w] += hgt
        else:
            raise SurfaceInputError("surface.defects", f"kind {k!r}: must be one of {', '.join(DEFECT_KINDS)}")
    return z


def _check_defect(df: Mapping, i: int, travel: float, how: str = "platform.velocity * duration") -> None:
    """A defect's keys, and that it lies on the travelled surface [0, v duration]."""
    key = f"surface.defects[{i}]"
    if df.get("kind") not in DEFECT_KINDS:
        raise SurfaceInputError(f"{key}.kind", f"{df.get('kind')!r}: must be one of {', '.join(DEFECT_KINDS)}")
    for name in ("position", "width", "height"):
        v = df.get(name)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
            raise SurfaceInputError(f"{key}.{name}", f"{v!r}: must be a finite number (m)")
    c, w, hgt = float(df["position"]), float(df["width"]), float(df["height"])
    if not w > 0.0:
        raise SurfaceInputError(f"{key}.width", f"{w:.6g} m: must be > 0")
    if not hgt > 0.0:
        raise SurfaceInputError(f"{key}.height", f"{hgt:.6g} m: must be > 0 (a pit or scratch is given by its depth)")
    if hgt > MAX_PROFILE_HEIGHT:
        raise SurfaceInputError(f"{key}.height", f"{hgt:.6g} is above {MAX_PROFILE_HEIGHT:g} m: metres?")
    lo, hi = (c, c + w) if df["kind"] == "step" else (c - 0.5 * w, c + 0.5 * w)
    if not (lo >= 0.0 and hi <= travel):
        raise SurfaceInputError(f"{key}.position",
                                f"the {df['kind']} over [{lo:.6g}, {hi:.6g}] m is not on the "
                                f"travelled surface [0, {travel:.6g}] m ({how})")
