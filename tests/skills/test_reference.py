"""docs/skills.md's reference is what the classes say (generated; cannot drift)."""

from __future__ import annotations

from pathlib import Path

import pytest

from motiontree.skills import FLOW_SKILLS, MOTION_SKILLS, standard_registry
from motiontree.skills.reference import BEGIN, END, reference_markdown, skill_section, spliced

DOC = Path(__file__).resolve().parents[2] / "docs" / "skills.md"


def test_the_doc_holds_the_generated_reference() -> None:
    text = DOC.read_text(encoding="utf-8")
    assert spliced(text) == text, "run: python -m motiontree.skills.reference docs/skills.md"


def test_every_registered_skill_has_a_section_with_every_param() -> None:
    ref = reference_markdown()
    lib = standard_registry()
    for cls in (*MOTION_SKILLS, *FLOW_SKILLS):
        assert cls.__name__ in lib
        section = skill_section(cls)
        assert section in ref
        for p in cls.params:
            assert f"| `{p.name}` |" in section
    assert ref.count("### ") == len(MOTION_SKILLS) + len(FLOW_SKILLS)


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
