"""Reading a BT.CPP element's attributes: json values, param declarations, conditions."""

from __future__ import annotations

import pytest

from motiontree.interop import InteropError
from motiontree.interop.btcpp_ports import PortReader
from motiontree.interop.xml import Elem
from motiontree.tree import Registry
from motiontree.world.conditions import IsGrounded, PropertyCompare


def _reader() -> PortReader:
    return PortReader("t.xml", Registry())


def _raises(fn: object, *args: object) -> InteropError:
    with pytest.raises(InteropError) as e:
        fn(*args)  # type: ignore[operator]
    return e.value


def test_err_names_file_line_element_path_and_field() -> None:
    e = _reader().err(Elem("Wait", {}, 7), "bad", "a/b", "x")
    assert (e.reason, e.file, e.line, e.element, e.node_path, e.field) == (
        "<Wait> bad",
        "t.xml",
        7,
        "Wait",
        "a/b",
        "x",
    )


def test_json_attr() -> None:
    r = _reader()
    assert r.json_attr(Elem("W", {"v": 'json:{"a": [1]}'}, 1), "v", "p") == {"a": [1]}
    e = _raises(r.json_attr, Elem("W", {"v": "1"}, 2), "v", "p")
    assert e.reason == "<W> expected a 'json:' value" and e.field == "v"
    e = _raises(r.json_attr, Elem("W", {"v": "json:{"}, 3), "v", "p")
    assert e.reason.startswith("<W> bad json:") and e.line == 3


def test_param_declarations() -> None:
    r = _reader()
    assert r.specs(Elem("W", {}, 1), "p") == []
    el = Elem("W", {"_mt_params": 'json:{"n": {"type": "int", "default": 2}}'}, 1)
    [s] = r.specs(el, "p")
    assert (s.name, s.type, s.default) == ("n", "int", 2)
    e = _raises(r.specs, Elem("W", {"_mt_params": 'json:{"n": "int"}'}, 1), "p")
    assert e.field == "_mt_params.n" and e.reason == "<W> a declaration is a mapping"
    e = _raises(r.specs, Elem("W", {"_mt_params": "json:[1]"}, 1), "p")
    assert e.field == "_mt_params"


def test_conditions_and_their_params() -> None:
    r = _reader()
    el = Elem(
        "W",
        {
            "_mt_pre": 'json:{"is_grounded": "x"}',
            "_mt_hold": 'json:[{"property": ["x", "F", ">", 1]}]',
        },
        1,
    )
    out = r.conditions(el, "p", {"x"})
    assert out == {
        "pre": [IsGrounded("x")],
        "post": [],
        "hold": [PropertyCompare("x", "F", ">", 1)],
    }
    e = _raises(r.conditions, el, "p", set())
    assert e.field == "_mt_pre" and "unknown param(s) ['x']" in e.reason


def test_check_attrs() -> None:
    r = _reader()
    r.check_attrs(Elem("W", {"name": "a", "ID": "W", "_mt_type": "T", "d": "1"}, 1), "p", {"d"})
    # BT.CPP's pre/post scripts are no ports: btcpp_hooks reads them
    r.check_attrs(Elem("W", {"_while": "x", "_onSuccess": "y := 1"}, 1), "p", set())
    e = _raises(r.check_attrs, Elem("W", {"speed": "3"}, 1), "p", {"d"})
    assert e.reason == "<W> unknown port 'speed'; expected one of ['d']"
