"""The analysis of a run: its summary (docs/contract.md, "summary.json").

Spectra: hapamp_sim/results/spectra.py (the one estimator every spectral quantity of a run uses).

Summary
-------
:func:`summarize` measures what the paper measured: positions from the
encoders (``x_m_enc``, ``x_r_enc``), forces from the RFOB estimates
(``f_m``, ``f_r``), over the steady window from ``meta['t_steady_start']``
to the end. A ``truth`` block repeats the scale and phase numbers from the
true signals (``x_m``, ``x_r``, ``f_m_true``, ``f_r_true``). NaN (and inf)
values mean "not defined" (e.g. scales on a flat surface) and become
``null`` through :func:`to_jsonable`. hapamp_sim.dotted.flatten turns the nested
summary into ``{"master.position.peak_frequency_hz": ...}`` for CSV tables.
"""
from __future__ import annotations

import math
import sys
from typing import Any, Dict, Mapping, Optional, Tuple

import numpy as np

from ..blocks import surface
from ..errors import ScenarioError, SimulationError
from ..shared import Held
from .spectra import (amplitude_spectrum, dtft, find_peak, relative_response, rms, sample_rate,  # noqa: F401
                      wrap180)  # (amplitude_spectrum, dtft: this module's public API since before spectra.py)

__all__ = [
    "amplitude_spectrum", "dtft", "find_peak", "relative_response", "wrap180", "rms",
    "sample_rate", "summarize", "to_jsonable",
]

#: Minimum number of surface periods the steady window must hold.
MIN_SURFACE_PERIODS = 2.0
#: Minimum number of samples of any analysis window.
MIN_WINDOW_SAMPLES = 8


# --------------------------------------------------------------------------- summary
def _get(d: Mapping, dotted: str, default: Any = KeyError):
    cur: Any = d
    for part in dotted.split("."):
        if not isinstance(cur, Mapping) or part not in cur:
            if default is KeyError:
                raise ScenarioError(None, dotted, "needed by the analysis but missing from the scenario")
            return default
        cur = cur[part]
    return cur


def surface_params(scenario_data: Mapping) -> "surface.Surface":
    """The scenario's lowered surface (blocks/surface.py), or ScenarioError naming the key it lacks."""
    kind = str(_get(scenario_data, "surface.kind"))
    if kind not in surface.KINDS:
        raise ScenarioError(None, "surface.kind", f"{kind!r} is not a surface kind ({' | '.join(surface.KINDS)})")
    try:
        return surface.params(scenario_data)
    except KeyError as e:
        raise ScenarioError(None, f"surface.{e.args[0]}", "needed by the analysis but missing from the scenario") \
            from None


def _require(signals, *names):
    """SimulationError naming every one of `names` the log lacks, in the log's row order
    (loop.layout.SIGNALS; a name not declared there last, as given), whatever order `names` come in."""
    from ..loop.layout import SIGNAL_INDEX

    order = {n: i for i, n in enumerate(names)}
    missing = sorted((n for n in names if n not in signals),
                     key=lambda n: (n not in SIGNAL_INDEX, SIGNAL_INDEX.get(n, order[n])))
    if missing:
        raise SimulationError(f"signals lack {', '.join(missing)}, needed by the analysis")


