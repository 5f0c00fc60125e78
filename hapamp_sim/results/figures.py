"""The run folder's figures (RUN_FIGURES, drawn by draw_figures into figures/) and the comparison of several runs
(compare_figure, paper Fig. 12); report.md's text is report_md's, the folder's writing report's.

    figures/position.png (a) x_m and s_x x_r vs time, mm        (paper Figs. 9-11 a)
    figures/force.png    (b) f_m and -beta f_r vs time, N       (paper Figs. 9-11 b)
    figures/fft.png      (c) master-side amplitude spectra of position (mm) and force (N)
    figures/profile.png  true surface, tip envelope and felt profile over platform position, defect zooms
    figures/psd.png      their PSDs over cycles/m (and Hz at v), reproduction gain and coherence

Plots use what the paper measured (encoder positions, RFOB forces). The time
plots run from shortly before the platform start to the end; the analysis
window (from ``meta['t_steady_start']``) is shaded and the platform start is
a dashed line. Matplotlib is used through its object API with the Agg canvas
(no pyplot, no global backend change).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Callable, Mapping, NamedTuple, Optional, Sequence, Tuple

import numpy as np

from . import analysis, labels, metrics, runfolder, spectra
from ..blocks import envelope, surface
from ..errors import ScenarioError
from ..exits import why
from .signals import Signals

MAX_PLOT_POINTS = 20000
#: Display-only zero padding of plotted spectra (smooth curves; the numbers come from find_peak).
PLOT_OVERSAMPLE = 8
#: Largest zero-padded FFT drawn (a full-rate log is ~5e5 samples): the oversampling drops to fit.
PLOT_FFT_MAX = 2**19
_DPI = 120
#: Fixed figure margins (fractions): tight_layout would cost ~0.13 s a figure.
_MARGINS = dict(left=0.1, right=0.97, bottom=0.12, top=0.92)


# --------------------------------------------------------------------------- small helpers


def finite(x) -> bool:
    """A real number (not a bool) that is finite."""
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _decimate(t: np.ndarray, y: np.ndarray, max_points: int = MAX_PLOT_POINTS):
    """Min/max decimation for plotting: keeps the envelope of fast vibration (no aliasing)."""
    n = t.size
    if n <= max_points:
        return t, y
    k = int(math.ceil(n / (max_points / 2)))
    m = n // k
    tb = t[: m * k].reshape(m, k)
    yb = y[: m * k].reshape(m, k)
    i_min, i_max = np.argmin(yb, axis=1), np.argmax(yb, axis=1)
    first = np.minimum(i_min, i_max)
    second = np.maximum(i_min, i_max)
    rows = np.arange(m)
    t_out = np.column_stack([tb[rows, first], tb[rows, second]]).ravel()
    y_out = np.column_stack([yb[rows, first], yb[rows, second]]).ravel()
    return np.concatenate([t_out, t[m * k:]]), np.concatenate([y_out, y[m * k:]])


def _pick(signals: Signals, *names: str) -> np.ndarray:
    for n in names:
        if n in signals:
            return signals[n]
    raise KeyError(f"signals lack all of {', '.join(names)}")


def _times(signals: Signals):
    """(t_platform_start, t_steady_start), NaN where unknown."""
    def m(key):
        v = signals.meta.get(key)
        return float(v) if finite(v) else math.nan
    return m("t_platform_start"), m("t_steady_start")


def _plot_range(signals: Signals) -> Signals:
    """Samples from a little before the platform start (whole run if it never started)."""
    t_p, _ = _times(signals)
    if not math.isfinite(t_p) or t_p > signals.t[-1]:
        return signals
    margin = 0.05 * (signals.t[-1] - t_p)
    return signals.window(max(signals.t[0], t_p - margin))


def _steady(signals: Signals) -> Optional[Signals]:
    _, t_s = _times(signals)
    if not math.isfinite(t_s) or t_s >= signals.t[-1]:
        return None
    w = signals.window(t_s)
    return w if len(w) >= analysis.MIN_WINDOW_SAMPLES else None


def _title(signals: Signals, scenario_data: Mapping, what: str, changed: Optional[str] = None) -> str:
    """'<what>: <name> (<kind> controller)', then 'with <the run's changes>' (labels.title) when it has any."""
    kind = metrics.get(scenario_data, "controller.kind", signals.meta.get("controller", "?"))
    name = metrics.get(scenario_data, "name", signals.meta.get("scenario", "?"))
    return labels.title(what, name, kind, changed)


