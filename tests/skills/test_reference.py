"""docs/skills.md's reference is what the classes say (generated; cannot drift)."""

from __future__ import annotations

from pathlib import Path

import pytest

from motiontree.skills import FLOW_SKILLS, MOTION_SKILLS, standard_registry
from motiontree.skills.reference import BEGIN, END, skill_section, spliced

DOC = Path(__file__).resolve().parents[2] / "docs" / "skills.md"


def test_the_doc_holds_the_generated_reference() -> None:
    text = DOC.read_text(encoding="utf-8")
    assert spliced(text) == text, "run: python -m motiontree.skills.reference docs/skills.md"


def test_every_registered_skill_has_a_section_with_every_param() -> None:
    # read from the doc (the registry and the classes, not the generator, say what must be
    # there): a skill registered in the standard library without a section fails here
    text = DOC.read_text(encoding="utf-8")
    lib = standard_registry()
    for name in lib:
        cls = lib.get(name)
        assert f"### {name}\n" in text, name
        section = text.split(f"### {name}\n", 1)[1].split("\n### ", 1)[0]
        for p in cls.params:
            assert f"| `{p.name}` |" in section, (name, p.name)
    assert set(lib) == {c.__name__ for c in (*MOTION_SKILLS, *FLOW_SKILLS)}


def test_a_required_param_and_a_default_read_as_such() -> None:
    from motiontree.skills import GuardedMotion

    section = skill_section(GuardedMotion)
    assert "| `force_n` | float | required |" in section
    assert "| `axis` | int | `3` |" in section
    assert "Answers: RUNNING." in section


def test_splicing_needs_both_markers() -> None:
    with pytest.raises(ValueError, match="markers"):
        spliced("no markers here")
    assert spliced(f"a\n{BEGIN}\nold\n{END}\nb").startswith(f"a\n{BEGIN}\n\n### ConfigMotion")
