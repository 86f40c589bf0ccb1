"""Every ```python block in README.md and docs/*.md runs as written (a fresh interpreter each).

House rule: a block fenced ```python is a complete, runnable example; a sketch with
placeholders (``robot``, ``...``) is fenced ```py, which GitHub highlights the same.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FENCE = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def _examples() -> list[tuple[str, str]]:
    out = []
    for doc in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for i, code in enumerate(FENCE.findall(doc.read_text(encoding="utf-8"))):
            out.append((f"{doc.relative_to(ROOT)}#{i + 1}", code))
    return out


EXAMPLES = _examples()


def test_there_are_runnable_examples() -> None:
    assert len(EXAMPLES) >= 5
    assert any(name.startswith("README.md") for name, _ in EXAMPLES)


@pytest.mark.parametrize(("name", "code"), EXAMPLES, ids=[n for n, _ in EXAMPLES])
def test_example_runs(name: str, code: str, tmp_path: Path) -> None:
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