def _top(fig, title: str, extra_in: float = 0.0) -> float:
    """The top margin (a fraction) that leaves room for `title`'s lines (~0.2 in each at 12 pt) and extra_in
    inches more (a secondary axis): a fixed fraction clips a second title line."""
    lines = title.count("\n") + 1
    return 1.0 - (0.15 + 0.21 * lines + extra_in) / fig.get_figheight()


def _mark_times(ax, signals: Signals):
    t_p, t_s = _times(signals)
    if math.isfinite(t_p):
        ax.axvline(t_p, color="0.3", ls="--", lw=1.0, label=f"platform start ({t_p:.2f} s)")
    else:
        ax.text(0.01, 0.02, "platform never started", transform=ax.transAxes, color="C3")
    if math.isfinite(t_s) and t_s < signals.t[-1]:
        ax.axvspan(t_s, signals.t[-1], color="0.9", zorder=0, label="analysis window")


def _position_label(scenario_data: Mapping, signals: Signals) -> str:
    kind = metrics.get(scenario_data, "controller.kind", signals.meta.get("controller"))
    s_x = metrics.get(scenario_data, "controller.position_scale", signals.meta.get("position_scale"))
    sx = f"{float(s_x):g}" if finite(s_x) else "s_x"
    if kind == "position":
        return rf"$\alpha\,x_r$ ($\alpha$ = {sx})"
    if kind == "sbc":
        return rf"$(\alpha/\gamma)\,x_r$ (= {sx} $x_r$)"
    return rf"$s_x\,x_r$ ($s_x$ = {sx})"


def _mpl():
    """(Figure, FigureCanvasAgg), imported when a figure is drawn: a run that draws none never loads
    matplotlib (~0.3-0.5 s)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    return Figure, FigureCanvasAgg


def _save(fig: "Figure", path):
    """Write fig as a PNG at path and return the path; with path None, return the Figure (notebooks)."""
    FigureCanvasAgg = _mpl()[1]
    if path is None:
        FigureCanvasAgg(fig)
        return fig
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=_DPI)
    return path


# --------------------------------------------------------------------------- figures
def _time_figure(signals: Signals, scenario_data: Mapping, sig: Signals, curves, ylabel: str, title: str, path,
                 changed: Optional[str] = None):
    """One time-response panel: `curves` are (values, label) drawn over sig.t, the paper's two-curve layout."""
    Figure = _mpl()[0]
    fig = Figure(figsize=(8, 4.2))
    title = _title(signals, scenario_data, title, changed)
    fig.subplots_adjust(**{**_MARGINS, "top": _top(fig, title)})
    ax = fig.add_subplot(1, 1, 1)
    _mark_times(ax, signals)
    for (values, label), color, alpha in zip(curves, ("C0", "C1"), (1.0, 0.85)):
        ax.plot(*_decimate(sig.t, values), color=color, lw=1.0, alpha=alpha, label=label)
    ax.set_xlim(sig.t[0], sig.t[-1])
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return _save(fig, path)


def figure_position(signals: Signals, scenario_data: Mapping, path, summary=None, changed=None) -> Path:
    """Position response (paper Figs. 9-11 a): x_m and s_x x_r (encoders, mm) vs time (s).

    ``scenario_data`` gives controller.kind, controller.position_scale (s_x)
    and name; ``changed``: the run's changes for the title (results/labels.py). Writes a PNG at ``path`` and
    returns it.
    """
    s_x = float(metrics.get(scenario_data, "controller.position_scale", signals.meta.get("position_scale", 1.0)))
    sig = _plot_range(signals)
    x_m = _pick(sig, "x_m_enc", "x_m")
    x_r = _pick(sig, "x_r_enc", "x_r")
    curves = ((1e3 * x_m, r"$x_m$"), (1e3 * s_x * x_r, _position_label(scenario_data, signals)))
    return _time_figure(signals, scenario_data, sig, curves, "position [mm]", "(a) position response", path,
                        changed)


def figure_force(signals: Signals, scenario_data: Mapping, path, summary=None, changed=None) -> Path:
    """Force response (paper Figs. 9-11 b): f_m and -beta f_r (RFOB estimates, N) vs time (s)."""
    beta = float(metrics.get(scenario_data, "controller.force_scale", signals.meta.get("beta", 1.0)))
    sig = _plot_range(signals)
    curves = ((sig["f_m"], r"$f_m$ (RFOB)"), (-beta * sig["f_r"], rf"$-\beta\,f_r$ ($\beta$ = {beta:g}, RFOB)"))
    return _time_figure(signals, scenario_data, sig, curves, "force [N]", "(b) force response", path, changed)


