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
import logging
import math
import re
from decimal import Decimal
from pathlib import Path
from typing import Any

import numpy as np
from rdflib import OWL, RDF, RDFS, XSD, BNode, Graph, Literal, Namespace, URIRef
from rdflib.term import Node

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


def local_name(node: Node) -> str:
    """The part of a URI after ``#`` or the last ``/`` (``owl:Thing`` -> ``Thing``)."""
    text = str(node)
    return re.split(r"[#/]", text)[-1]


def _class_uri(name: str) -> URIRef:
    return OWL.Thing if name == ROOT_CLASS else MT[name]


def _parse(text: str, file: str) -> Graph:
    g = Graph()
    # rdflib logs a full traceback for every ill-typed literal ("abc"^^xsd:integer); we
    # report those ourselves as TurtleFormatError, so keep the user's terminal clean
    term_log = logging.getLogger("rdflib.term")
    level = term_log.level
    term_log.setLevel(logging.CRITICAL)
    try:
        g.parse(data=text, format="turtle")
    except Exception as exc:  # rdflib raises many unrelated types for syntax errors
        raise TurtleFormatError(f"not valid Turtle: {exc}", file=file) from None
    finally:
        term_log.setLevel(level)
    return g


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
    """The ontology declared in ``g`` (``None`` if it declares no class)."""
    names: dict[str, Node] = {}

    def name_of(node: Node) -> str:
        n = local_name(node)
        if names.setdefault(n, node) != node:
            raise TurtleFormatError(
                f"two classes share the local name {n!r}", file=file, node=str(node)
            )
        return n

    edges: list[tuple[str, str | None]] = []
    declared = set(g.subjects(RDF.type, OWL.Class)) | set(g.subjects(RDF.type, RDFS.Class))
    for child, parent in g.subject_objects(RDFS.subClassOf):
        if isinstance(child, BNode) or isinstance(parent, BNode):
            continue  # OWL restrictions: not part of the type hierarchy we reason over
        if isinstance(child, Literal) or isinstance(parent, Literal):
            bad = child if isinstance(child, Literal) else parent
            raise TurtleFormatError(
                f"rdfs:subClassOf needs classes, got the literal {str(bad)!r}",
                file=file,
                node=str(child),
            )
        edges.append((name_of(child), name_of(parent)))
    with_parent = {c for c, _ in edges}
    for node in declared:
        if not isinstance(node, BNode) and name_of(node) not in with_parent:
            edges.append((name_of(node), None))
    if not edges:
        return None
    # Parents that are never declared themselves hang under Thing.
    known = {c for c, _ in edges} | {ROOT_CLASS}
    edges += [(p, None) for _, p in edges if p is not None and p not in known]
    try:
        return ontology_from_edges(edges)
    except OntologyError as exc:
        raise TurtleFormatError(str(exc), file=file, node=exc.class_name) from None


def ontology_from_turtle(text: str, *, file: str = "<string>") -> Ontology:
    """Parse an ontology from Turtle text."""
    onto = ontology_from_graph(_parse(text, file), file)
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


def _python(lit: Literal) -> Any:
    """The Python value of a property literal; ValueError for bad JSON or a non-finite
    number (a NaN property makes every comparison false and silently disables a guard)."""
    if lit.datatype == JSON_DATATYPE:
        try:
            return json.loads(str(lit), parse_constant=_no_constant)
        except RecursionError:
            raise ValueError("nested too deeply") from None
    value = lit.toPython()
    if isinstance(value, Decimal):
        value = float(value)
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"non-finite number {lit!s}")
    return str(value) if isinstance(value, Literal) else value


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
    g = _parse(text, file)
    onto = ontology if ontology is not None else ontology_from_graph(g, file)
    return _SceneReader(g, file).build(WorldModel(onto))


def load_scene(path: str | Path, ontology: Ontology | None = None) -> WorldModel:
    """Read a world model from a Turtle file (see :func:`scene_from_turtle`)."""
    return scene_from_turtle(_read(path), ontology, file=str(path))


def _read(path: str | Path) -> str:
    try:
        size = Path(path).stat().st_size
        if size > MAX_TURTLE_FILE_BYTES:  # bounded memory: rdflib holds the whole graph
            raise TurtleFormatError(
                f"file is {size} bytes, more than {MAX_TURTLE_FILE_BYTES}", file=str(path)
            )
        return Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise TurtleFormatError(f"cannot read: {exc.strerror}", file=str(path)) from None
    except UnicodeDecodeError as exc:
        raise TurtleFormatError(
            f"not UTF-8 text: {exc.reason} at byte {exc.start}", file=str(path)
        ) from None


