"""Python API: load a scenario, run it, get signals and summary back as objects.

    import hapamp_sim as hs
    sc = hs.load_scenario("scenarios/paper/sbc_surface1.yaml", overrides={"duration": 8})
    res = hs.run(sc)                  # in memory
    res = hs.run(sc, out="runs/sbc")  # and a run folder (scenario.yaml, summary.json, signals, figures, report)
    res.summary["position_scale_realized"], res.signals["x_m"], res.plot()

The CLI (`hapamp run`) is a thin layer over `run`.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from . import simulate
from .signals import Signals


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
        from . import report
        d = self.scenario.data
        return (report.figure_position(self.signals, d, None), report.figure_force(self.signals, d, None),
                report.figure_fft(self.signals, d, None))


def signals_from_loop(setup: simulate.LoopSetup, res: simulate.LoopResult) -> Signals:
    """Wrap a loop's raw log as a self-describing Signals object."""
    d, cp = setup.d, setup.cp
    data = {name: np.ascontiguousarray(res.log[:, i]) for i, (name, _, _) in enumerate(simulate.SIGNALS)}
    units = {name: unit for name, unit, _ in simulate.SIGNALS}
    units["t"] = "s"
    desc = {name: text for name, _, text in simulate.SIGNALS}
    t0 = res.t_platform_start
    meta = {
        "scenario": d["name"], "controller": d["controller"]["kind"],
        "contact_model": d["contact"]["model"],
        "t_platform_start": float(t0),
        "t_steady_start": float(t0 + d["analysis"]["settle_time"]),
        "control_period": setup.period, "log_period": setup.period * setup.decimation,
        "alpha": cp.alpha, "beta": cp.beta, "gamma": cp.gamma,
        "position_scale": d["controller"]["position_scale"],
    }
    return Signals(res.t, data, units, descriptions=desc, meta=meta)


def simulate_scenario(scenario) -> tuple[Signals, float]:
    """Run the closed loop of a scenario; returns (signals, wall time in s)."""
    setup = simulate.prepare(scenario)
    t0 = time.perf_counter()
    res = simulate.run_reference(setup)
    wall = time.perf_counter() - t0
    return signals_from_loop(setup, res), wall


def run(scenario, out=None, progress=False, overwrite=False) -> RunResult:
    """Simulate a scenario, analyse it and (if `out` is given) write the run folder atomically.

    scenario: a Scenario (see load_scenario); out: run folder path or None.
    Raises SimulationError (e.g. SimulationDiverged) for a run that cannot complete;
    nothing is written in that case.
    """
    from . import analysis, report
    signals, wall = simulate_scenario(scenario)
    summary = analysis.summarize(signals, scenario.data)
    summary["wall_time_s"] = wall
    out_dir = None
    if out is not None:
        out_dir = Path(report.write_run(Path(out), scenario.to_yaml(), signals, summary,
                                        write_mat=bool(scenario.data["log"]["mat"]), overwrite=overwrite))
    return RunResult(scenario=scenario, signals=signals, summary=summary, out_dir=out_dir, wall_time_s=wall)
