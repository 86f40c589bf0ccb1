"""Building a node's ``pre`` / ``post`` / ``hold`` conditions: each spec is parsed with the
conditions package, and the params it names are checked against what is in scope at the
node (its own params, the tree-level params and those of enclosing compound skills)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from motiontree.tree.build_state import COND_FIELDS, BuildState, Spec, key_line, plain
from motiontree.tree.params import ParamSpec


class ConditionBuilding(BuildState):
    """The builder's part that turns condition specs into checked condition objects."""

    def _conds(
        self,
        sources: list[Spec],
        specs: Mapping[str, ParamSpec],
        values: Mapping[str, Any],
        path: str,
        keys: frozenset[str],
    ) -> dict[str, list[Any]]:
        """Parse and validate conditions. They may read the node's params and, through the
        blackboard, tree-level params and params declared by enclosing compound skills."""
        out: dict[str, list[Any]] = {f: [] for f in COND_FIELDS}
        visible = {k: self.key_specs[k] for k in keys if k in self.key_specs}
        visible.update(specs)
        types = {n: (s.object_class or s.type) for n, s in visible.items()}
        defaults = {
            n: v
            for n, v in ((n, values.get(n, s.default)) for n, s in visible.items())
            if visible[n].type == "object" and isinstance(v, str)
        }
        for src in sources:
            for f in COND_FIELDS:
                if src.get(f) is None:
                    continue
                ln = key_line(src, f)
                try:
                    c = self.cond.condition_from_spec(plain(src[f]))
                    unknown = sorted(c.param_names() - set(types))
                    if unknown:
                        self.err(
                            f"condition names unknown param(s) {unknown}; declared: "
                            f"{sorted(types)}",
                            line=ln,
                            path=path,
                            field=f,
                        )
                        continue
                    self.cond.validate_condition(c, types, self.world, defaults=defaults)
                except Exception as e:  # ConditionSpecError of the world package
                    where = str(getattr(e, "path", "") or "")
                    sep = "" if not where or where.startswith("[") else "."
                    self.err(
                        getattr(e, "reason", str(e)), line=ln, path=path, field=f"{f}{sep}{where}"
                    )
                    continue
                out[f].append(c)
        return out
