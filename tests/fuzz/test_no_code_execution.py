"""Nothing from a file is executed: no pickle, eval, exec or unsafe YAML anywhere in src.

The check reads Python *tokens* (comments and strings do not count), so a docstring may
say "no pickle" while an ``import pickle`` anywhere fails the test.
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
    "pickle",
    "cPickle",
    "dill",
    "marshal",
    "shelve",
    "cloudpickle",
    "unsafe_load",
    "full_load",
    "FullLoader",
    "UnsafeLoader",
    "load_all",
}
FORBIDDEN_CALLS = {"eval", "exec", "__import__", "compile"}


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
        if t.string == "load" and prev == "." and i >= 2 and toks[i - 2].string == "yaml":
            # yaml.load(...) is only allowed with an explicit safe loader in the call
            depth, j, args = 0, i + 1, []
            while j < len(toks):
                s = toks[j].string
                depth += s == "("
                depth -= s == ")"
                args.append(s)
                if depth == 0:
                    break
                j += 1
            if not any(a in ("SafeLoader", "CSafeLoader") for a in args):
                found.append(f"{where}: yaml.load without SafeLoader")
        if t.string == "Loader" and prev == "." and i >= 2 and toks[i - 2].string == "yaml":
            found.append(f"{where}: yaml.Loader")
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
        "import pickle\nx = eval('1')\nyaml.load(text)\nyaml.load(t, Loader=yaml.SafeLoader)\n"
        "y = yaml.Loader\n# eval( in a comment\ns = 'exec(' \nobj.eval()\n"
    )
    global SRC
    old, SRC = SRC, tmp_path / "motiontree"
    try:
        found = offences(sample)
    finally:
        SRC = old
    assert [f.split(": ", 1)[1] for f in found] == [
        "pickle",
        "eval(",
        "yaml.load without SafeLoader",
        "yaml.Loader",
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
