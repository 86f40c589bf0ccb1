import signal

import pytest

from motiontree.safety.signals import stop_on_signals


class Target:
    def __init__(self) -> None:
        self.causes: list[str] = []

    def estop(self, cause: str = "") -> None:
        self.causes.append(cause)


@pytest.mark.parametrize("sig", [signal.SIGUSR1, signal.SIGTERM, signal.SIGINT])
def test_each_signal_requests_an_estop_naming_it(sig: signal.Signals) -> None:
    target = Target()
    before = signal.getsignal(sig)
    with stop_on_signals(target) as received:
        signal.raise_signal(sig)
    assert received == [sig.name]
    assert target.causes == [f"emergency stop: {sig.name} received"]
    assert signal.getsignal(sig) == before  # restored


def test_a_second_ctrl_c_gets_the_user_out() -> None:
    target = Target()
    with pytest.raises(KeyboardInterrupt), stop_on_signals(target):
        signal.raise_signal(signal.SIGINT)
        signal.raise_signal(signal.SIGINT)
    assert len(target.causes) == 1
