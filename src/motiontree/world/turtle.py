"""Turtle (RDF) files for ontologies and scenes, following SkiROS2's conventions.

One namespace, ``mt:`` = :data:`MT`, holds classes, individuals and predicates, as
``skiros:`` does in SkiROS2. Classes are ``owl:Class`` with ``rdfs:subClassOf`` (``Thing``
is ``owl:Thing``). A scene object is an individual named ``mt:<Type>-<id>``
(SkiROS2 writes ``skiros:Piston-3``) with::

    mt:Piston-3 a owl:NamedIndividual, mt:Piston ;
        rdfs:label "piston" ;
        mt:objectId 3 ;
        mt:PositionX 0.0 ; mt:PositionY 0.0 ; mt:PositionZ -0.08 ;
        mt:OrientationW 1.0 ; mt:OrientationX 0.0 ; mt:OrientationY 0.0 ; mt:OrientationZ 0.0 ;
        mt:SizeX 0.074 ; mt:SizeY 0.074 ; mt:SizeZ 0.06 ;
        mt:WrenchNorm 0.0 .
    mt:Gripper-2 mt:contain mt:Piston-3 .

Scalar properties are typed literals; lists and mappings are JSON strings typed
``mt:json`` (JSON, never ``eval``). rdflib is used only here, at load/save time.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable
from decimal import Decimal
from pathlib import Path
from typing import Any

import numpy as np
from rdflib import OWL, RDF, RDFS, XSD, Graph, Literal, Namespace, URIRef

from motiontree.world.errors import OntologyError, TurtleFormatError, WorldModelError
from motiontree.world.model import (
    ORIENTATION,
    POSITION,
    SIZE,
    TREE_RELATIONS,
    WorldModel,
    WorldObject,
)
from motiontree.world.ontology import ROOT_CLASS, Ontology, ontology_from_edges
from motiontree.world.turtle_scan import (
    MT_JSON,
    RDF_TYPE,
    Blank,
    Lit,
    Subject,
    Term,
    Triples,
    subject_key,
)
from motiontree.world.turtle_text import locate, read_triples, show, triples_from_graph

MT = Namespace("https://motiontree.dev/ns#")
JSON_DATATYPE = MT["json"]
_GEOMETRY: dict[str, tuple[str, ...]] = {
    POSITION: ("PositionX", "PositionY", "PositionZ"),
    ORIENTATION: ("OrientationW", "OrientationX", "OrientationY", "OrientationZ"),
    SIZE: ("SizeX", "SizeY", "SizeZ"),
}
_GEOMETRY_BY_LOCAL = {n: (k, i) for k, names in _GEOMETRY.items() for i, n in enumerate(names)}
MAX_TURTLE_FILE_BYTES = 16 * 1024 * 1024
"""Scene and ontology files above this size are refused before reading."""
RESERVED_NAMES = frozenset({"objectId", "json", *TREE_RELATIONS, *_GEOMETRY_BY_LOCAL})
_LOCAL = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def local_name(node: str) -> str:
    """The part of a URI after ``#`` or the last ``/`` (``owl:Thing`` -> ``Thing``)."""
    text = str(node)
    return text[max(text.rfind("#"), text.rfind("/")) + 1 :]


def _class_uri(name: str) -> URIRef:
    return OWL.Thing if name == ROOT_CLASS else MT[name]


# -- ontology ---------------------------------------------------------------------------
def ontology_to_graph(onto: Ontology, g: Graph | None = None) -> Graph:
    """Add the classes and ``rdfs:subClassOf`` edges of ``onto`` to ``g`` (a new graph)."""
    g = Graph() if g is None else g
    g.bind("mt", MT)
    g.bind("owl", OWL)
    for name in onto.classes():
        if name != ROOT_CLASS:
            g.add((_class_uri(name), RDF.type, OWL.Class))
    for child, parent in onto.edges():
        g.add((_class_uri(child), RDFS.subClassOf, _class_uri(parent)))
    return g


def ontology_to_turtle(onto: Ontology) -> str:
    """Serialise ``onto`` to Turtle text."""
    return ontology_to_graph(onto).serialize(format="turtle")


