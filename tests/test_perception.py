"""Perceptibility (issue 16, spec section 10, docs/perception.md): the threshold table and its loader, the
verdict logic on synthetic inputs, and the verdicts of the paper's surface 1 against closed forms."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import PAPER
from hapamp_sim import cli, perceive
from hapamp_sim.config.scenario import load_scenario
from hapamp_sim.config import thresholds as T
from hapamp_sim.results import perception as P

N = int(os.environ.get("HAPAMP_FUZZ_EXAMPLES", "200"))
SBC1 = PAPER / "sbc_surface1.yaml"
SHORT = ["duration=8.0"]  # 0.5 Hz: a 5.3 s steady window, 2.6 periods (the analysis needs 2)


# --------------------------------------------------------------------------- the table
def test_the_shipped_table_has_a_citation_and_a_validity_range_on_every_row():
    rows = P.load_table()
    assert {r.channel for r in rows} == set(T.CHANNELS)
    for r in rows:
        assert r.source and r.body_site and r.contactor and r.note
        assert 0.0 <= r.f_min_hz < r.f_max_hz
        assert r.threshold > 0.0 and r.measure in T.MEASURES
        assert (r.force_min_n is not None) == (r.channel == "force")
        # every row says what its number was checked against, or that it was not verified (docs/perception.md)
        assert "checked" in r.note or "NOT VERIFIED" in r.note, r.source
    # the spread: at the paper's 0.5 Hz two position sources disagree (most and least sensitive)
    at = [r for r in rows if r.channel == "position" and r.valid_at(0.5)]
    assert len(at) >= 2 and max(r.threshold for r in at) / min(r.threshold for r in at) > 2.0


def test_the_position_rows_are_the_angles_at_the_stated_lever():
    """0.13 deg and 2 deg (Taylor & McCloskey 1992) at 0.31 m, 2 deg (Tan et al. 1994) at 0.054 m."""
    rows = [r for r in P.load_table() if r.channel == "position"]
    for deg, lever, r in zip((0.13, 2.0, 2.0), (0.31, 0.31, 0.054), rows):
        assert r.threshold == pytest.approx(lever * math.radians(deg), rel=2e-3)  # the CSV's 3 digits


HEADER = ",".join(T.COLUMNS)
GOOD = "position,0.1,5,1e-3,detection,elbow,handle,,,Someone (2000) A paper,a note"


@pytest.mark.parametrize("line, match", [
    ("speed,0.1,5,1e-3,detection,elbow,handle,,,S (2000),n", r"row 1, column channel: 'speed'"),
    ("position,5,0.1,1e-3,detection,elbow,handle,,,S (2000),n", r"row 1, column f_max_hz"),
    ("position,0.1,5,-1,detection,elbow,handle,,,S (2000),n", r"row 1, column threshold: .* > 0"),
    ("position,0.1,5,2.0,detection,elbow,handle,,,S (2000),n", r"row 1, column threshold: .*in mm"),
    ("force,0.1,5,7,discrimination,pinch,plates,2.5,10,S (2000),n", r"row 1, column threshold: .*fraction"),
    ("force,0.1,5,0.07,discrimination,pinch,plates,,,S (2000),n", r"row 1, column force_min_n"),
    ("position,0.1,5,1e-3,detection,elbow,handle,1,2,S (2000),n", r"row 1, column force_min_n: only force"),
    ("position,0.1,5,1e-3,felt,elbow,handle,,,S (2000),n", r"row 1, column measure"),
    ("position,0.1,5,1e-3,detection,elbow,handle,,,,n", r"row 1, column source: empty"),
    ("position,0.1,nan,1e-3,detection,elbow,handle,,,S (2000),n", r"row 1, column f_max_hz: 'nan' is not finite"),
    ("position,0.1,5,1e-3,detection,elbow", r"row 1: 6 fields"),
])
def test_a_bad_row_names_the_file_row_and_column(line, match):
    with pytest.raises(T.TableError, match=r"^t\.csv: " + match):
        T.read_table_text(f"{HEADER}\n{GOOD}\n".replace(GOOD, line), "t.csv")


def test_a_bad_header_or_an_empty_table_is_refused():
    with pytest.raises(T.TableError, match=r"t\.csv: header: missing note"):
        T.read_table_text(HEADER.replace(",note", "") + "\n", "t.csv")
    with pytest.raises(T.TableError, match=r"unknown column 'extra'"):
        T.read_table_text(HEADER + ",extra\n", "t.csv")
    with pytest.raises(T.TableError, match=r"t\.csv: no rows"):
        T.read_table_text(HEADER + "\n", "t.csv")
    with pytest.raises(T.TableError, match=r"more than 1000 rows"):
        T.read_table_text(HEADER + "\n" + (GOOD + "\n") * 1001, "t.csv")


@settings(max_examples=N, deadline=None, database=None, derandomize=not os.environ.get("HAPAMP_FUZZ_RANDOM"),
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.data())
def test_fuzzed_tables_load_or_give_one_table_error(data):
    """Mutated shipped rows and random text: rows that pass every check, or a TableError naming the file."""
    base = open(T.default_table_path(), encoding="utf-8").read().splitlines()
    lines = list(base)
    for _ in range(data.draw(st.integers(0, 4))):
        i = data.draw(st.integers(0, len(lines) - 1))
        how = data.draw(st.sampled_from(["cut", "field", "junk", "dup"]))
        if how == "cut":
            lines[i] = lines[i][: data.draw(st.integers(0, len(lines[i])))]
        elif how == "field":
            parts = lines[i].split(",")
            j = data.draw(st.integers(0, len(parts) - 1))
            parts[j] = data.draw(st.sampled_from(["", "-1", "nan", "inf", "1e400", "x", '"', "0", "1e9", "force"]))
            lines[i] = ",".join(parts)
        elif how == "junk":
            lines[i] = data.draw(st.text(max_size=60))
        else:
            lines.insert(i, lines[i])
    text = "\n".join(lines)
    try:
        rows = T.read_table_text(text, "fuzz.csv")
    except T.TableError as e:
        assert str(e).startswith("fuzz.csv: ") and "\n" not in str(e)
        return
    for r in rows:
        assert r.channel in T.CHANNELS and 0 <= r.f_min_hz < r.f_max_hz and r.threshold > 0 and r.source


def test_perception_thresholds_key_resolves_like_surface_file(tmp_path):
    table = tmp_path / "my.csv"
    table.write_text(f"{HEADER}\n{GOOD}\n")
    scen = tmp_path / "s.yaml"
    scen.write_text(SBC1.read_text() + "perception:\n  thresholds: my.csv\n")
    sc = load_scenario(scen)
    import hashlib
    assert sc["perception.thresholds"] == str(table)
    assert sc["perception.thresholds_sha256"] == hashlib.sha256(table.read_bytes()).hexdigest()
    assert load_scenario(SBC1)["perception.thresholds"] is None  # null: the shipped table


def test_a_bad_thresholds_file_is_exit_2_naming_file_row_and_column(tmp_path, capsys):
    table = tmp_path / "bad.csv"
    table.write_text(f"{HEADER}\n{GOOD}\n{GOOD.replace('detection', 'sniff')}\n")
    assert cli.main(["validate", str(SBC1), "--set", f"perception.thresholds={table}"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "perception.thresholds" in err and "row 2, column measure" in err
    assert str(table) in err and "Traceback" not in err
    assert cli.main(["validate", str(SBC1), "--set", f"perception.thresholds={tmp_path / 'none.csv'}"]) == 2
    assert "no such file" in capsys.readouterr().err
    table.write_text(f"{HEADER}\n{GOOD}\n")
    assert cli.main(["validate", str(SBC1), "--set", f"perception.thresholds={table}",
                     "--set", "perception.thresholds_sha256=" + "0" * 64]) == 2
    assert "perception.thresholds_sha256" in capsys.readouterr().err


# --------------------------------------------------------------------------- the verdict logic
ROWS = T.read_table_text("\n".join([
    HEADER,
    "position,0.1,5,1e-3,detection,elbow,handle,,,Most (2000),n",
    "position,0.1,2,4e-3,detection,elbow,handle,,,Least (2001),n",
    "force,0.4,16,0.07,discrimination,pinch,plates,2.5,10,Pang (1991),n",
    "vibration,150,200,1e-8,detection,hand,cylinder,,,Brisben (1999),n",
]), "synthetic.csv")


@pytest.mark.parametrize("amplitude, margin", [(1e-3, 0.0), (1e-2, 20.0), (1e-4, -20.0), (2e-3, 6.0206)])
def test_a_margin_at_above_and_below_threshold(amplitude, margin):
    v = P.channel_verdict(ROWS, "position", 1.0, amplitude)
    assert v["margin_db"] == pytest.approx(margin, abs=1e-4) and v["reason"] is None
    # the spread: against the least sensitive row valid at 1 Hz (4 mm), 20 log10(4) dB lower
    assert v["margin_db_least_sensitive"] == pytest.approx(margin - 20 * math.log10(4.0), abs=1e-4)
    assert P.verdict({"position": v})["perceivable"] is (margin >= 0.0)


def test_outside_every_rows_range_is_no_data():
    v = P.channel_verdict(ROWS, "position", 7.0, 1e-2)  # rows end at 5 Hz
    assert v["margin_db"] is None and v["reason"].startswith("no data: no position row holds at 7 Hz")
    at3 = P.channel_verdict(ROWS, "position", 3.0, 1e-3)  # only the 0.1-5 Hz row: no spread left
    assert at3["margin_db"] == at3["margin_db_least_sensitive"] == pytest.approx(0.0, abs=1e-12)
    f = P.channel_verdict(ROWS, "force", 0.5, 0.1, mean_force=2.4)  # Pang's range starts at 2.5 N
    assert f["margin_db"] is None and "mean force 2.4 N" in f["reason"]
    f = P.channel_verdict(ROWS, "force", 0.5, 0.14, mean_force=2.5)
    assert f["margin_db"] == pytest.approx(20 * math.log10(2.0), abs=1e-9)
    none = P.verdict({"position": v, "force": P.channel_verdict(ROWS, "force", 100.0, 0.1, 3.0)})
    assert none["margin_db"] is None and none["perceivable"] is None and "no data" in none["reason"]


def test_the_run_margin_is_the_largest_channel_and_names_it():
    chans = {"position": P.channel_verdict(ROWS, "position", 0.5, 5e-4),  # -6 dB
             "force": P.channel_verdict(ROWS, "force", 0.5, 0.14, 5.0),  # +6 dB
             "vibration": P.channel_verdict(ROWS, "vibration", 60.0, 1e-6)}  # no data
    v = P.verdict(chans)
    assert v["channel"] == "force" and v["margin_db"] == pytest.approx(6.0206, abs=1e-4) and v["perceivable"]


def test_min_position_scale_from_the_margins():
    assert P.min_position_scale({"perceivable": True}, {"margin_db": -50.0}, 3.0) == 1.0
    assert P.min_position_scale({"perceivable": False}, {"margin_db": 20 * math.log10(1.5)}, 3.0) == \
        pytest.approx(2.0, rel=1e-12)
    assert P.min_position_scale({"perceivable": False}, {"margin_db": -41.0}, 1.0) is None  # needs 112 > 100
    assert P.min_position_scale({"perceivable": False}, {"margin_db": None}, 1.0) is None


def test_band_peak_reads_a_sine_inside_its_band_only():
    """A sine of 8.5 periods plus a larger one outside the band: the in-band amplitude to the Hann window's
    negative-frequency leakage bound 1/(2 pi P (4 P^2 - 1)) (< 1e-4 at P = 8.5) plus the out-of-band line's
    skirt at 20 bins (< 1e-4 relative, Hann sidelobes fall as 1/k^3)."""
    fs, n = 1000.0, 17000
    t = np.arange(n) / fs
    x = 1e-3 * np.sin(2 * np.pi * 0.5 * t + 0.3) + 5e-3 * np.sin(2 * np.pi * 30.0 * t)
    f, a = P.band_peak(x, fs, 0.1, 5.0)
    assert f == pytest.approx(0.5, rel=1e-3) and a == pytest.approx(1e-3, rel=2e-4)
    f, a = P.band_peak(x, fs, 10.0, 40.0)
    assert f == pytest.approx(30.0, rel=1e-5) and a == pytest.approx(5e-3, rel=2e-4)


def test_hand_force_gain_closed_form():
    d = {"operator": {"model": "impedance", "stiffness": 300.0, "damping": 5.0, "mean_time_constant": 5.0}}
    w = 2 * math.pi * 0.5
    expect = abs(300.0 * 1j * w * 5.0 / (1 + 1j * w * 5.0) + 1j * w * 5.0)
    assert P.hand_force_gain(d, 0.5) == pytest.approx(expect, rel=1e-14)
    assert P.hand_force_gain({"operator": dict(d["operator"], model="constant_force")}, 0.5) == 0.0


# --------------------------------------------------------------------------- runs of surface 1
@pytest.fixture(scope="module")
def surface1():
    """sbc_surface1 (short) at its amplitude and 60 times smaller: (scenario, signals, perception) each."""
    out = []
    for amp in (0.3e-3, 0.3e-3 / 60):
        sc = load_scenario(SBC1, overrides=SHORT + [f"surface.amplitude={amp!r}"])
        sig, per = perceive.simulate_perception(sc)
        out.append((sc, sig, per))
    return out


def test_surface1_direct_position_margin_is_the_envelope_amplitude_against_the_table(surface1):
    """A sine with R A k^2 < 1 is its own envelope: the probe's felt amplitude is A; the window holds 2.6
    periods, so the Hann estimate's leakage (< 1/(2 pi P (4P^2 - 1)) = 2.3e-3 at P = 2.6) bounds the error:
    0.02 dB (and the 5 um case the same, up to the envelope's 12 nm sampling error, 2.4e-3 relative)."""
    rows = P.load_table()
    thr = min(r.threshold for r in rows if r.channel == "position" and r.valid_at(0.5))
    for (sc, _, per), amp in zip(surface1, (0.3e-3, 0.3e-3 / 60)):
        d = per["direct"]["channels"]["position"]
        assert d["frequency_hz"] == pytest.approx(0.5, rel=1e-2)
        assert d["margin_db"] == pytest.approx(20 * math.log10(amp / thr), abs=0.05)


def test_surface1_verdicts_and_a_60_times_smaller_amplitude(surface1):
    (_, _, big), (sc_small, sig_small, small) = surface1
    assert big["direct"]["verdict"]["perceivable"] is False and big["amplified"]["verdict"]["perceivable"] is True
    assert big["amplified"]["verdict"]["channel"] == "position"
    want = 20 * math.log10(60.0)
    # direct: the closed form is linear in the amplitude (envelope = the sine): the same estimator on A and A/60;
    # the Hann leakage bound at 2.6 periods (2.3e-3, test above) on each: 2 x 0.02 dB
    dd = big["direct"]["verdict"]["margin_db"] - small["direct"]["verdict"]["margin_db"]
    assert dd == pytest.approx(want, abs=0.04)
    # amplified: the loop model is linear in the surface (contact kept, no saturation), so the felt x_m scales by 60
    # up to the loop's noise (encoder quantisation through the controller) on the small run's amplitude estimate:
    # the noise floor of x_m next to the line, measured, bounds that error (3 x: the Rayleigh 0.2 % tail), plus the
    # estimator's 0.04 dB. Not derived from the two margins themselves (that would be an identity).
    run = perceive._run_context(sig_small, sc_small.data)
    from hapamp_sim.results.spectra import prepare
    amp = small["amplified"]["channels"]["position"]["amplitude"]
    noise = P.noise_floor(prepare(run.w["x_m"]), run.fs, (0.0, 5.4), 0.5)
    tol = 20 * math.log10(1 + 3 * noise / amp) + 0.04
    assert noise > 0 and tol < 1.0  # the bound is informative: the small run is well above its noise
    da = big["amplified"]["verdict"]["margin_db"] - small["amplified"]["verdict"]["margin_db"]
    assert da == pytest.approx(want, abs=tol)


def test_surface1_force_felt_is_the_hand_impedance_times_the_felt_position(surface1):
    """f_h = F_op - K_h (x_m - xbar) - B_h xd_m: its 0.5 Hz amplitude is hand_force_gain times x_m's (an
    independent route through the logged f_h); the shipped force row (2.5-10 N) does not hold at 2.4 N."""
    sc, sig, per = surface1[0]
    run = perceive._run_context(sig, sc.data)
    f, ax = P.band_peak(run.w["x_m"], run.fs, 0.1, 5.0)
    _, af = P.band_peak(run.w["f_h"], run.fs, 0.1, 5.0)
    assert af == pytest.approx(P.hand_force_gain(sc.data, f) * ax, rel=0.01)
    assert per["amplified"]["channels"]["force"]["margin_db"] is None
    assert "no data" in per["amplified"]["channels"]["force"]["reason"]


@pytest.mark.slow
def test_min_position_scale_agrees_with_a_bisection_over_the_scale_by_simulation(surface1):
    sc, _, per = surface1[0]
    predicted = per["min_position_scale"]
    found = perceive.bisect_scale(sc, rtol=0.01, s0=predicted)
    assert found["value"] is not None
    assert found["value"] == pytest.approx(predicted, rel=0.10)  # the 10 %


def test_perceive_refuses_a_surface_it_cannot_scale(capsys, tmp_path):
    assert cli.main(["perceive", str(SBC1), "--set", "surface.kind=flat", "--out", str(tmp_path / "o")]) == 2
    for rtol in ("0", "-1", "1e308", "1e-308", "nan", "abc"):  # exit 2 before simulating, nothing written
        assert cli.main(["perceive", str(SBC1), "--rtol", rtol, "--out", str(tmp_path / "r")]) == 2
        assert not (tmp_path / "r").exists()
    err = capsys.readouterr().err
    assert "surface.kind" in err and "cannot scale a flat surface" in err and not (tmp_path / "o").exists()


@pytest.mark.slow
def test_perceive_writes_its_folder(tmp_path, capsys):
    out = tmp_path / "p"
    assert cli.main(["perceive", str(SBC1), "--set", "duration=8.0", "--out", str(out), "--rtol", "0.02"]) == 0
    import json
    doc = json.loads((out / "perceive.json").read_text())
    assert (out / "scenario.yaml").is_file() and (out / ".hapamp-run").is_file()
    assert doc["amplified"]["min_amplitude_m"] < 0.3e-3 < doc["direct"]["min_amplitude_m"]
    # the bisections land on the linear predictions (margins linear in the amplitude) to the bracket and 1 %
    for case in ("direct", "amplified"):
        assert doc[case]["min_factor"] == pytest.approx(doc[case]["predicted_factor"], rel=0.03)
    assert doc["gain"] == pytest.approx(3.0, rel=0.05)  # about s_x = 3


def test_the_dominant_component_is_looked_for_where_the_table_has_rows():
    """A large 80 Hz line sits in the gap between the vibration rows (10-40, 150-200 Hz here): the channel reads the
    small 175 Hz line, which has a threshold, not the one it cannot judge."""
    fs, n = 2000.0, 20000
    t = np.arange(n) / fs
    x = 1e-5 * np.sin(2 * np.pi * 80.0 * t) + 1e-7 * np.sin(2 * np.pi * 175.0 * t)
    f, a = P.dominant(x, fs, ROWS, "vibration", 0.1)
    assert f == pytest.approx(175.0, rel=1e-4) and a == pytest.approx(1e-7, rel=0.02)  # the 80 Hz line's skirt
    assert P.dominant(x, fs, ROWS, "vibration", 500.0) == (pytest.approx(math.nan, nan_ok=True), 0.0)


def test_report_line_states_both_verdicts_margins_and_channel():
    from hapamp_sim.results import report_md
    s = {"perception": {"direct": {"margin_db": -7.41, "margin_db_least_sensitive": -15.9, "channel": "position"},
                        "amplified": {"margin_db": 2.06, "margin_db_least_sensitive": -6.45},
                        "channel": "position", "perceivable_direct": False, "perceivable_amplified": True,
                        "min_position_scale": 2.37, "reason": None}}
    (line,) = report_md.perception_line(s)
    assert "directly not perceivable (margin -7.4 dB" in line and "through the amplifier perceivable (margin +2.1 dB" in line
    assert "channel position" in line and "2.37" in line
    assert report_md.perception_line({}) == []


def test_the_thenar_vibration_rows_follow_the_verified_shape_from_their_anchor():
    """Flat to 40 Hz, then 12 dB/octave (x 10^(12/20) = 3.98 per octave) to the 250 Hz minimum (Verrillo 1963, as
    Gescheider & Verrillo describe it): each stepped row is the curve at its lower end, to the CSV's 2 digits."""
    rows = sorted((r for r in P.load_table() if r.channel == "vibration" and "thenar" in r.body_site),
                  key=lambda r: r.f_min_hz)
    anchor = rows[-1].threshold  # the minimum, at 250 Hz
    curve = lambda f: anchor * 10 ** (12 / 20 * math.log2(250.0 / max(f, 40.0)))  # noqa: E731
    for r in rows:
        assert r.threshold == pytest.approx(curve(r.f_min_hz), rel=0.03), r
        assert r.threshold >= curve(r.f_max_hz) * (1 - 0.03)  # the row never understates the curve in its range


def test_noise_floor_is_the_rayleigh_median_of_white_noise_and_ignores_the_line():
    """White Gaussian noise sigma: a Hann bin's amplitude (2/sum w)|X| is Rayleigh with E|X|^2 = 6 sigma^2 / N, so its
    median is sqrt(3/N) sigma sqrt(2 ln 2); the sample median over M bins has a relative SD 1/(2 ln 2 sqrt(M)) (M ~
    4800 here: 1 %): 5 SD. A strong line at f (its +-4 bins left out) does not move it."""
    from hapamp_sim.results.spectra import prepare
    fs, n, sigma = 1000.0, 20000, 1e-6
    rng = np.random.default_rng(3)
    t = np.arange(n) / fs
    x = sigma * rng.standard_normal(n) + 1e-3 * np.sin(2 * np.pi * 100.0 * t)
    m = P.noise_floor(prepare(x), fs, (10.0, 250.0), 100.0)
    expect = math.sqrt(3.0 / n) * sigma * math.sqrt(2 * math.log(2))
    assert m == pytest.approx(expect, rel=5 / (2 * math.log(2) * math.sqrt(4800)))


def test_a_felt_line_below_three_times_the_loop_noise_is_not_judged():
    """The amplified case reads the felt signal at the texture's frequency; a felt line that does not stand out of the
    felt signal's noise (3 x the band median, the Rayleigh 0.2 % tail) is no verdict, one above it is judged."""
    fs, n = 1000.0, 20000
    t = np.arange(n) / fs
    z = 1e-3 * np.sin(2 * np.pi * 0.5 * t)
    rng = np.random.default_rng(5)
    noise = 1e-6 * rng.standard_normal(n)
    from hapamp_sim.results.spectra import prepare
    floor = P.noise_floor(prepare(noise), fs, (0.0, 5.4), 0.5)
    sc = {"operator": {"model": "constant_force"}}
    rows = P.load_table()
    for k, judged in ((1.0, False), (10.0, True)):
        x = k * floor * np.sin(2 * np.pi * 0.5 * t) + noise
        v = P.texture_verdicts(rows, z, fs, 0.05, sc, 2.0, felt=(x, np.full(n, 2.0) + 0 * x))
        assert (v["position"]["margin_db"] is not None) is judged, v["position"]
        if not judged:
            assert "does not stand out of the loop's noise" in v["position"]["reason"]
        # the force channel: no row holds at 2 N, which the reason says whatever the noise (f_h constant here)
        assert "no data" in v["force"]["reason"]