#: The share of a spectrum's power (above the lowest peak frequency) that the FFT axis covers.
CONTENT_POWER = 0.99
#: An FFT axis spanning more than this ratio (top / lowest peak frequency) is logarithmic: broadband content
#: (a random surface: 0.5-50 Hz) reads on it; a sinusoid's 0-5 Hz stays linear, as the paper draws it.
LOG_SPAN = 100.0


def _fft_xmax(f_surf: float, fs: float, spectra_=(), fmin: float = 0.0, f_content: float = math.nan) -> float:
    """The FFT axis' top (Hz): 5 Hz or 5 surface frequencies (the paper's view of a sinusoid), widened to cover
    the content: the frequency below which CONTENT_POWER of each (freqs, amps) in spectra_ lies above fmin
    (the drift below it left out), and f_content (a random surface's v / short_cutoff); at most Nyquist."""
    top = max(5.0, 5.0 * f_surf) if math.isfinite(f_surf) else 5.0
    for freqs, amps in spectra_:
        keep = freqs >= fmin
        power = np.cumsum(np.asarray(amps)[keep] ** 2)
        if power.size and power[-1] > 0:
            top = max(top, 1.1 * float(freqs[keep][np.searchsorted(power, CONTENT_POWER * power[-1])]))
    if math.isfinite(f_content):
        top = max(top, 1.1 * f_content)
    return min(top, 0.5 * fs)


def _content_frequency(scenario_data: Mapping) -> float:
    """The highest frequency (Hz) the surface declares: v / surface.short_cutoff of a random surface; NaN for
    the others (their spectra say it: _fft_xmax)."""
    v = metrics.get(scenario_data, "platform.velocity")
    lc = metrics.get(scenario_data, "surface.short_cutoff")
    if metrics.get(scenario_data, "surface.kind") == "random" and finite(v) and finite(lc) and lc > 0:
        return float(v) / float(lc)
    return math.nan


def _surface_frequency(scenario_data: Mapping) -> float:
    """The surface's characteristic frequency (Hz, blocks/surface.py); NaN when it has none or the
    scenario read back cannot say (a hand-edited scenario.yaml draws without it)."""
    v = metrics.get(scenario_data, "platform.velocity")
    try:
        sp = surface.params(scenario_data)
    except (KeyError, TypeError, ValueError, ArithmeticError):
        return math.nan
    if not (finite(v) and finite(sp.period)) or sp.period <= 0:
        return math.nan
    return surface.temporal_frequency(sp, float(v))


