"""A replay's cost against the full simulation of the same scenario, per control step and end to end.

    python benchmarks/bench_replay.py [SCENARIO.yaml] [--rounds 7]

For the scenario (default: the 20 s SBC paper scenario), logged every control period: its recording is made
once (recording.from_signals, as `hapamp record` does), then, in alternating rounds (the median of the per-round
ratios is the figure of merit: this 2-core VM's timing noise is large):
- the compiled closed loop of the full simulation, per control step;
- the compiled closed loop of its replay (`replica.source: recording`), per control step;
- bare mj_step of the composed model (master, replica arm, platform) and of a master-only model (one slide
  joint of the master's mass) per step: the physics share a master-only replay could save;
then end to end (`api.run`, figures off, in memory) of both, alternated, the fastest of each. Timings are measured here, never asserted by tests.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

REPO = Path(__file__).resolve().parents[1]

MASTER_ONLY = """<mujoco><option timestep="{h}" integrator="implicitfast"/>
<worldbody><body><joint name="x" type="slide" axis="1 0 0"/><geom type="box" size=".02 .02 .02" mass="{m}"/></body>
</worldbody><actuator><motor joint="x" gear="1"/></actuator></mujoco>"""


def _bare(model, n: int) -> float:
    """Seconds per mj_step, MuJoCo's profiling timers off as the loops run (loop/mjtimer.py)."""
    from hapamp_sim.loop import mjtimer
    data = mujoco.MjData(model)
    with mjtimer.off():
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, nstep=n)
        return (time.perf_counter() - t0) / n


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenario", nargs="?", default=str(REPO / "scenarios/paper/sbc_surface1.yaml"))
    ap.add_argument("--rounds", type=int, default=7)
    args = ap.parse_args(argv)
    import hapamp_sim as hs
    from hapamp_sim import recording
    from hapamp_sim.loop import engines, fastloop, simulate

    sc = hs.load_scenario(args.scenario, overrides={"log.decimation": 1})
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        orig = hs.run(sc)
        t_full_e2e = time.perf_counter() - t0
        path = Path(tmp) / "rec.npz"
        recording.write(recording.from_signals(orig.signals, sc.data, args.scenario), path)
        rp = sc.with_overrides({"replica.source": "recording", "replica.recording": str(path)})
        full, replay = simulate.prepare(sc), simulate.prepare(rp)
        fastloop.load(full)
        fastloop.load(replay)
        n = full.n_steps
        m_only = mujoco.MjModel.from_xml_string(MASTER_ONLY.format(h=sc["timestep"], m=sc["master.mass"]))
        ratios, t_f, t_r, b_full, b_master = [], [], [], [], []
        for k in range(args.rounds):
            order = [("full", full), ("replay", replay)]
            if k % 2:
                order.reverse()
            got = {}
            for name, setup in order:
                t0 = time.perf_counter()
                engines.run_loop(setup, "compiled")
                got[name] = (time.perf_counter() - t0) / n
            t_f.append(got["full"])
            t_r.append(got["replay"])
            ratios.append(got["replay"] / got["full"])
            b_full.append(_bare(full.model, n * full.n_sub) * full.n_sub)
            b_master.append(_bare(m_only, n * full.n_sub) * full.n_sub)
        e2e = {"full": [t_full_e2e], "replay": []}  # the first full run also warmed the analysis: alternate
        for name in ("replay", "full", "replay"):
            t0 = time.perf_counter()
            r = hs.run(rp if name == "replay" else sc)
            e2e[name].append(time.perf_counter() - t0)
            if name == "replay":
                rep = r
        t_full_e2e, t_rep_e2e = min(e2e["full"]), min(e2e["replay"])
        same = all(np.array_equal(rep.signals[s], orig.signals[s]) for s in orig.signals.names)
    us = 1e6
    print(f"scenario {sc.name}: {n} control steps of {sc['control_period'] * us:.3g} us, {args.rounds} rounds")
    print(f"compiled loop, full simulation:  {statistics.median(t_f) * us:.3f} us/step (fastest {min(t_f) * us:.3f})")
    print(f"compiled loop, replay:           {statistics.median(t_r) * us:.3f} us/step (fastest {min(t_r) * us:.3f})")
    print(f"replay / full (median of the per-round ratios): {statistics.median(ratios):.3f}")
    print(f"bare mj_step, composed model:    {statistics.median(b_full) * us:.3f} us/step")
    print(f"bare mj_step, master-only model: {statistics.median(b_master) * us:.3f} us/step")
    print(f"end to end (api.run, in memory, figures off; fastest of 2): full {t_full_e2e:.2f} s, "
          f"replay {t_rep_e2e:.2f} s")
    print(f"self-replay bit for bit: {same}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
