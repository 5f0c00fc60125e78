"""`hapamp view` on a machine with no display: one clear line, exit 1, nothing simulated."""
from __future__ import annotations

import pytest

from conftest import PAPER
from hapamp_sim import load_scenario
from hapamp_sim import view as view_mod
from hapamp_sim.errors import HapampError


@pytest.fixture
def no_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(view_mod.sys, "platform", "linux")


def test_view_without_a_display_raises_one_clear_line(no_display):
    sc = load_scenario(PAPER / "sbc_surface1.yaml")
    with pytest.raises(HapampError) as e:
        view_mod.view(sc)
    msg = str(e.value)
    assert msg == view_mod.NO_DISPLAY
    assert "\n" not in msg and "needs a display" in msg and "hapamp render" in msg



def test_cli_view_without_a_display_exits_1(no_display, capsys):
    from hapamp_sim import cli
    assert cli.main(["view", str(PAPER / "sbc_surface1.yaml")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: hapamp view needs a display")


def test_cli_view_bad_scenario_exits_2_before_the_display_check(no_display, tmp_path, capsys):
    from hapamp_sim import cli
    assert cli.main(["view", str(PAPER / "sbc_surface1.yaml"), "--set", "controller.kind=nope"]) == 2
    assert "controller.kind" in capsys.readouterr().err
