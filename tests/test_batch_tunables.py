"""batch.PRESCAN, CASE_WARN, CONNECT_TIMEOUT_S and DASK_WINDOW are the values the batch modules read: the package
holds no copies, so reading one through `hapamp_sim.batch` is current and setting one there takes effect."""
from __future__ import annotations

import pytest

from hapamp_sim import batch
from hapamp_sim.batch import executors, run

OWNERS = {"PRESCAN": run, "CASE_WARN": run, "CONNECT_TIMEOUT_S": executors, "DASK_WINDOW": executors}


@pytest.mark.parametrize("name", OWNERS)
def test_a_tunable_read_or_set_through_the_package_is_the_owners(name, monkeypatch):
    owner = OWNERS[name]
    old = getattr(owner, name)
    assert name not in vars(batch)  # no copy to go stale
    assert getattr(batch, name) == old
    monkeypatch.setattr(owner, name, old * 2)
    assert getattr(batch, name) == old * 2  # read live
    monkeypatch.undo()
    monkeypatch.setattr(batch, name, old + 1)  # set through the package: the owner reads it
    assert getattr(owner, name) == old + 1 and name not in vars(batch)
    monkeypatch.undo()
    assert getattr(owner, name) == old == getattr(batch, name)
    setattr(batch, name, old + 2)
    try:
        assert getattr(owner, name) == old + 2
    finally:
        setattr(owner, name, old)


def test_other_attributes_behave_as_usual():
    batch.some_plugin_flag = 1
    assert vars(batch)["some_plugin_flag"] == 1
    del batch.some_plugin_flag
    assert not hasattr(batch, "some_plugin_flag")
    with pytest.raises(AttributeError):
        batch.NO_SUCH_NAME  # noqa: B018
    assert set(OWNERS) <= set(batch.__all__) and batch.METRICS
