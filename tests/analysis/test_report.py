"""The table and the JSON object of a check report."""

from __future__ import annotations

import json

from motiontree.analysis.check import check_tree
from motiontree.analysis.report import format_table, key_parameters, to_json
from motiontree.motion import MotionConfig, Sinusoid
from motiontree.tree import load_tree_text

from .prims import INSERT_YAML, registry


def test_table_has_one_row_per_combination_with_parameters_and_verdict() -> None:
    report = check_tree(load_tree_text(INSERT_YAML, registry(), file="insert.yaml"))
    text = format_table(report)
    lines = text.splitlines()
    rows = [ln for ln in lines[2:] if ln[:4].strip().isdigit()]
    assert len(rows) == len(report.combinations)
    push = next(r for r in rows if "  Push  " in r)
    assert "k_3=0" in push and "c_F3=-80" in push and "warning: drift" in push
    assert "[1] reachable only while" in text  # the Shake+Retreat rows
    assert lines[-1].startswith("insert.yaml: ") and "0 unsafe" in lines[-1]


def test_json_has_combinations_and_unsafe_and_survives_a_round_trip() -> None:
    report = check_tree(load_tree_text(INSERT_YAML, registry()))
    obj = json.loads(json.dumps(to_json(report)))
    assert obj["unsafe"] == 0
    assert len(obj["combinations"]) == len(report.combinations)
    shake = next(c for c in obj["combinations"] if c["names"] == ["Push", "Shake"])
    assert shake["key_parameters"]["A_F2"]["phase_deg"] == 90.0
    assert shake["verdict"] == "warning"
    assert shake["issues"][0]["code"] == "drift"
    assert {"primitives", "config", "conflicts", "conditions", "simultaneous"} <= set(shake)


def test_key_parameters_lists_what_differs_from_the_base() -> None:
    base = MotionConfig()
    cfg = MotionConfig(
        k=(2000.0, 2000.0, 0.0),
        c_F=(0.0, 0.0, -5.0),
        v_max=0.1,
        force_excitation=(Sinusoid(1, 3.0, 1.0), Sinusoid(1, 2.0, 4.0)),
    )
    kp = key_parameters(cfg, base)
    assert kp["k_3"] == 0.0 and kp["c_F3"] == -5.0 and kp["v_max"] == 0.1
    assert kp["A_F1"]["amplitude"] == 3.0 and kp["A_F1#2"]["frequency_hz"] == 4.0
    assert key_parameters(base, base) == {}


def test_key_parameters_compares_constants_and_goals_with_the_base_too() -> None:
    base = MotionConfig(x_g=(0.5, 0.0, 0.25), c_F=(0.0, 0.0, -80.0))
    same_push = MotionConfig(x_g=(0.5, 0.0, 0.25), c_F=(0.0, 0.0, -80.0), k=(2000.0, 2000.0, 0.0))
    assert key_parameters(same_push, base) == {"k_3": 0.0}  # the base's push is not news
    moved = MotionConfig(x_g=(0.5, 0.1, 0.25), c_F=(0.0, 0.0, 0.0), q_g=(0.0, 1.0, 0.0, 0.0))
    kp = key_parameters(moved, base)
    assert kp["x_g"] == [0.5, 0.1, 0.25] and kp["q_g"] == [0.0, 1.0, 0.0, 0.0]
    assert kp["c_F3"] == 0.0  # released the base's push