def _plot_oversample(n: int) -> int:
    return max(1, min(PLOT_OVERSAMPLE, PLOT_FFT_MAX // max(n, 1)))


def figure_fft(signals: Signals, scenario_data: Mapping, path, summary=None, changed=None) -> Path:
    """Master-side spectra (paper Figs. 9-11 c): amplitude of x_m (mm) and f_m (N) vs frequency (Hz).

    Spectra are those of :func:`spectra.amplitude_spectrum` over the steady
    window (the whole record, noted in the title, when there is none), drawn
    on a grid PLOT_OVERSAMPLE times finer than the FFT bins (display only); the
    surface frequency v / lambda is a dashed line and each refined peak
    (:func:`spectra.find_peak`) is marked. The frequency axis covers the content (_fft_xmax).
    """
    w = _steady(signals)
    note = ""
    if w is None:
        w, note = signals, " (no steady window: whole record)"
    fs = spectra.sample_rate(w.t)
    fmin = float(metrics.get(scenario_data, "analysis.min_peak_frequency", 0.1))
    f_surf = _surface_frequency(scenario_data)
    Figure = _mpl()[0]
    fig = Figure(figsize=(8, 5.6))
    title = _title(signals, scenario_data, "(c) master-side FFT", changed) + note
    fig.subplots_adjust(hspace=0.25, **{**_MARGINS, "top": _top(fig, title)})
    axes = [fig.add_subplot(2, 1, 1)]
    axes.append(fig.add_subplot(2, 1, 2, sharex=axes[0]))
    series = [(1e3 * _pick(w, "x_m_enc", "x_m"), "master position $x_m$", "amplitude [mm]", "mm", "C0"),
              (np.asarray(w["f_m"]), "master force $f_m$ (RFOB)", "amplitude [N]", "N", "C3")]
    spec = [spectra.amplitude_spectrum(x, fs, _plot_oversample(len(x)), fast_length=True) for x, *_ in series]
    xmax = _fft_xmax(f_surf, fs, spec, fmin, _content_frequency(scenario_data))
    for ax, (x, label, ylabel, unit, color), (freqs, amps) in zip(axes, series, spec):
        keep = freqs <= xmax * 1.05
        ax.plot(freqs[keep], amps[keep], color=color, lw=1.2, label=label)
        try:
            fp, ap = spectra.find_peak(x, fs, fmin)
            ax.plot([fp], [ap], "kv", ms=6, label=f"peak {fp:.3f} Hz, {ap:.3g} {unit}")
        except ValueError:
            pass
        if math.isfinite(f_surf):
            ax.axvline(f_surf, color="0.4", ls="--", lw=1.0, label=f"surface {f_surf:.3g} Hz")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
        ax.set_ylim(bottom=0)
    if xmax / max(fmin, 1e-9) > LOG_SPAN:
        axes[0].set_xscale("log")
        axes[0].set_xlim(fmin, xmax)
    else:
        axes[0].set_xlim(0, xmax)
    axes[1].set_xlabel("frequency [Hz]")
    axes[0].set_title(title, fontsize=10)
    return _save(fig, path)


# --------------------------------------------------------------------------- issue 13: the felt profile
def _spatial_of(signals: Signals, scenario_data: Mapping, profile=None, spatial_result=None):
    """spatial.analyse of the run (given, or computed from `profile` or envelope.run_profile); None without a
    steady window."""
    if spatial_result is not None:
        return spatial_result
    from . import spatial
    _, t_s = _times(signals)
    if not math.isfinite(t_s) or t_s >= signals.t[-1] or any(n not in signals for n in spatial.SIGNALS):
        return None
    prof = profile if profile is not None else envelope.run_profile(scenario_data)
    return spatial.analyse(signals, scenario_data, prof, t_s)


def _no_window(fig: "Figure", path, what: str):
    ax = fig.add_subplot(1, 1, 1)
    ax.text(0.5, 0.5, f"{what}: no steady window (the platform never started) or no x_platform in the log",
            ha="center", va="center")
    ax.set_axis_off()
    return _save(fig, path)


def figure_profile(signals: Signals, scenario_data: Mapping, path, summary=None, profile=None,
                   spatial_result=None, changed=None):
    """The true surface, the tip envelope and the felt profile (um) over platform position (mm), with a zoom
    panel on each defect (true ones in the window, and found ones that match none), docs/felt-profile.md.

    The felt profile is mean-free by definition; it is drawn on the envelope's least-squares line so the
    three overlay. Positions of found defects are lag-corrected (summary reproduction.lag_m)."""
    from . import spatial
    sp = _spatial_of(signals, scenario_data, profile, spatial_result)
    fig = _mpl()[0](figsize=(9, 6.4))
    if sp is None or sp["grid"] is None or sp["grid"]["x"].size < 2:
        return _no_window(fig, path, "felt profile")
    g = sp["grid"]
    x, env = g["x"], g["envelope"]
    base = env - spatial._detrend(x, env)
    felt = g["felt"] + base
    zooms = [t for t in sp["defects_truth"] if t["covered"]]
    zooms += [dd for dd in sp["defects"] if dd.get("true_index") is None]
    zooms = zooms[:4]
    title = _title(signals, scenario_data, "felt profile", changed)
    if math.isfinite(sp["lag_m"]):  # on the first line, after the run's name
        head, nl, rest = title.partition("\n")
        title = head + f" (lag {1e6 * sp['lag_m']:.3g} um)" + nl + rest
    # the legend sits in a strip above the plot (one row): inside, wherever it goes, it covers a crest
    fig.subplots_adjust(left=0.09, right=0.97, bottom=0.09, top=_top(fig, title, 0.3), hspace=0.45, wspace=0.3)
    grid = fig.add_gridspec(2 if zooms else 1, max(1, len(zooms)))
    ax = fig.add_subplot(grid[0, :])
    curves = ((g["height"], "true surface", "0.55", 1.6), (env, "tip envelope", "C0", 1.0),
              (felt, r"felt $-(x_m - \mathrm{trend})/s_x$", "C3", 0.8))
    for z, label, color, lw in curves:
        ax.plot(*_decimate(1e3 * x, 1e6 * z), color=color, lw=lw, label=label)
    for i, dd in enumerate(sp["defects"]):
        ax.axvline(1e3 * dd["position"], color="C2", ls=":", lw=1.0, label="defect found" if i == 0 else None)
    ax.set_xlim(1e3 * x[0], 1e3 * x[-1])
    ax.set_xlabel("platform position x [mm]")
    ax.set_ylabel("height [um]")
    ax.set_title(title, fontsize=10, pad=22)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=4, fontsize=8, frameon=False,
              borderaxespad=0.1)
    shift = sp["lag_m"] if math.isfinite(sp["lag_m"]) else 0.0
    period = float(surface.params(scenario_data).period)
    radius = float(profile["tip_radius"]) if profile is not None else 0.5e-3
    # the zooms show each profile less its own periodic model (spatial.periodic_residual, as the detector
    # sees the felt one), so a defect on a large texture shows
    # (only where there are zooms: three least-squares fits over the whole grid, most of this figure's cost)
    resid = ([spatial.periodic_residual(x, z, period, 2.0 * radius) for z in (g["height"], env, g["felt"])]
             if zooms else [])
    for i, dd in enumerate(zooms):
        zx = fig.add_subplot(grid[1, i])
        half = max(2.0 * dd["width"], 1e-3)
        sel = (x >= dd["position"] - half) & (x <= dd["position"] + half)
        xs = x[sel]
        if xs.size < 2:
            continue
        for z, (_, label, color, lw) in zip(resid[:2], curves[:2]):
            zx.plot(1e3 * xs, 1e6 * z[sel], color=color, lw=lw)
        zx.plot(1e3 * (xs - shift), 1e6 * resid[2][sel], color="C3", lw=0.8)
        zx.axvline(1e3 * dd["position"], color="0.3", ls="--", lw=0.8, label="true position" if i == 0 else None)
        for found in sp["defects"]:
            if abs(found["position"] - dd["position"]) <= half:
                zx.axvline(1e3 * found["position"], color="C2", ls=":", lw=1.2,
                           label="found (lag-corrected)" if i == 0 else None)
        if i == 0:
            zx.legend(loc="upper left", fontsize=6, framealpha=0.6)
        if i == 0:
            zx.set_ylabel("less periodic model [um]", fontsize=8)
        what = dd.get("kind", "found")
        zx.set_title(f"{what} at {1e3 * dd['position']:.2f} mm", fontsize=8)
        zx.set_xlabel("platform position x [mm]", fontsize=8)
        zx.tick_params(labelsize=7)
        zx.grid(True, alpha=0.3)
    return _save(fig, path)


def figure_psd(signals: Signals, scenario_data: Mapping, path, summary=None, profile=None, spatial_result=None,
               changed=None):
    """PSDs (m^2 m, Welch) of the true surface, the envelope and the felt profile over spatial frequency
    (cycles/m, temporal frequency at the drag velocity on the top axis), and the reproduction gain and
    coherence; marked: the tip-radius limit q = 1 / (2 pi sqrt(R A)) at A = sqrt(2) Rq of the true
    surface, the measured reproduction bandwidth, and the linear model's amplification bandwidth / v.

    The true surface's and the envelope's PSDs are taken on the transfer's own segments (the q grid of
    spatial.analyse's transfer), so all three curves are what the computation resolved; a periodic surface's
    fundamental 1/period is marked and the q axis covers it, with a note where it lies below the first bin
    (the segments are shorter than one period: what is drawn there is leakage, not content)."""
    from . import spatial
    sp = _spatial_of(signals, scenario_data, profile, spatial_result)
    fig = _mpl()[0](figsize=(8, 6.4))
    if sp is None or sp["grid"] is None or sp["grid"]["x"].size < 16:
        return _no_window(fig, path, "PSD")
    g, tr = sp["grid"], sp["transfer"]
    v = float(metrics.get(scenario_data, "platform.velocity"))
    nper, how = tr.get("nper", max(8, g["x"].size // spatial.WELCH_SEGMENTS)), tr.get("detrend", "linear")
    q, spec_h = spatial._segments(g["height"], nper, g["dx"], how)  # the transfer's segments (its resolution)
    psd_h = np.mean(np.abs(spec_h) ** 2, axis=0)
    psd_c = np.mean(np.abs(spatial._segments(g["envelope"], nper, g["dx"], how)[1]) ** 2, axis=0)  # the closing
    title = _title(signals, scenario_data, "PSD", changed)
    fig.subplots_adjust(left=0.11, right=0.97, bottom=0.09, top=_top(fig, title, 0.55), hspace=0.12)
    ax = fig.add_subplot(2, 1, 1)
    ax2 = fig.add_subplot(2, 1, 2, sharex=ax)
    k = q > 0
    for y, label, color in ((psd_h, "true surface", "0.55"), (psd_c, "tip envelope", "C0"),
                            (tr["psd_felt"], "felt", "C3")):
        ax.loglog(q[k], np.maximum(y[k], 1e-40), color=color, lw=1.0, label=label)
    marks = []
    rq = (sp["iso"].get("surface") or {}).get("Rq")
    radius = float(profile["tip_radius"]) if profile is not None else \
        float(metrics.get(scenario_data, "replica.tip_radius", math.nan))
    if finite(rq):
        marks.append((spatial.tip_limit_per_m(math.sqrt(2.0) * rq, radius),
                      "tip-radius limit $1/(2\\pi\\sqrt{R A})$, $A = \\sqrt{2}\\,R_q$", "C1", "--"))
    with np.errstate(divide="ignore", invalid="ignore"):
        off = np.flatnonzero(k & (np.abs(np.log10(psd_c / psd_h)) > 0.3))  # factor 2 = 3 dB
    if off.size:
        marks.append((float(q[off[0]]), "envelope leaves the surface by 3 dB (measured)", "C1", ":"))
    marks.append((sp["bandwidth_per_m"], "reproduction bandwidth", "C2", "-"))
    bw_lin = metrics.get(summary or {}, "amplification.bandwidth_hz")
    if finite(bw_lin):
        marks.append((bw_lin / v, "linear model bandwidth / v", "C4", ":"))
    q_lo = float(q[k][0])
    try:
        period = float(surface.params(scenario_data).period)
    except (KeyError, TypeError, ValueError, ArithmeticError):
        period = math.nan
    q_line = 1.0 / period if finite(period) and period > 0 else math.nan
    if finite(q_line):
        marks.append((q_line, f"surface fundamental 1/period = {q_line:.4g} cycles/m", "k", (0, (1, 3))))
        q_lo = min(q_lo, q_line / 1.5)  # the axis covers the line, resolved or not
    for axis in (ax, ax2):
        for qm, label, color, ls in marks:
            if finite(qm) and q_lo <= qm <= q[-1]:
                axis.axvline(qm, color=color, ls=ls, lw=1.0, label=label if axis is ax else None)
    if finite(q_line) and q_line < 0.999 * float(q[k][0]):
        ax.text(0.99, 0.97, f"the fundamental lies below the first resolved bin ({float(q[k][0]):.4g} cycles/m):\n"
                f"segments of {nper * g['dx'] * 1e3:.3g} mm < one period; left of the bins there is no estimate",
                transform=ax.transAxes, ha="right", va="top", fontsize=7, color="C3")
    ax.set_xlim(q_lo, float(q[-1]))
    ax.set_ylabel("PSD [m$^2$ m]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower left", fontsize=7)
    ax2.semilogx(q[k], tr["gain"][k], color="C3", lw=1.0, label="|felt / tip-centre locus|")
    ax2.semilogx(q[k], tr["coherence"][k], color="0.4", lw=0.8, label="coherence")
    ax2.axhspan(10 ** (-3 / 20), 10 ** (3 / 20), color="C2", alpha=0.1, label="+-3 dB")
    ax2.set_ylim(0, 2)
    ax2.set_xlabel("spatial frequency q [cycles/m]")
    ax2.set_ylabel("gain, coherence (-)")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(loc="upper left", fontsize=7)
    top = ax.secondary_xaxis("top", functions=(lambda qq: qq * v, lambda ff: ff / v))
    top.set_xlabel(f"temporal frequency f = v q [Hz] at v = {1e3 * v:g} mm/s")
    ax.set_title(title, fontsize=9, pad=6)  # placed above the top axis (matplotlib moves it there)
    return _save(fig, path)


class RunFigure(NamedTuple):
    """One figure of a run folder: figures/<file>, its report.md section and how it is drawn."""

    file: str        #: file name in figures/ (runfolder.FIGURE_FILES lists every one a run may write)
    heading: str     #: report.md section heading
    alt: str         #: the image's alt text in report.md
    draw: Callable   #: draw(signals, scenario_data, path, summary=None, **context): writes the PNG at path
    context: Tuple[str, ...] = ()  #: what it takes when given: the run's analysis (profile, spatial_result),
    #: the run's changes for its title (changed: results/labels.py)
    cost: float = 1.0  #: its drawing time relative to the others (to share them between processes: forked)


#: The run figures, in report.md's order: write_run, `hapamp report RUN_DIR` (redraw) and report.md's links
#: all read this list; adding a figure is one entry (and its file name in runfolder.FIGURE_FILES).
def _module_function(name: str) -> Callable:
    """A draw function that calls this module's `name` as it is at call time (so figures.figure_X, patched
    or wrapped by a test or a benchmark, is what is drawn)."""
    def draw(signals, scenario_data, path, summary=None, **context):
        return globals()[name](signals, scenario_data, path, summary, **context)
    draw.__name__ = draw.__qualname__ = name
    return draw


# cost: seconds to draw each for the paper run, warm, on a 2-core VM (benchmarks/bench_run.py's figure stages)
RUN_FIGURES = [
    RunFigure("position.png", "(a) Position response", "position response", _module_function("figure_position"),
              ("changed",), cost=0.25),
    RunFigure("force.png", "(b) Force response", "force response", _module_function("figure_force"),
              ("changed",), cost=0.2),
    RunFigure("fft.png", "(c) Master-side FFT", "master-side FFT", _module_function("figure_fft"),
              ("changed",), cost=0.33),
    RunFigure("profile.png", "(d) Felt profile", "felt profile", _module_function("figure_profile"),
              ("profile", "spatial_result", "changed"), cost=0.2),
    RunFigure("psd.png", "(e) Spatial PSD and reproduction", "PSD", _module_function("figure_psd"),
              ("profile", "spatial_result", "changed"), cost=0.5),
]


def draw_figures(out_dir, signals: Signals, scenario_data: Mapping, summary: Optional[Mapping] = None,
                 processes: int = 1, **context) -> list:
    """Draw every RUN_FIGURES entry into out_dir/figures/ (made); returns the paths written. context: the run's
    analysis results a figure may reuse instead of recomputing them (profile, spatial_result; None: computed),
    and `changed`, the run's changes from its scenario file for the titles (labels.describe; None: none).
    processes: 2 shares the figures with a forked child where results.forked.available() (the same files:
    the child is this process); 1 draws them all here."""
    from . import forked
    from .analysis import single_threaded_blas
    fig_dir = Path(out_dir) / runfolder.FIGURES
    fig_dir.mkdir(exist_ok=True)
    wanted = {k for f in RUN_FIGURES for k in f.context}
    # BLAS on one thread as in the analysis (the spatial fits: the same values, no thread wake-ups)
    with single_threaded_blas():
        if "spatial_result" in wanted and context.get("spatial_result") is None:
            # `hapamp report`: the spatial analysis (and its profile) once for every figure that reads it,
            # not once per figure; the very call each figure would make (_spatial_of)
            _, t_s = _times(signals)
            from . import spatial
            if math.isfinite(t_s) and t_s < signals.t[-1] and all(n in signals for n in spatial.SIGNALS):
                if context.get("profile") is None:
                    context["profile"] = envelope.run_profile(scenario_data)
                context["spatial_result"] = _spatial_of(signals, scenario_data, context["profile"])

        def draw(f: RunFigure):
            return f.draw(signals, scenario_data, fig_dir / f.file, summary,
                          **{k: context[k] for k in f.context if context.get(k) is not None})

        forked.run(RUN_FIGURES, draw, [f.cost for f in RUN_FIGURES], lambda f: (fig_dir / f.file).is_file(),
                   processes)
    return [fig_dir / f.file for f in RUN_FIGURES]


# --------------------------------------------------------------------------- compare (Fig. 12)
def _figure_format(path: Path) -> str:
    """The matplotlib format named by path's suffix; ScenarioError for one it cannot write."""
    from matplotlib.backend_bases import FigureCanvasBase

    fmt = path.suffix.lower().lstrip(".")
    supported = FigureCanvasBase.get_supported_filetypes()
    if fmt not in supported:
        raise ScenarioError(path, None, f"--out: unsupported figure format {path.suffix or '(no suffix)'!r}; "
                            f"use one of {', '.join('.' + k for k in sorted(supported))}")
    return fmt


def _save_atomic(fig: "Figure", path: Path, fmt: str) -> Path:
    """Write fig to path through a temporary file beside it (runfolder.write_atomic: never half-written)."""
    FigureCanvasAgg = _mpl()[1]
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    return runfolder.write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=_DPI, format=fmt))


def compare_figure(run_dirs: Sequence, out_path) -> Path:
    """Overlay the master position spectra (mm) of several run folders (paper Fig. 12).

    Each run folder must hold signals.npz, scenario.yaml and summary.json
    (as :func:`write_run` writes them); its spectrum is taken over its steady
    window (summary ``window_start``, else ``meta['t_steady_start']``). The
    legend gives each run's name, the keys whose values differ between the
    runs (their resolved scenario.yaml files; labels.differing), else what
    its scenario.yaml records it changed (labels.read_comment), else its
    folder name, and its peak frequency. Raises ScenarioError naming the
    folder when one is missing or incomplete.
    """
    run_dirs = list(run_dirs)
    if not run_dirs:
        raise ScenarioError(None, None, "compare needs at least one run folder")
    out_path = Path(out_path)
    fmt = _figure_format(out_path)  # before any reading
    if out_path.is_dir():
        raise ScenarioError(out_path, None, "--out is a folder; give a file name such as fig12.png")
    runs = [(Path(d), *runfolder.read_run(d)) for d in run_dirs]
    names = _compare_labels(runs)
    Figure = _mpl()[0]
    fig = Figure(figsize=(8, 4.5))
    fig.subplots_adjust(**_MARGINS)
    ax = fig.add_subplot(1, 1, 1)
    xmax = 0.0
    for i, (d, sig, scen, summ) in enumerate(runs):
        try:
            xmax = max(xmax, _compare_one(ax, i, d, sig, scen, summ, names[i]))
        except (KeyError, ValueError, TypeError, IndexError, AttributeError) as exc:  # a malformed record
            raise ScenarioError(d, None, f"cannot be compared: {why(exc)}") from None
    fmin = min(float(metrics.get(s, "analysis.min_peak_frequency", 0.1)) for _, _, s, _ in runs)
    if xmax / max(fmin, 1e-9) > LOG_SPAN:  # broadband content, as figure_fft draws it
        ax.set_xscale("log")
        ax.set_xlim(fmin, xmax)
    else:
        ax.set_xlim(0, xmax)
    ax.set_ylim(bottom=0)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("master position amplitude [mm]")
    ax.set_title("Master position FFT of several runs (paper Fig. 12)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    try:
        return _save_atomic(fig, out_path, fmt)
    except OSError as exc:
        raise ScenarioError(out_path, None, f"cannot write the figure: {exc.strerror or why(exc)}") from None


def _compare_labels(runs) -> list:
    """Each compared run's legend name: its scenario name, and for runs that share a name the keys whose
    values differ between them (labels.differing over their scenario.yaml files, values as labels.fmt_value,
    at most COMPARE_KEYS); runs with equal keys add what their scenario.yaml records they changed, then their
    folder name, so no two labels are equal. Runs of different scenarios are told apart by name alone."""
    from ..dotted import flatten
    flat = [flatten(scen) for _, _, scen, _ in runs]
    names = [str(summ.get("scenario") or metrics.get(scen, "name", d.name)) for d, _, scen, summ in runs]
    out = []
    for i, name in enumerate(names):
        group = [f for f, n in zip(flat, names) if n == name]
        keys = labels.differing(group) if len(group) > 1 else []
        shown = ", ".join(f"{k}={labels.fmt_value(flat[i].get(k))}" for k in keys[:COMPARE_KEYS])
        shown += f" (+{len(keys) - COMPARE_KEYS} more)" if len(keys) > COMPARE_KEYS else ""
        out.append(name + (f" [{shown}]" if shown else ""))
    for i, (d, _, _, _) in enumerate(runs):
        if out.count(out[i]) > 1:
            try:
                said = labels.read_comment((d / "scenario.yaml").read_text(encoding="utf-8"))
            except OSError:
                said = ""
            if said:
                out[i] += f" [{said}]"
    for i, (d, _, _, _) in enumerate(runs):
        if out.count(out[i]) > 1:
            out[i] += f" ({d.name})"
    return out


#: At most this many differing keys in a compare label (a legend entry is read at a glance).
COMPARE_KEYS = 3


def _compare_one(ax, i: int, d: Path, sig: Signals, scen: Mapping, summ: Mapping, name: str) -> float:
    """Draw one run's master position spectrum on ax; returns its x-axis extent (Hz)."""
    t0 = summ.get("window_start")
    if not finite(t0):
        t0 = sig.meta.get("t_steady_start")
    if not finite(t0) or t0 >= sig.t[-1]:
        raise ScenarioError(d, None, "run has no steady window (the platform never started)")
    w = sig.window(t0)
    fs = spectra.sample_rate(w.t)
    x = 1e3 * _pick(w, "x_m_enc", "x_m")
    freqs, amps = spectra.amplitude_spectrum(x, fs, _plot_oversample(len(x)), fast_length=True)
    fp = metrics.get(summ, "master.position.peak_frequency_hz")
    ap = metrics.get(summ, "master.position.peak_amplitude")
    if not finite(fp):
        fp, ap_mm = spectra.find_peak(x, fs, float(metrics.get(scen, "analysis.min_peak_frequency", 0.1)))
    else:
        ap_mm = 1e3 * float(ap) if finite(ap) else math.nan
    color = f"C{i % 10}"
    fmin = float(metrics.get(scen, "analysis.min_peak_frequency", 0.1))
    x_hi = _fft_xmax(_surface_frequency(scen), fs, [(freqs, amps)], fmin, _content_frequency(scen))
    keep = freqs <= x_hi * 1.05
    ax.plot(freqs[keep], amps[keep], color=color, lw=1.2, label=f"{name}: peak {fp:.3f} Hz")
    if math.isfinite(ap_mm):
        ax.plot([fp], [ap_mm], "v", color=color, ms=6)
    return x_hi
