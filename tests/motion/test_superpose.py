"""The superposition rules: merge, summed excitation terms, rightmost wins with a conflict."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from motiontree.motion import MotionConfig, MotionContribution, superpose

BASE = MotionConfig(x_g=(0.5, 0.0, 0.3))
ALIGN = MotionContribution("Align", {"k_3": 0.0})
PUSH = MotionContribution("Push", {"c_F3": -80.0})
SHAKE = MotionContribution(
    "Shake", {"A_F1": 10.0, "f_F1": 2.0, "A_F2": 10.0, "f_F2": 2.0, "phi_F2_deg": 90.0}
)
CHECK = MotionContribution("CheckCollision", {"x_off": (0.0, 0.0, 0.2)})


def test_non_overlapping_contributions_merge_into_their_union() -> None:
    s = superpose([ALIGN, PUSH, SHAKE, CHECK], BASE)
    cfg = s.config
    assert cfg.k == (2000.0, 2000.0, 0.0)
    assert cfg.c_F == (0.0, 0.0, -80.0)
    assert cfg.x_off == (0.0, 0.0, 0.2)
    assert [t.axis for t in cfg.force_excitation] == [1, 2]
    assert cfg.x_g == BASE.x_g and cfg.v_max == BASE.v_max
    assert s.conflicts == ()
    assert s.sources == ("Align", "Push", "Shake", "CheckCollision")


def test_two_sinusoids_on_one_axis_stay_two_terms_with_their_own_frequencies() -> None:
    slow = MotionContribution("Slow", {"A_F1": 5.0, "f_F1": 1.0})
    fast = MotionContribution("Fast", {"A_F1": 3.0, "f_F1": 7.0})
    cfg = superpose([slow, fast], BASE).config
    assert [(t.axis, t.amplitude, t.frequency_hz, t.source) for t in cfg.force_excitation] == [
        (1, 5.0, 1.0, "Slow"),
        (1, 3.0, 7.0, "Fast"),
    ]
    assert superpose([slow, fast], BASE).conflicts == ()


def test_constant_excitations_sum_per_axis() -> None:
    extra = MotionContribution("Extra", {"c_F3": -5.0, "c_T3": 0.5})
    cfg = superpose([PUSH, extra], BASE).config
    assert cfg.c_F == (0.0, 0.0, -85.0)
    assert cfg.c_T == (0.0, 0.0, 0.5)


def test_overlapping_stiffness_rightmost_wins_and_is_reported_as_conflict() -> None:
    soft = MotionContribution("Soft", {"k_3": 100.0})
    s = superpose([ALIGN, PUSH, soft], BASE)
    assert s.config.k[2] == 100.0
    (conflict,) = s.conflicts
    assert conflict.field == "k_3"
    assert conflict.sources == ("Align", "Soft")
    assert conflict.values == (0.0, 100.0)
    assert conflict.winner == "Soft" and not conflict.agrees


def test_two_goals_conflict_and_the_rightmost_goal_wins() -> None:
    a = MotionContribution("A", {"x_g": (1.0, 0.0, 0.0)})
    b = MotionContribution("B", {"x_g": (0.0, 1.0, 0.0)})
    c = MotionContribution("C", {"x_g": (0.0, 0.0, 1.0)})
    s = superpose([a, b, c], BASE)
    assert s.config.x_g == (0.0, 0.0, 1.0)
    assert s.conflicts[0].sources == ("A", "B", "C") and s.conflicts[0].winner == "C"


def test_equal_overlapping_values_are_a_conflict_that_agrees() -> None:
    s = superpose([ALIGN, MotionContribution("Align2", {"k_3": 0.0})], BASE)
    assert s.conflicts[0].agrees


def test_base_values_are_not_conflicts_and_base_is_unchanged() -> None:
    s = superpose([MotionContribution("Goal", {"x_g": (0.1, 0.1, 0.1)})], BASE)
    assert s.conflicts == ()
    assert BASE.x_g == (0.5, 0.0, 0.3)


def test_base_excitation_is_kept_and_contributions_add_to_it() -> None:
    base = superpose([SHAKE, PUSH], BASE).config
    cfg = superpose([PUSH], base).config
    assert len(cfg.force_excitation) == 2 and cfg.c_F[2] == -160.0


def test_no_contributions_give_the_base_values() -> None:
    cfg = superpose([], BASE).config
    assert cfg == BASE


def test_same_objects_give_the_same_superposition_object() -> None:
    assert superpose([ALIGN, PUSH], BASE) is superpose([ALIGN, PUSH], BASE)
    assert superpose([PUSH, ALIGN], BASE) is not superpose([ALIGN, PUSH], BASE)


def test_superposed_config_equals_a_directly_built_config() -> None:
    cfg = superpose([ALIGN, PUSH, CHECK], BASE).config
    direct = MotionConfig(
        x_g=(0.5, 0.0, 0.3), k=(2000.0, 2000.0, 0.0), c_F=(0, 0, -80), x_off=(0, 0, 0.2)
    )
    assert cfg == direct


POOL = [
    ALIGN,
    PUSH,
    SHAKE,
    CHECK,
    MotionContribution("Soft", {"k_3": 100.0, "k_1": 50.0}),
    MotionContribution("Goal", {"x_g": (0.0, 0.0, 0.0)}),
    MotionContribution("Slow", {"A_F1": 5.0, "f_F1": 1.0, "c_F1": 1.0}),
]


@given(st.lists(st.sampled_from(POOL), max_size=6))
def test_merge_is_the_left_to_right_fold_of_the_rules(chosen: list[MotionContribution]) -> None:
    s = superpose(chosen, BASE)
    expected_k = list(BASE.k)
    c_f3 = 0.0
    n_terms = 0
    setters: dict[str, list[str]] = {}
    for c in chosen:
        for i in range(3):
            expected_k[i] = c.fields.get(f"k_{i + 1}", expected_k[i])
        c_f3 += c.fields.get("c_F3", 0.0)
        n_terms += len(c.force_terms)
        for key in c.assignments:
            setters.setdefault(key[0], []).append(c.source)
    assert list(s.config.k) == expected_k
    assert s.config.c_F[2] == c_f3
    assert len(s.config.force_excitation) == n_terms
    assert {c.field: list(c.sources) for c in s.conflicts} == {
        k: v for k, v in setters.items() if len(v) > 1
    }
