"""Cost of loading Turtle files and BehaviorTree.CPP XML, against their parsers alone.

Generates, in a temporary directory:

1. ``ontology_10k``: a 10,000-class ``rdfs:subClassOf`` chain, parents first (~0.5 MB).
2. ``ontology_10k_children_first``: the same statements, deepest class first (the worst
   order for a loader that adds a class once its parent is known).
3. ``scene_50k``: 50,000 objects (class, label, id, position; each contained in the object
   ``(i - 1) // 4``: a tree 8 levels deep), ~7.7 MB.
4. ``scene_50k_chain``: the same objects, each containing the next: 50,000 levels.
5. ``btcpp_100k``: a BT.CPP v4 XML Sequence of 100,000 leaves with a port each (~4.4 MB),
   imported onto a one-port primitive (``load_btcpp``); the baseline is the same
   text through ``defusedxml``'s SAX parser with an empty handler.

For each it times :func:`motiontree.world.turtle.load_ontology` / ``load_scene`` (best of
``--repeat`` runs) and, in the same run, a bare ``rdflib.Graph().parse`` of the same text
(once: the baseline), and prints their ratio; for XML also the peak memory of the import
(tracemalloc). Goals (issue 11): a 10,000-class ontology <= 1 s, 50,000 objects <= 5 s,
BT.CPP XML of 100,000 siblings <= 3 s. A load still running after ``--limit-s`` is
reported as ``>limit`` (for measuring the quadratic loaders this replaced).

Run: ``PYTHONPATH=src .venv/bin/python benchmarks/loaders.py``; the LAST line is
``ontology_10k_s=<float> scene_50k_s=<float> btcpp_100k_s=<float>``.
"""

from __future__ import annotations

import argparse
import signal
import tempfile
import time
import tracemalloc
import xml.sax.handler
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import defusedxml.sax
from rdflib import Graph

from motiontree.interop.btcpp_import import load_btcpp
from motiontree.tree import ParamSpec, Primitive, Registry, Status, TickContext
from motiontree.world.turtle import load_ontology, load_scene

PREFIX = """@prefix mt: <https://motiontree.dev/ns#> .
@prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
"""
N_CLASSES = 10_000
N_OBJECTS = 50_000
N_SIBLINGS = 100_000


def ontology_chain(n: int = N_CLASSES, *, children_first: bool = False) -> str:
    lines = ["mt:C0 a owl:Class ; rdfs:subClassOf owl:Thing .\n"]
    lines += [f"mt:C{i} a owl:Class ; rdfs:subClassOf mt:C{i - 1} .\n" for i in range(1, n)]
    return PREFIX + "".join(reversed(lines) if children_first else lines)


def scene(n: int = N_OBJECTS, *, chain: bool = False) -> str:
    out = [PREFIX, "mt:Box a owl:Class ; rdfs:subClassOf owl:Thing .\n"]
    for i in range(n):
        out.append(
            f'mt:Box-{i} a owl:NamedIndividual, mt:Box ; rdfs:label "box {i}" ;\n'
            f"    mt:objectId {i} ;\n"
            f"    mt:PositionX {i % 100 * 0.01:.2f} ; mt:PositionY {i // 100 % 100 * 0.01:.2f} ;"
            f" mt:PositionZ 0.05 .\n"
        )
        if i:
            parent = i - 1 if chain else (i - 1) // 4
            out.append(f"mt:Box-{parent} mt:contain mt:Box-{i} .\n")
    return "".join(out)


class Contribute(Primitive):
    """The XML case's leaf: one string port, as the tree examples' Contribute."""

    params = (ParamSpec("motion", "str", required=True),)

    def on_tick(self, ctx: TickContext) -> Status:
        return Status.RUNNING


def btcpp_siblings(n: int = N_SIBLINGS) -> str:
    leaves = "".join(f'      <Contribute name="c{i}" motion="m{i}"/>\n' for i in range(n))
    return (
        '<root BTCPP_format="4" main_tree_to_execute="Main">\n  <BehaviorTree ID="Main">\n'
        f"    <Sequence>\n{leaves}    </Sequence>\n  </BehaviorTree>\n</root>\n"
    )


def sax_only(text: str) -> None:
    defusedxml.sax.parseString(text.encode("utf-8"), xml.sax.handler.ContentHandler())


def peak_mb(fn: Callable[[], Any]) -> float:
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1] / 1e6
    finally:
        tracemalloc.stop()


class OvertimeError(Exception):
    pass


@contextmanager
def limit(seconds: float) -> Iterator[None]:
    def alarm(signum: int, frame: object) -> None:
        raise OvertimeError

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def timed(fn: Callable[[], Any], repeat: int, limit_s: float) -> float | None:
    """Best wall time of ``repeat`` calls, ``None`` if one ran past ``limit_s``."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        try:
            with limit(limit_s):
                fn()
        except OvertimeError:
            return None
        best = min(best, time.perf_counter() - t0)
    return best


def show(seconds: float | None, limit_s: float) -> str:
    return f">{limit_s:.0f} s" if seconds is None else f"{seconds:.3f} s"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2, help="runs per loader (best is kept)")
    ap.add_argument("--limit-s", type=float, default=120.0, help="give up on a load after")
    ap.add_argument("--only", action="append", metavar="NAME", help="run only these cases")
    args = ap.parse_args()
    registry = Registry()
    registry.register(Contribute)
    cases: list[tuple[str, str, Callable[[Path], Any], float]] = [
        ("ontology_10k", ontology_chain(), load_ontology, 1.0),
        ("ontology_10k_children_first", ontology_chain(children_first=True), load_ontology, 1.0),
        ("scene_50k", scene(), load_scene, 5.0),
        ("scene_50k_chain", scene(chain=True), load_scene, 5.0),
        ("btcpp_100k", btcpp_siblings(), lambda p: load_btcpp(p, registry), 3.0),
    ]
    results: dict[str, float | None] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, text, load, goal_s in cases:
            if args.only and name not in args.only:
                continue
            is_xml = name.startswith("btcpp")
            path = Path(tmp) / f"{name}.{'xml' if is_xml else 'ttl'}"
            path.write_text(text, encoding="utf-8")
            ours = timed(lambda p=path, f=load: f(p), args.repeat, args.limit_s)
            if is_xml:
                raw = timed(lambda t=text: sax_only(t), 1, args.limit_s)
                base = "defusedxml SAX parse alone"
                mem = f", peak {peak_mb(lambda p=path, f=load: f(p)):.0f} MB (tracemalloc)"
            else:
                raw = timed(lambda t=text: Graph().parse(data=t, format="turtle"), 1, args.limit_s)
                base, mem = "rdflib parse alone", ""
            ratio = "-" if ours is None or raw is None else f"{ours / raw:.2f}"
            verdict = "ok" if ours is not None and ours <= goal_s else "OVER"
            print(
                f"{name}: {path.stat().st_size / 1e6:.1f} MB, load {show(ours, args.limit_s)} "
                f"(goal {goal_s:.0f} s: {verdict}){mem}, {base} "
                f"{show(raw, args.limit_s)}, ratio {ratio}"
            )
            results[name] = ours
    last = {k: results.get(k) for k in ("ontology_10k", "scene_50k", "btcpp_100k")}
    print(" ".join(f"{k}_s={'nan' if v is None else f'{v:.3f}'}" for k, v in last.items()))


if __name__ == "__main__":
    main()
