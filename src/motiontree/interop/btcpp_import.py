"""Import BehaviorTree.CPP v4 XML onto motiontree nodes (parsed with defusedxml).

Control nodes and decorators are mapped onto ours (``docs/interop.md``), leaves onto the
registered primitive of the same ID, ``{key}`` ports onto blackboard remaps, literal ports
onto param values (typed by the primitive's ParamSpec). Every problem — unknown ID, unknown
port, a value that does not fit, an unsupported construct (scripts, SubTree ports) — is an
:class:`InteropError` naming the file, line, element and attribute.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from motiontree.interop.errors import InteropError
from motiontree.interop.values import decode, is_remap
from motiontree.interop.xml import Elem, parse_xml
from motiontree.tree import (
    ForceSuccess,
    Inverter,
    Node,
    ParallelFf,
    ParallelFfStar,
    ParallelFs,
    ParamSpec,
    Procedure,
    Registry,
    Repeat,
    Retry,
    Selector,
    SelectorStar,
    Sequence,
    SerialStar,
    Skill,
    Timeout,
    Tree,
    TreeDefinitionError,
)
from motiontree.tree.processors import Processor

SEQUENTIAL: dict[str, type[Processor]] = {
    "Sequence": SerialStar,  # BT.CPP Sequence resumes at the running child: our SerialStar
    "SequenceWithMemory": SerialStar,  # also keeps its index after a failure (docs)
    "ReactiveSequence": Sequence,
    "Fallback": SelectorStar,
    "ReactiveFallback": Selector,
    "ParallelFf": ParallelFf,
}
DECORATOR_IDS = ("Inverter", "ForceSuccess", "RetryUntilSuccessful", "Repeat", "Timeout")
EXPLICIT = ("Action", "Condition", "Control", "Decorator")
#: BT.CPP v4 built-ins we do not map (a clear error instead of "unknown ID")
UNSUPPORTED_BUILTINS = frozenset(
    {
        "ForceFailure",
        "KeepRunningUntilFailure",
        "Delay",
        "RunOnce",
        "Precondition",
        "Script",
        "ScriptCondition",
        "SetBlackboard",
        "UnsetBlackboard",
        "AlwaysSuccess",
        "AlwaysFailure",
        "Sleep",
        "ParallelAll",
        "IfThenElse",
        "WhileDoElse",
        "Switch2",
        "Switch3",
        "Switch4",
        "Switch5",
        "Switch6",
        "ManualSelector",
        "LoopInt",
        "LoopDouble",
        "LoopString",
        "LoopBool",
        "WasEntryUpdated",
        "SkipUnlessUpdated",
        "WaitValueUpdate",
        "EntryUpdated",
        "ReactiveSequenceWithMemory",
        "SubTreePlus",
    }
)
SUPPORTED = (
    "Sequence",
    "SequenceWithMemory",
    "ReactiveSequence",
    "Fallback",
    "ReactiveFallback",
    "Parallel",
    "Inverter",
    "ForceSuccess",
    "RetryUntilSuccessful",
    "Repeat",
    "Timeout",
    "SubTree",
)
#: BT.CPP scripted pre/post conditions: we cannot evaluate BT.CPP scripts
SCRIPT_ATTRS = (
    "_skipIf",
    "_failureIf",
    "_successIf",
    "_while",
    "_onSuccess",
    "_onFailure",
    "_onHalted",
    "_post",
)
MT_ATTRS = ("_mt_pre", "_mt_post", "_mt_hold", "_mt_params", "_mt_values", "_mt_remap", "_mt_type")
IGNORED = ("name", "ID", "_description", "_uid", "_fullpath")


def load_btcpp(path: str | Path, registry: Registry, *, world: Any = None) -> Tree:
    """Load a BT.CPP v4 XML file; see :func:`load_btcpp_text`."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise InteropError(f"cannot read XML file: {e.strerror}", file=str(p)) from None
    except UnicodeDecodeError as e:
        raise InteropError(
            f"not UTF-8 text (byte {e.start}): BT.CPP XML files must be UTF-8", file=str(p)
        ) from None
    return load_btcpp_text(text, registry, file=str(p), world=world)