class _SceneReader:
    """Turns the individuals of a graph into objects, then wires the tree parents-first."""

    def __init__(self, g: Graph, file: str) -> None:
        self.g = g
        self.file = file
        self.objects: dict[Node, WorldObject] = {}
        self.edges: list[tuple[Node, str, Node]] = []

    def fail(self, reason: str, node: Node | None = None) -> TurtleFormatError:
        return TurtleFormatError(reason, file=self.file, node=None if node is None else str(node))

    def build(self, world: WorldModel) -> WorldModel:
        individuals = set(self.g.subjects(MT.objectId, None))
        individuals |= set(self.g.subjects(RDF.type, OWL.NamedIndividual))
        for s in sorted(individuals, key=str):
            self.objects[s] = self.read_object(s)
        for s, obj in self.objects.items():
            self.read_links(s, obj)
        parent: dict[Node, tuple[Node, str]] = {}
        for s, p, o in self.edges:
            if p in TREE_RELATIONS:
                if o in parent:
                    raise self.fail("has two parents in the scene graph", o)
                parent[o] = (s, p)
        added: set[Node] = set()
        pending = sorted(self.objects, key=lambda n: self.objects[n].id)
        while pending:
            ready = [n for n in pending if n not in parent or parent[n][0] in added]
            if not ready:
                raise self.fail("contain/hasA edges form a cycle", pending[0])
            for n in ready:
                edge = parent.get(n)
                try:
                    if edge is None:
                        world.add(self.objects[n])
                    else:
                        world.add(self.objects[n], self.objects[edge[0]].id, edge[1])
                except WorldModelError as exc:
                    raise self.fail(str(exc), n) from None
                added.add(n)
            pending = [n for n in pending if n not in added]
        for s, p, o in self.edges:
            if p not in TREE_RELATIONS:
                world.add_relation(self.objects[s].id, p, self.objects[o].id)
        return world

    def read_object(self, s: Node) -> WorldObject:
        ids = list(self.g.objects(s, MT.objectId))
        labels = list(self.g.objects(s, RDFS.label))
        types = [t for t in self.g.objects(s, RDF.type) if t != OWL.NamedIndividual]
        if (
            len(ids) != 1
            or not isinstance(ids[0], Literal)
            or not isinstance(ids[0].toPython(), int)
            or isinstance(ids[0].toPython(), bool)  # `mt:objectId true` is not object 1
        ):
            raise self.fail(f"needs exactly one integer mt:objectId, got {ids}", s)
        if len(labels) != 1:
            raise self.fail(f"needs exactly one rdfs:label, got {len(labels)}", s)
        if len(types) != 1:
            raise self.fail(
                f"needs exactly one class besides owl:NamedIndividual, got {len(types)}", s
            )
        props: dict[str, Any] = {}
        geometry: dict[str, list[float | None]] = {}
        for p, o in self.g.predicate_objects(s):
            if not str(p).startswith(str(MT)) or not isinstance(o, Literal) or p == MT.objectId:
                continue
            name = local_name(p)
            if name in _GEOMETRY_BY_LOCAL:
                key, i = _GEOMETRY_BY_LOCAL[name]
                slot = geometry.setdefault(key, [None] * len(_GEOMETRY[key]))
                if slot[i] is not None:  # rdflib's triple order would pick one at random
                    raise self.fail(f"{name} is given more than once", s)
                value = o.toPython()
                if isinstance(value, bool) or not isinstance(value, int | float | Decimal):
                    raise self.fail(f"{name} must be a number, got {o!r}", s)
                slot[i] = float(value)
            else:
                try:
                    props[name] = _python(o)
                except ValueError as exc:
                    raise self.fail(f"property {name!r} has an invalid value: {exc}", s) from None
        for key, slot in geometry.items():
            missing = [n for n, v in zip(_GEOMETRY[key], slot, strict=True) if v is None]
            if missing:
                raise self.fail(f"{key} is incomplete: missing {', '.join(missing)}", s)
            props[key] = tuple(slot)
        return WorldObject(int(ids[0].toPython()), local_name(types[0]), str(labels[0]), props)

    def read_links(self, s: Node, obj: WorldObject) -> None:
        for p, o in self.g.predicate_objects(s):
            if isinstance(o, Literal) or not str(p).startswith(str(MT)):
                continue
            if o not in self.objects:
                raise self.fail(f"{local_name(p)} points to {o}, which is not a scene object", s)
            self.edges.append((s, local_name(p), o))
