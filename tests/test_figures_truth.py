"""Issue 30 part B: figures that say which run they show and show its content, compare labels that tell runs
apart, stability checks that say where a run failed, and `hapamp frf`'s console words.

Each figure kind changed is rendered on a short run (or, for sweep.png and the map, on rows shaped as the batch
and the map write them) and checked for what was wrong before: the title names the run and its changes, the
axis labels carry units, the frequency axis covers the content, every text lies inside the figure (a clipped
title line is a text outside it), sizes are bounded. The bounds are the figure's own geometry (pixels of
the canvas) or the physics of the run (v / short_cutoff, 1 / wavelength), never a tuned number.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from hapamp_sim import api, cli
from hapamp_sim.config.scenario import load_scenario
from hapamp_sim.errors import SimulationDiverged
from hapamp_sim.results import figures, labels, runfolder

REPO = Path(__file__).resolve().parents[1]
SBC = REPO / "scenarios" / "paper" / "sbc_surface1.yaml"
BROADBAND = REPO / "scenarios" / "surfaces" / "broadband_random.yaml"
# sbc_surface1 for 3 s on a 2.5 mm wavelength (2 Hz at 5 mm/s): the shortest run whose analysis holds 2 periods
SHORT = {"duration": 3.0, "analysis.settle_time": 0.5, "surface.wavelength": 2.5e-3}


def _texts_inside(fig):
    """The texts of fig drawn outside its canvas (a title line cut off by the figure's edge, a label off it):
    [] when everything drawn lies inside. Titles, axis labels, legends and annotations are checked one by one;
    tick labels through each axes' tight bounding box (matplotlib draws only the ticks in view)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    w, h = fig.canvas.get_width_height()

    def outside(bb):
        return bb.x0 < -1 or bb.y0 < -1 or bb.x1 > w + 1 or bb.y1 > h + 1  # a pixel of antialiasing

    texts = list(fig.texts) + [t for leg in fig.legends for t in leg.get_texts()]
    for ax in fig.axes:
        texts += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label, *ax.texts]
        if ax.get_legend() is not None:
            texts += list(ax.get_legend().get_texts())
    out = [t.get_text() for t in texts
           if t.get_visible() and t.get_text().strip() and outside(t.get_window_extent(renderer))]
    out += [f"ticks of axes {i}" for i, ax in enumerate(fig.axes) if outside(ax.get_tightbbox(renderer))]
    return out


def _all_titles(fig) -> str:
    return "\n".join([a.get_title() for a in fig.axes] + ([fig._suptitle.get_text()] if fig._suptitle else []))


@pytest.fixture(scope="module")
def short_run():
    """A short SBC run with two overrides (s_x = 5 and the SHORT keys), analysed in memory."""
    sc = load_scenario(SBC, overrides={**SHORT, "controller.position_scale": 5.0})
    res = api.run(sc, figures=False)
    data = runfolder.load_yaml_text(sc.to_yaml())
    return sc, res, data


def test_changes_are_the_overrides_and_nothing_derived(short_run):
    sc, _, _ = short_run
    changed = labels.changes(sc)
    # exactly the overrides that differ from the file (name/description and auto keys left out)
    assert changed == {"duration": 3.0, "analysis.settle_time": 0.5, "surface.wavelength": 2.5e-3,
                       "controller.position_scale": 5.0}
    assert labels.changes(load_scenario(SBC)) == {}  # the file alone differs from itself in nothing
    text = labels.with_comment(sc.to_yaml(), changed)
    assert runfolder.load_yaml_text(text) == runfolder.load_yaml_text(sc.to_yaml())
    assert labels.read_comment(text) == labels.describe(changed)
    assert "controller.position_scale=5" in labels.read_comment(text)


