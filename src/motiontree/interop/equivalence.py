"""Structural equivalence of two trees (what a round trip through BT.CPP XML must keep)."""

from __future__ import annotations

from typing import Any

from motiontree.tree import Tree


def _plain(v: Any) -> Any:
    if isinstance(v, dict):
        return tuple(sorted((k, _plain(x)) for k, x in v.items()))
    if isinstance(v, list | tuple):
        return tuple(_plain(x) for x in v)
    if isinstance(v, int | float) and not isinstance(v, bool):
        return float(v)
    return v


def _conjuncts(conds: Any) -> list[Any]:
    """A node's conditions of one kind mean "all of": nested all() flattened."""
    out: list[Any] = []
    for c in conds:
        if type(c).__name__ == "All":
            out.extend(_conjuncts(c.children))
        else:
            out.append(c)
    return out


def signature(tree: Tree) -> list[tuple[Any, ...]]:
    """Per node, depth first: path, kind, implementation (primitive class / processor and
    its arguments), skill type, literal params, blackboard keys, declared param specs and
    the YAML form of its pre/post/hold conditions (each kind as its flattened
    conjuncts: a list of conditions means all of them). Two trees with equal signatures tick
    identically on the same world and primitives."""
    out = []
    for n in tree.nodes():
        proc = getattr(n, "processor", None)
        impl = (
            type(n).__name__
            if n.kind == "primitive"
            else (proc.name, _plain(proc.args()))
            if proc is not None
            else n.kind
        )
        out.append(
            (
                n.path,
                n.kind,
                impl,
                n.skill_type,
                _plain(n.consts),
                tuple(sorted((p, n.blackboard_key(p)) for p in n.specs if p not in n.consts)),
                tuple(
                    sorted(
                        (s.name, s.type, _plain(s.default), s.required, s.object_class)
                        for s in n.specs.values()
                    )
                ),
                tuple(
                    tuple(_plain(c.to_spec()) for c in _conjuncts(getattr(n, f)))
                    for f in ("pre", "post", "hold")
                ),
            )
        )
    return out


def tree_params_signature(tree: Tree) -> tuple[Any, ...]:
    return tuple(sorted((s.name, s.type, _plain(s.default)) for s in tree.params.values()))
