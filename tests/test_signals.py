"""Signals: validation, immutability, windows and exact file round trips."""
import json
import math

import numpy as np
import pytest
from scipy.io import loadmat

from hapamp_sim.results.signals import FORMAT_NAME, Signals


def make(n=50, **kw):
    t = np.arange(n) * 1e-3
    data = {"x_m": np.sin(t), "f_r": np.cos(t) + 0.8}
    units = {"t": "s", "x_m": "m", "f_r": "N"}
    args = dict(descriptions={"x_m": "true master position"},
                meta={"scenario": "demo", "controller": "sbc", "t_platform_start": 0.01,
                      "t_steady_start": math.nan, "log_period": 1e-3, "alpha": 0.4945, "seed": 7,
                      "computation_delay": False, "note": None})
    args.update(kw)
    return Signals(t, data, units, **args), t, data


def test_access():
    s, t, data = make()
    assert s.names == ("x_m", "f_r")
    np.testing.assert_array_equal(s.t, t)
    np.testing.assert_array_equal(s["x_m"], data["x_m"])
    assert s["t"] is s.t
    assert s.unit("t") == "s" and s.unit("f_r") == "N"
    assert s.description("x_m") == "true master position" and s.description("f_r") == ""
    assert s.meta["seed"] == 7 and math.isnan(s.meta["t_steady_start"])
    assert len(s) == 50 and "x_m" in s and "t" in s and "nope" not in s
    assert s.t.dtype == np.float64 and s["x_m"].dtype == np.float64
    assert s.sample_period == pytest.approx(1e-3)
    with pytest.raises(KeyError, match="no signal 'nope'"):
        s["nope"]


