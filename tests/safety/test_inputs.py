"""Motion mapping files: form and safety errors name the file, line, node and field."""

from __future__ import annotations

from pathlib import Path

import pytest

from motiontree.motion import MotionConfigError
from motiontree.safety.inputs import load_motion_file


def test_a_duplicate_key_names_its_line(tmp_path: Path) -> None:
    f = tmp_path / "dup.yaml"
    f.write_text("source: Push\nfields: {k_3: 0.0}\nsource: Other\n", encoding="utf-8")
    with pytest.raises(MotionConfigError) as info:
        load_motion_file(f)
    assert str(f) in str(info.value)
    assert "duplicate key 'source'" in info.value.reason
    assert "(line 3)" in info.value.reason


def test_a_duplicate_key_is_not_called_a_yaml_syntax_error(tmp_path: Path) -> None:
    # worded as the tree loader words it: a duplicate key is well-formed YAML we refuse
    f = tmp_path / "dup.yaml"
    f.write_text("source: Push\nfields: {k_3: 0.0, k_3: 1.0}\n", encoding="utf-8")
    with pytest.raises(MotionConfigError) as info:
        load_motion_file(f)
    assert info.value.reason == "duplicate key 'k_3' (line 2)"
    assert info.value.field == "k_3"