@pytest.mark.parametrize("name", ["figure_position", "figure_force", "figure_fft", "figure_profile", "figure_psd"])
def test_run_figures_name_the_run_and_its_changes_with_units(short_run, name):
    sc, res, data = short_run
    changed = labels.describe(labels.changes(sc))
    fig = getattr(figures, name)(res.signals, data, None, res.summary, changed=changed)
    titles = _all_titles(fig)
    assert "sbc_surface1" in titles and "controller.position_scale=5" in titles and "duration=3" in titles
    for ax in fig.axes:
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            if label:  # every axis label names its unit: [unit] or (unit)
                assert re.search(r"\[[^\]]+\]|\([^)]+\)", label), (name, label)
    assert _texts_inside(fig) == [], (name, _texts_inside(fig))


def test_psd_draws_the_surface_line_on_a_bin_of_its_own_estimate(short_run):
    """The window holds ~1.8 s x 5 mm/s of surface; the transfer's Welch segments are whole periods of the
    2.5 mm wavelength (spatial.welch_segment), so the line at 1 / 2.5 mm = 400 cycles/m is the estimate's first
    bin (N/8 segments, before, were shorter than one period and put it below the first bin): the figure draws
    the PSDs on those bins, marks the fundamental there, and has no "no estimate" note."""
    sc, res, data = short_run
    fig = figures.figure_psd(res.signals, data, None, res.summary)
    ax = fig.axes[0]
    q_line = 1.0 / 2.5e-3
    assert ax.get_xlim()[0] <= q_line <= ax.get_xlim()[1]
    felt = next(line for line in ax.get_lines() if line.get_label() == "felt")
    q = np.asarray(felt.get_xdata(), dtype=float)
    assert np.min(np.abs(q / q_line - 1.0)) < 1e-9  # a bin at the line (whole periods per segment)
    assert not any("below the first resolved bin" in t.get_text() for t in ax.texts)
    assert any("surface fundamental" in (line.get_label() or "") for line in ax.get_lines())


def test_fft_axis_covers_broadband_content():
    """broadband_random holds texture from 10 mm to 0.1 mm: v / short_cutoff = 5 mm/s / 0.1 mm = 50 Hz; the
    axis used to stop at 5 Hz."""
    sc = load_scenario(BROADBAND, overrides={"duration": 3.0, "analysis.settle_time": 0.5})
    res = api.run(sc, figures=False)
    data = runfolder.load_yaml_text(sc.to_yaml())
    fig = figures.figure_fft(res.signals, data, None, res.summary)
    f_content = sc["platform.velocity"] / sc["surface.short_cutoff"]
    assert fig.axes[0].get_xlim()[1] >= f_content
    assert _texts_inside(fig) == []


def test_a_run_folder_keeps_its_changes_and_redraws_the_same_titles(tmp_path):
    """hapamp run records the overrides in scenario.yaml's comment; hapamp report redraws byte-identical
    figures from it (the titles come from the folder, not from the command line)."""
    out = tmp_path / "run"
    args = [a for k, v in SHORT.items() for a in ("--set", f"{k}={v}")]
    assert cli.main(["run", str(SBC), *args, "--set", "controller.position_scale=5", "--out", str(out)]) == 0
    text = (out / "scenario.yaml").read_text()
    assert "controller.position_scale=5" in labels.read_comment(text)
    assert load_scenario(out / "scenario.yaml")["controller.position_scale"] == 5.0
    before = {p.name: p.read_bytes() for p in (out / "figures").glob("*.png")}
    assert cli.main(["report", str(out)]) == 0
    assert {p.name: p.read_bytes() for p in (out / "figures").glob("*.png")} == before


def test_compare_labels_tell_runs_of_one_scenario_apart(tmp_path):
    """An s_x = 3 run and an s_x = 5 run of sbc_surface1 were both 'sbc_surface1'."""
    def run(sx):
        d = {"name": "sbc_surface1", "description": "x", "controller": {"position_scale": sx, "kp": 1500.0}}
        return (tmp_path / f"r{sx}", None, d, {"scenario": "sbc_surface1"})
    names = figures._compare_labels([run(3.0), run(5.0)])
    assert names == ["sbc_surface1 [controller.position_scale=3]", "sbc_surface1 [controller.position_scale=5]"]
    same = figures._compare_labels([run(3.0), run(3.0)])  # nothing differs: the folder names do
    assert len(set(same)) == 2
    other = (tmp_path / "r2", None, {"name": "sbc_surface2", "controller": {"position_scale": 9.0}},
             {"scenario": "sbc_surface2"})
    mixed = figures._compare_labels([run(3.0), run(5.0), other])  # another scenario: its name is enough
    assert mixed[2] == "sbc_surface2" and mixed[:2] == names


