"""Enumeration semantics per processor, pruning, and soundness against real ticking."""

from __future__ import annotations

import itertools
from typing import Any

from hypothesis import HealthCheck, given, reject, settings
from hypothesis import strategies as st

from motiontree.analysis.enumerate import Enumerator
from motiontree.analysis.errors import AnalysisError
from motiontree.tree import (
    ForceSuccess,
    Inverter,
    Node,
    ParallelFf,
    ParallelFfStar,
    ParallelFs,
    ParamSpec,
    Procedure,
    Repeat,
    Retry,
    Selector,
    SelectorStar,
    Sequence,
    SerialStar,
    Skill,
    Timeout,
    Tree,
    load_tree_text,
)
from motiontree.world.allen import AllenRelation
from motiontree.world.conditions import (
    All,
    AllenCondition,
    AnyOf,
    DistanceCompare,
    Not,
    ParamRef,
    PropertyCompare,
)
from motiontree.world.model import WorldModel, WorldObject

from .prims import FLAGS, INSERT_YAML, RAN, SCRIPT, F, FlagCond, Motion, R, S, Scripted, registry

K0 = {"fields": {"k_1": 100.0}}


def m(name: str, **kw: Any) -> Motion:
    return Motion(name, params=K0, **kw)


def names(sets: Any) -> set[frozenset[str]]:
    return {frozenset(p.rsplit("/", 1)[-1] for p in s) for s in sets}


def sets_of(root: Node, **kw: Any) -> set[frozenset[str]]:
    return names(Enumerator(Tree(root, **kw)).active_sets())


def test_selector_activates_one_child_at_a_time() -> None:
    root = Skill(
        "Sel",
        Selector(),
        children=[m("A", pre=[FlagCond("a")]), m("B", pre=[FlagCond("b")]), m("C")],
    )
    assert sets_of(root) == {frozenset({"A"}), frozenset({"B"}), frozenset({"C"})}


def test_sequence_of_running_children_activates_only_the_first() -> None:
    # Motion answers RUNNING, so a Sequence never gets past its first child
    root = Skill("Seq", Sequence(), children=[m("A"), m("B")])
    assert sets_of(root) == {frozenset({"A"})}
    root = Skill("Seq", SerialStar(), children=[m("A"), m("B")])
    assert sets_of(root) == {frozenset({"A"})}


def test_serial_star_resumes_at_the_running_child_without_earlier_ones() -> None:
    SCRIPT.clear()
    root = Skill("Ser", SerialStar(), children=[Scripted("A", params=K0), Scripted("B", params=K0)])
    got = sets_of(root)
    # B alone needs A's success in an earlier tick (memory); A+B in one tick is possible too
    assert {frozenset({"B"}), frozenset({"A", "B"}), frozenset({"A"})} <= got
    plain = sets_of(
        Skill("Seq", Sequence(), children=[Scripted("A", params=K0), Scripted("B", params=K0)])
    )
    assert frozenset({"B"}) not in plain  # no memory: A is re-ticked (and must succeed) first


def test_parallel_prunes_contradicting_pre_conditions() -> None:
    lo = PropertyCompare("src", "force", "<", 4.0)
    hi = PropertyCompare("src", "force", ">", 8.0)
    root = Skill(
        "Par",
        ParallelFf(),
        children=[
            Skill("B2", ForceSuccess(), children=[m("Shake", pre=[lo])]),
            Skill("B3", ForceSuccess(), children=[m("Lift", pre=[hi])]),
        ],
    )
    # both run forever, so one may keep running after the other's pre-condition held
    e = Enumerator(Tree(root, params={"src": ParamSpec("src", "object", default="src")}))
    sets = e.active_sets()
    both = next(k for k in sets if len(k) == 2)
    assert sets[both][0] is False  # never with both pre-conditions holding together


def test_pruning_is_exact_when_pre_conditions_are_rechecked_every_tick() -> None:
    lo = PropertyCompare("src", "force", "<", 4.0)
    hi = PropertyCompare("src", "force", ">", 8.0)

    def branch(name: str, cond: Any) -> Node:
        prim = Scripted(name, params=K0, pre=[cond])
        return Skill(f"B{name}", ForceSuccess(), children=[prim])

    Scripted.tick_statuses = frozenset({S})  # type: ignore[assignment]
    try:
        root = Skill("Par", ParallelFf(), children=[branch("Shake", lo), branch("Lift", hi)])
        got = sets_of(root, params={"src": ParamSpec("src", "object", default="src")})
    finally:
        Scripted.tick_statuses = None
    assert got == {frozenset(), frozenset({"Shake"}), frozenset({"Lift"})}


def test_parallel_fs_continuing_children_all_continue() -> None:
    root = Skill(
        "Fs", ParallelFs(), pre=[FlagCond("go")], children=[m("Retreat"), Scripted("W", params=K0)]
    )
    e = Enumerator(Tree(root))
    assert frozenset({"Fs/Retreat", "Fs/W"}) in e.active_sets()


