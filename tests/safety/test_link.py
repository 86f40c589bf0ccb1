import pytest

from motiontree.motion import MotionConfig, superpose
from motiontree.safety.link import TreeLink


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def test_publish_takes_a_superposition_or_a_config_and_beats() -> None:
    clock = Clock()
    link = TreeLink(clock)
    base = MotionConfig(x_g=(0.5, 0.0, 0.3))
    clock.t = 0.1
    link.publish(superpose([], base))
    assert link.config == base and link.superposition is not None
    assert link.last_beat_s == 0.1 and link.heartbeat_age_s(0.35) == pytest.approx(0.25)
    other = MotionConfig(x_g=(0.5, 0.0, 0.2))
    clock.t = 0.2
    link.publish(other)
    assert link.config is other and link.beats == 2 and link.last_beat_s == 0.2


def test_first_reported_problem_wins() -> None:
    link = TreeLink(Clock())
    link.report_error("primitive_error", "Push raised", {"node": "Push"})
    link.report_error("tree_error", "later", {})
    assert link.problem == ("primitive_error", "Push raised", {"node": "Push"})
    link.reset()
    assert link.problem is None and link.config is None


def test_liveness_probe() -> None:
    link = TreeLink(Clock())
    assert link.alive()
    alive = [True]
    link.attach_liveness(lambda: alive[0])
    assert link.alive()
    alive[0] = False
    assert not link.alive()


def test_now_reads_the_controller_clock_the_link_stamps_with() -> None:
    clock = Clock()
    link = TreeLink(clock)
    clock.t = 1.25
    assert link.now() == 1.25
    link.beat()
    assert link.heartbeat_age_s(link.now()) == 0.0