def test_sweep_figure_only_swept_keys_bounded_with_units(tmp_path):
    """Nine columns before (one of a single value, a list's label off the figure): now one per key that
    varies, a list summarised, at most MAX_WIDTH_IN wide, every text inside, units on the x labels."""
    from hapamp_sim import batch
    from hapamp_sim.batch import figure as bfig
    keys = ["name", "seed", "operator.force", "operator.stiffness", "surface.kind", "surface.wavelength",
            "surface.roughness.rms_height", "surface.roughness.hurst", "surface.defects"]
    rows = []
    for i in range(16):
        rows.append({"case": f"c{i}", "status": "ok", "name": f"surface_class_{i % 4}_long_name", "seed": i // 4,
                     "operator.force": 2.2 + 0.03 * i, "operator.stiffness": 250.0 + 7 * ((5 * i) % 16),
                     "surface.kind": "sinusoid" if i % 2 else "multisine",
                     "surface.wavelength": 0.005 * (1 + (i // 2) % 2),
                     "surface.roughness.rms_height": 5e-6 * ((i // 4) % 2), "surface.roughness.hurst": 0.8,  # one value
                     "surface.defects": [{"kind": "bump", "position": 0.025, "width": 0.002, "height": 2e-5}]
                     if i % 3 == 0 else [],
                     "position_scale_realized": 2.97 + 0.001 * i, "force_scale_realized": 3.2})
    path = batch.sweep_figure(rows, keys, tmp_path / "sweep.png", title="t")
    from matplotlib.image import imread
    h, w = imread(path).shape[:2]
    assert w <= bfig.MAX_WIDTH_IN * 100 + 1
    # draw it again to read its artists: the same function with the canvas kept
    from matplotlib.figure import Figure
    made = {}
    real = Figure.savefig

    def keep(self, *a, **k):
        made["fig"] = self
        return real(self, *a, **k)
    try:
        Figure.savefig = keep
        batch.sweep_figure(rows, keys, tmp_path / "again.png", title="t")
    finally:
        Figure.savefig = real
    fig = made["fig"]
    xlabels = [a.get_xlabel() for a in fig.axes if a.get_xlabel()]
    assert not any(lab.startswith("surface.roughness.hurst") for lab in xlabels)  # a single value: no column
    assert "operator.force [N]" in xlabels and "surface.wavelength [m]" in xlabels
    ticks = [t.get_text() for a in fig.axes for t in a.get_xticklabels()]
    assert "1 item" in ticks and "[]" in ticks  # the list-valued key by its length
    assert _texts_inside(fig) == []


def test_stability_map_legend_explains_every_marker_and_title_fits(tmp_path):
    from hapamp_sim.linear.stability import compute_map, figure, parse_grid
    sc = load_scenario(SBC)
    axes = [parse_grid("controller.cf=log:0.1:12:6"), parse_grid("operator.stiffness=log:30:3000:5")]
    rows = compute_map(sc, axes)
    r0, r1 = rows[0], rows[-1]
    checks = [{"controller.cf": r0["controller.cf"], "operator.stiffness": r0["operator.stiffness"],
               "simulated": "held", "phase": None, "agree": True},
              {"controller.cf": r1["controller.cf"], "operator.stiffness": r1["operator.stiffness"],
               "simulated": "contact lost", "phase": "approach", "agree": False},
              {"controller.cf": r1["controller.cf"], "operator.stiffness": r0["operator.stiffness"],
               "simulated": "failed", "phase": None, "agree": None}]
    from matplotlib.figure import Figure
    made = {}
    real = Figure.savefig

    def keep(self, *a, **k):
        made["fig"] = self
        return real(self, *a, **k)
    try:
        Figure.savefig = keep
        figure.map_figure(rows, axes, "min_damping_ratio", labels.title("stability map", "sbc_surface1", None,
                          "with duration=7"), tmp_path / "map.png", checks)
    finally:
        Figure.savefig = real
    fig = made["fig"]
    legend = " | ".join(t.get_text() for leg in fig.legends for t in leg.get_texts())
    assert "undecided" in legend and "held" in legend and "the approach failed" in legend
    assert fig.axes[0].get_xlabel() == "controller.cf [m/(s^2 N)]"
    assert fig.axes[0].get_ylabel() == "operator.stiffness [N/m]"
    assert _texts_inside(fig) == []


def test_check_outcomes_say_where_the_run_failed():
    from hapamp_sim.linear.stability import checks
    from hapamp_sim.loop.simulate import BEFORE_START
    ok = {"status": "ok", "contact_lost_fraction": 0.0}
    lost = {"status": "ok", "contact_lost_fraction": 0.3}
    never = {"status": "failed", "error_kind": "simulation",
             "error": "no steady window to analyse (t_steady_start = nan); the platform never started"}
    late = {"status": "failed", "error_kind": "simulation",
            "error": "the steady window starts at 9.56 s, after the run ends (7 s); lengthen duration"}
    div_a = {"status": "failed", "error_kind": "diverged", "error": f"diverged at t = 0.03 s: theta ({BEFORE_START})"}
    div_c = {"status": "failed", "error_kind": "diverged", "error": "diverged at t = 3 s: theta (2.5 s after the "
             "platform start)"}
    got = [(checks.outcome(r), checks.phase(r)) for r in (ok, lost, never, late, div_a, div_c)]
    assert got == [("held", None), ("contact lost", "contact"), ("contact lost", "approach"),
                   ("contact lost", "approach"), ("diverged", "approach"), ("diverged", "contact")]
    kinds = [checks.phase_of({"simulated": s, "phase": p}) for s, p in got]
    assert kinds == ["held", "contact lost", "no start", "no start", "diverged in the approach",
                     "diverged in contact"]
    assert set(kinds) <= set(checks.MARKERS)


@pytest.mark.parametrize("start_time, before", [(0.4, True), (0.01, False)])
def test_a_divergence_names_its_phase(start_time, before):
    """Force control with C_f = 2000 diverges at ~0.033 s (tests/test_closed_loop.py): with a timed platform
    start at 0.4 s that is in the approach, at 0.01 s after the start; the message says which, from the loop's
    own start time (err.t_platform_start, NaN before the start)."""
    from hapamp_sim.loop.simulate import BEFORE_START
    sc = load_scenario(SBC, overrides={"duration": 1.7, "platform.start": "time", "platform.start_time": start_time,
                                       "analysis.settle_time": 0.0, "surface.wavelength": 3e-3,
                                       "controller.kind": "force", "controller.cf": 2000.0,
                                       "controller.replica_force_reference": 0.8})
    with pytest.raises(SimulationDiverged) as exc:
        api.simulate_scenario(sc)
    err = exc.value
    assert (BEFORE_START in str(err)) == before
    if before:
        assert math.isnan(err.t_platform_start)
    else:
        assert err.t_platform_start == pytest.approx(start_time, abs=sc["control_period"])
        assert f"{err.time - err.t_platform_start:.3g} s after the platform start" in str(err)


def test_frf_console_words_units_and_rounding():
    from hapamp_sim.frf.outputs import summary_lines
    doc = {"frequency_hz": [1.0, 2.0], "good": [True, False], "transparent_band_hz": None,
           "llewellyn_band_hz": [0.51234567, 40.987654], "llewellyn_min": {"value": -0.25551856971748454,
                                                                            "frequency_hz": 14.500725036251815},
           "experiment": {"wall_time_s": {"total": 21.61}}}
    text = "\n".join(summary_lines(doc))
    assert "None" not in text and "0.2555185" not in text
    assert "none (no good bin within 3 dB)" in text and "0.512 to 41 Hz" in text and "-0.256 at 14.5 Hz" in text
    doc["llewellyn_min"] = {"value": None, "frequency_hz": None}
    assert "None" not in "\n".join(summary_lines(doc))
