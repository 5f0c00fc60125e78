"""Run folders (atomic write_run), figures, report.md and the Fig. 12 comparison."""
import json
import math
import os

import numpy as np
import pytest
import yaml

from hapamp_sim.results import analysis, figures, report, runfolder
from hapamp_sim.errors import ScenarioError
from hapamp_sim.results.signals import Signals

PNG = b"\x89PNG\r\n\x1a\n"
FS = 500.0


def scenario(name="synthetic_sbc", wavelength=10e-3, kind="sbc"):
    return {
        "name": name, "duration": 16.0, "timestep": 35e-6, "seed": 1,
        "controller": {"kind": kind, "position_scale": 3.0, "force_scale": 3.0, "kp": 1500.0, "kd": 1000.0,
                       "cf": 1.0, "replica_force_reference": 0.8},
        "master": {"mass": 0.643, "nominal_mass": 0.643},
        "replica": {"mass": 0.106, "nominal_mass": 0.106},
        "surface": {"kind": "sinusoid", "amplitude": 0.3e-3, "wavelength": wavelength},
        "platform": {"velocity": 5e-3},
        "contact": {"model": "analytic"},
        "analysis": {"settle_time": 2.0, "min_peak_frequency": 0.1},
    }


def synthetic_run(scen, n=8000, seed=0):
    """A plausible SBC-like record: contact at 1 s, platform start 2 s, steady from 4 s."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / FS
    f_s = scen["platform"]["velocity"] / scen["surface"]["wavelength"]
    moving = t >= 2.0
    phase = 2 * np.pi * f_s * np.where(moving, t - 2.0, 0.0)
    x_r = 1e-3 * np.minimum(t, 1.0) + np.where(moving, 0.3e-3 * np.sin(phase), 0.0)
    x_m = 3.0 * x_r + 2e-6 * rng.normal(size=n)
    f_r = np.where(t >= 1.0, 0.8, 0.0) + np.where(moving, 0.1 * np.sin(phase), 0.0)
    f_m = -3.0 * f_r + 0.01 * rng.normal(size=n)
    data = {"x_m": x_m, "x_r": x_r, "x_m_enc": x_m, "x_r_enc": x_r, "f_m": f_m, "f_r": f_r,
            "f_m_true": -3.0 * f_r, "f_r_true": f_r, "f_contact": f_r}
    units = {"t": "s", **{k: ("m" if k.startswith("x") else "N") for k in data}}
    meta = {"scenario": scen["name"], "controller": scen["controller"]["kind"], "t_platform_start": 2.0,
            "t_steady_start": 4.0, "log_period": 1 / FS, "position_scale": 3.0, "beta": 3.0}
    return Signals(t, data, units, meta=meta)


def make_run(tmp_path, dirname="run", **kw):
    scen = scenario(**kw)
    sig = synthetic_run(scen)
    summary = analysis.summarize(sig, scen)
    out = report.write_run(tmp_path / dirname, yaml.safe_dump(scen, sort_keys=False), sig, summary)
    return out, sig, summary, scen


def leftovers(parent):
    return [p.name for p in parent.iterdir() if p.name.startswith(".")]


def test_write_run_contents(tmp_path):
    out, sig, summary, scen = make_run(tmp_path)
    assert out == (tmp_path / "run").absolute()
    for f in ("scenario.yaml", "summary.json", "versions.json", "signals.npz", "report.md",
              "figures/position.png", "figures/force.png", "figures/fft.png"):
        assert (out / f).is_file(), f
    assert not (out / "signals.mat").exists()
    for f in ("position", "force", "fft"):
        assert (out / "figures" / f"{f}.png").read_bytes()[:8] == PNG
    assert runfolder.load_yaml_text((out / "scenario.yaml").read_text()) == scen
    text = (out / "summary.json").read_text()
    back = json.loads(text)
    assert back["position_scale_realized"] == pytest.approx(3.0, rel=1e-3)
    assert back["force_phase_deg"] == pytest.approx(180.0, abs=0.5)
    assert back["master"]["position"]["peak_frequency_hz"] == pytest.approx(0.5, abs=1e-3)
    assert json.loads((out / "versions.json").read_text())["numpy"] == np.__version__
    rt = Signals.from_npz(out / "signals.npz")
    assert rt["x_m"].tobytes() == sig["x_m"].tobytes()
    md = (out / "report.md").read_text()
    for f in ("figures/position.png", "figures/force.png", "figures/fft.png"):
        assert f"]({f})" in md
    assert "180 deg" in md and "synthetic_sbc" in md
    assert leftovers(tmp_path) == []


def test_write_run_nan_becomes_null_and_mat(tmp_path):
    scen = scenario()
    sig = synthetic_run(scen)
    summary = dict(analysis.summarize(sig, scen), force_phase_deg=math.nan, extra=np.float64(np.inf))
    out = report.write_run(tmp_path / "r", yaml.safe_dump(scen), sig, summary, write_mat=True)
    text = (out / "summary.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    back = json.loads(text)
    assert back["force_phase_deg"] is None and back["extra"] is None
    assert (out / "signals.mat").is_file()


def test_write_run_is_atomic_on_failure(tmp_path, monkeypatch):
    def boom(*args, **kwargs):
        raise RuntimeError("figure failed")

    monkeypatch.setattr(figures, "figure_force", boom)
    scen = scenario()
    sig = synthetic_run(scen)
    summary = analysis.summarize(sig, scen)
    with pytest.raises(RuntimeError, match="figure failed"):
        report.write_run(tmp_path / "run", yaml.safe_dump(scen), sig, summary)
    assert not (tmp_path / "run").exists()
    assert leftovers(tmp_path) == []
    assert list(tmp_path.iterdir()) == []


def test_failed_overwrite_keeps_the_old_run(tmp_path, monkeypatch):
    out, *_ = make_run(tmp_path)
    inode = out.stat().st_ino
    monkeypatch.setattr(figures, "figure_fft", lambda *a, **k: (_ for _ in ()).throw(KeyboardInterrupt()))
    scen = scenario()
    sig = synthetic_run(scen)
    with pytest.raises(KeyboardInterrupt):
        report.write_run(out, yaml.safe_dump(scen), sig, analysis.summarize(sig, scen), overwrite=True)
    assert out.stat().st_ino == inode and (out / "summary.json").is_file()  # the old folder, untouched
    assert leftovers(tmp_path) == []


def test_existing_out_dir(tmp_path):
    out, sig, summary, scen = make_run(tmp_path)
    text = yaml.safe_dump(scen)
    with pytest.raises(FileExistsError, match="already exists"):
        report.write_run(out, text, sig, summary)
    (out / "marker").write_text("not written by a run")  # a run folder with a foreign file is not replaced
    with pytest.raises(FileExistsError, match="not a complete hapamp run folder"):
        report.write_run(out, text, sig, summary, overwrite=True)
    assert (out / "marker").read_text() == "not written by a run"
    (out / "marker").unlink()
    inode = out.stat().st_ino
    again = report.write_run(out, text, sig, summary, overwrite=True)
    assert again == out and out.stat().st_ino != inode and (out / "summary.json").is_file()
    assert leftovers(tmp_path) == []
    plain = tmp_path / "not_a_run"
    plain.mkdir()
    (plain / "precious.txt").write_text("keep")
    with pytest.raises(FileExistsError, match="not a complete hapamp run folder"):
        report.write_run(plain, text, sig, summary, overwrite=True)
    assert (plain / "precious.txt").read_text() == "keep"
    assert leftovers(tmp_path) == []


def test_compare_figure(tmp_path):
    d1, *_ = make_run(tmp_path, "s1", name="sbc_surface1", wavelength=10e-3)
    d2, *_ = make_run(tmp_path, "s2", name="sbc_surface2", wavelength=5e-3)
    png = report.compare_figure([d1, d2], tmp_path / "cmp" / "fig12.png")
    assert png.read_bytes()[:8] == PNG
    assert png.stat().st_size > 10_000


def test_compare_figure_errors(tmp_path):
    d1, *_ = make_run(tmp_path, "s1")
    with pytest.raises(ScenarioError, match="does not exist"):
        report.compare_figure([d1, tmp_path / "missing"], tmp_path / "x.png")
    os.remove(d1 / "summary.json")
    with pytest.raises(ScenarioError, match=r"s1: incomplete run folder: summary.json is missing"):
        report.compare_figure([d1], tmp_path / "x.png")
    with pytest.raises(ScenarioError, match="at least one run folder"):
        report.compare_figure([], tmp_path / "x.png")
    assert not (tmp_path / "x.png").exists()


def test_figures_without_platform_start_and_large_records(tmp_path):
    scen = scenario(kind="position")
    sig = synthetic_run(scen, n=60000)       # > MAX_PLOT_POINTS: min/max decimated
    sig = Signals(sig.t, sig.data, sig.units,
                  meta=dict(sig.meta, t_platform_start=math.nan, t_steady_start=math.nan))
    for fn in (figures.figure_position, figures.figure_force, figures.figure_fft):
        p = fn(sig, scen, tmp_path / f"{fn.__name__}.png")
        assert p.read_bytes()[:8] == PNG


def test_decimate_keeps_envelope():
    t = np.arange(100_001) * 1e-4
    y = np.sin(2 * np.pi * 3.0 * t) + np.where(np.arange(t.size) == 54_321, 5.0, 0.0)   # one spike
    td, yd = figures._decimate(t, y, 2000)
    assert td.size <= 2100 and np.all(np.diff(td) >= 0)
    assert yd.max() == y.max() > 5.0 and yd.min() == y.min()


def test_yaml_numbers_as_a_user_means_them():
    d = runfolder.load_yaml_text("a: 5e-3\nb: 1E4\nc: 1.0e-7\nd: 7\ne: name\nf: -2.5E+2\n")
    assert d == {"a": 5e-3, "b": 1e4, "c": 1e-7, "d": 7, "e": "name", "f": -250.0}
    assert isinstance(d["b"], float) and isinstance(d["d"], int)
