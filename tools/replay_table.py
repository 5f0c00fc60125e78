"""Replay against full re-simulation on the paper scenarios at s_x = beta = 1, 3, 5 (docs/replay.md's table).

    python tools/replay_table.py [--duration S] [--out FILE.md]

For each paper scenario: run it at its own scales (s_x = beta = 3) logged every control period, make its
recording (recording.from_signals, as `hapamp record` does), then at s_x = beta = 1, 3, 5 both re-simulate the
whole rig and replay the recording to the master; print the re-simulation's realised position and force scales
and amplified perception margin, the replay's differences from them (scales relative, phases in degrees, margin in
dB), the rms differences of the master's felt signals and of the replica's true position and force between the two (the replay's replica is the
s = 3 session: it never felt the new master), and whether the s = 3 replay (a self-replay) is bit for bit the run.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper"
FILES = ("sbc_surface1.yaml", "sbc_surface2.yaml", "position_surface1.yaml", "force_surface1.yaml")
KEYS = ("position_scale_realized", "position_phase_deg", "force_scale_realized", "force_phase_deg",
        "perception.amplified.margin_db")
SCALES = (1.0, 3.0, 5.0)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=None, help="override the scenarios' duration (s)")
    ap.add_argument("--out", help="also write the markdown table here")
    args = ap.parse_args(argv)
    import hapamp_sim as hs
    from hapamp_sim import recording
    from hapamp_sim.results.metrics import get

    rows = ["| scenario | s_x = beta | position scale | replay - re-sim | force scale | replay - re-sim | "
            "phase x, f: replay - re-sim (deg) | amplified margin (dB) | replay - re-sim (dB) | master x_m_enc, f_m: "
            "rms(replay - re-sim) | replica x_r, f_r_true: rms(replay - re-sim) |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    checks = []

    def rel(a, b):
        return f"{(a - b) / abs(b):+.2e}" if a is not None and b else "n/a"

    def dif(a, b, fmt="{:+.2e}"):
        return fmt.format(a - b) if a is not None and b is not None else "n/a"

    def rms(a, b):
        return float(np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2)))
    with tempfile.TemporaryDirectory() as tmp:
        for f in FILES:
            base = {"log.decimation": 1}
            if args.duration:
                base["duration"] = args.duration
            t0 = time.perf_counter()
            orig = hs.run(hs.load_scenario(PAPER / f, overrides=base))
            rec = recording.from_signals(orig.signals, orig.scenario.data, f)
            path = Path(tmp) / (Path(f).stem + ".npz")
            recording.write(rec, path)
            for s in SCALES:
                scales = {"controller.position_scale": s, "controller.force_scale": s}
                full = orig if s == 3.0 else hs.run(hs.load_scenario(PAPER / f, overrides={**base, **scales}))
                rep = hs.run(hs.load_scenario(PAPER / f, overrides={**base, **scales, "replica.source": "recording",
                                                                      "replica.recording": str(path)}))
                if s == 3.0:
                    same = all(np.array_equal(rep.signals[n], orig.signals[n]) for n in orig.signals.names)
                    checks.append(f"{Path(f).stem}: self-replay bit for bit: {same}")
                a = {k: get(rep.summary, k) for k in KEYS}
                b = {k: get(full.summary, k) for k in KEYS}
                rows.append(
                    f"| {Path(f).stem} | {s:g} | {b[KEYS[0]]:.4g} | {rel(a[KEYS[0]], b[KEYS[0]])} | {b[KEYS[2]]:.4g} | "
                    f"{rel(a[KEYS[2]], b[KEYS[2]])} | {dif(a[KEYS[1]], b[KEYS[1]], '{:+.3f}')}, "
                    f"{dif(a[KEYS[3]], b[KEYS[3]], '{:+.3f}')} | {b[KEYS[4]]:.3f} | "
                    f"{dif(a[KEYS[4]], b[KEYS[4]], '{:+.3f}')} | "
                    f"{rms(rep.signals['x_m_enc'], full.signals['x_m_enc']) * 1e6:.3g} um, "
                    f"{rms(rep.signals['f_m'], full.signals['f_m']) * 1e3:.3g} mN | "
                    f"{rms(rep.signals['x_r'], full.signals['x_r']) * 1e6:.3g} um, "
                    f"{rms(rep.signals['f_r_true'], full.signals['f_r_true']) * 1e3:.3g} mN |")
            print(f"{f}: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    text = "\n".join(rows) + "\n\n" + "\n".join(checks) + "\n"
    print(text)
    if args.out:
        Path(args.out).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
