"""Mapping BT.CPP elements onto motiontree nodes, per kind: control nodes onto compound
skills (``Parallel`` by its counts), decorators onto decorator skills, leaves onto the
registered primitive of the same ID with ``{key}`` ports as remaps and literal ports as
typed param values."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

from motiontree.interop.btcpp_ids import SEQUENTIAL, TICKS_DIFFERENTLY
from motiontree.interop.btcpp_ports import PortReader
from motiontree.interop.values import decode, is_remap
from motiontree.interop.xml import Elem
from motiontree.tree import (
    ForceSuccess,
    Inverter,
    Node,
    ParallelFfStar,
    ParallelFs,
    Procedure,
    Repeat,
    Retry,
    Skill,
    Timeout,
)
from motiontree.tree.processors import Processor


class NodeMapper(PortReader, ABC):
    """The importer's part that builds compound, parallel, decorator and leaf nodes."""

    @abstractmethod
    def node(self, el: Elem, prefix: str, keys: set[str], stack: tuple[str, ...]) -> Node:
        """Map element ``el`` (any node kind) under path ``prefix``."""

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
        if tag in TICKS_DIFFERENTLY:
            self.warn(el, TICKS_DIFFERENTLY[tag], path)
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
            if tag == "Timeout" and not text.strip().isdigit():
                # BT.CPP parses msec as an unsigned int and stops at a '.': "1.5" runs as
                # 1 ms there (test_btcpp_runtime.py::test_btcpp_truncates_a_fractional_msec)
                raise self.err(
                    el,
                    f"bad msec {text!r}: BT.CPP reads a whole number of milliseconds",
                    path,
                    arg,
                )
            try:
                v = int(text)
                proc = (
                    Timeout(v / 1000.0)
                    if tag == "Timeout"
                    else Retry(int(v))
                    if tag == "RetryUntilSuccessful"
                    else Repeat(int(v))
                )
            except ValueError as e:
                raise self.err(el, f"bad {arg} {text!r}: {e}", path, arg) from None
            if tag in TICKS_DIFFERENTLY and v > 1:
                self.warn(el, TICKS_DIFFERENTLY[tag], path)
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
