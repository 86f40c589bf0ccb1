#!/usr/bin/env python3
"""The BehaviorTree.CPP corpus, ticked in both runtimes (docs/interop.md, "The corpus").

    PYTHONPATH=src python benchmarks/btcpp_corpus.py            # every file, the table
    PYTHONPATH=src python benchmarks/btcpp_corpus.py -v FILE…   # some files, each one's result

For every file of tests/interop/btcpp_corpus (BT.CPP's examples and tests, Nav2's trees;
SOURCES.tsv says where each comes from) the user's nodes are replaced by stubs in both
runtimes — in motiontree by :func:`motiontree.interop.btcpp_stubs.stub_registry`, in BT.CPP
(``behaviortreepy``) by stateful actions and simple decorators of the same IDs — whose
statuses follow a script: per scenario a seeded list of statuses per node ID. Counted:

* ``btcpp_loads``: BT.CPP creates the tree (a stub has no ports in ``behaviortreepy``, so
  the BT.CPP side reads the file with the ports of the user's nodes removed);
* ``imports``: motiontree imports the original file (of those BT.CPP loads);
* ``ticks_identical``: every scenario gives the same root status and the same stub
  ticks and halts, in order, per tick (``tick_exactly_once`` against one motiontree tick);
* ``export_identical``: motiontree's export, loaded by BT.CPP, ticks as the original;
* ``refused_both``: of the files BT.CPP refuses, motiontree refuses too.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import subprocess
import sys
import tempfile
import time
import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from defusedxml import ElementTree as SafeET

from motiontree.interop import export_btcpp, load_btcpp
from motiontree.interop.btcpp_import import lenient
from motiontree.interop.btcpp_stubs import StubLeaf, stub_registry, used_ids
from motiontree.interop.xml import Elem, parse_xml
from motiontree.tree import Status, TickContext

CORPUS = Path(__file__).resolve().parents[1] / "tests/interop/btcpp_corpus"
STATUSES = ("SUCCESS", "FAILURE", "RUNNING")
WALL_CLOCK = ("Sleep", "Delay", "Timeout")
SCENARIOS = 3
TICKS = 8
#: a fixed sample for `make test` (tests/interop/test_btcpp_corpus.py): a few files of each
#: kind, fast
SAMPLE = (
    "btcpp/inline/examples__t09_scripting__L12.xml",
    "btcpp/inline/examples__t05_crossdoor__L13.xml",
    "btcpp/inline/tests__gtest_preconditions__L178.xml",
    "btcpp/inline/tests__gtest_postconditions__L45.xml",
    "btcpp/inline/tests__gtest_skipping__L19.xml",
    "btcpp/inline/tests__gtest_subtree__L562.xml",
    "btcpp/inline/tests__gtest_loop__L40.xml",
    "btcpp/tests/trees/parent_include_child.xml",
    "nav2/odometry_calibration.xml",
    "nav2/navigate_to_pose_w_bounds_check.xml",
)

Event = tuple[str, str]
Trace = list[str]


class _Log:
    """The events of one run and each stub ID's script."""

    def __init__(self, scripts: dict[str, list[str]]) -> None:
        self.scripts = scripts
        self.pos = dict.fromkeys(scripts, 0)
        self.events: list[str] = []

    def step(self, nid: str) -> str:
        self.events.append(nid)
        script = self.scripts[nid]
        s = script[self.pos[nid] % len(script)]
        self.pos[nid] += 1
        return s

    def halted(self, nid: str) -> None:
        self.events.append("-" + nid)


class ScriptedStub(StubLeaf):
    """A stub leaf answering its ID's scripted statuses (the harness sets ``log``)."""

    log: _Log

    def on_tick(self, ctx: TickContext) -> Status:
        return Status[self.log.step(type(self).__name__)]

    def on_end(self, ctx: TickContext, preempted: bool) -> None:
        if preempted:
            self.log.halted(type(self).__name__)


def documents(path: Path) -> list[Elem]:
    """The file's document and those it includes (for the stubs of both runtimes)."""
    out, todo, seen = [], [path], set()
    while todo:
        p = todo.pop()
        if p in seen or not p.exists():
            continue
        seen.add(p)
        root = parse_xml(lenient(p.read_text(encoding="utf-8")), str(p))
        out.append(root)
        for el in root.children:
            if el.tag == "include" and el.attrs.get("path"):
                todo.append((p.parent / el.attrs["path"]).resolve())
    return out


