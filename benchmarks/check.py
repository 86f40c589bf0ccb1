"""Cost of ``motiontree check``: the piston Insert tree, 20 conditional branches, and how the
check grows with the tree (every processor shape at 1k, 2k, 5k and 10k nodes).

1. The piston library's ``insert.yaml`` (Fig. 6): load + validate + enumerate + superpose +
   screen every combination. Budget: 1 s.
2. A generated tree: a ParallelFf of 20 ``ForceSuccess(ConfigMotion)`` branches, branch i
   active while ``src[WrenchNorm]`` is in [10·i, 10·i + 15) N (pre- and hold-condition, so
   it is re-checked every tick it runs), next to MotionCtrl. Neighbouring bands overlap, so
   the reachable combinations are: none, each branch alone, and each adjacent pair — 40 of
   the 2^20 subsets. Budget: 10 s. The enumeration prunes every partial combination as soon
   as its conditions contradict, so it never visits the 2^20.
   Without the hold conditions the branches keep running once activated, every one of the
   2^20 subsets is reachable, and the analyser stops with an ``AnalysisError`` (timed too).
3. Growth (issue 11): for every shape of :data:`SHAPES` a YAML tree of about n nodes is
   loaded and checked for n in ``--sizes`` (best of ``--repeat`` runs, each on a collected
   heap). Per shape it prints the load+check times and the exponents of least-squares fits
   of log(time) against log(n) (1.0 is linear; n log n over 1k..10k fits to 1.12): of
   load+check as a user runs it, of the check alone (enumerate, superpose, screen), and of
   load+check with CPython's cyclic garbage collector paused — its full collections, mostly
   over the loader's objects, start only past a few thousand nodes and bend the first fit
   upwards. Budget: 10 s per 10,000-node tree, as run. A shape whose run takes longer than
   ``--give-up-s`` is not run at the larger sizes.

Prints the times and the combination counts; the last lines are ``check_insert_s=<float>``,
``check_10k_max_s=<float>`` (the slowest shape at the largest size, load+check), the
largest exponents ``check_growth_max_exponent=<float> load_check_max_exponent=<float>
load_check_no_gc_max_exponent=<float>`` and, last, ``check_20_branches_s=<float>``.

    PYTHONPATH=src python benchmarks/check.py                    # everything
    PYTHONPATH=src python benchmarks/check.py --sizes 1000 2000 --shapes sequence_wait
"""

from __future__ import annotations

import argparse
import gc
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from motiontree.analysis import AnalysisError, check_tree
from motiontree.skills import standard_registry
from motiontree.tree import Registry, load_tree, load_tree_text

INSERT = Path(__file__).parents[1] / "src/motiontree/tasks/piston/insert.yaml"
N_BRANCHES = 20
SIZES = (1000, 2000, 5000, 10000)
#: depth of one decorator chain in the decorator shapes (the loader recurses per level)
CHAIN_DEPTH = 100
HEAD = (
    "params:\n  src: {type: object, default: ft_sensor}\n"
    "  contributions: {type: list}\n  base: {type: mapping, default: {}}\n  sink: {type: any}\n"
)
FORCE = "{property: [src, WrenchNorm, '>', 10.0]}"
#: a leaf per kind of child: Wait answers RUNNING/SUCCESS, WaitUntil also FAILURE,
#: ConfigMotion only RUNNING (and it moves)
LEAVES = {
    "Wait": "{skill: Wait}",
    "WaitUntil": "{skill: WaitUntil, params: {until: " + FORCE + ", timeout_s: 1.0}}",
    "ConfigMotion": "{skill: ConfigMotion, params: {fields: {k_3: 100.0}}}",
}


def branches_yaml(n: int = N_BRANCHES) -> str:
    """The generated tree of ``n`` conditional parallel branches (see the module doc)."""
    skills = []
    kids = []
    for i in range(n):
        band = (
            f"[{{property: [src, WrenchNorm, '>=', {10.0 * i}]}}, "
            f"{{property: [src, WrenchNorm, '<', {10.0 * i + 15.0}]}}]"
        )
        skills.append(
            f"  B{i}:\n    primitive: ConfigMotion\n"
            f"    params: {{fields: {{A_F1: {1.0 + 0.1 * i}, f_F1: {1.0 + i}}}}}\n"
            f"    pre: {band}\n    hold: {band}\n"
        )
        kids.append(f"        - {{decorator: ForceSuccess, name: Branch{i}, child: B{i}}}\n")
    return (
        HEAD + "skills:\n" + "".join(skills) + "tree:\n  processor: ParallelFf\n  name: Root\n"
        "  children:\n    - processor: ParallelFf\n      name: Config\n      children:\n"
        + "".join(kids)
        + "    - MotionCtrl\n"
    )


