"""Every malformed file of the corpus (tests/corpus/make_corpus.py) through its loader.

Each must end in OUR typed error (no traceback to the user) that names the file, within a
time limit (SIGALRM: no hang) and a tracemalloc peak bound (no memory blow-up).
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

from motiontree.interop.btcpp_import import load_btcpp
from motiontree.motion import MotionConfigError
from motiontree.safety.inputs import load_motion_file
from motiontree.tree import TreeDefinitionError, load_tree
from motiontree.world.errors import TurtleFormatError
from motiontree.world.turtle import load_ontology, load_scene
from tests.tree.example_tree import example_registry, example_world

HERE = Path(__file__).resolve().parent
TIME_LIMIT_S = 5.0
PEAK_LIMIT_MB = 64.0

Loader = Callable[[Path], Any]
LOADERS: dict[str, tuple[Loader, type[Exception]]] = {
    "tree": (
        lambda p: load_tree(p, example_registry(), world=example_world()),
        TreeDefinitionError,
    ),
    "scene": (load_scene, TurtleFormatError),
    "ontology": (load_ontology, TurtleFormatError),
    "motion": (load_motion_file, MotionConfigError),
    "xml": (
        lambda p: load_btcpp(p, example_registry(), world=example_world()),
        TreeDefinitionError,
    ),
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


def test_nothing_in_the_corpus_ran_code() -> None:
    # tag__python_object_apply would have created this file had it been constructed
    assert not Path("/tmp/pwned").exists()