def ontology_from_graph(g: Graph, file: str = "<string>") -> Ontology | None:
    """The ontology declared in the rdflib graph ``g`` (``None`` if it declares no class)."""
    return ontology_from_triples(triples_from_graph(g), file)


def ontology_from_triples(t: Triples, file: str = "<string>", text: str = "") -> Ontology | None:
    """The ontology declared in ``t`` (``None`` if it declares no class); ``text`` is the
    Turtle it was read from, for the line numbers of errors."""

    def fail(reason: str, node: str, field: str | None = str(RDFS.subClassOf)) -> Exception:
        line = locate(text, node, field) if text else 0
        return TurtleFormatError(
            reason, file=file, node=show(node, t.prefixes), line=line, field=_short(field, t)
        )

    names: dict[str, str] = {}

    def name_of(node: str) -> str:
        n = local_name(node)
        first = names.setdefault(n, node)
        if first != node:
            raise fail(
                f"two classes share the local name {n!r}: {show(first, t.prefixes)} and "
                f"{show(node, t.prefixes)}",
                node,
                None,
            )
        return n

    edges: list[tuple[str, str | None]] = []
    with_parent: set[str] = set()
    for child in t.subjects_with(str(RDFS.subClassOf)):
        if isinstance(child, Blank):
            continue  # OWL restrictions: not part of the type hierarchy we reason over
        for parent in _ordered(t.objects(child, str(RDFS.subClassOf))):
            if isinstance(parent, Blank):
                continue
            if isinstance(parent, Lit):
                raise fail(f"rdfs:subClassOf needs a class, got the literal {show(parent)}", child)
            if name_of(child) == ROOT_CLASS:
                raise fail(
                    f"the root class cannot be a subclass of {show(parent, t.prefixes)}: every "
                    "class is under it",
                    child,
                )
            edges.append((name_of(child), name_of(parent)))
            with_parent.add(child)
    declared = t.subjects_with(RDF_TYPE, str(OWL.Class)) + t.subjects_with(
        RDF_TYPE, str(RDFS.Class)
    )
    for node in declared:
        if isinstance(node, str) and node not in with_parent:
            edges.append((name_of(node), None))
    if not edges:
        return None
    # Parents that are never declared themselves hang under Thing.
    known = {c for c, _ in edges} | {ROOT_CLASS}
    edges += [(p, None) for _, p in edges if p is not None and p not in known]
    try:
        return ontology_from_edges(edges)
    except OntologyError as exc:
        node = names.get(exc.class_name or "", exc.class_name or "")
        raise fail(exc.reason, node) from None


def _ordered(terms: Iterable[Term]) -> list[Term]:
    """``terms`` in one order whichever parser read them (errors name the same one)."""
    terms = list(terms)
    if len(terms) < 2:
        return terms
    return sorted(
        terms,
        key=lambda o: (
            (2, o.lexical)
            if isinstance(o, Lit)
            else ((1, o.id) if isinstance(o, Blank) else (0, o))
        ),
    )


def _short(predicate: str | None, t: Triples) -> str | None:
    return None if predicate is None else show(predicate, t.prefixes)


def ontology_from_turtle(text: str, *, file: str = "<string>") -> Ontology:
    """Parse an ontology from Turtle text."""
    onto = ontology_from_triples(read_triples(text, file), file, text)
    if onto is None:
        raise TurtleFormatError("declares no class", file=file)
    return onto


def save_ontology(onto: Ontology, path: str | Path) -> None:
    """Write ``onto`` as a Turtle file."""
    Path(path).write_text(ontology_to_turtle(onto), encoding="utf-8")


def load_ontology(path: str | Path) -> Ontology:
    """Read an ontology from a Turtle file."""
    return ontology_from_turtle(_read(path), file=str(path))


# -- scenes -----------------------------------------------------------------------------
def _float_literal(v: float) -> Literal:
    # rdflib's Turtle writer prints xsd:double with 7 significant digits, which would
    # move objects by up to ~0.1 mm per save; xsd:decimal keeps repr()'s exact digits.
    return Literal(Decimal(repr(v))) if math.isfinite(v) else Literal(v)