def load_btcpp_text(
    text: str, registry: Registry, *, file: str = "<string>", world: Any = None
) -> Tree:
    """Build a :class:`~motiontree.tree.Tree` from BT.CPP v4 XML text."""
    return _Importer(file, registry).run(parse_xml(text, file), world)


class _Importer:
    def __init__(self, file: str, registry: Registry) -> None:
        self.file = file
        self.registry = registry
        self.trees: dict[str, Elem] = {}

    def err(self, el: Elem, reason: str, path: str = "", field: str = "") -> InteropError:
        return InteropError(
            reason, file=self.file, line=el.line, element=el.tag, node_path=path, field=field
        )

    # ------------------------------------------------------------------ document
    def run(self, root: Elem, world: Any) -> Tree:
        if root.tag != "root":
            raise self.err(root, "the document element must be <root>")
        fmt = root.attrs.get("BTCPP_format")
        if fmt != "4":
            raise self.err(
                root, f'only BTCPP_format="4" is supported, got {fmt!r}', field="BTCPP_format"
            )
        for el in root.children:
            if el.tag == "BehaviorTree":
                tid = el.attrs.get("ID")
                if not tid:
                    raise self.err(el, "a BehaviorTree needs an ID", field="ID")
                if tid in self.trees:
                    raise self.err(el, f"duplicate BehaviorTree ID {tid!r}", field="ID")
                self.trees[tid] = el
            elif el.tag not in ("TreeNodesModel", "include"):
                raise self.err(el, "unexpected element under <root>")
            elif el.tag == "include":
                raise self.err(el, "<include> is not supported: merge the files first")
        if not self.trees:
            raise self.err(root, "no <BehaviorTree> in the document")
        main = root.attrs.get("main_tree_to_execute") or next(iter(self.trees))
        if main not in self.trees:
            raise self.err(
                root,
                f"main_tree_to_execute {main!r} is not a BehaviorTree ID",
                field="main_tree_to_execute",
            )
        bt = self.trees[main]
        if len(bt.children) != 1:
            raise self.err(bt, f"a BehaviorTree has exactly one root node, got {len(bt.children)}")
        tree_params = self.specs(bt, "")
        keys = {s.name for s in tree_params}
        root_node = self.node(bt.children[0], "", keys, (main,))
        try:
            return Tree(
                root_node, world=world, params={s.name: s for s in tree_params}, file=self.file
            )
        except TreeDefinitionError as e:
            raise InteropError(
                e.reason,
                file=self.file,
                line=bt.children[0].line,
                node_path=e.node_path,
                field=e.field,
            ) from None

    # ------------------------------------------------------------------ helpers
    def json_attr(self, el: Elem, name: str, path: str) -> Any:
        text = el.attrs[name]
        if not text.startswith("json:"):
            raise self.err(el, "expected a 'json:' value", path, name)
        try:
            return json.loads(text[5:])
        except json.JSONDecodeError as e:
            raise self.err(el, f"bad json: {e.msg}", path, name) from None

    def specs(self, el: Elem, path: str) -> list[ParamSpec]:
        if "_mt_params" not in el.attrs:
            return []
        decls = self.json_attr(el, "_mt_params", path)
        if not isinstance(decls, dict):
            raise self.err(el, "expected a mapping name -> declaration", path, "_mt_params")
        out = []
        for name, decl in decls.items():
            try:
                if not isinstance(decl, dict):
                    raise ValueError("a declaration is a mapping")
                out.append(
                    ParamSpec(
                        str(name),
                        str(decl.get("type", "any")),
                        default=decl.get("default"),
                        required=bool(decl.get("required", False)),
                        description=str(decl.get("description", "")),
                        object_class=decl.get("class"),
                    )
                )
            except ValueError as e:
                raise self.err(el, str(e), path, f"_mt_params.{name}") from None
        return out

    def conditions(self, el: Elem, path: str, visible: set[str]) -> dict[str, list[Any]]:
        from motiontree.world.conditions import condition_from_spec

        out: dict[str, list[Any]] = {"pre": [], "post": [], "hold": []}
        for f in out:
            attr = f"_mt_{f}"
            if attr not in el.attrs:
                continue
            specs = self.json_attr(el, attr, path)
            if not isinstance(specs, list):
                specs = [specs]
            for spec in specs:
                try:
                    cond = condition_from_spec(spec)
                except Exception as e:
                    raise self.err(el, str(getattr(e, "reason", e)), path, attr) from None
                unknown = sorted(cond.param_names() - visible)
                if unknown:
                    raise self.err(el, f"condition names unknown param(s) {unknown}", path, attr)
                out[f].append(cond)
        return out

    def check_attrs(self, el: Elem, path: str, allowed: set[str]) -> None:
        for a in el.attrs:
            if a in SCRIPT_ATTRS:
                raise self.err(
                    el,
                    f"BT.CPP script attribute {a} is not supported (motiontree "
                    "conditions are world conditions, see docs/interop.md)",
                    path,
                    a,
                )
            if a not in allowed and a not in IGNORED and a not in MT_ATTRS:
                raise self.err(
                    el, f"unknown port {a!r}; expected one of {sorted(allowed)}", path, a
                )

    # ------------------------------------------------------------------ nodes
    def node(self, el: Elem, prefix: str, keys: set[str], stack: tuple[str, ...]) -> Node:
        tag = el.tag
        if tag in EXPLICIT:
            tag = el.attrs.get("ID", "")
            if not tag:
                raise self.err(el, f"<{el.tag}> needs an ID", prefix, "ID")
        name = el.attrs.get("name") or tag
        path = f"{prefix}/{name}" if prefix else name
        if tag == "SubTree":
            return self.subtree(el, prefix, keys, stack)
        if tag in DECORATOR_IDS:
            return self.decorator(el, tag, name, path, keys, stack)
        if tag in SEQUENTIAL or tag in ("Parallel", "Procedure"):
            return self.compound(el, tag, name, path, keys, stack)
        if tag in self.registry:
            return self.leaf(el, tag, name, path, keys)
        if tag in UNSUPPORTED_BUILTINS:
            raise self.err(
                el,
                f"BT.CPP node {tag!r} has no motiontree equivalent (supported: "
                f"{', '.join(SUPPORTED)})",
                path,
                "ID",
            )
        raise self.err(
            el,
            f"unknown node ID {tag!r}; registered primitives: {self.registry.names()}",
            path,
            "ID",
        )

    def children(
        self, el: Elem, path: str, keys: set[str], stack: tuple[str, ...], exactly_one: bool = False
    ) -> list[Node]:
        if not el.children:
            raise self.err(el, "needs at least one child", path)
        if exactly_one and len(el.children) != 1:
            raise self.err(el, f"a decorator needs exactly one child, got {len(el.children)}", path)
        return [self.node(c, path, keys, stack) for c in el.children]

    def compound_parts(self, el: Elem, path: str, keys: set[str]) -> dict[str, Any]:
        specs = self.specs(el, path)
        spec_map = {s.name: s for s in specs}
        values = self.json_attr(el, "_mt_values", path) if "_mt_values" in el.attrs else {}
        remap = self.json_attr(el, "_mt_remap", path) if "_mt_remap" in el.attrs else {}
        for field, got in (("_mt_values", values), ("_mt_remap", remap)):
            if not isinstance(got, dict) or set(got) - set(spec_map):
                raise self.err(el, f"must map declared params {sorted(spec_map)}", path, field)
        for k, v in values.items():
            if not spec_map[k].check(v):
                raise self.err(
                    el, f"expected {spec_map[k].type}, got {v!r}", path, f"_mt_values.{k}"
                )
        visible = keys | set(spec_map)
        conds = self.conditions(el, path, visible)
        return {
            "specs": specs,
            "params": values,
            "remap": remap,
            **conds,
            "skill_type": el.attrs.get("_mt_type"),
            "keys": keys | {remap.get(n, n) for n in spec_map},
        }

    def compound(
        self, el: Elem, tag: str, name: str, path: str, keys: set[str], stack: tuple[str, ...]
    ) -> Node:
        allowed = {"success_count", "failure_count"} if tag == "Parallel" else set()
        self.check_attrs(el, path, allowed)
        parts = self.compound_parts(el, path, keys)
        kids = self.children(el, path, parts.pop("keys"), stack)
        if tag == "Procedure":
            return Procedure(name, kids, skill_type=parts["skill_type"] or name)
        proc = self.parallel(el, path, len(kids)) if tag == "Parallel" else SEQUENTIAL[tag]()
        return Skill(name, proc, children=kids, **parts)

    def parallel(self, el: Elem, path: str, n: int) -> Processor:
        def count(attr: str, default: int) -> int:
            text = el.attrs.get(attr, str(default))
            try:
                v = int(text)
            except ValueError:
                raise self.err(el, f"{attr} must be an integer, got {text!r}", path, attr) from None
            return n if v < 0 else v

        s, f = count("success_count", -1), count("failure_count", 1)
        every = el.attrs.get("success_count", "-1").strip() == "-1"
        if f == 1 and (every or (s == n and s != 1)):
            return ParallelFfStar()  # BT.CPP does not re-tick children that finished
        if f == 1 and s == 1:
            return ParallelFs()  # with one child both mean the same; keep what was written
        raise self.err(
            el,
            f"Parallel with success_count={s}, failure_count={f} (of {n} "
            "children) has no motiontree processor; supported: all/1 and 1/1",
            path,
            "success_count",
        )

    def decorator(
        self, el: Elem, tag: str, name: str, path: str, keys: set[str], stack: tuple[str, ...]
    ) -> Node:
        arg = {
            "RetryUntilSuccessful": "num_attempts",
            "Repeat": "num_cycles",
            "Timeout": "msec",
        }.get(tag)
        self.check_attrs(el, path, {arg} if arg else set())
        proc: Processor
        if arg is None:
            proc = Inverter() if tag == "Inverter" else ForceSuccess()
        else:
            text = el.attrs.get(arg)
            if text is None:
                raise self.err(el, f"{tag} needs {arg}", path, arg)
            if is_remap(text):
                raise self.err(el, f"{arg} from the blackboard is not supported", path, arg)
            try:
                v = float(text) if tag == "Timeout" else int(text)
                proc = (
                    Timeout(v / 1000.0)
                    if tag == "Timeout"
                    else Retry(int(v))
                    if tag == "RetryUntilSuccessful"
                    else Repeat(int(v))
                )
            except ValueError as e:
                raise self.err(el, f"bad {arg} {text!r}: {e}", path, arg) from None
        parts = self.compound_parts(el, path, keys)
        kids = self.children(el, path, parts.pop("keys"), stack, exactly_one=True)
        return Skill(name, proc, children=kids, **parts)

    def leaf(self, el: Elem, tag: str, name: str, path: str, keys: set[str]) -> Node:
        cls = self.registry.get(tag)
        specs = {s.name: s for s in cls.params}
        self.check_attrs(el, path, set(specs))
        values: dict[str, Any] = {}
        remap: dict[str, str] = {}
        for port, text in el.attrs.items():
            if port not in specs:
                continue
            if text == "{=}":
                continue  # the entry of the port's own name: our default binding
            if is_remap(text):
                key = text[1:-1]
                if key != port:
                    remap[port] = key
                continue
            try:
                values[port] = decode(text, specs[port])
            except ValueError as e:
                raise self.err(el, str(e), path, port) from None
        for pname, spec in specs.items():
            if (
                spec.required
                and pname not in values
                and pname not in el.attrs
                and pname not in keys
            ):
                raise self.err(el, f"missing required port {pname!r} ({spec.type})", path, pname)
        conds = self.conditions(el, path, keys | set(specs))
        try:
            return cls(
                name, params=values, remap=remap, skill_type=el.attrs.get("_mt_type"), **conds
            )
        except Exception as e:
            raise self.err(el, f"{tag}: {e}", path) from None

    def subtree(self, el: Elem, prefix: str, keys: set[str], stack: tuple[str, ...]) -> Node:
        tid = el.attrs.get("ID", "")
        ports = [a for a in el.attrs if a not in ("ID", "name", "_autoremap")]
        if ports:
            raise self.err(
                el,
                f"SubTree port remapping is not supported (ports {ports}); "
                'use _autoremap="true" or inline the tree',
                prefix,
                ports[0],
            )
        if tid not in self.trees:
            raise self.err(el, f"unknown SubTree ID {tid!r}", prefix, "ID")
        if tid in stack:
            raise self.err(el, f"recursive SubTree {' -> '.join((*stack, tid))}", prefix, "ID")
        body = self.trees[tid]
        if len(body.children) != 1:
            raise self.err(body, "a BehaviorTree has exactly one root node", prefix)
        return self.node(body.children[0], prefix, keys, (*stack, tid))
