"""DIR/sweep.png: each summary metric with a batch rank (hapamp_sim.results.metrics) against each swept key (matplotlib, imported when drawn)."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

from ..results.runfolder import write_atomic

# The metrics drawn in sweep.png (a row of panels each, their targets dashed) are those registered with a
# batch rank in hapamp_sim.results.metrics (light: no numpy); METRICS lists them when asked.


def __getattr__(name: str):
    if name == "METRICS":  # (summary key, axis label) of each sweep.png row, read from the registry now
        from ..results.metrics import batch_panels
        return tuple((m.key, m.axis_label) for m in batch_panels())
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def sweep_figure(rows: Sequence[Dict[str, Any]], swept_keys: Sequence[str], path, title: str = "") -> Optional[Path]:
    """Each summary metric with a batch rank (rows of panels) against each swept key (columns), written to path.

    The metrics, their order, axis labels and dashed targets are the registry's (hapamp_sim.results.metrics).

    A column's points that share the values of the other swept keys are joined by a line (one
    line per combination, legend when there are few). Failed cases are red crosses on the x
    axis. Numeric keys spanning a factor of 50 or more get a log axis; others (choices,
    booleans) are categorical; a list-valued key (surface.defects ...) by its length or short
    form (_summarise). A key with fewer than two values over the cases gets no column (nothing is
    swept along it), nor one that moves one-to-one with an earlier key. The figure is at most
    MAX_WIDTH_IN wide (at 100 dpi: a normal screen), its panels narrowed to fit, 2 in a metric row;
    x axes carry the keys' units (the schema's). Returns None when there is no swept key.
    """
    if not swept_keys:
        return None
    rows = [{**r, **{k: _summarise(r.get(k)) for k in swept_keys}} for r in rows]
    swept_keys = [k for k in _independent_keys(rows, swept_keys)
                  if len({str(_fmt(r.get(k))) for r in rows if r.get(k) is not None}) > 1] or list(swept_keys[:1])
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    ok = [r for r in rows if r.get("status") == "ok"]
    bad = [r for r in rows if r.get("status") == "failed"]
    from ..results.metrics import batch_panels
    panels = batch_panels()
    targets = {m.key: m.target for m in panels}
    # a batch_nonzero metric (contact_lost_fraction) only where some case has it non-zero (0 when healthy)
    metrics = [(m.key, m.axis_label) for m in panels
               if any(_is_number(r.get(m.key)) and (not m.batch_nonzero or r.get(m.key)) for r in ok)]
    metrics = metrics or [(m.key, m.axis_label) for m in panels[:1]]
    nr, nc = len(metrics), len(swept_keys)
    width, height = min(3.6 * nc + 0.9, MAX_WIDTH_IN), 2.0 * nr + 1.4  # a row per metric: 2 in each
    fig = Figure(figsize=(width, height), dpi=100)
    FigureCanvasAgg(fig)
    axes = fig.subplots(nr, nc, squeeze=False, sharex="col")
    from matplotlib.ticker import FuncFormatter, MaxNLocator
    panel_w = (width - 1.05) / nc  # inches a panel has
    _all_cats: List[str] = []
    for j, key in enumerate(swept_keys):
        values = [r.get(key) for r in rows]
        numeric = all(_is_number(v) for v in values if v is not None) and any(v is not None for v in values)
        if numeric:
            xs_all = [float(v) for v in values if v is not None]
            log = min(xs_all) > 0 and max(xs_all) / min(xs_all) >= 50
            cats = None
        else:
            cats = []
            for v in values:
                if str(v) not in cats:
                    cats.append(str(v))
            _all_cats.extend(cats)
            log = False

        def xpos(v):
            if v is None:
                return None
            return float(v) if cats is None else float(cats.index(str(v)))

        # Lines join the points that share the values of the other swept keys (those that vary).
        others = [k for k in swept_keys if k != key and len({str(_fmt(r.get(k))) for r in ok}) > 1]
        groups: Dict[tuple, List[Dict[str, Any]]] = {}
        for r in ok:
            groups.setdefault(tuple(str(_fmt(r.get(k))) for k in others), []).append(r)
        legend = 1 < len(groups) <= 6
        leaves = [k.rsplit(".", 1)[-1] for k in others]
        short = [leaf if leaves.count(leaf) == 1 else k for k, leaf in zip(others, leaves)]
        for i, (metric, label) in enumerate(metrics):
            ax = axes[i][j]
            for g, (gkey, grows) in enumerate(groups.items()):
                pts = sorted((xpos(r.get(key)), r.get(metric)) for r in grows
                             if xpos(r.get(key)) is not None and _is_number(r.get(metric))
                             and math.isfinite(r.get(metric)))
                if not pts:
                    continue
                name = ", ".join(f"{k}={v}" for k, v in zip(short, gkey)) if others else None
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=_COLORS[g % len(_COLORS)], ms=4, lw=1.2,
                        label=name if (legend and i == 0) else None)
                tkey = targets.get(metric)
                if tkey:
                    tp = sorted((xpos(r.get(key)), r.get(tkey)) for r in grows
                                if xpos(r.get(key)) is not None and _is_number(r.get(tkey))
                                and math.isfinite(r.get(tkey)))
                    if tp:
                        ax.plot([p[0] for p in tp], [p[1] for p in tp], "--", color=_COLORS[g % len(_COLORS)],
                                lw=0.8, alpha=0.6)
            fx = [xpos(r.get(key)) for r in bad if xpos(r.get(key)) is not None]
            if fx:
                ax.plot(fx, [0.0] * len(fx), "x", color="red", ms=7, mew=1.5, transform=ax.get_xaxis_transform(),
                        clip_on=False, label="failed" if i == 0 else None)
            if log:
                ax.set_xscale("log")
            elif cats is None:
                ax.xaxis.set_major_locator(MaxNLocator(nbins=max(3, int(panel_w / 0.55)), min_n_ticks=2))
                # the values themselves (3 digits): an offset or a "1e-6" multiplier would sit on the label
                ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.3g}"))
            ax.ticklabel_format(axis="y", useOffset=False)
            if cats is not None:
                ax.set_xticks(range(len(cats)))
                long_cats = max(len(c) for c in cats) > 6 or len(cats) * 0.5 > panel_w
                ax.set_xticklabels([c if len(c) <= 14 else c[:13] + "~" for c in cats],
                                   rotation=35 if long_cats else 0, ha="right" if long_cats else "center")
                ax.set_xlim(-0.5, len(cats) - 0.5)
            lo, hi = ax.get_ylim()
            floor = 0.01 * max(abs(lo), abs(hi))  # a flat metric reads flat, not as a trend in the 5th digit
            if not log and hi - lo < floor:
                mid = 0.5 * (lo + hi)
                ax.set_ylim(mid - floor / 2, mid + floor / 2)
            if j == 0:
                ax.set_ylabel(label, fontsize=8)
            if i == nr - 1:
                ax.set_xlabel(_axis_label(key), fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(True, alpha=0.3)
        handles, labels = axes[0][j].get_legend_handles_labels()
        if labels:
            axes[0][j].legend(fontsize=6, loc="best", framealpha=0.6)
    fig.suptitle((title or "sweep") + "   (dashed: target; red x: failed case)", fontsize=10)
    # room below for the x labels (rotated categories need more), to the left for the y labels
    bottom_in = 1.1 if any(len(str(c)) > 6 for c in _all_cats) else 0.7
    fig.subplots_adjust(left=0.9 / width, right=1 - 0.15 / width, bottom=bottom_in / height,
                        top=1 - 0.5 / height, wspace=0.35, hspace=0.15)
    path = Path(path)
    write_atomic(path, lambda tmp: fig.savefig(tmp, format="png"))
    return path


def _independent_keys(rows: Sequence[Dict[str, Any]], keys: Sequence[str]) -> List[str]:
    """keys without those that move one-to-one with an earlier one (paired values: one column each pair)."""
    kept: List[str] = []
    for k in keys:
        vk = [str(_fmt(r.get(k))) for r in rows]
        for j in kept:
            vj = [str(_fmt(r.get(j))) for r in rows]
            pairs = set(zip(vj, vk))
            if len(pairs) == len(set(vj)) == len(set(vk)):
                break
        else:
            kept.append(k)
    return kept


#: sweep.png's largest width (inches, at 100 dpi: 1600 px, a normal screen's); columns narrow to fit.
MAX_WIDTH_IN = 16.0


def _summarise(v: Any) -> Any:
    """A list or mapping value (surface.defects, surface.components ...) as one short category: its values
    when short, else its length ('3 items'); anything else as it is."""
    if isinstance(v, (list, tuple)):
        text = "[" + ", ".join(str(_fmt(x)) for x in v) + "]"
        return text if len(text) <= 14 else f"{len(v)} item" + ("s" if len(v) != 1 else "")
    if isinstance(v, dict):
        return f"{len(v)} keys"
    return v


def _axis_label(key: str) -> str:
    """The key with its unit (the schema's; none for a plug-in's or an unknown key)."""
    try:
        from ..config.schema import KEY_BY_PATH
        unit = getattr(KEY_BY_PATH.get(key), "unit", "") or ""
    except ImportError:
        unit = ""
    return f"{key} [{unit}]" if unit else key


_COLORS = ("C0", "C1", "C2", "C4", "C5", "C6", "C8", "C9", "C7")  # no red: red crosses are failed cases


def _fmt(v: Any) -> Any:
    return f"{v:.6g}" if isinstance(v, float) else v
