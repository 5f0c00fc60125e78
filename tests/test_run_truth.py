"""Issue 30, part A: reports that tell the truth about the run.

- no silent fallback: the ISO cutoff is null (with the duration that fits it) where the rule's cutoff does not
  fit the window; a defect not found says why; no spectral peak below two cycles of the window;
- Welch segments from the content (whole periods: the line on a bin, its power whole);
- warnings for values that run but measure nothing, and hints for unit slips (validate, run);
- the run's verdicts open report.md and the console; a degenerate run says so first.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import PAPER, LoggedSignals, one_error
from hapamp_sim import cli
from hapamp_sim.results import analysis, iso, report_md, spatial, spectra, verdicts

DX = 5e-6


# --------------------------------------------------------------------------- the ISO cutoff: no fallback
def test_a_cutoff_the_window_cannot_hold_is_null_not_a_shorter_one():
    """A 10 mm sine has RSm = 10 mm (closed form), so ISO 21920-3 selects 25 mm, which needs 2 x 25 = 50 mm
    (run-in, one section, run-out). On a 37 mm window (a 10 s run of surface 1) the old rule returned the
    8 mm cutoff it started from (Ra 66 um instead of 188); now NaN, with 25 mm wanted. On a 60 mm window, 25 mm."""
    def sine(window):
        x = np.arange(int(window / DX)) * DX
        return 3e-4 * np.sin(2 * np.pi * x / 10e-3)
    lc, wanted, why = spatial.cutoff_choice(sine(37e-3), DX)
    assert math.isnan(lc) and math.isnan(spatial.select_cutoff(sine(37e-3), DX))
    assert "25 mm" in why and "50 mm" in why
    # RSm was read at 8 mm, whose mean line passes exp(-pi (alpha 8 / 10)^2) = 64 % of the 10 mm sine: not
    # trusted to name the cutoff a longer window selects (the analysis asks the surface instead)
    assert iso.transmission(10e-3, 8e-3) == pytest.approx(math.exp(-math.pi * (iso.ALPHA * 0.8) ** 2))
    assert iso.transmission(10e-3, 8e-3) > spatial.RSM_TRUST and math.isnan(wanted)
    assert spatial.select_cutoff(sine(60e-3), DX) == 25e-3


def test_a_trusted_selection_names_the_longer_cutoff_it_needs():
    """A 10.1 mm sine on a 100 mm window: RSm at 25 mm is 10.1 mm (the 25 mm mean line passes 1.3 % of it,
    trusted), 2.5 x 10.1 = 25.25 mm selects 80 mm, which needs 160 mm: NaN, wanted 80 mm."""
    x = np.arange(int(100e-3 / DX)) * DX
    lc, wanted, why = spatial.cutoff_choice(3e-4 * np.sin(2 * np.pi * x / 10.1e-3), DX)
    assert math.isnan(lc) and wanted == 80e-3 and "160 mm" in why


def test_needed_duration_holds_two_cutoffs_of_travel():
    """t_steady + 2 lc / v, rounded up to 0.1 s with at least 0.05 s to spare: the issue's 12.6 s for surface 1
    (window from 2.53 s, 25 mm at 5 mm/s: 12.53 s)."""
    assert spatial.needed_duration(25e-3, 2.53, 5e-3) == pytest.approx(12.6)
    t = spatial.needed_duration(25e-3, 2.0, 5e-3)  # 12.0 exactly: 0.05 s to spare takes it to 12.1
    assert t == pytest.approx(12.1)
    assert math.isnan(spatial.needed_duration(math.nan, 2.0, 5e-3))




def _ideal_analysis(name, duration, t_start=2.0):
    """spatial.analyse of an ideal reproduction of `name` over `duration` s (no loop, no noise: felt = locus)."""
    import hapamp_sim as hs
    from hapamp_sim.blocks import envelope
    d = hs.load_scenario(f"scenarios/surfaces/{name}.yaml", overrides={"duration": duration}).data
    prof = envelope.run_profile(d)
    v, s_x = d["platform"]["velocity"], d["controller"]["position_scale"]
    t = np.arange(0.0, duration, 1e-3)
    xp = v * t
    xm = -s_x * np.interp(xp, prof["x"], prof["locus_minus_radius"])
    return spatial.analyse(LoggedSignals(t, x_platform=xp, x_m=xm), d, prof, t_start)


def test_a_short_run_of_surface_1_says_how_long_to_run_and_a_long_one_computes():
    """surface 1 (10 mm sine) at 10 s: the window (2 .. 10 s, 40 mm) cannot hold 2 x 25 mm, so every ISO value
    is null and the reason names the cutoff and 'run at least 12.1 s' (2 + 50 mm / 5 mm/s, +0.05 s); at 14 s
    (60 mm) Ra is the sine's 2 A / pi less the 25 mm filter's 1.72 % (docs/felt-profile.md) to 1 %."""
    short = _ideal_analysis("surface1", 10.0)
    assert math.isnan(short["cutoff_m"])
    assert all(v is None for k in ("surface", "envelope", "felt") for v in short["iso"][k].values())
    assert short["reason"].startswith("no ISO parameters") and "run at least 12.1 s" in short["reason"]
    assert "25 mm cutoff" in short["reason"]
    long = _ideal_analysis("surface1", 14.0)
    assert long["cutoff_m"] == 25e-3 and long["reason"] is None
    assert long["iso"]["surface"]["Ra"] == pytest.approx(2 * 3e-4 / math.pi * (1 - 0.0172), rel=0.01)


def test_a_defect_not_found_says_why():
    """fabricated_surface1's 20 um bump on an ideal 10 s reproduction: the felt profile is the locus, whose 5 um
    roughness is the bump's noise; whether found or not, the entry tells: found with height_sigma = |height| /
    snr (its definition), or a reason naming its sigma (window too short / marginal / below the noise)."""
    sp = _ideal_analysis("fabricated_surface1", 10.0)
    (t,) = sp["defects_truth"]
    assert t["covered"]
    if t["detected"] is None:
        assert "sigma" in t["reason"] and any(w in t["reason"] for w in ("window too short", "marginal", "below"))
    else:
        dd = sp["defects"][t["detected"]]
        assert t["reason"] is None and dd["height_sigma"] == pytest.approx(abs(dd["height"]) / dd["snr"])


def test_periods_needed_solves_the_fold_model():
    """|H| (1 - 1/N) >= 3.5 sigma_0 sqrt(1 + 1/N), sigma_0 = sigma / sqrt(1 + 1/N_now): the returned N meets it
    and N - 0.25 (the search step) does not; a defect under 3.5 sigma_0 is never read (NaN)."""
    h, sig, n_now = 20e-6, 5e-6, 3.7
    n = spatial.periods_needed(h, sig, n_now)
    s0 = sig / math.sqrt(1 + 1 / n_now)
    ok = lambda m: h * (1 - 1 / m) >= 3.5 * s0 * math.sqrt(1 + 1 / m)  # noqa: E731
    assert ok(n) and not ok(n - 0.25)
    assert math.isnan(spatial.periods_needed(3.0 * s0, sig, n_now))


def test_an_uncovered_defect_says_what_covers_it():
    """On a 10 s run at 5 mm/s (travel 47.5 mm, steady window from 2 s): a bump at 5 mm lies before the window
    (a shorter settle time covers it, not a longer run); one ending at the travel's end (47 mm, 1 mm wide) lies
    past the window's last node, and the reason asks for duration + (47.5 mm - window end) / v."""
    import hapamp_sim as hs
    from hapamp_sim.blocks import envelope
    bumps = [{"kind": "bump", "position": 5e-3, "width": 2e-3, "height": 20e-6},
             {"kind": "bump", "position": 47e-3, "width": 1e-3, "height": 20e-6}]
    d = hs.load_scenario("scenarios/surfaces/surface1_bump.yaml",
                         overrides={"duration": 10.0, "surface.defects": bumps}).data
    prof = envelope.run_profile(d)
    t = np.arange(0.0, 10.0, 1e-3)
    xp = np.interp(t, [0.0, d["platform"]["start_time"], 10.0], [0.0, 0.0, 5e-3 * (10.0 - d["platform"]["start_time"])])
    xm = -3.0 * np.interp(xp, prof["x"], prof["locus_minus_radius"])
    sp = spatial.analyse(LoggedSignals(t, x_platform=xp, x_m=xm), d, prof, 2.0)
    early, late = sp["defects_truth"]
    assert not early["covered"] and "before the steady window" in early["reason"]
    assert not late["covered"] and "window too short" in late["reason"] and "run at least" in late["reason"]
    need = float(late["reason"].split("run at least ")[1].split(" s")[0])
    x_end = float(sp["grid"]["x"][-1]) - (sp["lag_m"] if math.isfinite(sp["lag_m"]) else 0.0)
    assert 10.0 + (47.5e-3 - x_end) / 5e-3 + 0.05 <= need <= 10.0 + (47.5e-3 - x_end) / 5e-3 + 0.15 + 1e-9