def stubs_of(docs: Iterable[Elem]) -> dict[str, tuple[str, list[str]]]:
    out: dict[str, tuple[str, list[str]]] = {}
    for d in docs:
        for nid, (kind, ports) in used_ids(d).items():
            old = out.get(nid)
            if old is not None and old[0] != kind:
                kind = "control"
            out[nid] = (kind, list(dict.fromkeys([*(old[1] if old else []), *ports])))
    return out


def _btcpp_known() -> set[str]:
    from motiontree.interop.btcpp_ids import BTCPP_BUILTINS

    return set(BTCPP_BUILTINS) | {"TryCatch", "AsyncSequence", "AsyncFallback", "SequenceStar"}


def strip_ports(text: str, custom: set[str], controls: frozenset[str] = frozenset()) -> str:
    """The document with the attributes of the user's nodes removed but ``name`` and the
    scripts (BT.CPP's stubs have no ports), and the user's control nodes (``controls``)
    written as ``ReactiveSequence``, which motiontree's stub control ticks like
    (behaviortreepy registers no control node of Python's)."""
    root = SafeET.fromstring(lenient(text))
    for el in root.iter():
        cid = el.get("ID", "") if el.tag == "Control" else el.tag
        if cid in controls and el.tag != "SubTree" and len(el) > 0:
            el.tag = "ReactiveSequence"
            for a in list(el.attrib):
                if a != "name" and not a.startswith("_"):
                    del el.attrib[a]
            continue
        nid = (
            el.get("ID", "")
            if el.tag in ("Action", "Condition", "Control", "Decorator")
            else el.tag
        )
        if nid in custom and el.tag != "SubTree":
            for a in list(el.attrib):
                if a not in ("ID", "name") and not a.startswith("_"):
                    del el.attrib[a]
    import xml.etree.ElementTree as ET

    return ET.tostring(root, encoding="unicode")


def btcpp_run(
    path: Path,
    stubs: dict[str, tuple[str, list[str]]],
    log: _Log,
    ticks: int,
    name: str | None = None,
) -> Trace:
    """Load ``path`` in BT.CPP with the stubs and tick it; raises what BT.CPP raises."""
    import behaviortreepy as bt

    factory = bt.BehaviorTreeFactory()
    for nid, (kind, _) in stubs.items():
        if kind == "leaf":

            def step(node: Any, nid: str = nid) -> Any:
                return getattr(bt.NodeStatus, log.step(nid))

            def halted(node: Any, nid: str = nid) -> None:
                log.halted(nid)

            factory.register_simple_stateful_action(nid, step, step, halted)
        elif kind == "decorator":

            def deco(a: Any, b: Any) -> Any:
                return a if isinstance(a, bt.NodeStatus) else b

            factory.register_simple_decorator(nid, deco)
    if name is None:
        tree = factory.create_tree_from_file(str(path))
    else:  # as BT.CPP's own tests do: register the file's trees, create one by name
        factory.register_behavior_tree_from_text(path.read_text())
        tree = factory.create_tree(name)
    out: Trace = []
    for _ in range(ticks):
        log.events.clear()
        try:
            status = tree.tick_exactly_once().name
        except Exception as e:  # a node threw: the run ends here in both
            out.append(" ".join(["ERROR", *log.events]) + "|" + " ".join(str(e).split())[:300])
            break
        out.append(" ".join([status, *log.events]))
    return out


