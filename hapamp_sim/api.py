"""Python API: load a scenario, run it, get signals and summary back as objects.

    import hapamp_sim as hs
    sc = hs.load_scenario("scenarios/paper/sbc_surface1.yaml", overrides={"duration": 8})
    res = hs.run(sc)                  # in memory
    res = hs.run(sc, out="runs/sbc")  # and a run folder (scenario.yaml, summary.json, signals, figures, report)
    res.summary["position_scale_realized"], res.signals["x_m"], res.plot()

The CLI (`hapamp run`) is a thin layer over `run`.
"""
from __future__ import annotations

import importlib
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from .blocks import controllers as ctl
from .loop import ENGINES, engines, simulate
from .results.signals import Signals


@dataclass(frozen=True)
class RunResult:
    """One finished run: the scenario, its logged signals, the summary dict,
    the run folder (None if not written) and the simulation wall time (s)."""

    scenario: object
    signals: Signals
    summary: dict
    out_dir: Optional[Path]
    wall_time_s: float

    def plot(self):
        """The paper-style figures (position, force, FFT) as matplotlib Figures, for notebooks."""
        from .results import figures
        d = self.scenario.data
        return (figures.figure_position(self.signals, d, None), figures.figure_force(self.signals, d, None),
                figures.figure_fft(self.signals, d, None))


def signals_from_loop(setup: simulate.LoopSetup, res: simulate.LoopResult, engine: str = "reference") -> Signals:
    """Wrap a loop's raw log as a self-describing Signals object."""
    d = setup.d
    law = ctl.law_of(d)
    rows = setup.signals
    data = {name: res.log[i] for i, (name, _, _) in enumerate(rows)}  # rows: no copy
    units = {name: unit for name, unit, _ in rows}
    units["t"] = "s"
    desc = {name: text for name, _, text in rows}
    t0 = res.t_platform_start
    meta = {
        "scenario": d["name"], "controller": d["controller"]["kind"],
        "contact_model": d["contact"]["model"],
        "t_platform_start": float(t0),
        "t_steady_start": float(t0 + d["analysis"]["settle_time"]),
        "control_period": setup.period, "log_period": setup.period * setup.decimation,
        **(law.scales(d) if law.scales is not None else {}),
        "position_scale": d["controller"]["position_scale"],
        "engine": engine,
    }
    _channel_signals(setup, len(res.t), data, units, desc)
    return Signals(res.t, data, units, descriptions=desc, meta=meta, copy=False)


def _channel_signals(setup: simulate.LoopSetup, n_log: int, data: dict, units: dict, desc: dict) -> None:
    """Add each side's delivered-sample age and lost flag (blocks/netem.py `delivery`) at the logged periods,
    for a non-empty chain of built-in effects: names after the receiving side (`channel_age_r`: what the
    replica received through master_to_replica). None for the ideal channel: its signals are as they were."""
    import numpy as np
    from .blocks import netem
    for direction, side, who in (("mr", "r", "replica"), ("rm", "m", "master")):
        chain = getattr(setup.cp.channel, direction)
        if not chain:
            continue
        try:
            seq = netem.delivered(chain, setup.n_steps)
        except ValueError:  # a plug-in effect: its receiver is not known here
            continue
        got = netem.delivery(seq, setup.period)
        k = np.minimum(np.arange(n_log) * setup.decimation, setup.n_steps - 1)
        data[f"channel_age_{side}"] = got["age_s"][k]
        data[f"channel_lost_{side}"] = got["lost"][k].astype(np.float64)
        units[f"channel_age_{side}"], units[f"channel_lost_{side}"] = "s", ""
        desc[f"channel_age_{side}"] = f"age of the sample the {who} received (NaN: zeros, nothing yet)"
        desc[f"channel_lost_{side}"] = f"1 where the {who} received no new sample that period (lost, late, dropped)"


def resolve_engine(engine: str = "auto") -> str:
    """'compiled' (numba kernel) or 'reference' (plain Python); 'auto' picks compiled when numba is there."""
    from .loop import fastloop
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")
    if engine == "auto":
        return "compiled" if fastloop.available() else "reference"
    return engine


def simulate_scenario(scenario, engine: str = "auto", before_loop=None, progress=None) -> tuple[Signals, float]:
    """Run the closed loop of a scenario; returns (signals, wall time of the loop in s).

    engine: 'compiled', 'reference' or 'auto'; both paths give the same signals to the last bit. The compiled
    kernel is loaded before the clock starts (fastloop.load: numba's one-off load is not simulation).
    before_loop: called with no arguments just before the loop starts (the model built, the kernel loaded).
    progress: called between the loop's slices (about every 0.15 s of wall time, and once at the end) as
    progress(simulated_s, duration_s, wall_s): simulated seconds so far, in all, and the loop's wall seconds so
    far. Default: the reporter of an enclosing `hapamp_sim.progress.reporting` section (the CLI's), else none.
    """
    if progress is None:
        from . import progress as progress_mod
        progress = progress_mod.current()
    engine = resolve_engine(engine)
    setup = simulate.prepare(scenario)
    if engine == "compiled":
        from .loop import fastloop
        fastloop.load(setup)
    if before_loop is not None:
        before_loop()
    t0 = time.perf_counter()
    res = engines.run_loop(setup, engine, progress=progress)
    wall = time.perf_counter() - t0
    signals = signals_from_loop(setup, res, engine)
    return signals, wall


def _check_out(out: Path, overwrite: bool) -> None:
    """write_run's own refusal, made before the simulation instead of after it."""
    from .results.runfolder import check_target
    check_target(out, overwrite)


