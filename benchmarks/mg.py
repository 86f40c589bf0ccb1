"""Cost of one 6-DoF motion-generator step: merge of 4 contributions + one integration.

Not a test. Prints the uncached merge (fresh contribution objects: the worst case, what a
tree pays when a primitive rebuilds its contribution every tick), the cached merge (same
contribution objects tick after tick), the bare step, a numpy variant of the translational
update for comparison, and as its last line ``mg_step_us=<float>`` (the uncached figure).
"""

from __future__ import annotations

import importlib
import math
import timeit

import numpy as np

from motiontree.motion import (
    MotionConfig,
    MotionContribution,
    MotionGenerator,
    Platform,
    aligning,
    circular_search,
    guarded_motion,
    superpose,
    withdrawal,
)

N = 20000
REPEAT = 5


def best_us(fn: object, number: int = N) -> float:
    return min(timeit.repeat(fn, number=number, repeat=REPEAT)) / number * 1e6  # type: ignore[arg-type]


def main() -> None:
    platform = Platform()
    base = MotionConfig(x_g=(0.5, 0.0, 0.3))
    contribs = [
        aligning(),
        guarded_motion(-80.0),
        circular_search(10.0, 2.0),
        withdrawal((0.0, 0.0, 0.05)),
    ]
    rebuilt = [MotionContribution(c.source, dict(c.fields)) for c in contribs]
    mg = MotionGenerator(platform)
    mg.reset((0.5, 0.0, 0.35), (1.0, 0.0, 0.0, 0.0))
    wrench = (0.0, 0.0, 5.0, 0.0, 0.0, 0.0)
    # the package re-exports the function under the module's name: fetch the module itself
    sp = importlib.import_module("motiontree.motion.superpose")

    def uncached() -> None:
        sp._CACHE.clear()  # force a real merge through the public entry point
        mg.step(superpose(rebuilt, base).config, wrench)

    def cached() -> None:
        mg.step(superpose(contribs, base).config, wrench)

    cfg = superpose(contribs, base).config

    def bare() -> None:
        mg.step(cfg, wrench)

    def merge_only() -> None:
        sp._CACHE.clear()
        superpose(rebuilt, base)

    # numpy variant of the translational half only, for the choice documented in generator.py
    m, b, f_max, dt = 10.0, 750.0, 150.0, 0.001
    k = np.array([2000.0, 2000.0, 0.0])
    x = np.zeros(3)
    v = np.zeros(3)
    g = np.array([0.5, 0.0, 0.3])
    fd = np.zeros(3)

    def numpy_translation() -> None:
        nonlocal x, v
        f = -k * (x - g)
        n = float(np.linalg.norm(f))
        if n > f_max:
            f *= f_max / n
        v = v + (f + fd - b * v) / m * dt
        x = x + v * dt

    results = {
        "merge 4 contributions (uncached) + step": best_us(uncached),
        "merge 4 contributions (cached) + step": best_us(cached),
        "merge only (uncached)": best_us(merge_only),
        "step only (config unchanged)": best_us(bare),
        "numpy translation-only update (for comparison)": best_us(numpy_translation),
    }
    for name, us in results.items():
        print(f"{name:50s} {us:7.2f} us")
    total = results["merge 4 contributions (uncached) + step"]
    print(f"1 kHz loop share of one core (uncached): {total / 10.0:.2f} %")
    assert math.isfinite(total)
    print(f"mg_step_us={total:.3f}")


if __name__ == "__main__":
    main()
