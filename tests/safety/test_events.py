from motiontree.safety.events import FAULT_KINDS, FORCE_LIMIT, OK, Outcome, SafetyEvent


def test_outcome_says_ok_or_stopped_with_the_kind() -> None:
    assert str(OK) == "ok" and OK.ok and not OK.stopped
    stopped = Outcome(FORCE_LIMIT)
    assert str(stopped) == "stopped(force_limit)"
    assert stopped.stopped and not stopped.ok


def test_event_prints_time_kind_and_cause() -> None:
    e = SafetyEvent(1.25, FORCE_LIMIT, "|F| = 121.0 N > limit 120 N", {"force_n": 121.0})
    assert str(e) == "t=1.250s force_limit: |F| = 121.0 N > limit 120 N"
    assert e.detail["force_n"] == 121.0


def test_fault_kinds_are_unique_snake_case_names() -> None:
    assert len(set(FAULT_KINDS)) == len(FAULT_KINDS)
    assert all(k.isidentifier() and k == k.lower() for k in FAULT_KINDS)