def _literal(key: str, value: Any, node: str) -> Literal:
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        if not math.isfinite(value):
            # the reader refuses non-finite numbers: never write a file it cannot read back
            raise TurtleFormatError(
                f"property {key!r} is {value!r}; scene files hold finite numbers only", node=node
            )
        return _float_literal(value)
    if isinstance(value, bool | int | str):
        return Literal(value)
    try:
        text = json.dumps(
            value,
            allow_nan=False,  # NaN / Infinity are not JSON, and the reader refuses them
            default=lambda v: v.tolist() if isinstance(v, np.ndarray) else str(v),
        )
    except (TypeError, ValueError) as exc:
        raise TurtleFormatError(f"property value {value!r} is not JSON: {exc}", node=node) from None
    return Literal(text, datatype=JSON_DATATYPE)


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not allowed (numbers in scene files must be finite)")


def _python(lit: Lit) -> Any:
    """The Python value of a property literal; ValueError for an ill-typed literal, bad
    JSON or a non-finite number (a NaN property makes every comparison false and silently
    disables a guard)."""
    if lit.ill_typed:
        raise ValueError(f"not a valid {show(lit.datatype)}")
    if lit.datatype == MT_JSON:
        try:
            return json.loads(lit.lexical, parse_constant=_no_constant)
        except RecursionError:
            raise ValueError("nested too deeply") from None
        except json.JSONDecodeError as exc:
            raise ValueError(f"not JSON: {exc.msg} at character {exc.pos}") from None
    value = lit.value
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError("numbers in scene files must be finite")
    return value


def scene_to_graph(world: WorldModel, *, include_ontology: bool = True) -> Graph:
    """The scene (and, by default, its ontology) as an RDF graph."""
    g = Graph()
    g.bind("mt", MT)
    if include_ontology and world.ontology is not None:
        ontology_to_graph(world.ontology, g)
    uri = {obj.id: MT[f"{obj.type}-{obj.id}"] for obj in world}
    for obj in world:
        s = uri[obj.id]
        if not _LOCAL.match(obj.type):
            raise TurtleFormatError(f"type {obj.type!r} is not a valid local name", node=str(s))
        g.add((s, RDF.type, OWL.NamedIndividual))
        g.add((s, RDF.type, _class_uri(obj.type)))
        g.add((s, RDFS.label, Literal(obj.label)))
        g.add((s, MT.objectId, Literal(obj.id, datatype=XSD.integer)))
        for key, value in obj.properties.items():
            if key in _GEOMETRY:
                for name, v in zip(_GEOMETRY[key], value, strict=True):
                    g.add((s, MT[name], _float_literal(float(v))))
            elif not _LOCAL.match(key) or key in RESERVED_NAMES:
                raise TurtleFormatError(
                    f"property key {key!r} cannot be a Turtle name", node=str(s)
                )
            else:
                g.add((s, MT[key], _literal(key, value, str(s))))
    for subj, pred, obj_id in world.relations():
        if not _LOCAL.match(pred):
            raise TurtleFormatError(
                f"predicate {pred!r} is not a valid local name", node=str(uri[subj])
            )
        g.add((uri[subj], MT[pred], uri[obj_id]))
    return g


def scene_to_turtle(world: WorldModel, *, include_ontology: bool = True) -> str:
    """Serialise the scene (and by default its ontology) to Turtle text."""
    return scene_to_graph(world, include_ontology=include_ontology).serialize(format="turtle")


def save_scene(world: WorldModel, path: str | Path, *, include_ontology: bool = True) -> None:
    """Write the scene as a Turtle file."""
    Path(path).write_text(
        scene_to_turtle(world, include_ontology=include_ontology), encoding="utf-8"
    )


def scene_from_turtle(
    text: str, ontology: Ontology | None = None, *, file: str = "<string>"
) -> WorldModel:
    """Build a world model from Turtle text.

    The ontology is ``ontology`` if given, else the classes declared in the same text,
    else none (types are then free strings).
    """
    t = read_triples(text, file)
    onto = ontology if ontology is not None else ontology_from_triples(t, file, text)
    return _SceneReader(t, file, text).build(WorldModel(onto))


def load_scene(path: str | Path, ontology: Ontology | None = None) -> WorldModel:
    """Read a world model from a Turtle file (see :func:`scene_from_turtle`)."""
    return scene_from_turtle(_read(path), ontology, file=str(path))