class BtcppWorker:
    """BT.CPP in a child process (a C++ exception BT.CPP does not translate aborts the
    process): one JSON request per line, one JSON answer per line; restarted after a crash,
    the file that crashed it counted as refused by BT.CPP (its message: "aborted")."""

    def __init__(self) -> None:
        self.proc: subprocess.Popen[str] | None = None

    def _start(self) -> subprocess.Popen[str]:
        if self.proc is None or self.proc.poll() is not None:
            self.proc = subprocess.Popen(
                [sys.executable, __file__, "--worker"],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                text=True,
            )
        return self.proc

    def run(
        self,
        path: Path,
        stubs: dict[str, tuple[str, list[str]]],
        cases: list[Any],
        ticks: int,
        tree: str | None = None,
    ) -> list[Trace]:
        proc = self._start()
        assert proc.stdin is not None and proc.stdout is not None
        req = {"path": str(path), "stubs": stubs, "cases": cases, "ticks": ticks, "tree": tree}
        try:
            proc.stdin.write(json.dumps(req) + "\n")
            proc.stdin.flush()
            line = proc.stdout.readline()
        except BrokenPipeError:
            line = ""
        if not line:
            proc.wait()
            self.proc = None
            raise RuntimeError("BT.CPP aborted (an exception escaped into std::terminate)")
        got = json.loads(line)
        if "error" in got:
            raise RuntimeError(got["error"])
        return got["traces"]

    def close(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            assert self.proc.stdin is not None
            self.proc.stdin.close()
            self.proc.wait()


def worker() -> int:
    # BT.CPP prints to the C stdout: the answers go to a duplicate of it, fd 1 to stderr
    answers = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    for line in sys.stdin:
        req = json.loads(line)
        try:
            traces = [
                btcpp_run(Path(req["path"]), req["stubs"], _Log(sc), req["ticks"], req["tree"])
                for sc in req["cases"]
            ]
            out: dict[str, Any] = {"traces": traces}
        except Exception as e:
            out = {"error": (str(e) or type(e).__name__).splitlines()[0][:200]}
        answers.write(json.dumps(out) + "\n")
        answers.flush()
    return 0


def ours_run(tree: Any, log: _Log, ticks: int) -> Trace:
    out: Trace = []
    for k in range(ticks):
        log.events.clear()
        try:
            status = tree.tick(0.0 * k).name  # the clock stands still: no timer fires
        except Exception as e:
            out.append(" ".join(["ERROR", *log.events]) + "|" + " ".join(str(e).split())[:300])
            break
        out.append(" ".join([status, *log.events]))
    return out


def scenarios(ids: Iterable[str], n: int = SCENARIOS) -> list[dict[str, list[str]]]:
    ids = sorted(ids)
    out = []
    for k in range(n):
        rnd = random.Random(k)
        out.append({i: [rnd.choice(STATUSES) for _ in range(5)] for i in ids})
    return out


@dataclass
class Result:
    file: str
    btcpp_loads: bool = False
    imports: bool = False
    ticks_identical: bool = False
    export_identical: bool = False
    artifact: str = ""
    """Why the ticks differ, where motiontree is not the cause: ``ports`` (the stubs have
    none in behaviortreepy, :func:`_no_port_entry`), ``clock`` (a node of BT.CPP's counts
    wall time: ``Sleep``, ``Delay``, ``Timeout``; BT.CPP's Sleep also races its own timer
    thread after a halt)."""
    controls: set[str] = field(default_factory=set)
    """The user's control nodes the file uses (stubbed)."""
    tree: str = ""
    """The tree created by name (a file of several trees and no main_tree_to_execute)."""
    btcpp_error: str = ""
    our_error: str = ""
    diff: list[str] = field(default_factory=list)


def _plain(traces: list[Trace]) -> list[Trace]:
    """The traces without the error messages (the runtimes word them differently)."""
    return [[step.split("|", 1)[0] for step in t] for t in traces]


def _no_port_entry(theirs: list[Trace], ours: list[Trace]) -> bool:
    """A difference of the harness, not of motiontree: BT.CPP stopped at a script's ``=``
    to an entry that does not exist there, because the real node's typed port would have
    created it and a behaviortreepy stub has no ports (ours kept the port)."""
    for t, o in zip(theirs, ours, strict=True):
        if _plain([t]) != _plain([o]):
            last = t[len(o) - 1 if len(t) > len(o) else len(t) - 1]
            return "doesn't exist, yet" in last and not any("|" in step for step in o)
    return False


def chosen_tree(root: Elem) -> str | None:
    """For a document of several trees that names no main one, the tree BT.CPP's own tests
    create by name: ``MainTree`` when there is one, else the first (None: BT.CPP's rules
    choose)."""
    ids = [el.attrs.get("ID", "") for el in root.children if el.tag == "BehaviorTree"]
    if root.attrs.get("main_tree_to_execute") or len(ids) < 2:
        return None
    return "MainTree" if "MainTree" in ids else ids[0]


def _mirror(root: Path, out: Path, custom: set[str], controls: frozenset[str]) -> None:
    for p in root.rglob("*.xml"):
        target = out / p.relative_to(root)
        target.parent.mkdir(parents=True, exist_ok=True)
        try:
            target.write_text(strip_ports(p.read_text(encoding="utf-8"), custom, controls))
        except SafeET.ParseError:
            target.write_text(p.read_text(encoding="utf-8"))


def run_file(rel: str, mirror: Path, bt: BtcppWorker, ticks: int = TICKS) -> Result:
    """Compare one corpus file (``mirror``: the corpus with the stubs' ports removed)."""
    path = CORPUS / rel
    res = Result(rel)
    try:
        docs = documents(path)
    except Exception as e:  # XML BT.CPP may still read
        docs = []
        res.our_error = str(e)
    stubs = {k: v for k, v in stubs_of(docs).items() if k not in _btcpp_known()}
    res.controls = {k for k, v in stubs.items() if v[0] == "control"}
    name = chosen_tree(docs[0]) if docs else None
    res.tree = name or ""
    cases = scenarios([k for k, v in stubs.items() if v[0] == "leaf"])
    theirs: list[Trace] = []
    try:
        theirs = bt.run(mirror / rel, stubs, cases, ticks, name)
        res.btcpp_loads = True
    except Exception as e:
        res.btcpp_error = (str(e) or type(e).__name__).splitlines()[0][:200]
    ours: list[Trace] = []
    exports: list[str] = []
    try:
        for sc in cases:
            log = _Log(sc)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                base = type("Scripted", (ScriptedStub,), {"log": log})
                reg = stub_registry(docs[0], leaf=base, file=str(path)) if docs else None
                for d in docs[1:]:
                    reg = stub_registry(d, reg, leaf=base)
                assert reg is not None
                tree = load_btcpp(path, reg, include_root=CORPUS, tree=name)
            try:
                exports.append(export_btcpp(tree, registry=reg))
            except Exception as e:
                exports.append("")
                res.diff.append(f"export: {e}")
            ours.append(ours_run(tree, log, ticks))
        res.imports = True
    except Exception as e:
        res.our_error = (str(e) or type(e).__name__).splitlines()[0][:300]
    if res.btcpp_loads and res.imports:
        res.ticks_identical = _plain(theirs) == _plain(ours)
        if not res.ticks_identical:
            if _no_port_entry(theirs, ours):
                res.artifact = "ports"
            elif any(f"<{t}" in path.read_text(encoding="utf-8") for t in WALL_CLOCK):
                res.artifact = "clock"
        if not res.ticks_identical:
            for t, o in zip(theirs, ours, strict=True):
                if t != o:
                    res.diff += [f"btcpp {t}", f"ours  {o}"]
                    break
        same = True
        for sc, text, t in zip(cases, exports, theirs, strict=True):
            if not text:
                same = False
                break
            with tempfile.TemporaryDirectory() as d:
                p = Path(d) / "export.xml"
                p.write_text(strip_ports(text, set(stubs), frozenset(res.controls)))
                try:
                    (again,) = bt.run(p, stubs, [sc], ticks)
                except Exception as e:
                    res.diff.append(
                        f"export reload: {(str(e) or type(e).__name__).splitlines()[0][:200]}"
                    )
                    same = False
                    break
            if _plain([again]) != _plain([t]):
                res.diff += [f"export {again}", f"btcpp  {t}"]
                same = False
                break
        res.export_identical = same
    return res


def corpus_files() -> list[str]:
    rows = (CORPUS / "SOURCES.tsv").read_text(encoding="utf-8").splitlines()[1:]
    return [r.split("\t")[0] for r in rows]


def run(files: list[str], ticks: int = TICKS) -> list[Result]:
    every = corpus_files()
    custom: set[str] = set()
    found: set[str] = set()
    for rel in every:
        try:
            got = stubs_of(documents(CORPUS / rel))
        except Exception:  # noqa: S112 - a file we cannot parse has no stubs to strip
            continue
        custom |= set(got)
        found |= {k for k, (kind, _) in got.items() if kind == "control"}
    custom -= _btcpp_known()
    controls = frozenset(found - _btcpp_known())
    bt = BtcppWorker()
    try:
        with tempfile.TemporaryDirectory() as d:
            mirror = Path(d)
            _mirror(CORPUS, mirror, custom, controls)
            return [run_file(rel, mirror, bt, ticks) for rel in files]
    finally:
        bt.close()


#: nodes BT.CPP 4.x has that this behaviortreepy does not (TryCatch is 4.10's)
NEWER = ("TryCatch", "SequenceStar")


def refusal_kind(r: Result, controls: set[str]) -> str:
    """Why BT.CPP refused: ``newer`` (a node of a later BT.CPP than behaviortreepy's),
    ``control`` (a user's control node: behaviortreepy registers no stub control), or
    ``btcpp`` (BT.CPP's own reason)."""
    m = re.search(r"Node not recognized: (\w+)", r.btcpp_error)
    if m and m.group(1) in NEWER:
        return "newer"
    if m and m.group(1) in controls:
        return "control"
    return "btcpp"


def summary(results: list[Result]) -> dict[str, int]:
    loads = [r for r in results if r.btcpp_loads]
    refused = [r for r in results if not r.btcpp_loads]
    kinds = [refusal_kind(r, r.controls) for r in refused]
    both = [r for r in loads if r.imports]
    return {
        "files": len(results),
        "btcpp_loads": len(loads),
        "loads_with_controls": sum(bool(r.controls) for r in loads),
        "imports": len(both),
        "ticks_identical": sum(r.ticks_identical for r in both),
        "ticks_ports": sum(r.artifact == "ports" for r in both),
        "ticks_clock": sum(r.artifact == "clock" for r in both),
        "export_identical": sum(r.export_identical for r in both),
        "btcpp_refuses": len(refused),
        "refused_both": sum(not r.imports for r in refused),
        "refused_newer": kinds.count("newer"),
        "refused_control": kinds.count("control"),
        "refused_btcpp": kinds.count("btcpp"),
        "refused_btcpp_both": sum(
            not r.imports for r, k in zip(refused, kinds, strict=True) if k == "btcpp"
        ),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="*", help="corpus files (default: all)")
    ap.add_argument("-v", "--verbose", action="store_true", help="each file's result")
    ap.add_argument("--sample", action="store_true", help="the fixed sample of make test")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        return worker()
    files = args.files or (list(SAMPLE) if args.sample else corpus_files())
    t0 = time.perf_counter()
    results = run(files)
    for r in results:
        if args.verbose or (
            r.btcpp_loads and not (r.imports and r.ticks_identical and r.export_identical)
        ):
            flags = "".join(
                c if ok else "-"
                for c, ok in zip(
                    "LITE",
                    (r.btcpp_loads, r.imports, r.ticks_identical, r.export_identical),
                    strict=True,
                )
            )
            print(f"{flags} {r.file}")
            for why in (r.btcpp_error, r.our_error, *r.diff):
                if why:
                    print(f"      {why}")
    s = summary(results)
    pct = lambda a, b: f"{100 * a / b:.1f} %" if b else "-"  # noqa: E731
    print(
        f"files {s['files']}; BT.CPP loads {s['btcpp_loads']} ({s['loads_with_controls']} with a "
        "user's control node as a ReactiveSequence); motiontree imports "
        f"{s['imports']} ({pct(s['imports'], s['btcpp_loads'])}); ticks identical "
        f"{s['ticks_identical']} ({pct(s['ticks_identical'], s['imports'])}; of the others "
        f"{s['ticks_ports']} the stubs' missing ports, {s['ticks_clock']} wall-clock nodes); "
        "export -> BT.CPP "
        f"identical {s['export_identical']} ({pct(s['export_identical'], s['imports'])}); "
        f"BT.CPP refuses {s['btcpp_refuses']} ({s['refused_newer']} a node newer than "
        f"behaviortreepy's BT.CPP, {s['refused_control']} a user's control node behaviortreepy "
        f"cannot stub, {s['refused_btcpp']} for its own reasons: refused here too "
        f"{s['refused_btcpp_both']}); refused here too in all {s['refused_both']}; "
        f"{time.perf_counter() - t0:.1f} s"
    )
    print(  # the benchmarks' last line: name=value
        f"imports_pct={pct(s['imports'], s['btcpp_loads']).split()[0]} "
        f"ticks_identical_pct={pct(s['ticks_identical'], s['imports']).split()[0]} "
        f"export_identical_pct={pct(s['export_identical'], s['imports']).split()[0]}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