# --------------------------------------------------------------------------- spectra
def test_welch_segments_of_whole_periods_put_the_line_on_a_bin_with_its_power_whole():
    """A 10 mm sine, 3.7 periods: the segment is one period... at 37 mm, and one at 87 mm (floor(8.7 / 8));
    over segments of two whole periods (k = 2: the Hann window's square has no component at 2k bins) a
    'constant' detrend keeps the line's power exactly: sum P dq = A^2 / 2, at bin q = 1 / lambda."""
    lam, a = 10e-3, 3e-4
    for window in (37e-3, 87e-3):
        nper, how, why = spatial.welch_segment(int(window / DX), DX, period=lam)
        assert nper * DX == pytest.approx(lam) and how == "constant" and why is None
    nper, how, _ = spatial.welch_segment(int(170e-3 / DX), DX, period=lam)
    assert nper * DX == pytest.approx(2 * lam)
    x = np.arange(int(170e-3 / DX)) * DX
    q, spec = spatial._segments(a * np.sin(2 * np.pi * x / lam), nper, DX, how)
    psd = np.mean(np.abs(spec) ** 2, axis=0)
    assert q[int(np.argmax(psd))] == pytest.approx(1 / lam)
    assert np.sum(psd) * (q[1] - q[0]) == pytest.approx(a * a / 2, rel=1e-9)


