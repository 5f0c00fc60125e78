"""Recordings and replays (issue 28): `hapamp record`, `replica.source: recording`, the self-replay check."""
import json
import math

import numpy as np
import pytest

from conftest import make_scenario, one_error
from hapamp_sim import api, cli, recording
from hapamp_sim.loop import engines, fastloop, simulate

SHORT = dict(duration=1.7, platform__start="time", platform__start_time=0.4, analysis__settle_time=0.0,
             surface__wavelength=3e-3, log__decimation=1)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A short SBC run logged every period, and its recording (`hapamp record RUN_DIR`)."""
    tmp = tmp_path_factory.mktemp("replay")
    sc = make_scenario(**SHORT, replica__position_noise=2e-6, seed=3)  # noisy counts: the file must carry them
    res = api.run(sc, out=str(tmp / "run"), figures=False)
    assert cli.main(["record", str(tmp / "run"), "--out", str(tmp / "rec.npz")]) == 0
    return tmp, res


def _replay(rec, **kw):
    return make_scenario(**{**SHORT, "replica__position_noise": 2e-6, "seed": 3, "replica__source": "recording",
                            "replica__recording": str(rec), **kw})


def test_recording_holds_the_runs_counts_and_currents(recorded):
    tmp, res = recorded
    rec = recording.load(tmp / "rec.npz")
    s, d = res.signals, res.scenario.data
    r, q = d["replica"]["arm_radius"], d["replica"]["encoder_resolution"]
    c = rec.columns["count_r"]
    assert np.array_equal(c, np.round(c))  # whole counts, and exactly the logged encoder positions
    np.testing.assert_array_equal(r * (c * q), s["x_r_enc"])
    np.testing.assert_array_equal(rec.columns["i_r_ref"], s["i_r_ref"])
    np.testing.assert_array_equal(rec.columns["f_r_true"], s["f_r_true"])
    assert rec.rig == recording.rig_of(d) and rec.provenance["source"] == "run"
    assert rec.period == d["control_period"] and rec.n == len(s.t)


def test_self_replay_reproduces_every_signal_bit_for_bit_compiled(recorded):
    """The replay steps the same composed model: the master's law gets the very payload of the run (the
    replica axis observes the same counts and currents), so every master signal is the same to the bit; and
    the simulated arm, driven by the recorded currents on the same platform, repeats the replica's truth."""
    tmp, res = recorded
    out = tmp / "replay"
    rep = api.run(_replay(tmp / "rec.npz"), out=str(out), figures=False)
    assert rep.signals.names == res.signals.names
    for name in res.signals.names:
        np.testing.assert_array_equal(rep.signals[name], res.signals[name], err_msg=name)
    text = (out / "report.md").read_text()
    assert "**Replay**" in text and str(tmp / "rec.npz") in text and "open at the channel" in text
    def same(s):  # every analysis runs on the replay and gives the run's numbers (its own time aside)
        return json.dumps({k: v for k, v in s.items() if k != "wall_time_s"}, sort_keys=True, default=str)
    assert same(rep.summary) == same(res.summary)


def test_self_replay_is_bit_for_bit_on_the_reference_engine_too(tmp_path):
    """The first 3000 periods (105 ms) on the plain-Python loop, the tip on the surface from t = 0 (initial gap 0:
    the contact force, and the RFOB estimate the payload carries, are in play), both engines."""
    kw = dict(SHORT, replica__position_noise=2e-6, seed=3, replica__initial_gap=0.0)
    sig, _ = api.simulate_scenario(make_scenario(**kw))  # the recording, from the compiled engine
    recording.write(recording.from_signals(sig, make_scenario(**kw).data), tmp_path / "r.npz")
    n = 3000
    orig = simulate.prepare(make_scenario(**kw)).with_loop(n_steps=n)
    rep = simulate.prepare(make_scenario(**kw, replica__source="recording",
                                         replica__recording=str(tmp_path / "r.npz"))).with_loop(n_steps=n)
    assert rep.cp.replay.on == 1 and orig.cp.replay.on == 0
    a = engines.run_loop(orig, "reference").log
    b = engines.run_loop(rep, "reference").log
    row = [name for name, _, _ in orig.signals].index("f_contact")
    assert np.max(a[row]) > 0.1  # in contact (N)
    np.testing.assert_array_equal(a, b)
    if fastloop.available():
        np.testing.assert_array_equal(engines.run_loop(rep, "compiled").log, b)