def test_decorators_inverter_retry_repeat_timeout() -> None:
    for deco in (Inverter(), Retry(2), Repeat(2), Timeout(1.0), ForceSuccess()):
        root = Skill("D", deco, children=[m("A", pre=[FlagCond("a")])])
        assert sets_of(root) == {frozenset(), frozenset({"A"})}, deco


def test_procedure_chooses_the_first_implementation_whose_pre_holds() -> None:
    a = m("A", pre=[FlagCond("a")])
    b = m("B", pre=[Not(FlagCond("a"))])
    c = m("C")
    root = Procedure("P", [a, b, c])
    # C is never chosen: A's and B's pre-conditions are complementary
    assert sets_of(root) == {frozenset({"A"}), frozenset({"B"})}


def test_memory_processors_selector_star_and_parallel_ff_star() -> None:
    SCRIPT.clear()
    root = Skill("Sel", SelectorStar(), children=[Scripted("A", params=K0), m("B")])
    assert sets_of(root) == {frozenset({"A"}), frozenset({"B"})}  # B runs when A fails
    root = Skill("P", ParallelFfStar(), children=[Scripted("A", params=K0), m("B")])
    got = sets_of(root)
    assert frozenset({"B"}) in got and frozenset({"A", "B"}) in got


def test_twenty_exclusive_branches_enumerate_without_two_to_the_n() -> None:
    branches = []
    for i in range(20):
        band = All(
            (
                PropertyCompare("src", "force", ">=", 10.0 * i),
                PropertyCompare("src", "force", "<", 10.0 * i + 15.0),
            )
        )
        prim = Scripted(f"M{i}", params=K0, pre=[band])
        branches.append(Skill(f"B{i}", ForceSuccess(), children=[prim]))
    Scripted.tick_statuses = frozenset({S})  # type: ignore[assignment]
    try:
        tree = Tree(
            Skill("Par", ParallelFf(), children=branches),
            params={"src": ParamSpec("src", "object", default="src")},
        )
        got = Enumerator(tree).active_sets()
    finally:
        Scripted.tick_statuses = None
    # bands overlap only with their neighbour: none, one, or two adjacent branches
    assert len(got) == 1 + 20 + 19
    assert frozenset({"Par/B3/M3", "Par/B4/M4"}) in got
    assert frozenset({"Par/B3/M3", "Par/B5/M5"}) not in got


def test_outcome_bound_gives_a_typed_error() -> None:
    kids = [
        Skill(f"B{i}", ForceSuccess(), children=[m(f"M{i}", pre=[FlagCond(f"f{i}")])])
        for i in range(12)
    ]
    tree = Tree(Skill("Par", ParallelFf(), children=kids))
    try:
        Enumerator(tree, max_outcomes=100).active_sets()
    except AnalysisError as e:
        assert "do not prune" in e.reason
    else:
        raise AssertionError("expected AnalysisError")


def test_insert_shaped_tree_has_the_paper_combinations() -> None:
    tree = load_tree_text(INSERT_YAML, registry())
    sets = Enumerator(tree).active_sets()
    got = {frozenset(p.rsplit("/", 1)[-1] for p in k): v[0] for k, v in sets.items()}
    for combo in ({"Push"}, {"Push", "Shake"}, {"Align", "Retreat"}, {"Align"}, {"Done"}):
        assert got[frozenset(combo)] is True, combo
    # Shake needs |dz| < 4 cm, CheckCollision |dz| > 8 cm: together only while
    # CheckCollision keeps running from an earlier tick
    assert got[frozenset({"Push", "Shake", "Retreat"})] is False
    # Branch 1's Selector never makes two of Done/Push/Align active together
    assert not any(len(k & {"Done", "Push", "Align"}) > 1 for k in got)


# ----------------------------------------------------------------------- soundness
WORLD_OBJECTS = ("src", "a", "b")


def _world() -> WorldModel:
    w = WorldModel()
    w.add(WorldObject(w.next_id(), "Sensor", "src", {"force": 0.0}))
    for label in ("a", "b"):
        w.add(
            WorldObject(
                w.next_id(), "Thing", label, {"position": (0.0, 0.0, 0.0), "size": (0.1, 0.1, 0.1)}
            )
        )
    return w


