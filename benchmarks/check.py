"""Cost of ``motiontree check``: the piston Insert tree and a tree of 20 conditional branches.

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

Prints the times (best of 5 runs) and the combination counts; the LAST line is
``check_20_branches_s=<float>``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from motiontree.analysis import AnalysisError, check_tree
from motiontree.skills import standard_registry
from motiontree.tree import load_tree, load_tree_text

INSERT = Path(__file__).parents[1] / "src/motiontree/tasks/piston/insert.yaml"
N_BRANCHES = 20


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
        "params:\n  src: {type: object, default: ft_sensor}\n"
        "  contributions: {type: list}\n  base: {type: mapping, default: {}}\n"
        "  sink: {type: any}\n"
        "skills:\n" + "".join(skills) + "tree:\n  processor: ParallelFf\n  name: Root\n"
        "  children:\n    - processor: ParallelFf\n      name: Config\n      children:\n"
        + "".join(kids)
        + "    - MotionCtrl\n"
    )


def best_of(fn: Callable[[], int], runs: int = 5) -> tuple[float, int]:
    best, count = float("inf"), 0
    for _ in range(runs):
        t0 = time.perf_counter()
        count = fn()
        best = min(best, time.perf_counter() - t0)
    return best, count


def main() -> None:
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
    print(f"check_insert_s={insert_s:.4f}")
    print(f"check_20_branches_s={branches_s:.4f}")


if __name__ == "__main__":
    main()
