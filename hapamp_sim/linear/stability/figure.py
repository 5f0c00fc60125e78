"""`hapamp stability`'s figure: figures/map.png."""
from __future__ import annotations

from typing import Sequence

from .checks import stable_grid
from .grid import Axis


def map_figure(rows, axes: Sequence[Axis], metric: str, title: str, path, checks=(), loop: str = "contact") -> None:
    """figures/map.png: one loop's metric over the grid (the contact loop's by default; spectral_radius drawn
    as largest_other_modulus, the neutral modes left out), the `stable` boundary of both loops (black),
    invalid points grey, the checks marked (circle held, x diverged, triangle contact lost; green agrees, red
    does not)."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    n1, n2 = len(axes[0].values), len(axes[1].values)
    x, y = np.array(axes[0].values), np.array(axes[1].values)
    shown_key = "largest_other_modulus" if metric == "spectral_radius" else metric
    col = f"{shown_key}_{loop}"
    val = np.full((n1, n2), np.nan)
    for r in rows:
        if r["valid"] and r.get(col) is not None:
            val[r["i"], r["j"]] = r[col]
    g = stable_grid(rows, n1, n2)
    fig = Figure(figsize=(7.5, 5.8))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    shown = val.copy()
    if metric == "min_damping_ratio":
        shown = np.clip(shown, -0.2, 0.5)
        cmap = "RdYlGn"
    elif shown_key == "largest_other_modulus":
        cmap = "RdYlGn_r"
    else:
        shown = np.clip(shown, None, np.nanpercentile(shown, 95) if np.isfinite(shown).any() else None)
        cmap = "RdYlGn"
    norm = None
    if shown_key != "largest_other_modulus" and np.isfinite(shown).any() and np.nanmin(shown) < 0 < np.nanmax(shown):
        from matplotlib.colors import TwoSlopeNorm
        norm = TwoSlopeNorm(vcenter=0.0, vmin=float(np.nanmin(shown)), vmax=float(np.nanmax(shown)))  # 0: white
    elif shown_key == "largest_other_modulus" and np.isfinite(shown).any() and np.nanmin(shown) < 1 < np.nanmax(shown):
        from matplotlib.colors import TwoSlopeNorm
        norm = TwoSlopeNorm(vcenter=1.0, vmin=float(np.nanmin(shown)), vmax=float(np.nanmax(shown)))
    mesh = ax.pcolormesh(x, y, shown.T, shading="nearest", cmap=cmap, norm=norm)
    label = (f"{shown_key} ({loop} loop; spectral radius without the neutral modes)" if shown_key != metric
             else f"{metric} ({loop} loop)")
    fig.colorbar(mesh, ax=ax, label=label + (" (clipped to [-0.2, 0.5])" if metric == "min_damping_ratio" else ""))
    if (g == -1).any():
        inv = np.where(g == -1, 1.0, np.nan)
        ax.pcolormesh(x, y, inv.T, shading="nearest", cmap="Greys", vmin=0, vmax=2)
    if (g == 1).any() and (g == 0).any():
        ax.contour(x, y, np.where(g >= 0, g, np.nan).T.astype(float), levels=[0.5], colors="k", linewidths=1.8)
    gc = np.full((n1, n2), np.nan)  # the steady-contact loop alone, where the model has two operating points
    for r in rows:
        if r["valid"] and r.get("stable_contact") is not None:
            gc[r["i"], r["j"]] = 1.0 if r["stable_contact"] else 0.0
    contact_line = bool(np.nanmin(gc) == 0 and np.nanmax(gc) == 1) if np.isfinite(gc).any() else False
    if contact_line:
        ax.contour(x, y, gc.T, levels=[0.5], colors="0.3", linewidths=1.2, linestyles="--")
    marks = {"held": "o", "diverged": "x", "contact lost": "^"}
    k0, k1 = axes[0].keys[0], axes[1].keys[0]
    for c in checks:
        col = "limegreen" if c["agree"] else ("red" if c["agree"] is False else "0.5")
        ax.plot(c[k0], c[k1], marks.get(c["simulated"], "s"), color=col, ms=8, mew=2, mfc="none")
    if axes[0].log:
        ax.set_xscale("log")
    if axes[1].log:
        ax.set_yscale("log")
    ax.set_xlabel(axes[0].label)
    ax.set_ylabel(axes[1].label)
    ax.set_title(title + f" ({loop} loop)\nblack: predicted stability boundary (both loops stable)" + (
        " (dashed: the contact loop alone)" if contact_line else "") + (
        "; checks: o held, x diverged, ^ contact lost (green agrees)" if checks else ""), fontsize=9)
    fig.subplots_adjust(left=0.12, right=0.98, bottom=0.1, top=0.88)
    fig.savefig(path, dpi=110, format="png")
