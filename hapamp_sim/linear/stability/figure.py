"""`hapamp stability`'s figure: figures/map.png."""
from __future__ import annotations

from typing import Sequence

from .checks import stable_grid
from .grid import Axis


def map_figure(rows, axes: Sequence[Axis], metric: str, title: str, path, checks=(), loop: str = "contact") -> None:
    """figures/map.png: one loop's metric over the grid (the contact loop's by default; spectral_radius drawn
    as largest_other_modulus, the neutral modes left out), the `stable` boundary of both loops (black),
    invalid points grey, the checks marked (checks.MARKERS: held, unstable in contact, the approach failed;
    green agrees, red does not, grey undecided: an invalid or failed run), every line and marker in the legend
    below the map; the axes carry the keys' units (the schema's). title: its first line (the scenario and its
    changes: results/labels.title); the metric and loop are added here."""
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
    from matplotlib.lines import Line2D

    from ...results.labels import axis_label
    from .checks import MARKERS, phase_of
    fig = Figure(figsize=(7.5, 6.8))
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
    k0, k1 = axes[0].keys[0], axes[1].keys[0]
    seen = []
    for c in checks:
        col = "limegreen" if c["agree"] else ("red" if c["agree"] is False else "0.5")
        what = phase_of(c)
        seen.append(what)
        ax.plot(c[k0], c[k1], MARKERS[what][0], color=col, ms=8, mew=2, mfc="none")
    if axes[0].log:
        ax.set_xscale("log")
    if axes[1].log:
        ax.set_yscale("log")
    ax.set_xlabel(axis_label(axes[0].keys))
    ax.set_ylabel(axis_label(axes[1].keys))
    ax.set_title(title + f"\n{metric} ({loop} loop)", fontsize=9)
    handles = [Line2D([], [], color="k", lw=1.8, label="predicted stability boundary (both loops stable)")]
    if contact_line:
        handles.append(Line2D([], [], color="0.3", lw=1.2, ls="--", label="the contact loop alone"))
    if (g == -1).any():
        handles.append(Line2D([], [], color="0.75", marker="s", ls="", ms=8, label="invalid point"))
    for what in MARKERS:  # in MARKERS' order, those the map shows
        if what in seen:
            handles.append(Line2D([], [], color="0.2", marker=MARKERS[what][0], ls="", mfc="none", mew=2, ms=7,
                                  label=f"check: {MARKERS[what][1]}"))
    if checks:
        handles += [Line2D([], [], color=c, marker="o", ls="", mfc="none", mew=2, ms=7, label=t) for c, t in
                    (("limegreen", "check agrees with the prediction"), ("red", "check disagrees"))
                    if any((k["agree"] is True) == (c == "limegreen") and k["agree"] is not None for k in checks)]
        if any(k["agree"] is None for k in checks):
            handles.append(Line2D([], [], color="0.5", marker="o", ls="", mfc="none", mew=2, ms=7,
                                  label="undecided: the check run was invalid or failed (not counted)"))
    fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=7, frameon=False)
    rows_in = 0.18 * ((len(handles) + 1) // 2)  # the legend's height below the axis label
    top_in = 0.2 + 0.17 * (title.count("\n") + 2)
    fig.subplots_adjust(left=0.13, right=0.98, bottom=(0.55 + rows_in) / fig.get_figheight(),
                        top=1 - top_in / fig.get_figheight())
    fig.savefig(path, dpi=110, format="png")
