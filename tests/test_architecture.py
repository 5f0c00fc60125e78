"""The package's layering: configuration and the blocks' declarations import without the heavy stack.

`hapamp validate` and a batch's parent read the scenario and what the blocks declare (kinds, signals,
their own checks) without loading numpy, numba or MuJoCo; only the loop, the MuJoCo model and the
results need them. `jitable` marks functions without importing numba (`jit.enable` registers them).
"""
from __future__ import annotations

import json
import pkgutil
import subprocess
import sys

import hapamp_sim.blocks

HEAVY = ("numpy", "numba", "mujoco", "scipy", "matplotlib")
#: the blocks' MuJoCo half: the MJCF build of the three mechanisms
NEEDS_MUJOCO = {"hapamp_sim.blocks.model"}


def _loaded_after(*modules):
    code = ("import importlib, json, sys\n"
            f"for m in {list(modules)!r}: importlib.import_module(m)\n"
            f"print(json.dumps(sorted(m for m in {HEAVY!r} if m in sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_blocks_and_config_import_without_numpy_numba_or_mujoco():
    blocks = [f"hapamp_sim.blocks.{m.name}" for m in pkgutil.iter_modules(hapamp_sim.blocks.__path__)]
    light = [m for m in blocks if m not in NEEDS_MUJOCO]
    assert "hapamp_sim.blocks.controllers" in light and "hapamp_sim.blocks.surface" in light
    assert _loaded_after(*light, "hapamp_sim.config.scenario", "hapamp_sim.config.sweep",
                         "hapamp_sim.jit", "hapamp_sim.loop.layout", "hapamp_sim.loop.sequencer") == []


def test_the_compiled_path_registers_what_was_marked_before_and_after_it():
    code = ("from hapamp_sim import jit\n"
            "from hapamp_sim.blocks import sensors\n"
            "import numba\n"
            "from hapamp_sim.loop import fastloop\n"
            "@jit.jitable\n"
            "def later(x):\n"
            "    return sensors.encoder_count(x, 1e-3, 0.0) + 1.0\n"
            "@numba.njit\n"
            "def k(x):\n"
            "    return later(x)\n"
            "print(k(0.0105), later(0.0105))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    compiled, plain = out.stdout.split()
    assert compiled == plain == "11.0"
