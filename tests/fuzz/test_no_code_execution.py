"""Nothing from a file is executed: what ruff's bandit rules (``S`` in ``make lint``) do not
cover.

Ruff flags ``pickle``/``marshal`` deserialisation (S301, S302), ``eval`` (S307), ``exec``
(S102) and ``yaml.load`` without a safe loader (S506). This test checks the rest by name:
``compile(`` and ``__import__(``, the pickle-wrapping modules ruff's stable rules do not
name (dill, shelve, cloudpickle), and PyYAML's unsafe entry points used any other way
(``unsafe_load``, ``full_load``, ``load_all``, ``FullLoader``, ``UnsafeLoader``). It reads
Python *tokens* (comments and strings do not count).
"""

from __future__ import annotations

import io
import tokenize
from pathlib import Path

import pytest
import yaml

from motiontree.tree.yaml_marks import load_yaml

SRC = Path(__file__).resolve().parents[2] / "src" / "motiontree"
FORBIDDEN_NAMES = {
    "dill",
    "shelve",
    "cloudpickle",
    "unsafe_load",
    "full_load",
    "FullLoader",
    "UnsafeLoader",
    "load_all",
}
FORBIDDEN_CALLS = {"__import__", "compile"}


def code_tokens(path: Path) -> list[tokenize.TokenInfo]:
    text = path.read_text(encoding="utf-8")
    return [
        t
        for t in tokenize.generate_tokens(io.StringIO(text).readline)
        if t.type in (tokenize.NAME, tokenize.OP)
    ]


def offences(path: Path) -> list[str]:
    toks = code_tokens(path)
    found = []
    for i, t in enumerate(toks):
        nxt = toks[i + 1].string if i + 1 < len(toks) else ""
        prev = toks[i - 1].string if i > 0 else ""
        where = f"{path.relative_to(SRC.parent)}:{t.start[0]}"
        if t.type != tokenize.NAME:
            continue
        if t.string in FORBIDDEN_NAMES:
            found.append(f"{where}: {t.string}")
        if t.string in FORBIDDEN_CALLS and nxt == "(" and prev != ".":
            found.append(f"{where}: {t.string}(")
    return found


def test_src_has_no_pickle_eval_exec_or_unsafe_yaml() -> None:
    files = sorted(SRC.rglob("*.py"))
    assert len(files) > 20
    bad = [o for f in files for o in offences(f)]
    assert bad == []


def test_the_checker_catches_what_it_should(tmp_path: Path) -> None:
    sample = tmp_path / "motiontree" / "bad.py"
    sample.parent.mkdir()
    sample.write_text(
        "import dill\nx = compile('1', 'f', 'eval')\nyaml.full_load(text)\n"
        "yaml.safe_load(t)\n# compile( in a comment\ns = '__import__(' \nobj.compile()\n"
        "m = __import__('os')\n"
    )
    global SRC
    old, SRC = SRC, tmp_path / "motiontree"
    try:
        found = offences(sample)
    finally:
        SRC = old
    assert [f.split(": ", 1)[1] for f in found] == [
        "dill",
        "compile(",
        "full_load",
        "__import__(",
    ]


@pytest.mark.parametrize(
    "tag",
    [
        "!!python/object/apply:os.system ['true']",
        "!!python/object/new:os.system ['true']",
        "!!python/name:os.system",
        "!!python/module:os",
    ],
)
def test_python_tags_are_rejected_by_the_project_yaml_loader(tag: str) -> None:
    with pytest.raises(yaml.YAMLError):
        load_yaml(f"tree: {tag}\n")