def test_welch_segments_of_a_random_surface_resolve_its_longest_wavelength():
    """long cutoff 10 mm: segments at least 10 mm where N/8 is shorter (a 37 mm window), N/8 where it is
    longer (87 mm: 10.9 mm), capped at N/3 with a reason on a window shorter than 3 long cutoffs."""
    n37, n87, n20 = int(37e-3 / DX), int(87e-3 / DX), int(20e-3 / DX)
    assert spatial.welch_segment(n37, DX, longest=10e-3)[0] * DX >= 10e-3
    assert spatial.welch_segment(n87, DX, longest=10e-3)[0] == n87 // spatial.WELCH_SEGMENTS
    nper, _, why = spatial.welch_segment(n20, DX, longest=10e-3)
    assert nper == n20 // 3 and "too short" in why


def test_no_spectral_peak_below_two_cycles_of_the_window():
    """A drift (a parabola over the window) and nothing else: its largest bin after the linear detrend is the
    first; find_peak now starts at 2 / T (a component of one cycle is a drift), whatever fmin; a line of
    4.5 cycles is still found where it is."""
    fs, n = 100.0, 1000
    t = np.arange(n) / fs
    drift = (t - 5.0) ** 2
    f, _ = spectra.find_peak(drift, fs, fmin=0.0)
    assert f >= spectra.lowest_peak_frequency(n, fs) - 0.5 * fs / n  # refined within half a bin of 2 / T
    assert spectra.lowest_peak_frequency(n, fs) == pytest.approx(2.0 / (n / fs))
    # 4.5 cycles: the negative-frequency image leaks at most 1/(2 pi P (4 P^2 - 1)) = 4.4e-4 (spectra's
    # docstring) into the amplitude; twice that for the pull it also gives the refined frequency
    p = 4.5
    bound = 1.0 / (2 * math.pi * p * (4 * p * p - 1))
    f2, a2 = spectra.find_peak(np.sin(2 * np.pi * p / (n / fs) * t), fs, fmin=0.0)
    assert f2 == pytest.approx(p / (n / fs), rel=2 * bound) and a2 == pytest.approx(1.0, rel=2 * bound)


