"""Child process for the SIGKILL test: records as fast as it can until it is killed.

Each sample carries the wall time (CLOCK_MONOTONIC, shared by all processes on Linux) at which
it was handed to the recorder, so the parent can check which samples had to survive.
Prints ``recording`` once the first flush has happened, then ``steady`` after ``warmup_s``.
"""

from __future__ import annotations

import sys
import time

from motiontree.record.mcap_recorder import McapRecorder
from motiontree.record.trace import TickSample


def main(path: str, warmup_s: float) -> None:
    # A huge size trigger leaves only the wall-clock policy to make data durable.
    recorder = McapRecorder(path, metadata={"test": "sigkill"}, max_chunk_bytes=1 << 30)
    start = time.monotonic()
    announced = False
    k = 0
    while True:
        time.sleep(0.001)  # pace like a 1 kHz control loop
        now = time.monotonic()
        recorder.write(TickSample(t_s=k * 0.001, active=("Push",), blackboard={"wall_s": now}))
        k += 1
        if not announced and now - start >= warmup_s:
            print("steady", flush=True)
            announced = True


if __name__ == "__main__":
    main(sys.argv[1], float(sys.argv[2]))