def _read(path: str | Path) -> str:
    try:
        size = Path(path).stat().st_size
        if size > MAX_TURTLE_FILE_BYTES:  # bounded memory: a graph of the whole file is held
            raise TurtleFormatError(
                f"file is {size} bytes, more than {MAX_TURTLE_FILE_BYTES}", file=str(path)
            )
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise TurtleFormatError(f"cannot read: {exc.strerror}", file=str(path)) from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        hint = " (it looks like UTF-16: save it as UTF-8)" if raw[:2] in _UTF16_BOMS else ""
        raise TurtleFormatError(
            f"not UTF-8 text: {exc.reason} 0x{raw[exc.start]:02x} at byte offset {exc.start}{hint}",
            file=str(path),
            line=raw.count(b"\n", 0, exc.start) + 1,
        ) from None


_UTF16_BOMS = (b"\xff\xfe", b"\xfe\xff")
_OBJECT_ID = str(MT.objectId)
_NAMED_INDIVIDUAL = str(OWL.NamedIndividual)
_LABEL = str(RDFS.label)
_MT = str(MT)
# the Turtle predicate a WorldModelError's field was read from
_FIELD_PREDICATE = {
    "id": str(MT.objectId),
    "label": str(RDFS.label),
    "type": RDF_TYPE,
    **{key: str(MT[names[0]]) for key, names in _GEOMETRY.items()},
}