def test_the_replay_reads_the_recording_and_not_the_model(recorded, tmp_path):
    """Counts shifted by 200 (a 0.6 mm tip offset at r = 5 cm, 2^20 counts/rev) move a position-law master
    (5) by s_x times that offset: X_m / X_r = s_x (K_d s + K_p) / (s^2 + K_d s + K_p) is s_x at s = 0, its slow
    pole (-1.502 1/s) all but cancelled by the zero (-K_p / K_d = -1.5 1/s: 0.15 % of the step left), the
    hand's extra K_h dx a constant disturbance the DOB removes: within 1 %. The replica's truth (the same
    recorded currents) is unchanged."""
    tmp, res = recorded
    rec = recording.load(tmp / "rec.npz")
    cols = {k: np.array(v) for k, v in rec.columns.items()}
    cols["count_r"] += 200.0
    recording.write(recording.Recording(cols, rec.rig, rec.provenance), tmp_path / "s.npz")
    law = dict(controller__kind="position", controller__replica_force_reference=1.0)
    shifted, _ = api.simulate_scenario(_replay(tmp_path / "s.npz", **law))
    plain, _ = api.simulate_scenario(_replay(tmp / "rec.npz", **law))
    np.testing.assert_array_equal(shifted["x_r"], res.signals["x_r"])
    d = res.scenario.data
    dx = 200.0 * d["replica"]["encoder_resolution"] * d["replica"]["arm_radius"]
    tail = shifted.t > 0.2
    shift = shifted["x_m_enc"][tail] - plain["x_m_enc"][tail]
    assert np.mean(shift) == pytest.approx(3.0 * dx, rel=0.01)


def test_a_replay_under_another_master_law_keeps_the_replicas_truth(recorded):
    """The loop is open at the channel: under the position law the master moves otherwise, the replica
    (recorded currents, same platform start from the recorded RFOB) does not."""
    tmp, res = recorded
    sig, _ = api.simulate_scenario(_replay(tmp / "rec.npz", controller__kind="position",
                                           controller__replica_force_reference=1.0))
    for name in ("x_r", "f_r_true", "x_r_enc", "f_r", "i_r_ref"):
        np.testing.assert_array_equal(sig[name], res.signals[name], err_msg=name)
    assert not np.array_equal(sig["x_m"], res.signals["x_m"])


def test_a_lab_csv_sine_replays_with_the_expected_amplitude(tmp_path):
    """A hand-written lab CSV at 70 us (resampled to the 35 us control period): a 2 Hz, 0.1 mm tip sine in
    counts. Under the position law (5) with ideal acceleration control the master follows
    X_m / (s_x X_r) = (K_d G s + K_p) / (s^2 + K_d G s + K_p), G = g_pd / (s + g_pd) the pseudo-derivative of
    both velocities; the hand's impedance residual after the DOB is about K_h (w / g_d) / (M |s^2 + ...|)
    ~ 0.2 % and the encoder's quantisation 1/333 of the amplitude: within 2 % of that closed form."""
    T, f, A, r, res = 70e-6, 2.0, 1e-4, 0.05, 2 * math.pi / 2**20
    t = np.arange(int(1.7 / T) + 2) * T
    counts = np.round(A * np.sin(2 * math.pi * f * t) / (r * res))
    i = 0.0586 + 0.02 * np.sin(2 * math.pi * f * t)  # about the arm's gravity hold, plus a sine
    lines = ["t_s,count_r,i_r_ref_A"] + [f"{a:.9g},{c:.0f},{b:.9g}" for a, c, b in zip(t + 12.5, counts, i)]
    (tmp_path / "lab.csv").write_text("\n".join(lines) + "\n")
    (tmp_path / "rig.yaml").write_text(f"name: bench\ncontrol_period: 35.0e-6\nencoder_resolution: {res!r}\n"
                                       "arm_radius: 0.05\nnominal_mass: 0.106\nnominal_force_constant: 8.87\n")
    assert cli.main(["record", "--from-csv", str(tmp_path / "lab.csv"), "--rig", str(tmp_path / "rig.yaml"),
                     "--out", str(tmp_path / "lab.npz")]) == 0
    rec = recording.load(tmp_path / "lab.npz")
    assert rec.period == 35e-6 and "linear interpolation" in rec.provenance["resampling"]
    sx, kp, kd, gpd = 2.0, 1500.0, 1000.0, 250.0
    sc = make_scenario(**{**SHORT, "log__decimation": 10, "controller__kind": "position",
                          "controller__position_scale": sx, "controller__replica_force_reference": 1.0,
                          "replica__source": "recording", "replica__recording": str(tmp_path / "lab.npz")})
    sig, _ = api.simulate_scenario(sc)
    w = 2 * math.pi * f
    s = 1j * w
    g = gpd / (s + gpd)
    expected = sx * A * abs((kd * g * s + kp) / (s * s + kd * g * s + kp))
    keep = sig.t > 0.5
    tt = sig.t[keep]
    basis = np.column_stack([np.sin(w * tt), np.cos(w * tt), np.ones_like(tt), tt])
    coef, *_ = np.linalg.lstsq(basis, sig["x_m_enc"][keep], rcond=None)
    assert math.hypot(coef[0], coef[1]) == pytest.approx(expected, rel=0.02)


