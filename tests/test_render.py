"""Offscreen rendering (`hapamp_sim.render`, `hapamp render`): a frame is not blank.

Needs an OpenGL backend: headless, Mesa's EGL (software llvmpipe). Without one the
GL tests skip with the reason, except under CI (CI=true), where .ci/run installs one
and a missing backend is a failure.
"""
from __future__ import annotations

import os

import numpy as np
import pytest

from conftest import PAPER
from hapamp_sim import load_scenario, render as rnd
from hapamp_sim.errors import HapampError, ScenarioError

SHORT = {"duration": 6.0, "analysis.settle_time": 1.0}

# Colours of the model's geoms (rgba * 255), lit: matched loosely by hue.
def _mask_surface(img):  # green hfield
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return (g > r + 25) & (g > b + 15)


def _mask_tip(img):  # red read-head sphere
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return (r > 120) & (r > 2 * g) & (r > 2 * b)


def _mask_master(img):  # blue carriage
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return (b > 120) & (b > r + 60) & (b > g + 30)


def _mask_arm(img):  # light grey link and stylus: the close-up inset shows the stylus large
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return (abs(r - g) < 12) & (abs(g - b) < 14) & (r > 140) & (r < 215)


@pytest.fixture(scope="module")
def gl():
    ok, why = rnd.gl_available()
    if not ok:
        if os.environ.get("CI"):
            pytest.fail(f"no OpenGL backend under CI (.ci/run must install one): {why}")
        pytest.skip(f"no OpenGL backend for offscreen rendering here: {why}")
    return why


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(PAPER / "sbc_surface1.yaml", overrides=SHORT)


def _load_png(path):
    from PIL import Image
    with Image.open(path) as im:
        assert im.format == "PNG"
        return np.asarray(im.convert("RGB"))


def test_still_frame_is_not_blank_and_shows_the_testbed(gl, scenario, tmp_path):
    out = rnd.render(scenario, tmp_path / "frame.png", time=3.0, exaggerate=10.0, width=640, height=480)
    assert out == tmp_path / "frame.png" and out.is_file()
    img = _load_png(out)
    assert img.shape == (480, 640, 3)
    assert img.std() > 20.0, f"frame looks blank (pixel std {img.std():.1f})"
    n = img.shape[0] * img.shape[1]
    assert _mask_surface(img).sum() > 0.02 * n, "surface (green) not visible"
    assert _mask_master(img).sum() > 0.005 * n, "master carriage (blue) not visible"
    assert _mask_tip(img).sum() >= 8, "read-head tip (red) not visible"
    assert _mask_arm(img).sum() > 100, "arm (grey) not visible"
    # The close-up inset (lower right) holds the tip: it is there, not in the overview.
    inset = img[int(0.55 * 480):, int(0.55 * 640):]
    assert _mask_tip(inset).sum() >= 8
    assert not list(tmp_path.glob(".frame.*")), "temporary file left behind"


def test_exaggeration_moves_the_tip_and_relief_consistently(gl, scenario, tmp_path):
    """Same instant, k = 1 and k = 10: the pictures differ (relief and tip drawn taller)."""
    a = _load_png(rnd.render(scenario, tmp_path / "k1.png", time=3.0, exaggerate=1.0))
    b = _load_png(rnd.render(scenario, tmp_path / "k10.png", time=3.0, exaggerate=10.0))
    assert np.mean(np.any(a != b, axis=-1)) > 0.01


def test_gif_over_a_span_has_one_frame_per_period(gl, scenario, tmp_path):
    from PIL import Image
    out = rnd.render(scenario, tmp_path / "clip.gif", start=1.0, stop=1.3, fps=10, width=320, height=240)
    with Image.open(out) as im:
        assert im.n_frames == 4  # 1.0, 1.1, 1.2, 1.3 s
        assert im.size == (320, 240)


def test_mp4_when_imageio_ffmpeg_is_installed(gl, scenario, tmp_path):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg", reason="MP4 needs imageio-ffmpeg (extra 'render')")
    out = rnd.render(scenario, tmp_path / "clip.mp4", start=1.0, stop=1.2, fps=20, width=320, height=240)
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    frames = list(reader)
    assert meta["size"] == (320, 240) and len(frames) == 5


