"""Sweep specs: the shipped ones load, and every mistake names file, line and field."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from motiontree.sweep import SweepSpecError, load_sweep
from motiontree.sweep.loader import parse_sweep
from motiontree.tasks.piston.table2 import TABLE2_SPEC

TASKS = Path(__file__).resolve().parents[2] / "src" / "motiontree" / "tasks"


def _parse(text: str, tmp_path: Path) -> object:
    path = tmp_path / "bad.yaml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return load_sweep(path)


def test_the_shipped_specs_load_with_their_factors() -> None:
    t2 = load_sweep(TABLE2_SPEC)
    assert [f.name for f in t2.factors] == [
        "variant",
        "params.misalignment_mm",
        "params.direction_deg",
    ]
    assert t2.factor("params.misalignment_mm").levels() == ["0-1", "1-2", "2-5"]
    assert [f.name for f in t2.cell_factors()] == ["variant", "params.misalignment_mm"]
    regime = load_sweep(TASKS / "piston" / "regime.yaml")
    assert regime.factor("params.misalignment_mm").values[:3] == (0.0, 0.5, 1.0)
    assert len(regime.factor("params.direction_deg").values) == 8
    assert regime.report.map is not None and regime.report.map.polar


MM = "factors.params.misalignment_mm"
U = "{uniform: [0, 5]}"
GOOD = """\
sweep: s
task: piston
trials_per_cell: 2
run: {robot: gantry, time_limit_s: 1.0}
factors:
  variant: [A, C]
  params.misalignment_mm: {uniform: [0, 5]}
"""


@pytest.mark.parametrize(
    ("change", "line", "field", "needle"),
    [
        (("trials_per_cell: 2", "trials_per_cell: 0"), 3, "trials_per_cell", "integer >= 1"),
        (("robot: gantry", "robot: ur5"), 4, "run.robot", "runs on ['gantry', 'iiwa']"),
        (("[A, C]", "[A, D]"), 6, "factors.variant", "has the variants"),
        (("[A, C]", "[A, A]"), 6, "factors.variant", "repeated values ['A']"),
        (
            (U, "{uniform: [5, 0]}"),
            7,
            f"{MM}.uniform",
            "lo < hi",
        ),
        ((U, "{uniform: [0, 25]}"), 7, MM, "<= 20"),
        (
            (U, "{normal: [0, 5]}"),
            7,
            MM,
            "got ['normal']",
        ),
        (
            (U, "{uniform: [0, 5], n: 3}"),
            7,
            f"{MM}.n",
            "unknown key",
        ),
        (
            ("params.misalignment_mm", "params.bogus"),
            7,
            "factors.params.bogus",
            "unknown task param",
        ),
        (("params.misalignment_mm", "seed"), 7, "factors.seed", "a factor is one of"),
        (("time_limit_s: 1.0", "time_limit_s: -1.0"), 4, "run.time_limit_s", "finite number > 0"),
        (("sweep: s", "sweep: s\nbogus: 1"), 2, "bogus", "unknown key"),
        (("task: piston", "task: nowhere/task.yaml"), 2, "task", "no such task"),
    ],
)
def test_a_mistake_names_its_line_and_field(
    change: tuple[str, str], line: int, field: str, needle: str, tmp_path: Path
) -> None:
    with pytest.raises(SweepSpecError) as info:
        _parse(GOOD.replace(*change), tmp_path)
    err = info.value
    assert (err.file, err.line, err.field) == (str(tmp_path / "bad.yaml"), line, field), str(err)
    assert needle in err.reason
    assert str(err).startswith(f"{tmp_path / 'bad.yaml'}:{line}: field {field}: ")


def test_every_mistake_of_a_file_is_reported_at_once(tmp_path: Path) -> None:
    text = GOOD.replace("[A, C]", "[A, D]").replace("[0, 5]", "[0, 25]") + "outputs: [nope]\n"
    with pytest.raises(SweepSpecError) as info:
        _parse(text, tmp_path)
    got = {(e.line, e.field) for e in info.value.errors}
    assert got == {
        (6, "factors.variant"),
        (7, MM),
        (8, "outputs[0]"),
    }
    assert str(info.value).startswith("3 error(s):")


def test_a_field_is_fixed_or_a_factor_not_both(tmp_path: Path) -> None:
    text = GOOD.replace("robot: gantry", "robot: gantry, params: {misalignment_mm: 1.0}")
    with pytest.raises(SweepSpecError, match="either fixed or a factor") as info:
        _parse(text, tmp_path)
    assert (info.value.line, info.value.field) == (7, MM)


def test_design_rules(tmp_path: Path) -> None:
    with pytest.raises(SweepSpecError, match="power of 2 trials_per_cell, got 3; use 4") as info:
        _parse(GOOD.replace("trials_per_cell: 2", "trials_per_cell: 3\ndesign: sobol"), tmp_path)
    assert info.value.line == 3
    no_draws = GOOD.replace(U, "[1.0, 2.0]") + "design: halton\n"
    with pytest.raises(SweepSpecError, match="a halton design draws factors") as info:
        _parse(no_draws, tmp_path)
    assert info.value.field == "design"
    with pytest.raises(SweepSpecError, match="must be one of") as info:
        _parse(GOOD + "design: grid\n", tmp_path)
    assert (info.value.line, info.value.field) == (8, "design")


def test_the_report_names_factors_of_the_sweep(tmp_path: Path) -> None:
    text = GOOD + textwrap.dedent(
        """\
        report:
          table: {rows: variant, columns: params.misalignment_mm}
          map: {x: params.misalignment_mm, y: robot}
        """
    )
    with pytest.raises(SweepSpecError) as info:
        _parse(text, tmp_path)
    got = {(e.line, e.field, e.reason.split(";")[0]) for e in info.value.errors}
    assert got == {
        (
            9,
            "report.table.columns",
            "'params.misalignment_mm' is no cell factor (a grid or strata factor)",
        ),
        (10, "report.map.y", "'robot' is no factor"),
    }


def test_yaml_syntax_and_shape(tmp_path: Path) -> None:
    with pytest.raises(SweepSpecError, match="YAML syntax") as info:
        parse_sweep("sweep: s\nfactors: [\n", file=tmp_path / "x.yaml")
    assert info.value.line == 3
    with pytest.raises(SweepSpecError, match="duplicate key 'task'") as info:
        parse_sweep("sweep: s\ntask: piston\ntask: polish\n", file=tmp_path / "x.yaml")
    assert info.value.line == 3
    with pytest.raises(SweepSpecError, match="a sweep spec is a mapping"):
        parse_sweep("- 1\n", file=tmp_path / "x.yaml")
    with pytest.raises(SweepSpecError, match="missing") as info:
        parse_sweep("sweep: s\n", file=tmp_path / "x.yaml")
    assert info.value.field == "task"