class _SceneReader:
    """Turns the individuals of a graph into objects, then wires the tree parents-first."""

    def __init__(self, t: Triples, file: str, text: str = "") -> None:
        self.t = t
        self.file = file
        self.text = text
        self.objects: dict[Subject, WorldObject] = {}
        self.edges: list[tuple[Subject, str, Subject]] = []
        self.links: list[tuple[Subject, str, Term]] = []
        self.names: dict[str, str | None] = {}

    def fail(
        self, reason: str, node: Subject | None = None, field: str | None = None
    ) -> TurtleFormatError:
        """The error about ``node`` (and its predicate ``field``), with its line."""
        line = locate(self.text, node, field) if self.text else 0
        return TurtleFormatError(
            reason,
            file=self.file,
            node=None if node is None else show(node, self.t.prefixes),
            line=line,
            field=_short(field, self.t),
        )

    def build(self, world: WorldModel) -> WorldModel:
        individuals = set(self.t.subjects_with(_OBJECT_ID))
        individuals |= set(self.t.subjects_with(RDF_TYPE, _NAMED_INDIVIDUAL))
        for s in sorted(individuals, key=subject_key):
            self.objects[s] = self.read_object(s)
        self.check_links()
        parent: dict[Subject, tuple[Subject, str]] = {}
        children: dict[Subject, list[Subject]] = {}
        for s, p, o in self.edges:
            if p in TREE_RELATIONS:
                if o in parent:
                    raise self.fail("has two parents in the scene graph", o)
                parent[o] = (s, p)
                children.setdefault(s, []).append(o)
        # parents first, level by level, by id within a level: one pass, linear in the
        # objects (a chain of 50,000 contain edges is as cheap as a flat scene)
        by_id = lambda n: self.objects[n].id  # noqa: E731
        level = sorted((n for n in self.objects if n not in parent), key=by_id)
        done: set[Subject] = set()
        while level:
            for n in level:
                edge = parent.get(n)
                try:
                    if edge is None:
                        world.add(self.objects[n])
                    else:
                        world.add(self.objects[n], self.objects[edge[0]].id, edge[1])
                except WorldModelError as exc:
                    raise self.fail(exc.reason, n, _FIELD_PREDICATE.get(exc.field or "")) from None
                done.add(n)
            level = sorted((c for n in level for c in children.get(n, ())), key=by_id)
        if len(done) < len(self.objects):
            # never reached from a root: on a cycle, or below one
            stuck = min((n for n in self.objects if n not in done), key=by_id)
            raise self.fail("contain/hasA edges form a cycle", stuck)
        for s, p, o in self.edges:
            if p not in TREE_RELATIONS:
                world.add_relation(self.objects[s].id, p, self.objects[o].id)
        return world

    def read_object(self, s: Subject) -> WorldObject:
        """The object of individual ``s``; its links to other individuals are kept in
        ``self.links`` until every object is known. Runs once per object: measured by
        ``benchmarks/loaders.py``, kept as one pass over the subject's predicates."""
        po = self.t.by_subject.get(s, {})
        ids = _ordered(po.get(_OBJECT_ID, ()))
        oid = ids[0] if len(ids) == 1 else None
        if (
            not isinstance(oid, Lit)
            or oid.ill_typed
            or not isinstance(oid.value, int)
            or isinstance(oid.value, bool)  # `mt:objectId true` is not object 1
        ):
            got = ", ".join(show(i, self.t.prefixes) for i in ids) or "none"
            raise self.fail(f"needs exactly one integer mt:objectId, got {got}", s, _OBJECT_ID)
        labels = _ordered(po.get(_LABEL, ()))
        if len(labels) != 1:
            raise self.fail(f"needs exactly one rdfs:label, got {len(labels)}", s, _LABEL)
        label = labels[0]
        if not isinstance(label, Lit):
            got = show(label, self.t.prefixes)
            raise self.fail(f"rdfs:label must be a string, got {got}", s, _LABEL)
        types = [c for c in _ordered(po.get(RDF_TYPE, ())) if c != _NAMED_INDIVIDUAL]
        if len(types) != 1 or not isinstance(types[0], str):
            raise self.fail(
                f"needs exactly one class besides owl:NamedIndividual, got {len(types)}",
                s,
                RDF_TYPE,
            )
        props: dict[str, Any] = {}
        geometry: dict[str, list[float | None]] = {}
        for p in sorted(po):
            name = self.mt_name(p)
            if name is None or p == _OBJECT_ID:
                continue
            objs = _ordered(po[p])
            if name in _GEOMETRY_BY_LOCAL:
                key, i = _GEOMETRY_BY_LOCAL[name]
                slot = geometry.setdefault(key, [None] * len(_GEOMETRY[key]))
                slot[i] = self.number(s, p, objs)
                continue
            lits = [o for o in objs if isinstance(o, Lit)]
            if len(lits) > 1:  # rdflib's triple order would pick one at random
                raise self.fail(f"{name} is given more than once", s, p)
            if lits:
                try:
                    props[name] = _python(lits[0])
                except ValueError as exc:
                    got = show(lits[0], self.t.prefixes)
                    raise self.fail(f"invalid value {got}: {exc}", s, p) from None
            if len(lits) < len(objs):
                self.links += [(s, p, o) for o in objs if not isinstance(o, Lit)]
        for key, slot in geometry.items():
            missing = [n for n, v in zip(_GEOMETRY[key], slot, strict=True) if v is None]
            if missing:
                raise self.fail(
                    f"{key} is incomplete: missing {', '.join(missing)}", s, _MT + _GEOMETRY[key][0]
                )
            props[key] = tuple(slot)
        return WorldObject(oid.value, local_name(types[0]), label.lexical, props)

    def number(self, s: Subject, p: str, objs: list[Term]) -> float:
        """The one finite number ``s`` has for the geometry predicate ``p``."""
        if len(objs) > 1:  # rdflib's triple order would pick one at random
            raise self.fail(f"{local_name(p)} is given more than once", s, p)
        o = objs[0]
        value = o.value if isinstance(o, Lit) and not o.ill_typed else None
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(f"must be a number, got {show(o, self.t.prefixes)}", s, p)
        if not math.isfinite(value):  # 1e999, "NaN"^^xsd:double
            raise self.fail(f"must be a finite number, got {show(o, self.t.prefixes)}", s, p)
        return float(value)

    def mt_name(self, p: str) -> str | None:
        """The local name of an ``mt:`` predicate (``None`` for any other), cached: a
        file has a handful of predicates and many subjects."""
        try:
            return self.names[p]
        except KeyError:
            name = self.names[p] = local_name(p) if p.startswith(_MT) else None
            return name

    def check_links(self) -> None:
        for s, p, o in self.links:
            if o not in self.objects:
                raise self.fail(
                    f"points to {show(o, self.t.prefixes)}, which is not a scene object", s, p
                )
            self.edges.append((s, local_name(p), o))
