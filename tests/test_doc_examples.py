"""Every ```python block in README.md and docs/*.md runs as written (a fresh interpreter each),
and prints what the doc says it prints.

House rules: a block fenced ```python is a complete, runnable example; a sketch with
placeholders (``robot``, ``...``) is fenced ```py, which GitHub highlights the same. A
```output block right after a ```python block is what it prints: the test compares them
line by line (trailing spaces ignored; a line ``...`` stands for any number of lines, and
``...`` inside a line for any text, as doctest's ELLIPSIS).
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FENCE = re.compile(r"^```python\n(.*?)^```[ \t]*\n(?:\s*^```output\n(.*?)^```)?", re.S | re.M)


def _examples() -> list[tuple[str, str, str | None]]:
    out = []
    for doc in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        text = doc.read_text(encoding="utf-8")
        for i, m in enumerate(FENCE.finditer(text)):
            out.append((f"{doc.relative_to(ROOT)}#{i + 1}", m.group(1), m.group(2)))
    return out


EXAMPLES = _examples()


def _line_matches(want: str, got: str) -> bool:
    if "..." not in want:
        return want == got
    pattern = ".*".join(re.escape(part) for part in want.split("..."))
    return re.fullmatch(pattern, got) is not None


def output_matches(want: str, got: str) -> bool:
    """``got`` (stdout) against a doc's ```output block (module docstring's rules)."""
    w = [line.rstrip() for line in want.strip("\n").splitlines()]
    g = [line.rstrip() for line in got.strip("\n").splitlines()]

    def match(i: int, j: int) -> bool:
        if i == len(w):
            return j == len(g)
        if w[i] == "...":
            return any(match(i + 1, k) for k in range(j, len(g) + 1))
        return j < len(g) and _line_matches(w[i], g[j]) and match(i + 1, j + 1)

    return match(0, 0)


def test_output_matching_follows_the_rules() -> None:
    assert output_matches("a\nb\n", "a  \nb")
    assert not output_matches("a\nb", "a\nc")
    assert output_matches("first\n...\nlast", "first\nx\ny\nlast")
    assert output_matches("first\n...\nlast", "first\nlast")
    assert output_matches("took ... s", "took 0.25 s")
    assert not output_matches("took ... s", "took 0.25 ms")
    assert not output_matches("a", "a\nextra")


def test_some_examples_show_their_output() -> None:
    assert sum(want is not None for _, _, want in EXAMPLES) >= 3


def test_there_are_runnable_examples() -> None:
    assert len(EXAMPLES) >= 5
    assert any(name.startswith("README.md") for name, _, _ in EXAMPLES)


@pytest.mark.parametrize(("name", "code", "want"), EXAMPLES, ids=[n for n, _, _ in EXAMPLES])
def test_example_runs(name: str, code: str, want: str | None, tmp_path: Path) -> None:
    script = tmp_path / "example.py"
    script.write_text(code, encoding="utf-8")
    done = subprocess.run(
        [sys.executable, str(script)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, f"{name} failed:\n{done.stderr[-2000:]}"
    if want is not None:
        assert output_matches(want, done.stdout), (
            f"{name} printed:\n{done.stdout[-2000:]}\nbut the doc shows:\n{want}"
        )
