"""The channel section: the chains of effects per direction as scenario keys, checked before anything
simulates, reaching the loop and the linear model (delay states from the scenario's own delay)."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import PAPER
from hapamp_sim import linear, load_scenario
from hapamp_sim.blocks import channel
from hapamp_sim.errors import ScenarioError

SBC = PAPER / "sbc_surface1.yaml"
PERIOD = 35e-6


def _delayed(mr, rm=None):
    over = {"channel.master_to_replica": [{"kind": "delay", "delay": mr}]}
    if rm is not None:
        over["channel.replica_to_master"] = [{"kind": "delay", "delay": rm}]
    return load_scenario(SBC, overrides=over)


def test_the_default_chains_are_empty_the_ideal_channel():
    sc = load_scenario(SBC)
    assert sc["channel.master_to_replica"] == () and sc["channel.replica_to_master"] == ()
    assert channel.make_params(sc.data) == channel.ChannelParams((), ())
    assert "master_to_replica:        []" in sc.to_yaml()


def test_a_delay_in_seconds_becomes_whole_control_periods_and_round_trips(tmp_path):
    sc = _delayed(0.007, 3 * PERIOD)
    assert channel.make_params(sc.data) == channel.ChannelParams((channel.Delay(200),), (channel.Delay(3),))
    p = tmp_path / "resolved.yaml"
    p.write_text(sc.to_yaml())
    assert load_scenario(p) == sc
    # a sweep or --set addresses an item's field by its dotted key
    moved = sc.with_overrides(["channel.master_to_replica[0].delay=0.0035"])
    assert channel.make_params(moved.data).mr == (channel.Delay(100),)


@pytest.mark.parametrize("value, message", [
    (0.00701, r"channel.master_to_replica\[0\].delay: delay: 0.00701 s is not a whole number of control periods "
              r"\(3.5e-05 s\): the nearest are 0.007 s \(200 periods\) and 0.007035 s \(201 periods\)"),
    (-1e-3, r"channel.master_to_replica\[0\].delay: must be >= 0"),
    (1e308, r"channel.master_to_replica\[0\].delay: must be <= 60"),
    ("x", r"channel.master_to_replica\[0\].delay: expected a number"),
    (10 ** 400, r"channel.master_to_replica\[0\].delay: number too large"),
])
def test_a_bad_delay_is_refused_naming_its_dotted_key(value, message):
    with pytest.raises(ScenarioError, match=message):
        _delayed(value)


def test_an_unknown_effect_and_a_missing_item_are_refused_by_name():
    with pytest.raises(ScenarioError, match=r"channel.master_to_replica\[0\].kind: must be one of delay \| jitter \| loss"):
        load_scenario(SBC, overrides={"channel.master_to_replica": [{"kind": "corrupt"}]})
    with pytest.raises(ScenarioError, match=r"channel.replica_to_master\[0\].delay: no item 0"):
        load_scenario(SBC, overrides=["channel.replica_to_master[0].delay=0.001"])


def test_the_cli_refuses_a_bad_delay_with_exit_2_before_simulating(tmp_path, capsys):
    from hapamp_sim import cli
    out = tmp_path / "run"
    rc = cli.main(["run", str(SBC), "--set", "channel.master_to_replica=[{kind: delay, delay: 1.0e-5}]",
                   "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and "channel.master_to_replica[0].delay" in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_the_linear_model_reads_the_scenarios_delay():
    """d periods of delay each way add d shift states per payload entry and direction (the delay's z^-d), the
    channel is part of the batch structure, and the loop's response is the ideal one's times the delay's
    phase where the delay is all that differs (checked at dc: the gains equal)."""
    ideal = linear.build(load_scenario(SBC))
    d = linear.build(_delayed(4 * PERIOD, 2 * PERIOD))
    extra = [s for s in d.state_names if s.startswith(("ch_mr.", "ch_rm."))]
    assert len(extra) == 3 * (4 + 2) and len(d.state_names) == len(ideal.state_names) + len(extra)
    assert "ch_mr.x_4" in extra and "ch_rm.f_2" in extra
    assert linear.loop.structure_key(_delayed(4 * PERIOD, 2 * PERIOD)) != linear.loop.structure_key(load_scenario(SBC))
    with pytest.raises(ValueError, match="different structure"):
        linear.build_batch([load_scenario(SBC).flat, _delayed(4 * PERIOD).flat])
    # a delay is a pure phase: at f -> 0 the loop's gains are the ideal channel's
    g0, g1 = (m.freqresp([1e-6], ["x_m"], ["surface_height"])[0, 0, 0] for m in (ideal, d))
    assert abs(g1 - g0) <= 1e-6 * abs(g0)


def test_a_delayed_scenario_runs_as_the_delayed_params_on_both_engines():
    from hapamp_sim.loop import engines, fastloop, simulate
    sc = _delayed(7 * PERIOD, 3 * PERIOD)
    setup = simulate.prepare(sc).with_loop(n_steps=3000)
    by_hand = simulate.prepare(load_scenario(SBC)).with_loop(n_steps=3000)
    by_hand = by_hand.replace(controller=by_hand.cp._replace(channel=channel.ChannelParams(
        (channel.Delay(7),), (channel.Delay(3),))))
    ref = engines.run_loop(setup, "reference").log
    np.testing.assert_array_equal(engines.run_loop(by_hand, "reference").log, ref)
    if fastloop.available():
        np.testing.assert_array_equal(engines.run_loop(setup, "compiled").log, ref)
