"""check_tree on the local Insert-shaped tree and on the piston library's insert.yaml."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pytest

from motiontree.analysis.check import base_config_of, check_tree
from motiontree.analysis.errors import AnalysisError
from motiontree.motion import MotionConfig, Platform, derive
from motiontree.tree import Registry, load_tree, load_tree_text

from .prims import INSERT_YAML, Ctrl, Motion, registry

PISTON_TREE = Path(__file__).parents[2] / "src/motiontree/tasks/piston/insert.yaml"


def labels(report: Any) -> dict[str, Any]:
    return report.by_label()


def test_local_insert_tree_is_safe_with_its_combinations() -> None:
    report = check_tree(load_tree_text(INSERT_YAML, registry()))
    got = labels(report)
    assert report.unsafe == 0
    for name in ("Push", "Push+Shake", "Align+CheckCollision/Retreat", "Done", "Align"):
        assert got[name].verdict != "unsafe", name
    # Push frees k_3 under a constant force: the MG's drift warning, attributed to Push
    push = got["Push"]
    assert push.verdict == "warning"
    assert [f.issue.code for f in push.findings] == ["drift"]
    assert push.findings[0].skills == ("Insert/Config/Branch1/Push",)
    # the superposed config is the one the MG would get
    cfg = got["Push+Shake"].superposition.config
    assert cfg.k[2] == 0.0 and cfg.c_F[2] == -80.0
    assert len(cfg.force_excitation) == 2


def test_under_damped_copy_is_unsafe_naming_skill_axis_and_bound() -> None:
    text = INSERT_YAML.replace("{k_3: 0.0, c_F3: -80.0}", "{k_3: 20000.0, c_F3: -80.0}")
    report = check_tree(load_tree_text(text, registry()))
    assert report.unsafe > 0
    bad = labels(report)["Push"]
    assert bad.verdict == "unsafe"
    (finding,) = [f for f in bad.findings if f.issue.severity == "error"]
    assert finding.issue.code == "underdamped"
    assert finding.issue.axis == 3
    assert finding.issue.bound == pytest.approx(750.0**2 / 40.0)  # b²/4m at the defaults
    assert finding.skills == ("Insert/Config/Branch1/Push",)
    # every combination containing Push is unsafe, the others are not
    for c in report.combinations:
        assert (c.verdict == "unsafe") == ("Push" in c.names), c.label()


def test_platform_changes_the_verdict() -> None:
    tree = load_tree_text(INSERT_YAML, registry())
    light = check_tree(tree, platform=Platform(mass_kg=1.0))
    # with m = 1 kg F_max = 15 N: the 80 N push can never be delivered
    assert light.by_label()["Push"].verdict == "unsafe"
    assert "constant_beyond_limit" in {f.issue.code for f in light.by_label()["Push"].findings}


def test_malformed_contribution_is_an_analysis_error_naming_node_and_field() -> None:
    text = INSERT_YAML.replace("{k_3: 0.0, c_F3: -80.0}", "{k_3: 0.0, c_F9: -80.0}")
    tree = load_tree_text(text, registry(), file="bad.yaml")
    with pytest.raises(AnalysisError) as e:
        check_tree(tree)
    assert e.value.node_path == "Insert/Config/Branch1/Push"
    assert e.value.field == "c_F9"
    assert e.value.file == "bad.yaml"


class BaseCtrl(Ctrl):
    """A controller that declares the base config (the ``motion_base`` hook)."""

    def motion_base(self, params: Mapping[str, Any]) -> Mapping[str, Any]:
        return {"v_max": 0.1}


def test_motion_base_hook_sets_the_base_config() -> None:
    lib = Registry()
    lib.register(Motion)
    lib.register(BaseCtrl, name="Ctrl")
    from .prims import Wait

    lib.register(Wait)
    tree = load_tree_text(INSERT_YAML, lib)
    base = base_config_of(tree, MotionConfig(), file="x")
    assert base.v_max == 0.1
    assert check_tree(tree).base.v_max == 0.1


# --------------------------------------------------------------- the piston library's tree
def _piston_registry(declared: bool) -> Registry:
    """The standard skills (their params are inputs, their tick statuses declared), or the
    same skills declaring every param ``inout`` and no statuses: then any primitive may
    rewrite 'target' or the thresholds and answer anything (sound, prunes less)."""
    from dataclasses import replace

    from motiontree.skills import ConfigMotion, MotionCtrl, Wait, standard_registry

    if declared:
        return standard_registry()
    lib = Registry()
    for base in (ConfigMotion, MotionCtrl, Wait):
        params = tuple(replace(p, direction="inout") for p in base.params)
        lib.register(type(base.__name__, (base,), {"tick_statuses": None, "params": params}))
    return lib


@pytest.mark.skipif(not PISTON_TREE.exists(), reason="piston library not present")
@pytest.mark.parametrize("declared", [False, True])
def test_piston_insert_tree_real_combinations_and_safe(declared: bool) -> None:
    report = check_tree(load_tree(PISTON_TREE, _piston_registry(declared)))
    got = labels(report)
    assert report.unsafe == 0
    # measured (not left at its 0.0 default); the 1 s budget is a speed goal: benchmarks/check.py
    assert math.isfinite(report.elapsed_s) and report.elapsed_s > 0.0
    for name in (
        "Push",
        "Push+Shake",
        "Align+CheckCollision/Lift",
        "Align",
        "Done",
        "Push+CheckCollision/Lift",
    ):
        assert name in got, (name, sorted(got))
    assert not any(len({"Done", "Push", "Align"} & set(c.names)) > 1 for c in report.combinations)
    both = got["Push+Shake+CheckCollision/Lift"]
    # |dz| < 4 cm and |dz| > 8 cm never hold in one tick; that needs the declarations
    # telling the analyser that no primitive rewrites 'target' or the thresholds
    assert both.simultaneous is (not declared)


@pytest.mark.skipif(not PISTON_TREE.exists(), reason="piston library not present")
def test_piston_copy_with_under_damped_lift_is_unsafe(tmp_path: Path) -> None:
    # the Lift line (the one with x_off) gets an under-damped vertical stiffness
    lines = PISTON_TREE.read_text().splitlines()
    (i,) = [i for i, ln in enumerate(lines) if "x_off" in ln and "fields" in ln]
    lines[i] = re.sub(r"k_3: [0-9.]+", "k_3: 16000.0", lines[i])
    assert "16000" in lines[i]
    text = "\n".join(lines)
    path = tmp_path / "insert_underdamped.yaml"
    path.write_text(text)
    report = check_tree(load_tree(path, _piston_registry(False)))
    assert report.unsafe > 0
    for c in report.combinations:
        errors = [f for f in c.findings if f.issue.severity == "error"]
        assert bool(errors) == ("Lift" in c.names), c.label()
        for f in errors:
            assert f.issue.code == "underdamped" and f.issue.axis == 3
            assert f.skills == ("Insert/Config/Branch3/CheckCollision/Lift",)
            # b²/4m of the tree's own base config (MotionCtrl's base param)
            d = derive(report.base, report.platform)
            assert f.issue.bound == pytest.approx(d.stiffness_bound_n_per_m)


@pytest.mark.skipif(not PISTON_TREE.exists(), reason="piston library not present")
def test_piston_base_config_comes_from_motion_ctrl_base_param() -> None:
    tree = load_tree(PISTON_TREE, _piston_registry(False))
    base = tree.node("Insert/MotionCtrl").effective_params().get("base") or {}
    report = check_tree(tree)
    for key, value in base.items():
        if key == "v_max":
            assert report.base.v_max == value
        elif key.startswith("k_"):
            assert report.base.k[int(key[2]) - 1] == value