# --------------------------------------------------------------------------- refusals


def _csv(tmp_path, text, rig=None):
    (tmp_path / "rig.yaml").write_text(rig or "encoder_resolution: 6.0e-6\narm_radius: 0.05\nnominal_mass: 0.106\n"
                                              "nominal_force_constant: 8.87\n")
    (tmp_path / "lab.csv").write_text(text)
    return ["record", "--from-csv", tmp_path / "lab.csv", "--rig", tmp_path / "rig.yaml", "--out", tmp_path / "o.npz"]


GOOD = "t_s,count_r,i_r_ref_A\n0,0,0.1\n35e-6,1,0.1\n70e-6,2,0.1\n"


@pytest.mark.parametrize("text, column, what", [
    ("t_s,count_r\n0,0\n1e-3,1\n", "i_r_ref_A", "missing"),
    ("t_s,count_r,i_r_ref_A,volts\n0,0,0,1\n", "volts", "not a recording column"),
    ("t_s,count_r,i_r_ref_A\n0,0,0.1\n35e-6,x,0.1\n", "count_r", "line 3"),
    ("t_s,count_r,i_r_ref_A\n0,0,0.1\n35e-6,1,nan\n", "i_r_ref_A", "not finite"),
    ("t_s,count_r,i_r_ref_A\n0,0,0.1\n35e-6,1,0.1\n20e-6,2,0.1\n", "t_s", "not strictly increasing"),
    ("t_s,count_r,i_r_ref_A\n0,0,0.1\n35e-6,1,0.1\n105e-6,2,0.1\n", "t_s", "not uniformly sampled"),
    ("t_s,count_r,i_r_ref_A\n0,0,100\n35e-6,1,2000\n", "i_r_ref_A", "amperes?"),
    ("t_s,count_r,i_r_ref_A\n0,0,0.1\n35,1,0.1\n", "t_s", "seconds?"),
    ("t_s,count_r,i_r_ref_A\n0,0,0.1\n", "t_s", "at least 2"),
])
def test_a_malformed_lab_csv_is_refused_naming_the_file_and_the_column(tmp_path, capsys, text, column, what):
    line = one_error(capsys, _csv(tmp_path, text), str(tmp_path / "lab.csv"), f"column {column}", what)
    assert not (tmp_path / "o.npz").exists(), line


@pytest.mark.parametrize("rig, what", [
    ("arm_radius: 0.05\nnominal_mass: 0.106\nnominal_force_constant: 8.87\n", "encoder_resolution is missing"),
    ("encoder_resolution: 6.0e-6\narm_radius: 50\nnominal_mass: 0.106\nnominal_force_constant: 8.87\n", "metres?"),
    ("encoder_resolution: 6.0e-6\narm_radius: 0.05\nnominal_mass: -1\nnominal_force_constant: 8.87\n", "> 0"),
    ("encoder_resolution: 6.0e-6\narm_radius: 0.05\nnominal_mass: 0.1\nnominal_force_constant: 8.87\nfoo: 1\n",
     "'foo' is not a rig constant"),
])
def test_a_bad_rig_file_is_refused_naming_it(tmp_path, capsys, rig, what):
    one_error(capsys, _csv(tmp_path, GOOD, rig), str(tmp_path / "rig.yaml"), what)


def _bad_npz(tmp_path, good, **change):
    rec = recording.load(good)
    cols = {k: np.array(v) for k, v in rec.columns.items()}
    for k, v in change.items():
        if v is None:
            del cols[k]
        else:
            cols[k] = v(cols[k])
    recording.write(recording.Recording(cols, rec.rig, rec.provenance), tmp_path / "bad.npz")
    return tmp_path / "bad.npz"


def _nan_at_7(a):
    a[7] = np.nan
    return a


