"""Child process for the SIGKILL test: records as fast as it can until it is killed.

Each sample carries the wall time (CLOCK_MONOTONIC, shared by all processes on Linux) at which
it was handed to the recorder, so the parent can check which samples had to survive.
Prints ``steady`` after ``warmup_s`` of writing. With ``stall_s`` > 0 it then stops writing
(a stalled tree: only the recorder's background thread can flush) and prints
``stalled <samples written>`` ``stall_s`` later.
"""

from __future__ import annotations

import sys
import time

from motiontree.record.mcap_recorder import McapRecorder
from motiontree.record.trace import TickSample


def main(path: str, warmup_s: float, stall_s: float) -> None:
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
            if stall_s > 0.0:
                time.sleep(stall_s)  # the tree hangs; the process lives on
                print(f"stalled {recorder.samples_written}", flush=True)
                time.sleep(60.0)  # until killed


if __name__ == "__main__":
    main(sys.argv[1], float(sys.argv[2]), float(sys.argv[3]) if len(sys.argv) > 3 else 0.0)