class Run:
    """The analysis context a summary metric computes from (hapamp_sim.results.metrics).

    Attributes: ``signals`` (the whole log), ``w`` (the steady window), ``scenario`` (the resolved nested
    mapping), ``name``, ``kind`` (controller.kind), ``surface_kind``, ``s_x``, ``beta`` (the configured
    scales), ``v`` (m/s), ``surface`` (the lowered surface, blocks/surface.py), ``fmin`` (Hz), ``textured``
    (has a characteristic frequency), ``f_surf`` (Hz, v / its period, v / lambda for a sinusoid; NaN on a flat
    surface), ``window_start`` (s), ``duration`` (s), ``n`` (samples), ``fs`` (Hz).
    ``peak`` and ``relative`` are cached per signal, so metrics sharing a spectrum compute it once.
    """

    def __init__(self, signals, w, scenario_data: Mapping, **context: Any):
        self.signals, self.w, self.scenario = signals, w, scenario_data
        self.__dict__.update(context)
        self._cache: Dict[tuple, Any] = {}

    def peak(self, name: str) -> Tuple[float, float]:
        """(frequency Hz, amplitude) of the largest peak of window signal `name` (find_peak, fmin)."""
        key = ("peak", name)
        if key not in self._cache:
            self._cache[key] = find_peak(self.w[name], self.fs, self.fmin)
        return self._cache[key]

    def relative(self, num: str, den: str) -> Tuple[float, float]:
        """relative_response of window signals num over den at the surface frequency."""
        key = ("relative", num, den)
        if key not in self._cache:
            self._cache[key] = relative_response(self.w[num], self.w[den], self.fs, self.f_surf)
        return self._cache[key]

    @property
    def profile(self):
        """The realised profile over the travel (blocks.envelope.run_profile: x, height, envelope, ...), once per run."""
        key = ("profile",)
        if key not in self._cache:
            from ..blocks import envelope
            self._cache[key] = envelope.run_profile(self.scenario)
        return self._cache[key]

    rms = staticmethod(rms)
    wrap180 = staticmethod(wrap180)

    @staticmethod
    def mean(x) -> float:
        """Mean of x as a Python float."""
        return float(np.mean(x))


# --------------------------------------------------------------------------- BLAS threads
# The analysis is many matrix-vector products of ~1e4 samples (the DTFT blocks, the spatial fits). OpenBLAS
# threads them by default: on 2 cores that cost 1.5 s of thread wake-ups for a summarize that takes 0.4 s on
# one thread, and the thread count changes the last bits of the results (the summary depended on the
# machine's core count). So the analysis runs with BLAS on one thread, always: threadpoolctl's limit, process
# wide (OpenBLAS's setting is global), reference-counted so that overlapping analyses (api.run's ahead thread,
# a batch worker's threads) restore the caller's setting only when the last one ends.
_BLAS_STATE: Dict[str, Any] = {"controllers": {}}


def _blas_controller():
    """threadpoolctl's controller of the BLAS libraries loaded now; built once per set of them (scipy's own
    OpenBLAS is loaded with scipy.linalg, numba loads it with the kernel), ~20-40 ms a scan."""
    from threadpoolctl import ThreadpoolController
    key = "scipy.linalg" in sys.modules
    ctl = _BLAS_STATE["controllers"].get(key)
    if ctl is None:
        ctl = _BLAS_STATE["controllers"][key] = ThreadpoolController()
    return ctl


_ONE_BLAS_THREAD = Held(lambda: _blas_controller().limit(limits=1, user_api="blas"),
                        lambda limiter: limiter.restore_original_limits())


def single_threaded_blas():
    """Run the body with every loaded BLAS library on one thread (then restore the caller's setting):
    the analysis's results do not depend on the machine's core count, and are faster for it."""
    return _ONE_BLAS_THREAD.held()


