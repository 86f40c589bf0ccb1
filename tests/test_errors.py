"""motiontree's exceptions cross process boundaries intact (src/motiontree/_errors.py).

``motiontree table2`` and ``motiontree faults`` run trials in a process pool; an error
raised in a worker must reach the user as the typed error naming its field, not as
``BrokenProcessPool``.
"""

from __future__ import annotations

import importlib
import inspect
import pickle
import pkgutil
from concurrent.futures import ProcessPoolExecutor

import pytest

import motiontree
from motiontree._errors import reduce_without_init
from motiontree.analysis.errors import AnalysisError
from motiontree.motion.errors import MotionConfigError
from motiontree.record.errors import RecordingFileError
from motiontree.record.signals import TerminationRequested
from motiontree.runtime import RunSpecError, TaskFileError
from motiontree.sim.errors import SceneParameterError
from motiontree.skills import SkillConfigError
from motiontree.tree import Registry, load_tree_text
from motiontree.tree.errors import TreeDefinitionError
from motiontree.tree.yaml_marks import DuplicateKeyError


def _all_error_classes() -> list[type[BaseException]]:
    found: dict[str, type[BaseException]] = {}
    for info in pkgutil.walk_packages(motiontree.__path__, "motiontree."):
        module = importlib.import_module(info.name)
        for _, obj in inspect.getmembers(module, inspect.isclass):
            if issubclass(obj, BaseException) and obj.__module__.startswith("motiontree."):
                found[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return [found[k] for k in sorted(found)]


def _structured(cls: type[BaseException]) -> bool:
    """Has an ``__init__`` of ours (plain ``Exception(message)`` ones transport natively)."""
    return any("__init__" in vars(k) for k in cls.__mro__ if k.__module__.startswith("motiontree."))


def test_every_structured_error_of_ours_is_transportable() -> None:
    classes = _all_error_classes()
    assert len(classes) >= 25
    structured = [c for c in classes if _structured(c)]
    assert len(structured) >= 20
    missing = [c.__qualname__ for c in structured if c.__reduce__ is not reduce_without_init]
    assert missing == []


EXAMPLES = [
    RunSpecError("unknown task param", file="task.yaml", field="params.x"),
    TaskFileError("must be finite", file="task.yaml", line=12, field="safety.force_limit_n"),
    SkillConfigError("Insert/Config/Push", "fields", "not a mapping", file="insert.yaml"),
    SceneParameterError("PistonSceneParams", "n_segments", "must be >= 48"),
    MotionConfigError("MotionConfig", "k", "under-damped"),
    RecordingFileError("run.mcap", "Permission denied"),
    DuplicateKeyError("k_3", 7),
    AnalysisError("under-damped", file="t.yaml", node_path="Insert/Push", field="k_3"),
    TerminationRequested(15),
]


@pytest.mark.parametrize("err", EXAMPLES, ids=lambda e: type(e).__name__)
def test_round_trip_keeps_type_message_and_fields(err: BaseException) -> None:
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is type(err)
    assert str(back) == str(err)
    assert back.__dict__ == err.__dict__


def _raise_spec_error(field: str) -> None:
    raise RunSpecError("raised in a worker", file="task.yaml", field=field)


def test_an_error_raised_in_a_worker_process_reaches_the_parent_typed() -> None:
    with ProcessPoolExecutor(max_workers=1) as pool:
        future = pool.submit(_raise_spec_error, "tick_hz")
        with pytest.raises(RunSpecError) as info:
            future.result(timeout=60)
    assert info.value.field == "tick_hz" and "raised in a worker" in str(info.value)


def test_tree_definition_error_keeps_its_location() -> None:
    with pytest.raises(TreeDefinitionError) as info:
        load_tree_text("root: {processor: Bogus}\n", Registry(), file="bad.yaml")
    back = pickle.loads(pickle.dumps(info.value))
    assert type(back) is type(info.value)
    assert str(back) == str(info.value) and "bad.yaml" in str(back)
