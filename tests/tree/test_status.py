"""Statuses are singletons compared by identity."""

from motiontree.tree import Status
from motiontree.tree import status as st


def test_five_statuses_and_aliases() -> None:
    assert [s.value for s in Status] == ["IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED"]
    assert st.RUNNING is Status.RUNNING and st.IDLE is Status("IDLE")
    assert st.SKIPPED is Status("SKIPPED")