def summarize(signals, scenario_data: Mapping, cache: Optional[Dict[tuple, Any]] = None) -> Dict[str, Any]:
    """Summary numbers of one run (the ``summary.json`` content, docs/contract.md).

    Parameters
    ----------
    signals : Signals
        The logged run; needs the signals the registered metrics read (``metrics.needed_signals()``)
        and ``meta['t_steady_start']`` (s).
    scenario_data : mapping
        The resolved nested scenario: name, controller.kind,
        controller.position_scale (s_x), controller.force_scale (beta),
        platform.velocity (m/s), the surface section (surface.kind and the keys its kind needs),
        analysis.min_peak_frequency (Hz, default 0.1).
    cache : dict, optional
        The Run's cache of shared intermediate results (``("linear",)``: run_bandwidths, ``("profile",)``:
        blocks.envelope.run_profile, keyed as the Run computes them): api.run passes one, filled ahead
        with what it computed while the simulation ran, and reads back what the metrics computed
        (the profile surface.npz writes).

    Returns
    -------
    dict, nested (``summary["master"]["position"]["peak_frequency_hz"]``): one entry per metric
    registered in :mod:`hapamp_sim.results.metrics` (except its run metadata, which api.run fills), computed
    from a :class:`Run`, in declaration order. The keys, units and meanings are the registry's; the summary
    key table of docs/contract.md is generated from it.

    Raises
    ------
    SimulationError
        No steady window (t_steady_start missing or NaN: the platform never
        started), a window shorter than 2 surface periods or 8 samples, or
        missing signals.
    ScenarioError
        A needed scenario key is missing.
    """
    name = _get(scenario_data, "name")
    kind = _get(scenario_data, "controller.kind")
    s_x = float(_get(scenario_data, "controller.position_scale"))
    beta = float(_get(scenario_data, "controller.force_scale"))
    v = float(_get(scenario_data, "platform.velocity"))
    surface_kind = str(_get(scenario_data, "surface.kind"))
    fmin = float(_get(scenario_data, "analysis.min_peak_frequency", 0.1))
    # the surface's characteristic frequency v / period (sinusoid: v / lambda); NaN when it has none (flat)
    surf = surface_params(scenario_data)
    f_surf = surface.temporal_frequency(surf, v)
    textured = math.isfinite(f_surf)

    t_start = signals.meta.get("t_steady_start")
    if t_start is None or not isinstance(t_start, (int, float)) or not math.isfinite(t_start):
        raise SimulationError(
            f"scenario {name!r}: no steady window to analyse (t_steady_start = {t_start!r}); "
            "the platform never started, so contact was probably never made")
    if t_start > signals.t[-1]:
        raise SimulationError(
            f"scenario {name!r}: the steady window starts at {t_start:.6g} s, after the run ends "
            f"({signals.t[-1]:.6g} s); lengthen duration")
    from . import metrics

    _require(signals, *metrics.needed_signals())  # those the registered metrics read
    w = signals.window(t_start)
    n = len(w)
    duration = float(w.t[-1] - w.t[0]) if n > 1 else 0.0
    if n < MIN_WINDOW_SAMPLES:
        raise SimulationError(
            f"scenario {name!r}: the steady window from {t_start:.6g} s holds {n} samples; "
            f"at least {MIN_WINDOW_SAMPLES} are needed")
    if textured and duration * f_surf < MIN_SURFACE_PERIODS:
        raise SimulationError(
            f"scenario {name!r}: the steady window ({duration:.4g} s from {t_start:.6g} s) holds "
            f"{duration * f_surf:.3g} surface periods at {f_surf:.4g} Hz; at least "
            f"{MIN_SURFACE_PERIODS:g} are needed (lengthen duration or shorten analysis.settle_time)")
    fs = sample_rate(w.t)

    run = Run(signals, w, scenario_data, name=name, kind=kind, surface_kind=surface_kind, s_x=s_x, beta=beta,
              v=v, surface=surf, fmin=fmin, textured=textured, f_surf=f_surf, window_start=float(w.t[0]),
              duration=duration, n=n, fs=fs)
    if cache is not None:
        run._cache = cache
    out: Dict[str, Any] = {}
    with single_threaded_blas():  # results independent of the core count (see single_threaded_blas)
        for m in metrics.registered():
            if not m.run_meta:  # run metadata (wall_time_s, engine) is api.run's to fill
                metrics.put(out, m.key, m.compute(run))
    return out


# --------------------------------------------------------------------------- helpers

def to_jsonable(obj: Any) -> Any:
    """Copy of a nested summary that ``json.dumps(allow_nan=False)`` accepts.

    NaN and infinities become None (JSON null); NumPy scalars and arrays
    become Python numbers and lists; tuples become lists.
    """
    if isinstance(obj, Mapping):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        return f if math.isfinite(f) else None
    return obj
