"""Who may import whom (issue 10, "split by job"): an AST scan of every module of hapamp_sim.

- nothing imports the CLI module except the `__main__` modules (the cli <-> batch loop is gone: both reach
  the exit-status rules through hapamp_sim.exits);
- the loaders (config.sweep, identify) use the shared YAML helpers by public names: no underscore name is
  imported from another module;
- the engine list is written once (loop.ENGINES);
- the batch package's modules and the light modules import without the heavy stack, and the process
  pool's entry points are module-level functions (picklable by reference).
"""
from __future__ import annotations

import ast
import json
import pickle
import subprocess
import sys

from package_scan import imports as _imports, modules as _modules

HEAVY = ("numpy", "numba", "mujoco", "scipy", "matplotlib")


def test_the_scan_sees_the_package():
    names = {n for n, _, _ in _modules()}
    assert {"hapamp_sim.cli", "hapamp_sim.batch", "hapamp_sim.batch.case", "hapamp_sim.config.yamlio",
            "hapamp_sim.results.runfolder", "hapamp_sim.__main__", "hapamp_sim.batch.__main__"} <= names


def test_only_main_modules_import_the_cli():
    offenders = []
    for name, path, tree in _modules():
        if path.name == "__main__.py":
            continue
        for mod, _ in _imports(name, path, tree):
            if mod == "hapamp_sim.cli":
                offenders.append(name)
    assert offenders == []
    # and the batch's own command does not reach it at call time either
    code = ("import sys; from hapamp_sim import batch\n"
            "assert batch.main(['--help']) == 0\n"
            "print('cli loaded:', 'hapamp_sim.cli' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.startswith("usage: hapamp batch "), out.stdout + out.stderr
    assert out.stdout.strip().endswith("cli loaded: False")


def test_python_m_batch_and_hapamp_batch_share_one_parser():
    from hapamp_sim import batch, cli
    sub = next(a for a in cli._parser()._actions if getattr(a, "choices", None) and "batch" in a.choices)
    ours = batch.parser()
    assert sub.choices["batch"].format_help() == ours.format_help()
    assert sub.choices["batch"].get_default("func") is ours.get_default("func") is batch.command


def test_sweep_and_identify_import_no_private_names():
    offenders = []
    for name, path, tree in _modules():
        if name not in ("hapamp_sim.config.sweep", "hapamp_sim.identify"):
            continue
        for mod, names in _imports(name, path, tree):
            offenders += [f"{name}: {mod}.{n}" for n in names if n.startswith("_")]
    assert offenders == []


def test_the_engines_are_listed_once():
    from hapamp_sim import api, batch, cli
    from hapamp_sim.loop import ENGINES
    assert ENGINES == ("auto", "compiled", "reference") and api.ENGINES is ENGINES
    written = []
    for name, path, tree in _modules():
        for node in ast.walk(tree):
            # a tuple, list or set literal of two or more engine names is a second engine list
            if isinstance(node, (ast.Tuple, ast.List, ast.Set)) and len(node.elts) >= 2 and all(
                    isinstance(e, ast.Constant) and e.value in ENGINES for e in node.elts):
                written.append(f"{name}:{node.lineno}")
    assert len(written) == 1 and written[0].startswith("hapamp_sim.loop:"), written
    parsers = [cli._parser(), batch.parser()]
    for p in parsers:  # every --engine of every command offers exactly that list
        stack = [p]
        while stack:
            q = stack.pop()
            for a in q._actions:
                if "--engine" in a.option_strings:
                    assert tuple(a.choices) == ENGINES
                if getattr(a, "choices", None) and isinstance(a.choices, dict):
                    stack += list(a.choices.values())


def test_the_batch_package_and_runfolder_are_light():
    mods = [f"hapamp_sim.batch.{m}" for m in ("case", "executors", "progress", "results", "figure", "folder",
                                              "run", "commandline")]
    code = ("import importlib, json, sys\n"
            f"for m in {mods + ['hapamp_sim.results.runfolder', 'hapamp_sim.config.yamlio', 'hapamp_sim.exits']!r}:"
            " importlib.import_module(m)\n"
            f"print(json.dumps(sorted(m for m in {HEAVY!r} if m in sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []


def test_the_pool_entry_points_pickle_by_reference():
    from hapamp_sim.batch import case
    for fn in (case.run_case, case.worker_init):
        assert fn.__module__ == "hapamp_sim.batch.case" and pickle.loads(pickle.dumps(fn)) is fn


def test_the_run_folder_is_written_by_runfolder_only():
    """report draws and formats: renames, replaces and deletions are runfolder's (the batch case's own rename
    into cases/ is the batch's), and "complete means summary.json" is runfolder's (no path built from the
    name elsewhere; messages that mention it are whole strings, not this constant)."""
    moves = {"rename", "replace", "rmtree", "unlink", "mkstemp"}
    found = []
    for name, path, tree in _modules():
        for node in ast.walk(tree):
            if name not in ("hapamp_sim.results.report", "hapamp_sim.results.figures", "hapamp_sim.results.report_md",
                            "hapamp_sim.cli", "hapamp_sim.api"):
                pass
            elif isinstance(node, ast.Attribute) and node.attr in moves:  # os.rename(...), path.unlink()
                found.append(f"{name}:{node.lineno} {node.attr}")
            elif isinstance(node, ast.Name) and node.id in moves:  # rename(...) after `from os import rename`
                found.append(f"{name}:{node.lineno} {node.id}")
            elif isinstance(node, ast.ImportFrom) and any(a.name in moves for a in node.names):  # ... as mv
                found.append(f"{name}:{node.lineno} from {node.module} import "
                             + ", ".join(a.name for a in node.names if a.name in moves))
            if isinstance(node, ast.Constant) and node.value == "summary.json" \
                    and name != "hapamp_sim.results.runfolder":
                found.append(f"{name}:{node.lineno} summary.json")
    assert found == []