@pytest.mark.parametrize("change, column, what", [
    (dict(i_r_ref=None), "i_r_ref", "missing"),
    (dict(count_r=lambda a: a[:-1]), "count_r", "samples, but t has"),
    (dict(f_r_true=_nan_at_7), "f_r_true", "sample 7 is not finite"),
    (dict(t=lambda a: a * 1.01), "t", "control_period"),
    (dict(x_r=lambda a: a + 5.0), "x_r", "metres?"),
])
def test_a_malformed_recording_is_refused_by_the_scenario(recorded, tmp_path, capsys, change, column, what):
    tmp, _ = recorded
    bad = _bad_npz(tmp_path, tmp / "rec.npz", **change)
    (tmp_path / "s.yaml").write_text(f"name: r\nduration: 1.7\ntimestep: 35e-6\nseed: 0\n"
                                     "controller: {kind: sbc, position_scale: 3, force_scale: 3, kp: 1500, "
                                     "kd: 1000, cf: 1}\nplatform: {start: time, start_time: 0.4, velocity: 5e-3}\n"
                                     "analysis: {settle_time: 0}\ncontact: {model: analytic}\n"
                                     "surface: {kind: sinusoid, amplitude: 0.3e-3, wavelength: 3e-3}\n"
                                     f"replica: {{source: recording, recording: {bad.name}}}\n")
    one_error(capsys, ["validate", tmp_path / "s.yaml"], str(tmp_path / "s.yaml"), "replica.recording",
              str(bad), f"column {column}", what)


def test_replays_are_refused_where_they_cannot_run(recorded, tmp_path, capsys):
    tmp, _ = recorded
    base = ["validate", "tests/../scenarios/paper/sbc_surface1.yaml", "--set", "replica.source=recording"]
    one_error(capsys, base, "replica.recording", "required for replica.source recording")
    rec = f"replica.recording={tmp / 'rec.npz'}"
    one_error(capsys, base + ["--set", rec], "duration", "longer than the recording")
    one_error(capsys, base[:2] + ["--set", rec], "replica.recording", "replica.source is model")
    one_error(capsys, base + ["--set", rec, "--set", "duration=1.5", "--set", "replica.arm_radius=0.06"],
              "replica.arm_radius", "leave the key out")
    (tmp_path / "x.npz").write_bytes(b"not a zip")
    one_error(capsys, base + ["--set", f"replica.recording={tmp_path / 'x.npz'}"], str(tmp_path / "x.npz"),
              "cannot be read as a recording")


def test_a_decimated_run_is_refused_with_the_hint(tmp_path, capsys):
    sc = make_scenario(**{**SHORT, "log__decimation": 10, "duration": 1.7})
    api.run(sc, out=str(tmp_path / "run"), figures=False)
    one_error(capsys, ["record", tmp_path / "run", "--out", tmp_path / "r.npz"], "log.decimation is 10",
              "--set log.decimation=1")
    one_error(capsys, ["record", "--out", tmp_path / "r.npz"], "either RUN_DIR or --from-csv")
    one_error(capsys, ["record", tmp_path / "run", "--out", tmp_path / "run" / "r.npz"], "lies inside")


@pytest.mark.parametrize("cmd", ["identify", "linear", "frf", "stability", "perceive"])
def test_commands_that_close_the_loop_refuse_a_replay(recorded, tmp_path, capsys, cmd):
    tmp, _ = recorded
    argv = [cmd, "scenarios/paper/sbc_surface1.yaml", "--set", "replica.source=recording", "--set",
            f"replica.recording={tmp / 'rec.npz'}"]
    for k, v in SHORT.items():
        argv += ["--set", f"{k.replace('__', '.')}={v}"]
    argv += {"identify": ["--out", tmp_path / "o.yaml"], "stability": ["--grid", "controller.kp=1:2:2", "--grid",
             "controller.kd=1:2:2", "--out", tmp_path / "o"]}.get(cmd, ["--out", tmp_path / "o"])
    one_error(capsys, argv, "replica.source", f"hapamp {cmd}", "open at the channel")


def test_a_run_writes_its_own_recording_with_log_recording(recorded, tmp_path, capsys):
    """log.recording: the folder's recording.npz holds the columns `hapamp record` writes from the folder."""
    tmp, _ = recorded
    sc = make_scenario(**SHORT, replica__position_noise=2e-6, seed=3, log__recording=True)
    api.run(sc, out=str(tmp_path / "run"), figures=False)
    own, made = recording.load(tmp_path / "run" / "recording.npz"), recording.load(tmp / "rec.npz")
    assert own.rig == made.rig
    for c in made.columns:
        np.testing.assert_array_equal(own.columns[c], made.columns[c], err_msg=c)
    one_error(capsys, ["validate", "scenarios/paper/sbc_surface1.yaml", "--set", "log.recording=true"],
              "log.recording", "log.decimation: 1")


