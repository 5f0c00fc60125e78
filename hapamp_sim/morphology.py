"""Compiled inner loop of blocks/envelope.py's sampled dilation (numba; imported only when numba is there).

`dilate_rows` is the same arithmetic as envelope.dilate's chunked numpy pass, row by row: for each
output row r, the largest g[r + j] + disc[j] over the window (the first on a tie, as numpy's argmax),
refined by the parabola's vertex where the three-point pattern is smooth (-den <= smooth). Same
expressions in the same order, so both give the same bits; this one costs one pass over the window
instead of four array passes and a gather (about 3x faster: 0.7-0.9 s against 2.2-2.5 s for 2e5 samples
with a 1001-sample window, this shared 2-core VM).
"""
from __future__ import annotations

import math

import numba


@numba.njit(cache=True, nogil=True)
def dilate_rows(gp, disc, rows, smooth, value, index, frac_index):
    """value[k], index[k], frac_index[k] = refined max, its window index j and the vertex's shift dj for
    row rows[k] of gp's windows (gp padded, window 2w + 1 = len(disc))."""
    width = len(disc)
    last = width - 1
    for k in range(len(rows)):
        r = rows[k]
        best = -math.inf
        j = 0
        for q in range(width):
            v = gp[r + q] + disc[q]
            if v > best:
                best = v
                j = q
        v0 = best
        vm = gp[r + max(j - 1, 0)] + disc[max(j - 1, 0)]
        vp = gp[r + min(j + 1, last)] + disc[min(j + 1, last)]
        den = vm - 2.0 * v0 + vp
        ok = (j > 0 and j < last and math.isfinite(vm) and math.isfinite(vp) and den < 0.0
              and -den <= smooth)
        if ok:
            diff = vm - vp
            dj = 0.5 * diff / den
        else:  # as numpy's where(ok, ., 0.0) and where(ok, den, -1.0)
            diff = 0.0
            dj = 0.5 * diff / -1.0
        value[k] = v0 - 0.25 * diff * dj
        index[k] = j
        frac_index[k] = dj
    return value, index, frac_index