def test_immutable_and_copied():
    s, t, data = make()
    with pytest.raises(ValueError, match="read-only"):
        s["x_m"][0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        s.t[0] = 1.0
    with pytest.raises(AttributeError, match="immutable"):
        s.meta_extra = 1
    with pytest.raises(AttributeError, match="immutable"):
        s._t = np.zeros(3)
    with pytest.raises(TypeError):
        s.data["new"] = np.zeros(50)
    with pytest.raises(TypeError):
        s.meta["scenario"] = "other"
    with pytest.raises(TypeError):
        s.units["x_m"] = "mm"
    before = s["x_m"].copy()
    data["x_m"][:] = 99.0          # the caller's arrays are copied at construction
    t[:] = 0.0
    np.testing.assert_array_equal(s["x_m"], before)
    assert s.t[1] == pytest.approx(1e-3)


@pytest.mark.parametrize("t, data, units, match", [
    (np.zeros((2, 3)), {}, {"t": "s"}, "t must be 1-D"),
    ([], {}, {"t": "s"}, "at least one sample"),
    ([0.0, np.nan, 1.0], {}, {"t": "s"}, r"t must be finite; t\[1\]"),
    ([0.0, 1.0, 1.0], {}, {"t": "s"}, r"strictly increasing; t\[1\]"),
    ([0.0, 2.0, 1.0], {}, {"t": "s"}, "strictly increasing"),
    ([0.0, 1.0], {"x": [1.0, 2.0, 3.0]}, {"t": "s", "x": "m"}, "'x' has 3 samples but t has 2"),
    ([0.0, 1.0], {"x": [[1.0, 2.0]]}, {"t": "s", "x": "m"}, "'x' must be 1-D"),
    ([0.0, 1.0], {"x": ["a", "b"]}, {"t": "s", "x": "m"}, "'x' must be a 1-D array of numbers"),
    ([0.0, 1.0], {"x": [1.0, 2.0]}, {"t": "s"}, "missing units for 'x'"),
    ([0.0, 1.0], {"x": [1.0, 2.0]}, {"x": "m"}, "missing units for 't'"),
    ([0.0, 1.0], {"x": [1.0, 2.0]}, {"t": "s", "x": "m", "y": "N"}, "units given for unknown signals 'y'"),
    ([0.0, 1.0], {"x": [1.0, 2.0]}, {"t": "s", "x": 3}, "unit of 'x' must be a string"),
    ([0.0, 1.0], {"t": [1.0, 2.0]}, {"t": "s"}, "'t' is reserved"),
    ([0.0, 1.0], {"x m": [1.0, 2.0]}, {"t": "s", "x m": "m"}, "signal name 'x m' is not a valid identifier"),
    ([0.0, 1.0], {"__meta__": [1.0, 2.0]}, {"t": "s", "__meta__": ""}, "not a valid identifier"),
])
def test_validation_errors(t, data, units, match):
    with pytest.raises(ValueError, match=match):
        Signals(t, data, units)


def test_meta_and_description_validation():
    with pytest.raises(ValueError, match=r"meta\['bad'\] must be a scalar"):
        Signals([0.0], {}, {"t": "s"}, meta={"bad": [1, 2]})
    with pytest.raises(ValueError, match="meta name '1x' is not a valid identifier"):
        Signals([0.0], {}, {"t": "s"}, meta={"1x": 1})
    with pytest.raises(ValueError, match="description given for unknown signal 'y'"):
        Signals([0.0], {}, {"t": "s"}, descriptions={"y": "?"})
    s = Signals([0.0], {}, {"t": "s"}, meta={"a": np.float32(0.5), "b": np.int64(3), "c": np.bool_(True)})
    assert type(s.meta["a"]) is float and type(s.meta["b"]) is int and s.meta["c"] is True


def test_window():
    s, t, _ = make(n=100)
    w = s.window(0.0105, 0.0205)           # closed interval, samples 11..20
    np.testing.assert_array_equal(w.t, t[11:21])
    np.testing.assert_array_equal(w["x_m"], s["x_m"][11:21])
    assert w.units == s.units and w.meta["scenario"] == "demo"
    assert w.description("x_m") == "true master position"
    w = s.window(t[90])                    # to the end, t0 inclusive
    assert len(w) == 10 and w.t[0] == t[90]
    with pytest.raises(ValueError, match="holds no sample"):
        s.window(5.0)


def _assert_same(a, b):
    assert a.names == b.names
    np.testing.assert_array_equal(a.t, b.t)
    for k in a.names:
        assert a[k].dtype == b[k].dtype == np.float64
        assert a[k].tobytes() == b[k].tobytes()       # bit for bit, NaN included
    assert dict(a.units) == dict(b.units)
    assert dict(a.descriptions) == dict(b.descriptions)
    assert a.meta.keys() == b.meta.keys()
    for k, v in a.meta.items():
        w = b.meta[k]
        assert type(v) is type(w), k
        assert (isinstance(v, float) and math.isnan(v) and math.isnan(w)) or v == w, k


def test_npz_round_trip_exact(tmp_path):
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(1e-4, 2e-4, size=1000))
    x = rng.normal(size=1000) * 1e-7
    x[5] = np.nan
    s = Signals(t, {"x_m": x, "f_m": -x}, {"t": "s", "x_m": "m", "f_m": "N"},
                descriptions={"f_m": "RFOB"}, meta={"scenario": "rt", "alpha": 0.1 + 0.2, "t_steady_start": math.nan,
                                                    "k": 3, "flag": True, "none": None, "inf": math.inf})
    path = s.to_npz(tmp_path / "signals.npz")
    assert path == tmp_path / "signals.npz" and path.is_file()
    _assert_same(s, Signals.from_npz(path))
    # the exact path is kept (np.savez would append .npz to a bare name)
    bare = s.to_npz(tmp_path / "signals_file")
    assert bare.is_file() and not (tmp_path / "signals_file.npz").exists()
    _assert_same(s, Signals.from_npz(bare))


def test_npz_is_self_describing(tmp_path):
    s, _, _ = make()
    s.to_npz(tmp_path / "s.npz")
    with np.load(tmp_path / "s.npz", allow_pickle=False) as z:
        header = json.loads(str(z["__meta__"][()]))
        np.testing.assert_array_equal(z["x_m"], s["x_m"])
    assert header["format"] == FORMAT_NAME
    assert header["names"] == ["x_m", "f_r"]
    assert header["units"] == {"t": "s", "x_m": "m", "f_r": "N"}
    assert header["meta"]["controller"] == "sbc"


def test_from_npz_rejects_foreign_file(tmp_path):
    np.savez(tmp_path / "other.npz", a=np.zeros(3))
    with pytest.raises(ValueError, match="not a hapamp signals file"):
        Signals.from_npz(tmp_path / "other.npz")


def test_mat(tmp_path):
    s, _, _ = make()
    s.to_mat(tmp_path / "signals.mat")
    m = loadmat(tmp_path / "signals.mat", squeeze_me=True, struct_as_record=False)
    np.testing.assert_array_equal(m["signals"].t, s.t)
    np.testing.assert_array_equal(m["signals"].x_m, s["x_m"])
    assert m["units"].x_m == "m" and m["units"].t == "s"
    assert m["descriptions"].x_m == "true master position"
    assert m["meta"].scenario == "demo" and m["meta"].seed == 7
    assert math.isnan(m["meta"].t_steady_start)
    raw = loadmat(tmp_path / "signals.mat")
    assert raw["signals"]["x_m"][0, 0].shape == (50, 1)       # column vectors