def _scenario_only(scenario, cache: dict, profile: bool) -> None:
    """What a run's analysis and folder need from the scenario alone (no signals), into the Run cache of
    analysis.summarize: the linear bandwidths (metrics' ("linear",)) and, for a folder, the realised
    profile (("profile",)). Run on a thread while the compiled kernel (nogil) simulates; the very functions
    and arguments the metrics would call, so the values are the same. Where NumPy meets a floating-point
    error on the way (it would warn), nothing is kept: the metrics compute it again on the main thread,
    after a simulation that completed, and warn as they always did (a diverging run warns of nothing but
    its divergence). NumPy's error state is per thread (a context variable), so this changes nothing else."""
    import numpy as np

    from .linear.analysis import run_bandwidths
    from .results.analysis import single_threaded_blas
    errors: list = []
    got = {}
    # BLAS on one thread as in analysis.summarize, so these values are the same computed here or there
    with single_threaded_blas(), np.errstate(all="call", call=lambda kind, flag: errors.append(kind)):
        got[("linear",)] = run_bandwidths(scenario.data)
        if profile:
            from .blocks import envelope
            got[("profile",)] = envelope.run_profile(scenario.data)
    if not errors:
        cache.update(got)


def run(scenario, out=None, overwrite=False, engine: str = "auto", figures: bool = True,
        figure_processes: int = 1, progress=None) -> RunResult:
    """Simulate a scenario, analyse it and (if `out` is given) write the run folder atomically.

    scenario: a Scenario (see load_scenario); out: run folder path or None;
    engine: 'auto' (compiled when numba is installed), 'compiled' or 'reference';
    figures: draw the run folder's figures (False: none, matplotlib not imported; `hapamp report` draws
    them later); figure_processes: 2 draws them on this process and a forked child (Linux, two CPUs:
    results.forked; `hapamp run` does), 1 all here (the default: a notebook's kernel has threads of its own);
    progress: progress(simulated_s, duration_s, wall_s) between the loop's slices (see simulate_scenario).
    Raises SimulationError (e.g. SimulationDiverged) for a run that cannot complete;
    nothing is written in that case. An existing `out` that may not be replaced (it exists and
    `overwrite` is false, or it is not a complete run folder: hapamp_sim.results.runfolder) raises
    FileExistsError before simulating.
    """
    if out is not None:
        _check_out(Path(out), overwrite)
    # The compiled kernel releases the GIL: meanwhile compute what needs the scenario only (the linear
    # bandwidths, the realised profile) and import the figure stack (matplotlib, ~0.5 s) where figures
    # are drawn, instead of after the simulation. A failure there is left to the analysis to raise again.
    cache: dict = {}

    def ahead():
        try:
            _scenario_only(scenario, cache, out is not None)
        except Exception:  # noqa: BLE001 - the metrics compute it again and raise (or record) it themselves
            cache.clear()
        if out is not None and figures:
            importlib.import_module("hapamp_sim.results.report")
            importlib.import_module("matplotlib.figure")
            importlib.import_module("matplotlib.backends.backend_agg")
    # started once the kernel is loaded: numba's load holds the GIL, the loop does not. Not beside the
    # reference loop, which holds the GIL itself: nothing would overlap, and the thread, starved, would still
    # be running when a signal comes (the exit then waits for it: ~0.2-0.5 s instead of ~0.02 s)
    prefetch = threading.Thread(target=ahead, daemon=True)
    overlap = resolve_engine(engine) == "compiled"
    interrupted = False
    try:
        signals, wall = simulate_scenario(scenario, engine, before_loop=prefetch.start if overlap else None,
                                          progress=progress)
    except KeyboardInterrupt:  # Ctrl-C / SIGTERM: stop now, not after the thread's imports (up to a second);
        interrupted = True  # the daemon thread writes nothing, and what it computes is dropped with `cache`
        raise
    finally:
        if prefetch.ident is not None and not interrupted:
            prefetch.join()
    from .results import analysis
    summary = analysis.summarize(signals, scenario.data, cache=cache)
    # run metadata, declared in the metrics registry (results/metrics.py run_metadata), filled here
    summary["wall_time_s"] = wall
    summary["engine"] = signals.meta["engine"]
    out_dir = None
    if out is not None:
        from .results import report
        text, plugin_files = scenario.to_yaml(), {}
        if scenario["plugins"]:  # the folder keeps a copy of each plug-in, and its scenario.yaml names the copies
            from .config.plugins import folder_yaml
            text, plugin_files = folder_yaml(scenario)
        from .results import labels  # the keys that make this run differ from its file, for the figures' titles
        text = labels.with_comment(text, labels.changes(scenario))
        out_dir = Path(report.write_run(Path(out), text, signals, summary, plugins=plugin_files,
                                        write_mat=bool(scenario.data["log"]["mat"]), overwrite=overwrite,
                                        write_recording=bool(scenario.data["log"]["recording"]),
                                        figures=figures, profile=cache.get(("profile",)),
                                        spatial_result=cache.get(("spatial",)),
                                        figure_processes=figure_processes))
    return RunResult(scenario=scenario, signals=signals, summary=summary, out_dir=out_dir, wall_time_s=wall)


def linear_model(scenario):
    """The scenario's linearised closed loop (spec section 9) as a python-control StateSpace: discrete at the
    control period, with named states, inputs (surface_height m, surface_rate m/s, operator_force N) and
    outputs (x_m, x_r m; f_m_hat, f_r_hat N ...). hapamp_sim.linear.build gives the numpy matrices."""
    from .linear.outputs import state_space
    return state_space(scenario)


def load_linear(path):
    """A `hapamp linear` folder's linear.npz (the folder or the file) back as a python-control StateSpace."""
    from .linear.outputs import load_npz
    p = Path(path)
    return load_npz(p / "linear.npz" if p.is_dir() else p)