# --------------------------------------------------------------------------- warnings and unit hints
def _flat(**overrides):
    import hapamp_sim as hs
    return hs.load_scenario(PAPER / "sbc_surface1.yaml", overrides=overrides).flat


@pytest.mark.parametrize("key, value, needles", [
    ("platform.velocity", 5.0, ("platform.velocity = 5.0 m/s", "contact will be lost", "0.005 m/s")),
    ("surface.amplitude", 0.0, ("surface.amplitude = 0.0 m", "flat", "0.3e-3 m")),
    ("replica.encoder_resolution", 0.1, ("replica.encoder_resolution = 0.1 rad/count", "less than one",
                                         "the default")),
    ("controller.force_scale", 1e-9, ("controller.force_scale = 1e-09", "saturates", "the paper's 3")),
    ("replica.current_limit", 1e-9, ("replica.current_limit = 1e-09 A", "saturates", "default 5.0 A")),
])
def test_values_that_measure_nothing_are_warned_with_key_unit_and_a_sensible_value(key, value, needles):
    from hapamp_sim.config.degenerate import degenerate_warnings
    lines = degenerate_warnings(_flat(**{key: value}))
    assert len(lines) == 1 and lines[0].startswith(key), lines
    for n in needles:
        assert n in lines[0], lines[0]


def test_no_warning_on_the_shipped_scenarios():
    import hapamp_sim as hs
    from hapamp_sim.config.degenerate import degenerate_warnings
    for path in sorted(PAPER.glob("*.yaml")) + sorted((PAPER.parent / "surfaces").glob("*.yaml")):
        assert degenerate_warnings(hs.load_scenario(path).flat) == [], path


def test_the_velocity_bound_is_where_the_arm_can_no_longer_press_the_tip_down():
    """a_s = A (2 pi v / lambda)^2 against a_max = (I_max K_f + m g d / r) / m: a warning just above the v where
    they are equal, none just below (the bound's own closed form)."""
    from hapamp_sim.config.degenerate import degenerate_warnings
    f = _flat()
    a_max = (f["replica.current_limit"] * f["replica.force_constant"] + f["replica.mass"] * f["physics.gravity"]
             * f["replica.com_distance"] / f["replica.arm_radius"]) / f["replica.mass"]
    v_eq = f["surface.wavelength"] / (2 * math.pi) * math.sqrt(a_max / f["surface.amplitude"])
    assert degenerate_warnings(_flat(**{"platform.velocity": 1.01 * v_eq}))
    assert not degenerate_warnings(_flat(**{"platform.velocity": 0.99 * v_eq}))


def test_validate_warns_and_passes(capsys):
    rc = cli.main(["validate", str(PAPER / "sbc_surface1.yaml"), "--set", "platform.velocity=5"])
    cap = capsys.readouterr()
    assert rc == 0 and cap.out.startswith("ok: ")
    assert cap.err.startswith("warning: ") and "platform.velocity = 5.0 m/s" in cap.err


def test_a_wavelength_in_mm_is_refused_with_a_hint_in_metres(capsys):
    one_error(capsys, ["validate", PAPER / "sbc_surface1.yaml", "--set", "surface.wavelength=10"],
              "surface.wavelength = 10.0 m", "in metres", "0.01")


def test_an_encoder_coarser_than_the_travel_names_its_unit_and_default(capsys):
    one_error(capsys, ["validate", PAPER / "sbc_surface1.yaml", "--set", "replica.encoder_resolution=1e308"],
              "rad/count", "the default is")