atoms = st.one_of(
    st.sampled_from([FlagCond("p"), FlagCond("q")]),
    st.builds(
        PropertyCompare,
        st.just("src"),
        st.just("force"),
        st.sampled_from(["<", ">", "<=", ">=", "==", "!="]),
        st.sampled_from([0.0, 5.0, 10.0, ParamRef("thr")]),
    ),
    st.builds(
        DistanceCompare,
        st.just("a"),
        st.just("b"),
        st.just("z"),
        st.sampled_from(["<", ">", "<=", ">="]),
        st.sampled_from([-0.05, 0.0, 0.05]),
        absolute=st.booleans(),
    ),
    st.builds(
        AllenCondition,
        st.just("a"),
        st.sampled_from(
            [
                AllenRelation.DURING,
                AllenRelation.BEFORE,
                AllenRelation.OVERLAPS,
                AllenRelation.AFTER,
            ]
        ),
        st.just("x"),
        st.just("b"),
    ),
)
conditions = st.recursive(
    atoms,
    lambda inner: st.one_of(
        st.builds(Not, inner),
        st.builds(lambda a, b: All((a, b)), inner, inner),
        st.builds(lambda a, b: AnyOf((a, b)), inner, inner),
    ),
    max_leaves=4,
)
maybe_conds = st.lists(conditions, max_size=1)


@st.composite
def trees(draw: Any, depth: int = 0) -> Node:
    counter = draw(st.shared(st.builds(itertools.count), key="names"))
    name = f"n{next(counter)}"
    if depth >= 3 or draw(st.integers(0, 3)) == 0:
        return Scripted(name, params=K0, pre=draw(maybe_conds), hold=draw(maybe_conds))
    kind = draw(st.sampled_from(["proc", "proc", "deco", "procedure"]))
    if kind == "deco":
        deco = draw(
            st.sampled_from(
                [Inverter, ForceSuccess, lambda: Retry(2), lambda: Repeat(2), lambda: Timeout(0.15)]
            )
        )()
        return Skill(name, deco, children=[draw(trees(depth + 1))], pre=draw(maybe_conds))
    if kind == "procedure":
        impls = [draw(trees(3)) for _ in range(draw(st.integers(1, 3)))]
        return Procedure(name, impls)
    proc = draw(
        st.sampled_from(
            [Sequence, SerialStar, Selector, SelectorStar, ParallelFf, ParallelFs, ParallelFfStar]
        )
    )()
    kids = [draw(trees(depth + 1)) for _ in range(draw(st.integers(1, 3)))]
    return Skill(
        name,
        proc,
        children=kids,
        pre=draw(maybe_conds),
        hold=draw(maybe_conds),
        post=draw(maybe_conds),
    )


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(root=trees(), data=st.data())
def test_every_active_set_seen_while_ticking_is_enumerated(root: Node, data: Any) -> None:
    """Soundness: tick random trees under random worlds and statuses; every set of motion
    primitives that ran and answered RUNNING/SUCCESS in one tick was enumerated."""
    world = _world()
    tree = Tree(
        root,
        world=world,
        params={
            "src": ParamSpec("src", "object", default="src"),
            "a": ParamSpec("a", "object", default="a"),
            "b": ParamSpec("b", "object", default="b"),
            "thr": ParamSpec("thr", "float", default=5.0),
        },
    )
    try:
        enumerated = Enumerator(tree).active_sets()
    except AnalysisError:
        reject()  # a random tree beyond the outcome bound: nothing to compare
    scripted = [n.path for n in tree.nodes() if isinstance(n, Scripted)]
    src, a = world.by_label("src"), world.by_label("a")
    for tick in range(8):
        FLAGS.update(p=data.draw(st.booleans()), q=data.draw(st.booleans()))
        world.set_property(src.id, "force", data.draw(st.sampled_from([0.0, 5.0, 7.5, 10.0])))
        world.set_property(
            a.id,
            "position",
            (
                data.draw(st.sampled_from([-0.2, 0.0, 0.02])),
                0.0,
                data.draw(st.sampled_from([-0.05, 0.0, 0.1])),
            ),
        )
        for path in scripted:
            SCRIPT[path] = data.draw(st.sampled_from([S, F, R]))
        RAN.clear()
        tree.tick(0.1 * tick)
        active = frozenset(p for p, s in RAN if s is not F)
        assert active in enumerated, (active, sorted(map(sorted, enumerated)))


def test_hold_conditions_keep_running_branches_exclusive() -> None:
    lo = PropertyCompare("src", "force", "<", 4.0)
    hi = PropertyCompare("src", "force", ">", 8.0)
    root = Skill(
        "Par",
        ParallelFf(),
        children=[
            Skill("B2", ForceSuccess(), children=[m("Shake", pre=[lo], hold=[lo])]),
            Skill("B3", ForceSuccess(), children=[m("Lift", pre=[hi], hold=[hi])]),
        ],
    )
    sets = Enumerator(Tree(root, params={"src": ParamSpec("src", "object", default="src")}))
    got = sets.active_sets()
    # the hold condition is re-checked every tick: never both, and nothing is stale
    assert not any(len(k) == 2 for k in got)
    assert all(simultaneous for simultaneous, _ in got.values())
