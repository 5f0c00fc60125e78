"""The `hapamp` command line: exit codes, one-line errors, no tracebacks (hapamp_sim.cli).

The physics (api.run, model.compose_xml) and the figures (figures.compare_figure) are
replaced by stand-ins here: these tests check the CLI's own contract only.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import types
from pathlib import Path

import pytest

from hapamp_sim import cli
from hapamp_sim.errors import SimulationDiverged
from hapamp_sim.config.schema import markdown_table

from conftest import MINIMAL_YAML as MINIMAL  # noqa: E402  (the file form of conftest.MINIMAL)

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def scen(tmp_path) -> Path:
    p = tmp_path / "scen.yaml"
    p.write_text(MINIMAL)
    return p


@pytest.fixture
def bad_scen(tmp_path) -> Path:
    p = tmp_path / "bad.yaml"
    p.write_text(MINIMAL.replace("kp: 1500", "kp: -1500"))
    return p


def assert_one_line_error(err: str, *needles: str) -> None:
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ")
    for n in needles:
        assert n in lines[0], (n, lines[0])


@pytest.fixture
def fake_api(monkeypatch):
    """A stand-in hapamp_sim.api whose run() writes a tiny run folder and records its call."""
    calls = []

    def run(scenario, out=None, overwrite=False, engine="auto", figures=True, figure_processes=1):
        calls.append((scenario, out, engine, overwrite))
        if out is not None:
            # like report.write_run: refuses an existing folder unless overwriting a run folder
            if Path(out).exists() and not (overwrite and (Path(out) / "summary.json").is_file()):
                raise FileExistsError(f"{out}: already exists")
            Path(out).mkdir(parents=True, exist_ok=True)
            (Path(out) / "summary.json").write_text("{}")
        summary = {"surface_frequency_hz": 0.5, "position_scale_realized": 3.01,
                   "master": {"position": {"peak_frequency_hz": 0.5}}, "force_phase_deg": 179.0}
        return types.SimpleNamespace(out_dir=Path(out) if out else None, summary=summary)

    mod = types.ModuleType("hapamp_sim.api")
    mod.run = run
    mod.calls = calls
    monkeypatch.setitem(sys.modules, "hapamp_sim.api", mod)
    return mod


@pytest.fixture
def no_api(monkeypatch):
    """A hapamp_sim.api that fails the test if the CLI reaches it."""
    mod = types.ModuleType("hapamp_sim.api")

    def run(*a, **k):
        raise AssertionError("api.run must not be called")

    mod.run = run
    monkeypatch.setitem(sys.modules, "hapamp_sim.api", mod)
    return mod


# --- validate ------------------------------------------------------------------

def test_validate_ok(scen, capsys):
    assert cli.main(["validate", str(scen)]) == 0
    out, err = capsys.readouterr()
    assert out.strip() == f"ok: {scen} (minimal)"
    assert err == ""


def test_validate_with_set_numbers(scen, capsys):
    assert cli.main(["validate", str(scen), "--set", "surface.wavelength=7.5e-3",
                     "--set", "controller.kind=position", "--set", "controller.replica_force_reference=0.8",
                     "--set", "contact.stiffness=1E6"]) == 0
    assert "ok:" in capsys.readouterr().out


def test_validate_resolved_prints_loadable_yaml(scen, tmp_path, capsys):
    assert cli.main(["validate", str(scen), "--resolved", "--set", "controller.kp=1e3"]) == 0
    out, err = capsys.readouterr()
    assert "ok:" in err and "kp:" in out
    again = tmp_path / "again.yaml"
    again.write_text(out)
    assert cli.main(["validate", str(again)]) == 0


@pytest.mark.parametrize("args, needles", [
    (["--set", "controller.kp=-1"], ["controller.kp", "must be >= 0", "--set"]),
    (["--set", "controller.kpp=1"], ["controller.kpp", "unknown key", "did you mean 'controller.kp'"]),
    (["--set", "controller.kind=pid"], ["controller.kind", "must be one of"]),
    (["--set", "duration=true"], ["duration", "expected a number"]),
    (["--set", "timestep=2e-5"], ["control_period", "integer multiple"]),
    (["--set", "duration=3"], ["duration", "minimum duration"]),
    (["--set", "controller.kp=[1"], ["controller.kp", "not valid YAML"]),
    (["--set", "nonsense"], ["KEY=VALUE"]),
])
def test_validate_bad_input(scen, capsys, args, needles):
    assert cli.main(["validate", str(scen), *args]) == 2
    out, err = capsys.readouterr()
    assert_one_line_error(err, str(scen), *needles)
    assert out == ""


def test_validate_bad_file(bad_scen, capsys):
    assert cli.main(["validate", str(bad_scen)]) == 2
    assert_one_line_error(capsys.readouterr().err, str(bad_scen), "controller.kp", "must be >= 0", "line 5")


@pytest.mark.parametrize("text, needles", [
    ("", ["file is empty"]),
    ("name: x\n  duration: [\n", ["invalid YAML at line"]),
    ("- a\n", ["expected a mapping"]),
    (MINIMAL.replace("seed: 0\n", ""), ["seed", "required key missing"]),
    (MINIMAL + "controler: {kp: 1}\n", ["controler", "did you mean 'controller'"]),
    (MINIMAL + "surface: 3\n", ["given twice"]),
])
def test_validate_unreadable(tmp_path, capsys, text, needles):
    p = tmp_path / "s.yaml"
    p.write_text(text)
    assert cli.main(["validate", str(p)]) == 2
    assert_one_line_error(capsys.readouterr().err, str(p), *needles)


def test_validate_missing_file(tmp_path, capsys):
    p = tmp_path / "nope.yaml"
    assert cli.main(["validate", str(p)]) == 2
    assert_one_line_error(capsys.readouterr().err, str(p), "no such file")


def test_usage_errors_exit_2(capsys):
    assert cli.main([]) == 2
    assert cli.main(["frobnicate"]) == 2
    assert cli.main(["validate"]) == 2
    assert cli.main(["model", "x.yaml"]) == 2  # --out is required
    assert "Traceback" not in capsys.readouterr().err


def test_help_and_version(capsys):
    assert cli.main(["--help"]) == 0
    assert "validate" in capsys.readouterr().out
    assert cli.main(["--version"]) == 0
    assert "hapamp-sim" in capsys.readouterr().out


# --- subprocess: the real entry point ------------------------------------------------

def _python(*args, cwd=None):
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=120)


def test_python_m_validate(scen, bad_scen):
    ok = _python("-m", "hapamp_sim", "validate", str(scen))
    assert ok.returncode == 0, ok.stderr
    assert ok.stdout.strip() == f"ok: {scen} (minimal)"
    bad = _python("-m", "hapamp_sim", "validate", str(bad_scen), "--set", "surface.wavelength=5e-3")
    assert bad.returncode == 2
    assert_one_line_error(bad.stderr, str(bad_scen), "controller.kp")


def test_validate_does_not_import_mujoco(scen):
    code = ("import sys; from hapamp_sim.cli import main; rc = main(['validate', sys.argv[1]]); "
            "heavy = [m for m in ('mujoco', 'hapamp_sim.api', 'hapamp_sim.blocks.model', 'matplotlib') if m in sys.modules]; "
            "print('HEAVY', heavy); sys.exit(rc)")
    r = _python("-c", code, str(scen))
    assert r.returncode == 0, r.stderr
    assert "HEAVY []" in r.stdout, "validate must not load MuJoCo or matplotlib (keep hapamp_sim/__init__ light)"


def test_python_m_run_bad_scenario_writes_nothing(bad_scen, tmp_path):
    out = tmp_path / "run_out"
    r = _python("-m", "hapamp_sim", "run", str(bad_scen), "--out", str(out), cwd=tmp_path)
    assert r.returncode == 2
    assert_one_line_error(r.stderr, str(bad_scen), "controller.kp")
    assert not out.exists()
    assert not (tmp_path / "runs").exists()


# --- run -------------------------------------------------------------------------

def test_run_bad_scenario_exits_before_simulation(bad_scen, tmp_path, capsys, no_api, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out"
    assert cli.main(["run", str(bad_scen), "--out", str(out)]) == 2
    assert_one_line_error(capsys.readouterr().err, str(bad_scen), "controller.kp")
    assert not out.exists() and not (tmp_path / "runs").exists()
    assert cli.main(["run", str(bad_scen)]) == 2  # default folder: not created either
    assert not (tmp_path / "runs").exists()


def test_run_refuses_non_empty_foreign_folder(scen, tmp_path, capsys, no_api):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    assert cli.main(["run", str(scen), "--out", str(out)]) == 2
    assert_one_line_error(capsys.readouterr().err, str(out), "not empty", ".hapamp-run")
    assert sorted(p.name for p in out.iterdir()) == ["thesis.tex"]


def test_run_refuses_file_as_out(scen, tmp_path, capsys, no_api):
    out = tmp_path / "afile"
    out.write_text("x")
    assert cli.main(["run", str(scen), "--out", str(out)]) == 2
    assert_one_line_error(capsys.readouterr().err, "not a folder")


def test_run_calls_api(scen, tmp_path, capsys, fake_api):
    out = tmp_path / "r1"
    assert cli.main(["run", str(scen), "--out", str(out), "--set", "controller.kp=1e3"]) == 0
    (sc, out_arg, engine, overwrite), = fake_api.calls
    assert sc["controller.kp"] == 1000.0 and sc.name == "minimal"
    assert Path(out_arg) == out and engine == "auto" and overwrite is False
    text = capsys.readouterr().out
    assert f"wrote {out}" in text
    assert "position_scale_realized" in text and "3.01" in text
    assert "master.position.peak_frequency_hz" in text


def test_run_may_replace_previous_run_folder_and_empty_folder(scen, tmp_path, fake_api):
    from hapamp_sim.results import runfolder

    prev = tmp_path / "prev"
    prev.mkdir()
    (prev / "summary.json").write_text(json.dumps({"scenario": "old"}))
    for name in ("scenario.yaml", "signals.npz"):
        (prev / name).write_text("")
    (prev / runfolder.MARKER).write_text(runfolder.marker_text())  # a complete run folder of ours
    assert cli.main(["run", str(scen), "--out", str(prev)]) == 0
    assert fake_api.calls[-1][3] is True  # overwrite only a previous run folder
    empty = tmp_path / "empty"
    empty.mkdir()
    assert cli.main(["run", str(scen), "--out", str(empty), "--engine", "reference"]) == 0
    assert fake_api.calls[-1][2] == "reference" and fake_api.calls[-1][3] is False
    assert (empty / "summary.json").is_file()


def test_run_failure_keeps_empty_out_folder(scen, tmp_path, monkeypatch, capsys):
    mod = types.ModuleType("hapamp_sim.api")

    def run(scenario, out=None, overwrite=False, engine="auto", figures=True, figure_processes=1):
        raise SimulationDiverged(0.5, "theta", 1.0, 0.3)

    mod.run = run
    monkeypatch.setitem(sys.modules, "hapamp_sim.api", mod)
    empty = tmp_path / "empty"
    empty.mkdir()
    assert cli.main(["run", str(scen), "--out", str(empty)]) == 1
    assert empty.is_dir() and not any(empty.iterdir())


def test_run_race_file_exists_exit_2(scen, tmp_path, monkeypatch, capsys):
    mod = types.ModuleType("hapamp_sim.api")

    def run(scenario, out=None, overwrite=False, engine="auto", figures=True, figure_processes=1):
        raise FileExistsError(f"{out}: already exists")

    mod.run = run
    monkeypatch.setitem(sys.modules, "hapamp_sim.api", mod)
    assert cli.main(["run", str(scen), "--out", str(tmp_path / "x")]) == 2
    assert_one_line_error(capsys.readouterr().err, "already exists")


def test_run_default_out_dir(scen, tmp_path, monkeypatch, fake_api, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["run", str(scen)]) == 0
    assert cli.main(["run", str(scen)]) == 0  # same second: a fresh folder, not the same one
    outs = [Path(c[1]) for c in fake_api.calls]
    assert all(o.parent == Path("runs") and o.name.startswith("minimal-") for o in outs)
    assert outs[0] != outs[1]
    assert len(outs[0].name) == len("minimal-YYYYmmdd-HHMMSS")


def test_run_simulation_error_exit_1(scen, tmp_path, capsys, monkeypatch):
    mod = types.ModuleType("hapamp_sim.api")

    def run(scenario, out=None, overwrite=False, engine="auto", figures=True, figure_processes=1):
        raise SimulationDiverged(1.25, "x_m", float("nan"))

    mod.run = run
    monkeypatch.setitem(sys.modules, "hapamp_sim.api", mod)
    assert cli.main(["run", str(scen), "--out", str(tmp_path / "o")]) == 1
    assert_one_line_error(capsys.readouterr().err, "diverged", "x_m")


# --- model, compare, keys ---------------------------------------------------------

def test_model_writes_xml(scen, tmp_path, monkeypatch, capsys):
    mod = types.ModuleType("hapamp_sim.blocks.model")
    mod.compose_xml = lambda sc: f"<mujoco model='{sc.name}'/>\n"
    monkeypatch.setitem(sys.modules, "hapamp_sim.blocks.model", mod)
    out = tmp_path / "model.xml"
    assert cli.main(["model", str(scen), "--out", str(out)]) == 0
    assert out.read_text() == "<mujoco model='minimal'/>\n"
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == []


def test_model_bad_scenario(bad_scen, tmp_path, capsys):
    out = tmp_path / "model.xml"
    assert cli.main(["model", str(bad_scen), "--out", str(out)]) == 2
    assert_one_line_error(capsys.readouterr().err, str(bad_scen), "controller.kp")
    assert not out.exists()


def test_compare_missing_run_dir(tmp_path, capsys):
    missing = tmp_path / "no_such_run"
    assert cli.main(["compare", str(missing), "--out", str(tmp_path / "c.png")]) == 2
    assert_one_line_error(capsys.readouterr().err, str(missing), "no such run folder")
    notrun = tmp_path / "notrun"
    notrun.mkdir()
    assert cli.main(["compare", str(notrun), "--out", str(tmp_path / "c.png")]) == 2
    assert_one_line_error(capsys.readouterr().err, str(notrun), "summary.json")


def test_compare_calls_compare_figure(tmp_path, monkeypatch, capsys):
    runs = []
    for n in ("a", "b"):
        d = tmp_path / n
        d.mkdir()
        (d / "summary.json").write_text("{}")
        runs.append(str(d))
    seen = []
    mod = types.ModuleType("hapamp_sim.results.figures")
    mod.compare_figure = lambda run_dirs, out_path: seen.append((list(run_dirs), out_path))
    monkeypatch.setitem(sys.modules, "hapamp_sim.results.figures", mod)
    out = tmp_path / "c.png"
    assert cli.main(["compare", *runs, "--out", str(out)]) == 0
    assert seen == [(runs, str(out))]


def test_keys_prints_table(capsys):
    assert cli.main(["keys"]) == 0
    assert capsys.readouterr().out == markdown_table()


def test_keys_update(tmp_path, capsys):
    p = tmp_path / "README.md"
    p.write_text(f"intro\n\n{cli.README_BEGIN}\nstale\n{cli.README_END}\n\noutro\n")
    assert cli.main(["keys", "--update", str(p)]) == 0
    text = p.read_text()
    assert text.startswith("intro\n") and text.endswith("outro\n") and "stale" not in text
    assert markdown_table().strip() in text
    no_markers = tmp_path / "other.md"
    no_markers.write_text("nothing here\n")
    assert cli.main(["keys", "--update", str(no_markers)]) == 2