# --------------------------------------------------------------------------- verdicts, report, console
def _report_summary(lost=False, **change):
    from test_metrics_outputs import _lose_contact
    from test_report import scenario, synthetic_run
    scen = scenario()
    for k, v in change.items():
        a, b = k.split(".")
        scen[a][b] = v
    sig = synthetic_run(scen)
    if lost:
        sig = _lose_contact(sig)
    return analysis.summarize(sig, scen), scen


def test_a_healthy_run_opens_with_its_verdicts_then_the_paper(tmp_path):
    """The synthetic SBC run (scales exactly 3, phase 180): every claim held; report.md's first section is the
    run's, the paper's claim after it, labelled."""
    summary, scen = _report_summary()
    v = verdicts.run_verdicts(summary, scen)
    assert not v["degenerate"] and [c["verdict"] for c in v["claims"]] == [verdicts.HELD] * 4
    md = report_md.write_report_md(tmp_path, summary, scen).read_text()
    assert md.index("## What this run shows") < md.index("Paper, Section V (what the paper claims")
    assert "| position scaled by s_x |" in md and "**held**" in md


def test_a_run_with_contact_lost_says_so_first_in_report_and_console(tmp_path):
    """Contact lost over 30-70 % of the window (test_metrics_outputs' _lose_contact): the report's first line
    after its heading and the console's first line say so; no claim reads held."""
    summary, scen = _report_summary(lost=True)
    md = report_md.write_report_md(tmp_path, summary, scen).read_text()
    body = md.split("## What this run shows\n\n", 1)[1]
    assert body.startswith("**Degenerate run**: contact lost")
    lines = cli._summary_lines(summary, scen)
    assert lines[0].startswith("  DEGENERATE RUN: contact lost")
    assert all(c["verdict"] == verdicts.CANNOT_SAY for c in verdicts.run_verdicts(summary, scen)["claims"])


def test_a_texture_below_the_encoder_says_so_first(tmp_path):
    """A replica encoder of 0.1 rad/count (the 0.6 mm texture turns the arm 0.012 rad: 0.12 counts)."""
    import hapamp_sim as hs
    summary, _ = _report_summary()
    scen = hs.load_scenario(PAPER / "sbc_surface1.yaml", overrides={"replica.encoder_resolution": 0.1}).data
    lines = cli._summary_lines(summary, scen)
    assert lines[0].startswith("  DEGENERATE RUN: replica.encoder_resolution = 0.1 rad/count")


def test_console_lines_carry_units_and_say_why_a_value_is_null():
    """The synthetic sinusoid: the reproduction bandwidth is null, and its line says why (reproduction.reason)."""
    summary, scen = _report_summary()
    lines = cli._summary_lines(summary, scen)
    bw = [ln for ln in lines if ln.strip().startswith("reproduction.bandwidth_hz")]
    assert bw and "n/a (" in bw[0] and "nan" not in bw[0] and "None" not in bw[0]
    ph = [ln for ln in lines if ln.strip().startswith("force_phase_deg")]
    assert ph[0].endswith(" deg")
    assert not any(ln.rstrip().endswith((" nan", " None")) for ln in lines)


def test_too_few_welch_averages_give_no_bandwidth_but_the_duration_that_does():
    """fabricated_surface1 (roughness on a 10 mm sine) on a 2.5-period window (2 .. 7 s: 25 mm): one-period
    half-overlapping segments give (25 - 10) / 5 + 1 = 4 averages < 5: no bandwidth, and the reason asks for
    5 averages, 3 periods of travel: 2 s + 30 mm / v = 8 s (+0.05, rounded up: 8.1 s); the 10 s window (40 mm:
    7 averages) reads one."""
    short = _ideal_analysis("fabricated_surface1", 7.0)
    assert math.isnan(short["bandwidth_per_m"])
    assert "window too short for the coherence" in short["reproduction_reason"]
    assert "run at least 8.1 s" in short["reproduction_reason"]
    ok = _ideal_analysis("fabricated_surface1", 10.0)
    assert "window too short for the coherence" not in (ok["reproduction_reason"] or "")