# --------------------------------------------------------------------------- shapes
def flat(processor: str, leaf: str) -> Callable[[int], str]:
    """``processor`` over n - 1 leaves ``leaf``."""

    def make(n: int) -> str:
        kids = "".join(f"    - {LEAVES[leaf]}\n" for _ in range(n - 1))
        return HEAD + f"tree:\n  processor: {processor}\n  name: Root\n  children:\n" + kids

    return make


def chains(decorator: str) -> Callable[[int], str]:
    """A ParallelFf over chains of :data:`CHAIN_DEPTH` nested ``decorator``s, each over a
    WaitUntil (every status), about n nodes in all."""
    args = {"Retry": ", attempts: 3", "Repeat": ", count: 2", "Timeout": ", timeout_s: 1.0"}
    arg = args.get(decorator, "")

    def make(n: int) -> str:
        depth = CHAIN_DEPTH
        chain = LEAVES["WaitUntil"]
        for _ in range(depth - 1):
            chain = f"{{decorator: {decorator}{arg}, child: {chain}}}"
        kids = "".join(f"    - {chain}\n" for _ in range(max(1, (n - 1) // depth)))
        return HEAD + "tree:\n  processor: ParallelFf\n  name: Root\n  children:\n" + kids

    return make


def procedures(n: int) -> str:
    """A Sequence of procedures, each of two implementations of its own type: ``Fast``
    (pre-condition: the force above 10 N) and ``Slow`` (no pre-condition); all WaitUntil."""
    k = max(1, (n - 1) // 3)
    defs = []
    for i in range(k):
        defs.append(
            f"  Fast{i}: {{primitive: WaitUntil, type: P{i}, pre: {FORCE}, "
            f"params: {{until: {FORCE}}}}}\n"
            f"  Slow{i}: {{primitive: WaitUntil, type: P{i}, params: {{until: {FORCE}}}}}\n"
        )
    kids = "".join(f"    - {{procedure: P{i}}}\n" for i in range(k))
    return (
        HEAD
        + "skills:\n"
        + "".join(defs)
        + "tree:\n  processor: Sequence\n  name: Root\n  children:\n"
        + kids
    )


SHAPES: dict[str, Callable[[int], str]] = {
    "sequence_wait": flat("Sequence", "Wait"),
    "serialstar_wait": flat("SerialStar", "Wait"),
    "selector_configmotion": flat("Selector", "ConfigMotion"),
    "selector_waituntil": flat("Selector", "WaitUntil"),
    "selectorstar_waituntil": flat("SelectorStar", "WaitUntil"),
    "parallelff_configmotion": flat("ParallelFf", "ConfigMotion"),
    "parallelff_waituntil": flat("ParallelFf", "WaitUntil"),
    "parallelfs_wait": flat("ParallelFs", "Wait"),
    "parallelffstar_wait": flat("ParallelFfStar", "Wait"),
    "inverter_chains": chains("Inverter"),
    "forcesuccess_chains": chains("ForceSuccess"),
    "retry_chains": chains("Retry"),
    "repeat_chains": chains("Repeat"),
    "timeout_chains": chains("Timeout"),
    "procedures": procedures,
}


# --------------------------------------------------------------------------- timing
def best_of(fn: Callable[[], int], runs: int = 5) -> tuple[float, int]:
    best, count = float("inf"), 0
    for _ in range(runs):
        t0 = time.perf_counter()
        count = fn()
        best = min(best, time.perf_counter() - t0)
    return best, count


def exponent(sizes: list[int], times: list[float]) -> float:
    """Slope of the least-squares line through (log n, log t)."""
    xs = [math.log(n) for n in sizes]
    ys = [math.log(max(t, 1e-9)) for t in times]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sxx


@dataclass
class Growth:
    """One shape's times per size: load+check as a user runs it, its check part alone
    (enumerate, superpose, screen: the analysis), and load+check with the cyclic garbage
    collector paused (what the algorithms cost: CPython's full collections, mostly over the
    loader's objects, start only past a few thousand nodes and bend the fit upwards)."""

    name: str
    sizes: list[int] = field(default_factory=list)
    wall_s: list[float] = field(default_factory=list)
    check_s: list[float] = field(default_factory=list)
    paused_s: list[float] = field(default_factory=list)
    combos: int = 0
    nodes: int = 0

    def exponents(self) -> tuple[float, float, float]:
        if len(self.sizes) < 2:
            return math.nan, math.nan, math.nan
        fit = [exponent(self.sizes, t) for t in (self.wall_s, self.check_s, self.paused_s)]
        return fit[0], fit[1], fit[2]


def load_and_check(lib: Registry, text: str, runs: int, gc_paused: bool) -> tuple[float, float]:
    """Best load+check and best check-only seconds of ``runs`` runs, each on a collected
    heap (with ``gc_paused`` the cyclic collector does not run inside)."""
    total, check = math.inf, math.inf
    for _ in range(runs):
        gc.collect()
        if gc_paused:
            gc.disable()
        try:
            t0 = time.perf_counter()
            tree = load_tree_text(text, lib, file="<shape>")
            t1 = time.perf_counter()
            check_tree(tree)
            t2 = time.perf_counter()
        finally:
            gc.enable()
        total, check = min(total, t2 - t0), min(check, t2 - t1)
    return total, check


def measure(lib: Registry, name: str, sizes: list[int], repeat: int, give_up_s: float) -> Growth:
    g = Growth(name)
    for n in sizes:
        text = SHAPES[name](n)
        wall, check = load_and_check(lib, text, repeat, gc_paused=False)
        paused, _ = load_and_check(lib, text, repeat, gc_paused=True)
        tree = load_tree_text(text, lib)
        g.combos, g.nodes = len(check_tree(tree).combinations), len(tree.paths())
        g.sizes.append(n)
        g.wall_s.append(wall)
        g.check_s.append(check)
        g.paused_s.append(paused)
        if wall > give_up_s:
            break
    return g


def growth(
    lib: Registry, shapes: list[str], sizes: list[int], repeat: int, give_up_s: float
) -> tuple[float, tuple[float, float, float]]:
    """Time every shape at every size; returns the slowest run at the largest size (inf
    when a shape gave up before it) and the largest exponents (load+check, check alone,
    load+check with the GC paused)."""
    worst_s, worst = 0.0, (0.0, 0.0, 0.0)
    cols = "".join(f"{n:>9d}" for n in sizes)
    print(f"{'shape':24s}{cols}  exponent: all  check  no-GC  combos  nodes")
    for name in shapes:
        g = measure(lib, name, sizes, repeat, give_up_s)
        pad = " " * 9 * (len(sizes) - len(g.sizes))
        exps = g.exponents()
        print(
            f"{name:24s}{''.join(f'{t:9.3f}' for t in g.wall_s)}{pad}  "
            f"{exps[0]:13.2f} {exps[1]:6.2f} {exps[2]:6.2f}  {g.combos:6d}  {g.nodes}"
        )
        worst_s = max(worst_s, g.wall_s[-1]) if g.sizes[-1] == sizes[-1] else math.inf
        if not math.isnan(exps[0]):
            worst = (max(worst[0], exps[0]), max(worst[1], exps[1]), max(worst[2], exps[2]))
    return worst_s, worst


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=list(SIZES))
    ap.add_argument("--shapes", nargs="+", choices=sorted(SHAPES), default=list(SHAPES))
    ap.add_argument("--repeat", type=int, default=2, help="runs per size, best is kept")
    ap.add_argument("--give-up-s", type=float, default=60.0)
    args = ap.parse_args()
    lib = standard_registry()
    insert_s, insert_n = best_of(lambda: len(check_tree(load_tree(INSERT, lib)).combinations))
    print(f"insert: {insert_n} combinations, load+check {insert_s * 1e3:.1f} ms (budget 1 s)")
    text = branches_yaml()
    branches_s, branches_n = best_of(
        lambda: len(check_tree(load_tree_text(text, lib, file="<20 branches>")).combinations)
    )
    print(
        f"{N_BRANCHES} branches: {branches_n} combinations of 2^{N_BRANCHES} = "
        f"{2**N_BRANCHES} subsets, load+check {branches_s:.3f} s (budget 10 s)"
    )
    # the same branches without hold conditions keep running once activated (ConfigMotion
    # answers RUNNING), so all 2^20 subsets are reachable: the analyser must say so, fast
    unheld = text.replace("    hold: ", "    # hold: ")
    t0 = time.perf_counter()
    try:
        check_tree(load_tree_text(unheld, lib, file="<20 branches, no hold>"))
        verdict = "enumerated"
    except AnalysisError as e:
        verdict = f"AnalysisError at {e.node_path}"
    print(f"{N_BRANCHES} branches without hold: {verdict} after {time.perf_counter() - t0:.2f} s")
    print(f"load+check seconds (best of {args.repeat}) per size n, and fitted exponents:")
    worst_s, (all_exp, check_exp, paused_exp) = growth(
        lib, args.shapes, args.sizes, args.repeat, args.give_up_s
    )
    ref = math.log(args.sizes[-1] * math.log(args.sizes[-1])) - math.log(
        args.sizes[0] * math.log(args.sizes[0])
    )
    ref /= math.log(args.sizes[-1] / args.sizes[0])
    print(f"(n log n from {args.sizes[0]} to {args.sizes[-1]} fits to exponent {ref:.2f})")
    print(f"check_insert_s={insert_s:.4f}")
    print(f"check_{args.sizes[-1] // 1000}k_max_s={worst_s:.3f}")
    print(
        f"check_growth_max_exponent={check_exp:.2f} load_check_max_exponent={all_exp:.2f} "
        f"load_check_no_gc_max_exponent={paused_exp:.2f}"
    )
    print(f"check_20_branches_s={branches_s:.4f}")


if __name__ == "__main__":
    main()