def test_display_geometry_scales_the_tip_height_about_the_surface_level(scenario):
    """No GL needed: theta is remapped so the tip centre is k times as high above z_ref."""
    rm1 = rnd.build_render_model(scenario, 1.0)
    rm = rnd.build_render_model(scenario, 10.0)
    theta = np.linspace(0.0, 0.03, 7)
    np.testing.assert_array_equal(rnd.display_theta(rm1, theta), theta)
    z = lambda th: rm.pivot_z - rm.radius * np.sin(th)  # noqa: E731
    np.testing.assert_allclose(z(rnd.display_theta(rm, theta)) - rm.z_ref, 10.0 * (z(theta) - rm.z_ref),
                               rtol=0, atol=1e-12)
    # The drawn relief is 10 times the true one, centred on the same mean level.
    hf1 = rm1.model.hfield_size[0]
    hf = rm.model.hfield_size[0]
    assert hf[2] == pytest.approx(10.0 * hf1[2])
    g1, g = rm1.model.geom("platform/surface").id, rm.model.geom("platform/surface").id
    assert rm.model.geom_pos[g][2] + 0.5 * hf[2] == pytest.approx(rm1.model.geom_pos[g1][2] + 0.5 * hf1[2])
    # qpos from true positions: master and platform as logged, theta remapped.
    q = rnd.frame_qpos(rm, 2e-3, 1e-3, 0.01)
    assert q[rm.qadr_m] == 2e-3 and q[rm.qadr_p] == 0.01
    assert q[rm.qadr_r] == pytest.approx(float(rnd.display_theta(rm, 1e-3 / rm.radius)))


@pytest.mark.parametrize("name, kwargs, key", [
    ("x.jpg", {}, "--out"),
    ("x.png", {"time": 99.0}, "--time"),
    ("x.png", {"time": -1.0}, "--time"),
    ("x.png", {"start": 1.0}, "--start"),
    ("x.gif", {"time": 1.0}, "--time"),
    ("x.gif", {"start": 2.0, "stop": 1.0}, "--stop"),
    ("x.png", {"exaggerate": 0.0}, "--exaggerate"),
    ("x.png", {"width": 8}, "--width"),
    ("x.gif", {"fps": 0.0}, "--fps"),
])
def test_bad_arguments_are_input_errors_before_anything_runs(scenario, tmp_path, name, kwargs, key):
    with pytest.raises(rnd.RenderInputError) as e:
        rnd.render(scenario, tmp_path / name, **kwargs)
    assert isinstance(e.value, ScenarioError)  # the CLI's exit 2
    assert e.value.key == key
    assert not list(tmp_path.iterdir())


def test_missing_output_folder_is_an_input_error(scenario, tmp_path):
    with pytest.raises(rnd.RenderInputError, match="does not exist"):
        rnd.render(scenario, tmp_path / "nope" / "x.png")


def test_mp4_without_imageio_ffmpeg_says_what_to_install(scenario, tmp_path, monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import fails
    with pytest.raises(rnd.RenderError, match="imageio-ffmpeg") as e:
        rnd.render(scenario, tmp_path / "x.mp4")
    assert isinstance(e.value, HapampError) and not isinstance(e.value, ScenarioError)  # exit 1




def test_cli_render_writes_a_png(gl, tmp_path, capsys):
    from hapamp_sim import cli
    out = tmp_path / "f.png"
    rc = cli.main(["render", str(PAPER / "sbc_surface1.yaml"), "--out", str(out), "--time", "2.5",
                   "--exaggerate", "10", "--set", "duration=6", "--set", "analysis.settle_time=1"])
    assert rc == 0, capsys.readouterr().err
    assert out.is_file() and _load_png(out).std() > 20.0
    assert f"wrote {out}" in capsys.readouterr().out


@pytest.mark.parametrize("args, needle", [
    (["--out", "{d}/f.jpg"], "--out"),
    (["--out", "{d}/f.png", "--time", "25"], "--time"),
    (["--out", "{d}/f.png", "--set", "controller.kind=nope"], "controller.kind"),
    (["--out", "{d}/no/f.png"], "does not exist"),
    (["--out", "{d}/f.png", "--time", "abc"], "--time"),
])
def test_cli_render_bad_input_exits_2_with_one_line(tmp_path, capsys, args, needle):
    from hapamp_sim import cli
    rc = cli.main(["render", str(PAPER / "sbc_surface1.yaml")] + [a.format(d=tmp_path) for a in args])
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert needle in err[-1] and "Traceback" not in "\n".join(err)
    assert not list(tmp_path.glob("f.*"))