def test_export_writes_the_felt_signals_as_csv_and_wav(recorded, tmp_path):
    """CSV: the logged x_m and f_h to the bit. WAV: the 1.67 Hz surface tone of x_m survives resample_poly:
    its FIR is normalised to unit gain at DC (scipy firwin) and the tone lies 4e-4 of the way to its
    cutoff (4.4 kHz), so its amplitude is kept within 1e-4 (the edges, where the FIR's transient is, left out)."""
    from scipy.io import wavfile
    from hapamp_sim.results import export
    tmp, res = recorded
    assert cli.main(["export", str(tmp / "run"), "--out", str(tmp_path / "felt.csv")]) == 0
    a = np.loadtxt(tmp_path / "felt.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(a[:, 0], res.signals.t)
    np.testing.assert_array_equal(a[:, 1], res.signals["x_m"])
    np.testing.assert_array_equal(a[:, 2], res.signals["f_h"])
    info = export.write_wav(res.signals, tmp_path / "felt.wav", 8820.0)
    rate, data = wavfile.read(tmp_path / "felt.wav")
    assert rate == 8820 and data.dtype == np.float32 and data.shape[1] == 2
    assert np.max(np.abs(data[:, 0])) == pytest.approx(1.0, abs=1e-6)
    assert export.rate_error(info) < 1e-4
    f = res.scenario.data["platform"]["velocity"] / res.scenario.data["surface"]["wavelength"]

    def amp(t, y):
        keep = (t > 0.6) & (t < 1.6)
        b = np.column_stack([np.sin(2 * np.pi * f * t[keep]), np.cos(2 * np.pi * f * t[keep]), np.ones(keep.sum()),
                             t[keep], t[keep] ** 2])
        c, *_ = np.linalg.lstsq(b, y[keep], rcond=None)
        return math.hypot(c[0], c[1])
    tw = np.arange(len(data)) / info["true_rate_hz"]
    x = res.signals["x_m"]
    assert amp(tw, data[:, 0] * info["x_m_full_scale_m"]) == pytest.approx(amp(res.signals.t, x), rel=1e-4)


def test_a_recorded_hand_plays_its_force_to_the_bit_at_the_sampled_steps(recorded, tmp_path, capsys):
    """operator.model recorded: f_h is the recording, linearly interpolated onto each physics step; recorded at
    the physics step itself (a run's signals.npz, logged every period with n_sub = 1) it is played back exactly,
    and a constant_force run of the same force (its F_op ramp) gives the same master signals to the bit."""
    tmp, res = recorded
    base = dict(SHORT, operator__model="constant_force", operator__force=2.0, operator__ramp_time=0.3)
    api.run(make_scenario(**base), out=str(tmp_path / "hand"), figures=False)
    hand = make_scenario(**{**base, "operator__model": "recorded",
                            "operator__recording": str(tmp_path / "hand" / "signals.npz")})
    a, _ = api.simulate_scenario(make_scenario(**base))
    b, _ = api.simulate_scenario(hand)
    for name in a.names:
        np.testing.assert_array_equal(b[name], a[name], err_msg=name)
    t = np.arange(0, 1.8, 1e-3)  # a CSV at 1 kHz: the hand force between its samples is the linear interpolation
    (tmp_path / "h.csv").write_text("t_s,f_h_N\n" + "".join(f"{float(x)!r},{1.0 + 0.5 * math.sin(7 * x)!r}\n"
                                                         for x in t))
    c, _ = api.simulate_scenario(make_scenario(**{**base, "operator__model": "recorded",
                                                  "operator__recording": str(tmp_path / "h.csv")}))
    np.testing.assert_allclose(c["f_h"], np.interp(c.t, t, 1.0 + 0.5 * np.sin(7 * t)), rtol=0, atol=1e-12)
    (tmp_path / "bad.csv").write_text("t_s,f_h_N\n0,1\n1e-3,2e3\n")
    argv = ["validate", "scenarios/paper/sbc_surface1.yaml", "--set", "operator.model=recorded", "--set"]
    one_error(capsys, argv + [f"operator.recording={tmp_path / 'bad.csv'}"], "operator.recording",
              str(tmp_path / "bad.csv"), "column f_h_N", "newtons?")
    one_error(capsys, argv + [f"operator.recording={tmp_path / 'h.csv'}"], "duration", "longer than the hand")
    one_error(capsys, argv[:2] + ["--set", f"operator.recording={tmp_path / 'h.csv'}"], "operator.recording",
              "operator.model is impedance")
