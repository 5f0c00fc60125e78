"""Shared fixtures: a minimal valid scenario and the repository paths."""
from __future__ import annotations

from pathlib import Path

from hapamp_sim.config.scenario import Scenario

REPO = Path(__file__).resolve().parents[1]
PAPER = REPO / "scenarios" / "paper"

# The smallest scenario the schema accepts: the spec's required keys, paper values.
MINIMAL = {
    "name": "minimal", "duration": 10.0, "timestep": 35e-6, "seed": 0,
    "controller": {"kind": "sbc", "position_scale": 3.0, "force_scale": 3.0, "kp": 1500.0, "kd": 1000.0,
                   "cf": 1.0},
    "surface": {"kind": "sinusoid", "amplitude": 0.3e-3, "wavelength": 10e-3},
    "platform": {"velocity": 5e-3},
    "master": {"mass": 0.643}, "replica": {"mass": 0.106},
    "contact": {"model": "analytic"},
}


# MINIMAL as a scenario file: plain YAML flow style, 5e-3-style numbers included on purpose.
MINIMAL_YAML = """\
name: minimal
duration: 10
timestep: 35e-6
seed: 0
controller: {kind: sbc, position_scale: 3, force_scale: 3, kp: 1500, kd: 1000,
             cf: 1}
surface: {kind: sinusoid, amplitude: 0.3e-3, wavelength: 10e-3}
platform: {velocity: 5e-3}
master: {mass: 0.643}
replica: {mass: 0.106}
contact: {model: analytic}
"""


def copy_package(tmp_path: Path) -> Path:
    """A copy of the package (with its models) under tmp_path/pkg, to be put first on PYTHONPATH: the folder."""
    import shutil
    pkg = tmp_path / "pkg"
    ignore = shutil.ignore_patterns("__pycache__")
    shutil.copytree(REPO / "hapamp_sim", pkg / "hapamp_sim", ignore=ignore)
    shutil.copytree(REPO / "models", pkg / "hapamp_sim" / "models", ignore=ignore)
    return pkg


def shortest_run_json() -> str:
    """MINIMAL at the shortest run the scenario checks accept (start + 2 surface periods: 0.05 + 2 * 3 mm /
    20 mm/s = 0.35 s), as JSON for a child process."""
    import json
    return json.dumps(dict(MINIMAL, duration=0.4, platform={"velocity": 20e-3, "start": "time", "start_time": 0.05},
                           analysis={"settle_time": 0.0},
                           surface={"kind": "sinusoid", "amplitude": 0.3e-3, "wavelength": 3e-3}))


#: F_r^ref of the paper (section V-A) for a MINIMAL switched to the force or position law (SBC has none)
FORCE_REFERENCE = 0.8


def make_scenario(**overrides) -> Scenario:
    """MINIMAL with dotted-key overrides given as keyword arguments (dots written as '__'); switched to the
    force or position law it gets the paper's F_r^ref unless the overrides give one."""
    sc = Scenario.from_dict(MINIMAL)
    if overrides:
        over = {k.replace("__", "."): v for k, v in overrides.items()}
        if over.get("controller.kind") in ("force", "position"):
            over.setdefault("controller.replica_force_reference", FORCE_REFERENCE)
        sc = sc.with_overrides(over)
    return sc




def one_error(capsys, argv, *needles):
    """cli.main(argv) exits 2 with exactly one stderr line, "error: ...", no traceback, holding every needle;
    returns that line."""
    from hapamp_sim import cli
    rc = cli.main([str(a) for a in argv])
    cap = capsys.readouterr()
    lines = cap.err.splitlines()
    assert rc == 2, cap.err
    assert len(lines) == 1 and lines[0].startswith("error: "), lines
    assert "Traceback" not in cap.err + cap.out
    for n in needles:
        assert n in lines[0], lines[0]
    return lines[0]


class _Window(dict):
    """A logged window as felt_grid reads it: w.t and w[name]."""

    def __init__(self, t, **sig):
        super().__init__(sig)
        self.t = t


class LoggedSignals:
    """A logged run as spatial.analyse and felt_grid read it (signals.window(t_start)), from arrays: for tests that
    give the master a known motion (e.g. one that follows the tip centre exactly)."""

    def __init__(self, t, **sig):
        self._w = _Window(t, **sig)

    def window(self, t_start):
        k = self._w.t >= t_start
        return _Window(self._w.t[k], **{n: v[k] for n, v in self._w.items()})
