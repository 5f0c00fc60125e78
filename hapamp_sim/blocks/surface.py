"""Surface profiles: height h(u) of the surface along the travel direction.

u is the coordinate along +x in the platform frame (m); h is the height above
the surface's mean level (m, up positive). A sinusoid h(u) = A sin(k u + phi),
k = 2 pi / lambda; a flat surface is the sinusoid with A = 0. The tip sits at
u = -x_platform, so as the platform moves at v the tip sees h at the surface
frequency v / lambda.

Functions are plain floats-in floats-out so the loop can be compiled.
"""
from __future__ import annotations

import math

from ..loop.jit import jitable


@jitable
def height(u, amplitude, wavenumber, phase):
    """h(u) in m."""
    return amplitude * math.sin(wavenumber * u + phase)


@jitable
def height_derivatives(u, amplitude, wavenumber, phase):
    """(h, dh/du, d2h/du2) at u."""
    s = math.sin(wavenumber * u + phase)
    c = math.cos(wavenumber * u + phase)
    return amplitude * s, amplitude * wavenumber * c, -amplitude * wavenumber * wavenumber * s


def height_array(u, amplitude, wavenumber, phase):
    """Vectorised h(u) for model building and analysis (numpy array in m)."""
    import numpy as np
    return amplitude * np.sin(wavenumber * np.asarray(u, dtype=float) + phase)


def min_radius_of_curvature(amplitude, wavenumber):
    """Smallest radius of curvature of the profile, 1 / (A k^2), in m (inf if flat)."""
    curv = amplitude * wavenumber * wavenumber
    return math.inf if curv == 0.0 else 1.0 / curv
