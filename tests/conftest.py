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
                   "cf": 1.0, "replica_force_reference": 0.8},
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
controller: {kind: sbc, position_scale: 3, force_scale: 3, kp: 1500, kd: 1000, cf: 1,
             replica_force_reference: 0.8}
surface: {kind: sinusoid, amplitude: 0.3e-3, wavelength: 10e-3}
platform: {velocity: 5e-3}
master: {mass: 0.643}
replica: {mass: 0.106}
contact: {model: analytic}
"""


def make_scenario(**overrides) -> Scenario:
    """MINIMAL with dotted-key overrides given as keyword arguments (dots written as '__')."""
    sc = Scenario.from_dict(MINIMAL)
    if overrides:
        sc = sc.with_overrides({k.replace("__", "."): v for k, v in overrides.items()})
    return sc


