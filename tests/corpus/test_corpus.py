"""Every malformed file of the corpus (tests/corpus/make_corpus.py) through its loader.

Each must end in OUR typed error (no traceback to the user) that names the file, within a
time limit (SIGALRM: no hang) and a tracemalloc peak bound (no memory blow-up). The cases of
issue 14 (``cases_issue14.py``) also say *where*: ``expected.tsv`` holds, per file, the
line, node, field and reason its refusal must carry, and ``unsafe/`` the finding ``motiontree
check`` must report (field, setter, and the file:line of the value behind it).
"""

from __future__ import annotations

import signal
import time
import tracemalloc
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

from motiontree.analysis.check import check_tree
from motiontree.interop.btcpp_import import load_btcpp
from motiontree.motion import MotionConfigError
from motiontree.runtime.task import TaskFileError, load_task
from motiontree.safety.inputs import load_motion_file
from motiontree.skills import standard_registry
from motiontree.tree import TreeDefinitionError, TreeValidationError, load_tree
from motiontree.world.errors import TurtleFormatError
from motiontree.world.turtle import load_ontology, load_scene
from tests.tree.example_tree import example_registry, example_world

HERE = Path(__file__).resolve().parent
TIME_LIMIT_S = 5.0
PEAK_LIMIT_MB = 64.0

Loader = Callable[[Path], Any]


def _xml_registry() -> Any:
    """The tree examples' primitives and the standard skills (ConfigMotion, Wait, ...)."""
    reg = example_registry()
    std = standard_registry()
    for name in std:
        if name not in reg:
            reg.register(std.get(name), name=name)
    return reg


LOADERS: dict[str, tuple[Loader, type[Exception]]] = {
    "tree": (
        lambda p: load_tree(p, example_registry(), world=example_world()),
        TreeDefinitionError,
    ),
    "scene": (load_scene, TurtleFormatError),
    "ontology": (load_ontology, TurtleFormatError),
    "motion": (load_motion_file, MotionConfigError),
    "xml": (
        lambda p: load_btcpp(p, _xml_registry(), world=example_world()),
        TreeDefinitionError,
    ),
    # issue 14: the piston's Insert tree and task file, each with one bad value
    "semantic": (lambda p: load_tree(p, standard_registry()), TreeDefinitionError),
    "task": (load_task, TaskFileError),
}
FILES = sorted(p for d in LOADERS for p in (HERE / d).iterdir() if p.is_file())


class HangError(Exception):
    pass


@contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    def alarm(signum: int, frame: object) -> None:
        raise HangError(f"still loading after {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def test_the_corpus_is_big_enough_and_covers_every_loader() -> None:
    assert len(FILES) >= 200
    for d in LOADERS:
        assert any(p.parent.name == d for p in FILES), d


@pytest.mark.parametrize("path", FILES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_malformed_file_gives_a_typed_error_naming_the_file(path: Path) -> None:
    load, expected = LOADERS[path.parent.name]
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        with time_limit(TIME_LIMIT_S):
            load(path)
    except expected as e:
        error: Exception = e
    except HangError:
        pytest.fail(f"{path.name}: no answer within {TIME_LIMIT_S} s")
    except BaseException as e:  # anything else would reach the user as a traceback
        pytest.fail(f"{path.name}: untyped {type(e).__name__}: {e}")
    else:
        pytest.fail(f"{path.name}: loaded without error")
    finally:
        elapsed = time.perf_counter() - t0
        peak_mb = tracemalloc.get_traced_memory()[1] / 1e6
        tracemalloc.stop()
    assert elapsed < TIME_LIMIT_S
    assert peak_mb < PEAK_LIMIT_MB, f"{path.name}: peak {peak_mb:.1f} MB"
    assert getattr(error, "file", None) == str(path), f"error does not name the file: {error}"
    assert str(path) in str(error)
    # the node / field the error is about, where one exists: the attribute is always there
    assert any(hasattr(error, a) for a in ("node_path", "node", "field"))


WHOLE_FILE = ("declares no class",)
"""Refusals about the whole file, where no line is the one at fault (an empty ontology)."""


@pytest.mark.parametrize("path", FILES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_a_refusal_names_a_line(path: Path) -> None:
    # encoding errors at the line of the first byte that is not UTF-8, YAML reader errors
    # (a control character) at the line of the character, syntax errors at their mark
    load, expected = LOADERS[path.parent.name]
    with time_limit(TIME_LIMIT_S), pytest.raises(expected) as info:
        load(path)
    if any(w in str(info.value) for w in WHOLE_FILE):
        return
    lines = [getattr(e, "line", 0) or 0 for e in _errors(info.value)]
    n_lines = path.read_bytes().count(b"\n") + 1
    assert any(1 <= ln <= n_lines for ln in lines), f"{path.name}: lines {lines}: {info.value}"


def test_nothing_in_the_corpus_ran_code() -> None:
    # tag__python_object_apply would have created this file had it been constructed
    assert not Path("/tmp/pwned").exists()


# --------------------------------------------------------------------------- issue 14
def _rows() -> list[tuple[Path, int, str, str, str]]:
    rows = []
    for line in (HERE / "expected.tsv").read_text(encoding="utf-8").splitlines():
        if line and not line.startswith("#"):
            path, ln, node, field, reason = line.split("\t")
            rows.append((HERE / path, int(ln), node, field, reason))
    return rows


ROWS = _rows()
REFUSED = [r for r in ROWS if r[0].parent.name != "unsafe"]
UNSAFE = [r for r in ROWS if r[0].parent.name == "unsafe"]


def _errors(e: Exception) -> list[Any]:
    if isinstance(e, TreeValidationError):
        return list(e.errors)
    if isinstance(e, TaskFileError):
        return list(e.errors)
    return [e]


def _node(e: Any) -> str:
    return str(getattr(e, "node_path", None) or getattr(e, "node", None) or "")


def _matches(e: Any, line: int, node: str, field: str, reason: str) -> bool:
    node_ok = _node(e).startswith(node[:-3]) if node.endswith("...") else _node(e) == node
    return (
        getattr(e, "line", 0) == line
        and node_ok
        and (getattr(e, "field", "") or "") == field
        and reason in str(getattr(e, "reason", e))
    )


def test_issue_14_cases_are_many_and_each_has_its_file() -> None:
    assert len(ROWS) >= 100
    for path, *_ in ROWS:
        assert path.is_file(), path


@pytest.mark.parametrize("row", REFUSED, ids=lambda r: f"{r[0].parent.name}/{r[0].name}")
def test_a_refusal_says_where_the_corpus_expects(row: tuple[Path, int, str, str, str]) -> None:
    path, line, node, field, reason = row
    load, expected = LOADERS[path.parent.name]
    with time_limit(TIME_LIMIT_S), pytest.raises(expected) as info:
        load(path)
    errors = _errors(info.value)
    got = [
        (getattr(e, "line", 0), _node(e), getattr(e, "field", ""), str(getattr(e, "reason", e)))
        for e in errors
    ]
    assert any(_matches(e, line, node, field, reason) for e in errors), (
        f"expected line {line}, node {node!r}, field {field!r}, reason ~ {reason!r}; got {got}"
    )
    if line:  # the line of the offending value, never 0
        assert all(
            getattr(e, "line", 1) >= 1 for e in errors if _matches(e, line, node, field, reason)
        )


@pytest.mark.parametrize("row", UNSAFE, ids=lambda r: r[0].name)
def test_an_unsafe_verdict_names_the_field_that_causes_it(
    row: tuple[Path, int, str, str, str],
) -> None:
    path, line, setter, field, expected = row
    code, where = expected.split("|")
    report = check_tree(load_tree(path, standard_registry()))
    assert report.unsafe > 0
    findings = [f for c in report.combinations for f in c.findings if f.issue.severity == "error"]
    hit = [f for f in findings if f.issue.field == field and f.issue.code == code]
    assert hit, [f.describe() for f in findings][:3]
    f = hit[0]
    assert setter in f.skills
    assert f"{path}:{line} {where}" in f.where, f.describe()
