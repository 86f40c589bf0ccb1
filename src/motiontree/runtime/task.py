"""Task files: what a closed-loop run needs besides the tree, as data (docs/tasks.md).

A task file (YAML) declares the scene (an environment, a tool, the robots it may run on),
the controller's world model (objects tracking the tool, sensors with their signals,
objects whose pose is *estimated*, with a placement error the controller does not know),
the tree file and its params, the start pose, the time limit and tick rate, the safety
limits, what happens when the tree finishes, and how the run is judged — from the
simulator's truth, never from what the controller saw. It is validated when loaded: every
problem is a :class:`TaskFileError` naming file, line and field, all of them at once.

``$name`` (or ``-$name``, its negative) in a numeric field refers to a task param
(``params:``, set per run), a scene param (``scene.params``) or a scene dimension
(``scene.dimensions``, computed from the scene params by the task's Python factory): it is
resolved when the run is built.

Example::

    task = load_task("src/motiontree/tasks/polish/task.yaml")
    task.robots, task.tree.file, task.params["press_n"].default
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from motiontree._errors import TransportableError
from motiontree.runtime.task_model import (
    EndDecl,
    HangingDecl,
    JudgeDecl,
    MetricDecl,
    Num,
    ObjectDecl,
    ParamDecl,
    PlacementDecl,
    RobotDecl,
    SafetyDecl,
    SignalDecl,
    Source,
    StartDecl,
    Task,
    ToolDecl,
    TreeDecl,
)
from motiontree.tree.yaml_marks import (
    DuplicateKeyError,
    LocDict,
    LocList,
    as_loc,
    bad_numbers,
    load_yaml,
    plain,
    read_text_file,
    yaml_error_line,
    yaml_error_reason,
)

MAX_TASK_FILE_BYTES = 1024 * 1024
REF = re.compile(r"^-?\$([A-Za-z_][A-Za-z0-9_]*)$")
"""``$name``, or ``-$name`` for its negative (a task's ``press_n: 15`` is the tree's
pressing force ``-$press_n`` in the task frame, z up)."""
FACTORY = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$")
PARAM_TYPES = ("float", "int", "bool", "str")
RELATIONS = ("contain", "hasA")
SIGNAL_FILTERS = ("tick_mean", "lowpass")
END_ACTIONS = ("hold", "config")
PLOTS = ("fig8", "press")


class TaskFileError(TransportableError, ValueError):
    """A task file is wrong: ``str()`` gives ``file:line: field: reason``, one per line when
    there are several (``errors``)."""

    def __init__(
        self, reason: str, *, file: str = "<task>", line: int = 0, field: str = ""
    ) -> None:
        self.reason = reason
        self.file = file
        self.line = line
        self.field = field
        self.others: list[TaskFileError] = []
        """The further errors of the same file (``errors`` lists them all)."""
        super().__init__(self.one_line())

    @property
    def errors(self) -> list[TaskFileError]:
        return [self, *self.others]

    def one_line(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file  # <command line>
        return f"{where}: field {self.field or '-'}: {self.reason}"

    @classmethod
    def many(cls, errors: Sequence[TaskFileError]) -> TaskFileError:
        first = errors[0]
        out = cls(first.reason, file=first.file, line=first.line, field=first.field)
        out.others = list(errors[1:])
        if len(errors) > 1:
            out.args = (f"{len(errors)} error(s):\n" + "\n".join(e.one_line() for e in errors),)
        return out


# ----------------------------------------------------------------------------- reading
def _line(m: Any, key: str | None = None) -> int:
    if key is not None and isinstance(m, LocDict):
        return m.line_of(key)
    return int(getattr(m, "line", 0) or 0)


class FieldReader:
    """Typed reads of a parsed YAML document (a task file, a sweep spec): every problem is
    collected as a :class:`TaskFileError` with its line and field, all reported at once."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.errors: list[TaskFileError] = []

    def err(self, reason: str, line: int, fld: str) -> None:
        self.errors.append(TaskFileError(reason, file=self.file, line=line, field=fld))

    def section(self, doc: Any, key: str, fld: str, *, required: bool = False) -> LocDict:
        v = doc.get(key) if isinstance(doc, dict) else None
        if v is None:
            if required:
                self.err("missing", _line(doc), fld)
            return as_loc({}, _line(doc, key))
        if not isinstance(v, dict):
            self.err(f"must be a mapping, got {type(v).__name__}", _line(doc, key), fld)
            return as_loc({}, _line(doc, key))
        return v  # type: ignore[return-value]

    def keys(self, m: Any, allowed: Sequence[str], fld: str) -> None:
        if not isinstance(m, dict):
            return
        for k in m:
            if k not in allowed:
                self.err(
                    f"unknown key; expected one of {sorted(allowed)}",
                    _line(m, str(k)),
                    _join(fld, str(k)),
                )

    def num(
        self,
        m: Any,
        key: str,
        fld: str,
        default: Any = None,
        *,
        refs: bool = True,
        positive: bool = False,
        minimum: float | None = None,
    ) -> Any:
        """A finite number (or ``$param`` when ``refs``); ``default`` when absent. Whole
        numbers stay ints where the default is an int (counts), else become floats."""
        v = m.get(key) if isinstance(m, dict) else None
        if v is None:
            return default
        ln = _line(m, key)
        f = _join(fld, key)
        if isinstance(v, str):
            if refs and REF.match(v):
                return v
            self.err(f"expected a number{' or $param' if refs else ''}, got {v!r}", ln, f)
            return default
        if isinstance(v, bool) or not isinstance(v, int | float):
            self.err(f"expected a number, got {type(v).__name__} {v!r}", ln, f)
            return default
        try:
            finite = math.isfinite(v)
        except OverflowError:
            finite = False
        if not finite:
            self.err(f"must be finite, got {v!r}", ln, f)
            return default
        if positive and not v > 0:
            self.err(f"must be > 0, got {v!r}", ln, f)
            return default
        if minimum is not None and v < minimum:
            self.err(f"must be >= {minimum:g}, got {v!r}", ln, f)
            return default
        keep_int = isinstance(default, int) and not isinstance(default, bool)
        return v if keep_int and isinstance(v, int) else float(v)

    def vec(self, m: Any, key: str, fld: str, n: int, default: Any = None) -> Any:
        v = m.get(key) if isinstance(m, dict) else None
        ln = _line(m, key)
        f = _join(fld, key)
        if v is None:
            return default
        if isinstance(v, str) and REF.match(v):
            return v  # a whole vector from a dimension
        if not isinstance(v, list) or len(v) != n:
            self.err(f"expected {n} numbers, got {v!r}", ln, f)
            return default
        out: list[Num] = []
        for i, x in enumerate(v):
            if isinstance(x, str) and REF.match(x):
                out.append(x)
            elif isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
                self.err(f"expected a finite number or $param, got {x!r}", ln, f"{f}[{i}]")
                return default
            else:
                out.append(float(x))
        return tuple(out)

    def text(
        self,
        m: Any,
        key: str,
        fld: str,
        default: str | None = None,
        *,
        choices: Sequence[str] | None = None,
    ) -> Any:
        v = m.get(key, default) if isinstance(m, dict) else default
        if v is None:
            return v
        if not isinstance(v, str) or not v:
            self.err(f"expected a non-empty string, got {v!r}", _line(m, key), _join(fld, key))
            return default
        if choices is not None and v not in choices:
            self.err(f"must be one of {list(choices)}, got {v!r}", _line(m, key), _join(fld, key))
            return default
        return v

    def names(self, m: Any, key: str, fld: str) -> tuple[str, ...]:
        v = m.get(key) if isinstance(m, dict) else None
        if v is None:
            return ()
        if isinstance(v, str):
            v = [v]
        if not isinstance(v, list) or not all(isinstance(x, str) and x for x in v):
            self.err(
                f"expected a name or a list of names, got {v!r}", _line(m, key), _join(fld, key)
            )
            return ()
        return tuple(v)

    def flag(self, m: Any, key: str, fld: str, default: bool) -> bool:
        v = m.get(key, default) if isinstance(m, dict) else default
        if not isinstance(v, bool):
            self.err(f"expected true or false, got {v!r}", _line(m, key), _join(fld, key))
            return default
        return v


def _join(a: str, b: str) -> str:
    return f"{a}.{b}" if a else b


TOP_KEYS = (
    "task", "description", "params", "tree", "scene", "robots", "world", "placement",
    "signals", "start", "limits", "safety", "platform", "end", "judge", "report",
)  # fmt: skip


def load_task(path: str | Path) -> Task:
    """Load and validate a task file (see the module docstring)."""
    p = Path(path)
    error = functools.partial(TaskFileError, file=str(p))
    return parse_task(read_text_file(p, MAX_TASK_FILE_BYTES, "task file", error), file=p)


def parse_task(text: str, *, file: Path) -> Task:
    """:func:`load_task` for text in memory (``file`` locates relative paths and errors)."""
    f = str(file)
    try:
        doc = load_yaml(text, bad_numbers="keep")
    except DuplicateKeyError as e:
        raise TaskFileError(str(e), file=f, line=e.line, field=e.key) from None
    except yaml.YAMLError as e:
        raise TaskFileError(
            f"YAML syntax: {yaml_error_reason(e)}", file=f, line=yaml_error_line(e, text)
        ) from None
    bad = [TaskFileError(b.message(), file=f, line=b.line, field=w) for w, b in bad_numbers(doc)]
    if bad:  # NaN / inf / overlong numbers, named by their place in the file
        raise bad[0] if len(bad) == 1 else TaskFileError.many(bad)
    if not isinstance(doc, dict):
        raise TaskFileError("a task file is a mapping (task:, tree:, scene:, ...)", file=f, line=1)
    r = FieldReader(f)
    r.keys(doc, TOP_KEYS, "")
    task = _build(doc, r, file)  # type: ignore[arg-type]  # a LocDict from load_yaml
    if r.errors:
        raise r.errors[0] if len(r.errors) == 1 else TaskFileError.many(r.errors)
    if task is None:  # no errors means a task was built
        raise TaskFileError("the task file gave no task", file=str(file))
    return task


def _build(doc: LocDict, r: FieldReader, file: Path) -> Task | None:
    name = r.text(doc, "task", "", None)
    if name is None:
        r.err("missing (the task's name)", _line(doc), "task")
    params = _params(doc, r)
    tree = _tree(doc, r, file)
    env, tool, scene_params, dims = _scene(doc, r, file)
    robots, default_robot = _robots(doc, r, file)
    ontology, objects = _world(doc, r)
    limits = r.section(doc, "limits", "limits")
    r.keys(limits, ("time_s", "tick_hz"), "limits")
    judge = _judge(doc, r)
    report = r.section(doc, "report", "report")
    r.keys(report, ("skills", "plot", "plot_options"), "report")
    plot_opts = report.get("plot_options") or {}
    if not isinstance(plot_opts, dict):
        r.err("must be a mapping", _line(report, "plot_options"), "report.plot_options")
        plot_opts = {}
    refs_ok = set(params) | set(scene_params)
    _check_refs(doc, r, refs_ok, dims is not None)
    _check_labels(r, objects, judge, doc)
    return Task(
        name=name or "?",
        file=file,
        description=str(doc.get("description", "")),
        params=params,
        tree=tree,
        environment=env,
        tool=tool,
        scene_params=scene_params,
        dimensions=dims,
        robots=robots,
        default_robot=default_robot,
        ontology=ontology,
        objects=objects,
        placement=_placement(doc, r),
        signals=_signals(doc, r),
        start=_start(doc, r),
        time_limit_s=r.num(limits, "time_s", "limits", 60.0, refs=False, positive=True),
        tick_hz=r.num(limits, "tick_hz", "limits", 20.0, refs=False, positive=True),
        safety=_safety(doc, r),
        platform=_platform(doc, r),
        end=_end(doc, r),
        judge=judge,
        report_skills=r.names(report, "skills", "report"),
        plot=r.text(report, "plot", "report", "fig8", choices=PLOTS),
        plot_options=plain(plot_opts),
    )


def _params(doc: LocDict, r: FieldReader) -> dict[str, ParamDecl]:
    sec = r.section(doc, "params", "params")
    out: dict[str, ParamDecl] = {}
    for name, d in sec.items():
        fld = f"params.{name}"
        ln = _line(sec, str(name))
        if not (isinstance(name, str) and name.isidentifier()):
            r.err("a param name is an identifier", ln, fld)
            continue
        if not isinstance(d, dict):
            r.err("a param is a mapping {type, default, ...}", ln, fld)
            continue
        r.keys(d, ("type", "default", "description", "min", "max", "nullable"), fld)
        ptype = r.text(d, "type", fld, "float", choices=PARAM_TYPES)
        decl = ParamDecl(
            name,
            ptype,
            plain(d.get("default")),
            str(d.get("description", "")),
            r.num(d, "min", fld, refs=False),
            r.num(d, "max", fld, refs=False),
            r.flag(d, "nullable", fld, False),
            ln,
        )
        bad = decl.check(decl.default)
        if bad:
            r.err(f"default: {bad}", _line(d, "default") or ln, f"{fld}.default")
        out[name] = decl
    return out


def _tree(doc: LocDict, r: FieldReader, file: Path) -> TreeDecl:
    sec = r.section(doc, "tree", "tree", required=True)
    r.keys(
        sec, ("file", "params", "library", "variants", "default_variant", "variant_option"), "tree"
    )
    tf = r.text(sec, "file", "tree")
    if tf is None:
        r.err("missing (the tree file, relative to the task file)", _line(sec), "tree.file")
        tf = "?"
    path = (file.parent / tf).resolve()
    if tf != "?" and not path.is_file():
        r.err(f"no such tree file: {path}", _line(sec, "file"), "tree.file")
    tparams = sec.get("params") or {}
    if not isinstance(tparams, dict):
        r.err("must be a mapping of the tree's params", _line(sec, "params"), "tree.params")
        tparams = {}
    for k, v in tparams.items():
        if isinstance(v, float) and not math.isfinite(v):
            r.err(f"must be finite, got {v!r}", _line(tparams, str(k)), f"tree.params.{k}")
    variants_sec = sec.get("variants") or {}
    variants: dict[str, tuple[str, ...]] = {}
    if not isinstance(variants_sec, dict):
        r.err(
            "must be a mapping name -> {remove: [node paths]}",
            _line(sec, "variants"),
            "tree.variants",
        )
        variants_sec = {}
    for vname, v in variants_sec.items():
        fld = f"tree.variants.{vname}"
        if v is None:
            variants[str(vname)] = ()
            continue
        if not isinstance(v, dict):
            r.err(
                "a variant is a mapping {remove: [node paths]}",
                _line(variants_sec, str(vname)),
                fld,
            )
            continue
        r.keys(v, ("remove",), fld)
        variants[str(vname)] = r.names(v, "remove", fld)
    default_variant = r.text(sec, "default_variant", "tree")
    if default_variant is not None and default_variant not in variants:
        r.err(
            f"not one of the variants {sorted(variants)}",
            _line(sec, "default_variant"),
            "tree.default_variant",
        )
    lib = r.names(sec, "library", "tree")
    for item in lib:
        if not FACTORY.match(item):
            r.err(f"a library is MODULE:ATTR, got {item!r}", _line(sec, "library"), "tree.library")
    return TreeDecl(
        path,
        plain(tparams),
        lib,
        variants,
        default_variant,
        r.text(sec, "variant_option", "tree", "variant") or "variant",
    )


def _source(m: Any, r: FieldReader, fld: str, file: Path) -> Source:
    if not isinstance(m, dict):
        r.err("expected {mjcf: FILE} or {factory: MODULE:FUNCTION}", _line(m), fld)
        return Source()
    mj, fac = m.get("mjcf"), m.get("factory")
    if (mj is None) == (fac is None):
        r.err("give exactly one of mjcf (a file) and factory (MODULE:FUNCTION)", _line(m), fld)
        return Source()
    if mj is not None:
        if not isinstance(mj, str):
            r.err(f"expected a file name, got {mj!r}", _line(m, "mjcf"), f"{fld}.mjcf")
            return Source()
        path = (file.parent / mj).resolve()
        if not path.is_file():
            r.err(f"no such MJCF file: {path}", _line(m, "mjcf"), f"{fld}.mjcf")
        return Source(mjcf=path)
    if not (isinstance(fac, str) and FACTORY.match(fac)):
        r.err(f"a factory is MODULE:FUNCTION, got {fac!r}", _line(m, "factory"), f"{fld}.factory")
        return Source()
    return Source(factory=fac)


def _scene(
    doc: LocDict, r: FieldReader, file: Path
) -> tuple[Source, ToolDecl, dict[str, Any], str | None]:
    sec = r.section(doc, "scene", "scene", required=True)
    r.keys(sec, ("environment", "tool", "params", "dimensions"), "scene")
    env = _source(sec.get("environment"), r, "scene.environment", file)
    if isinstance(sec.get("environment"), dict):
        r.keys(sec["environment"], ("mjcf", "factory"), "scene.environment")
    t = sec.get("tool")
    tool = ToolDecl(Source(), "?", "?", "?")
    if not isinstance(t, dict):
        r.err(
            "missing or not a mapping {mjcf|factory, root, tcp, ft}",
            _line(sec, "tool"),
            "scene.tool",
        )
    else:
        r.keys(t, ("mjcf", "factory", "root", "tcp", "ft", "hanging", "tcp_offset_m"), "scene.tool")
        hanging = []
        for i, h in enumerate(t.get("hanging") or []):
            fld = f"scene.tool.hanging[{i}]"
            if not isinstance(h, dict):
                r.err("expected {body, pivot_m}", _line(t, "hanging"), fld)
                continue
            r.keys(h, ("body", "pivot_m"), fld)
            body = r.text(h, "body", fld)
            pivot = r.vec(h, "pivot_m", fld, 3, (0.0, 0.0, 0.0))
            if body is None:
                r.err("missing", _line(h), f"{fld}.body")
            else:
                hanging.append(HangingDecl(body, pivot))
        names = {}
        for k in ("root", "tcp", "ft"):
            names[k] = r.text(t, k, "scene.tool")
            if names[k] is None:
                r.err("missing", _line(t), f"scene.tool.{k}")
        tool = ToolDecl(
            _source(t, r, "scene.tool", file),
            names["root"] or "?",
            names["tcp"] or "?",
            names["ft"] or "?",
            tuple(hanging),
            r.vec(t, "tcp_offset_m", "scene.tool", 3),
        )
    params = sec.get("params") or {}
    if not isinstance(params, dict):
        r.err("must be a mapping of the factories' params", _line(sec, "params"), "scene.params")
        params = {}
    dims = r.text(sec, "dimensions", "scene")
    if dims is not None and not FACTORY.match(dims):
        r.err(
            f"dimensions is MODULE:FUNCTION, got {dims!r}",
            _line(sec, "dimensions"),
            "scene.dimensions",
        )
        dims = None
    return env, tool, plain(params), dims


def _robots(doc: LocDict, r: FieldReader, file: Path) -> tuple[dict[str, RobotDecl], str]:
    sec = r.section(doc, "robots", "robots")
    out: dict[str, RobotDecl] = {}
    default = None
    for name, d in sec.items():
        fld = f"robots.{name}"
        if name == "default":
            default = d if isinstance(d, str) else None
            if default is None:
                r.err("default names one of the robots", _line(sec, "default"), fld)
            continue
        if d is None:
            d = {}
        if not isinstance(d, dict):
            r.err("a robot is a mapping {mount_m, ...}", _line(sec, str(name)), fld)
            continue
        r.keys(
            d,
            (
                "mount_m",
                "mount_quat",
                "mjcf",
                "joints",
                "flange",
                "control",
                "seed_postures",
                "gains",
            ),
            fld,
        )
        mj = d.get("mjcf")
        path = None
        if mj is not None:
            path = (file.parent / str(mj)).resolve()
            if not path.is_file():
                r.err(f"no such MJCF file: {path}", _line(d, "mjcf"), f"{fld}.mjcf")
        elif name not in ("iiwa", "gantry"):
            r.err(
                "not a built-in robot (iiwa, gantry): give its mjcf, joints and flange",
                _line(sec, str(name)),
                fld,
            )
        gains = d.get("gains") or {}
        if not isinstance(gains, dict) or not all(
            isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
            for v in gains.values()
        ):
            r.err("gains maps gain names to finite numbers", _line(d, "gains"), f"{fld}.gains")
            gains = {}
        seeds = d.get("seed_postures") or []
        if not (isinstance(seeds, list) and all(isinstance(s, list) for s in seeds)):
            r.err("a list of joint-angle lists", _line(d, "seed_postures"), f"{fld}.seed_postures")
            seeds = []
        joints = r.names(d, "joints", fld)
        if mj is not None and not joints:
            r.err("an MJCF robot names its controlled joints", _line(d), f"{fld}.joints")
        out[str(name)] = RobotDecl(
            str(name),
            r.vec(d, "mount_m", fld, 3, (0.0, 0.0, 0.0)),
            r.vec(d, "mount_quat", fld, 4, (1.0, 0.0, 0.0, 0.0)),
            path,
            joints,
            r.text(d, "flange", fld, "flange") or "flange",
            r.text(d, "control", fld, "arm", choices=("arm", "gantry")) or "arm",
            tuple(tuple(float(x) for x in s) for s in plain(seeds)),
            {str(k): float(v) for k, v in gains.items()},
        )
    if not out:
        r.err(
            "no robot: name at least one (iiwa, gantry or an MJCF arm)",
            _line(doc, "robots"),
            "robots",
        )
        out["iiwa"] = RobotDecl("iiwa")
    if default is None:
        default = next(iter(out))
    elif default not in out:
        r.err(
            f"default {default!r} is not one of {sorted(out)}",
            _line(sec, "default"),
            "robots.default",
        )
        default = next(iter(out))
    return out, default


def _world(
    doc: LocDict, r: FieldReader
) -> tuple[tuple[tuple[str, str], ...], tuple[ObjectDecl, ...]]:
    sec = r.section(doc, "world", "world", required=True)
    r.keys(sec, ("classes", "objects"), "world")
    classes = sec.get("classes") or {}
    onto: list[tuple[str, str]] = []
    if not isinstance(classes, dict):
        r.err("classes maps a class to its parent class", _line(sec, "classes"), "world.classes")
    else:
        for c, parent in classes.items():
            if not (isinstance(c, str) and isinstance(parent, str)):
                r.err(
                    "a class and its parent are names", _line(classes, str(c)), f"world.classes.{c}"
                )
            else:
                onto.append((c, parent))
    objs = sec.get("objects") or {}
    out: list[ObjectDecl] = []
    if not isinstance(objs, dict):
        r.err("objects maps a label to its description", _line(sec, "objects"), "world.objects")
        objs = {}
    for label, d in objs.items():
        fld = f"world.objects.{label}"
        if not isinstance(d, dict):
            r.err("an object is a mapping {type, ...}", _line(objs, str(label)), fld)
            continue
        r.keys(
            d,
            (
                "type",
                "parent",
                "relation",
                "position_m",
                "orientation",
                "size_m",
                "tracks",
                "offset_m",
                "signals",
                "estimate",
                "properties",
            ),
            fld,
        )
        est = d.get("estimate")
        estimate = None
        if est is not None:
            if not (
                isinstance(est, dict)
                and len(est) == 1
                and next(iter(est)) in ("site", "body")
                and isinstance(next(iter(est.values())), str)
            ):
                r.err(
                    "estimate is {site: NAME} or {body: NAME} of the environment",
                    _line(d, "estimate"),
                    f"{fld}.estimate",
                )
            else:
                k, v = next(iter(est.items()))
                estimate = (str(k), str(v))
        props = d.get("properties") or {}
        if not isinstance(props, dict):
            r.err("properties is a mapping", _line(d, "properties"), f"{fld}.properties")
            props = {}
        typ = r.text(d, "type", fld)
        if typ is None:
            r.err("missing (an ontology class)", _line(d), f"{fld}.type")
        out.append(
            ObjectDecl(
                str(label),
                typ or "?",
                r.text(d, "parent", fld),
                r.text(d, "relation", fld, "contain", choices=RELATIONS) or "contain",
                r.vec(d, "position_m", fld, 3),
                r.vec(d, "orientation", fld, 4),
                r.vec(d, "size_m", fld, 3),
                r.text(d, "tracks", fld, choices=("tcp", "start")),
                r.vec(d, "offset_m", fld, 3, (0.0, 0.0, 0.0)),
                r.text(d, "signals", fld, choices=("wrench",)),
                estimate,
                plain(props),
            )
        )
    labels = [o.label for o in out]
    for o in out:
        if o.parent is not None and o.parent not in labels:
            r.err(
                f"parent {o.parent!r} is no object of the world",
                _line(objs, o.label),
                f"world.objects.{o.label}.parent",
            )
    return tuple(onto), tuple(out)


def _placement(doc: LocDict, r: FieldReader) -> tuple[PlacementDecl, ...]:
    sec = doc.get("placement") or []
    if not isinstance(sec, list):
        r.err(
            "placement is a list of {body, offset_m | magnitude_m, direction_deg}",
            _line(doc, "placement"),
            "placement",
        )
        return ()
    out = []
    for i, d in enumerate(sec):
        fld = f"placement[{i}]"
        ln = sec.line_of(i) if isinstance(sec, LocList) else 0
        if not isinstance(d, dict):
            r.err("expected a mapping", ln, fld)
            continue
        r.keys(
            d,
            (
                "body",
                "offset_m",
                "magnitude_m",
                "magnitude_mm",
                "direction_deg",
                "height_mm",
                "height_range_mm",
            ),
            fld,
        )
        body = r.text(d, "body", fld)
        if body is None:
            r.err("missing (an environment body)", ln, f"{fld}.body")
            continue
        off = r.vec(d, "offset_m", fld, 3)
        mag_m = r.num(d, "magnitude_m", fld)
        mag_mm = r.num(d, "magnitude_mm", fld)
        height = r.num(d, "height_mm", fld)
        if sum(x is not None for x in (off, mag_m, mag_mm)) > 1 or (
            off is None and mag_m is None and mag_mm is None and height is None
        ):
            r.err(
                "give one of offset_m, magnitude_m or magnitude_mm (with direction_deg), "
                "and/or height_mm",
                ln,
                fld,
            )
        if off is not None and height is not None:
            r.err("offset_m is the whole offset; give height_mm with a magnitude", ln, fld)
        hrange = r.vec(d, "height_range_mm", fld, 2)
        out.append(
            PlacementDecl(body, off, mag_m, mag_mm, r.num(d, "direction_deg", fld), height, hrange)
        )
    return tuple(out)


def _signals(doc: LocDict, r: FieldReader) -> SignalDecl:
    sec = r.section(doc, "signals", "signals")
    r.keys(sec, ("lowpass_hz",), "signals")
    return SignalDecl(r.num(sec, "lowpass_hz", "signals", refs=False, positive=True))


def _start(doc: LocDict, r: FieldReader) -> StartDecl:
    sec = r.section(doc, "start", "start")
    r.keys(sec, ("relative_to", "offset_m", "disc_radius_m", "height_m", "settle"), "start")
    settle = sec.get("settle") or {}
    if not isinstance(settle, dict):
        r.err("settle is {below_m, duration_s}", _line(sec, "settle"), "start.settle")
        settle = {}
    r.keys(settle, ("below_m", "duration_s"), "start.settle")
    return StartDecl(
        r.text(sec, "relative_to", "start"),
        r.vec(sec, "offset_m", "start", 3, (0.0, 0.0, 0.0)),
        r.num(sec, "disc_radius_m", "start", 0.0, minimum=0.0),
        r.vec(sec, "height_m", "start", 2, (0.0, 0.0)),
        r.num(settle, "below_m", "start.settle", 0.0, minimum=0.0),
        r.num(settle, "duration_s", "start.settle", 0.0, refs=False, minimum=0.0),
    )


def _safety(doc: LocDict, r: FieldReader) -> SafetyDecl:
    sec = r.section(doc, "safety", "safety")
    names = [f for f in SafetyDecl.__dataclass_fields__]
    r.keys(sec, names, "safety")
    base = SafetyDecl()
    kw: dict[str, Any] = {}
    for n in names:
        dflt = getattr(base, n)
        if isinstance(dflt, bool):
            kw[n] = r.flag(sec, n, "safety", dflt)
        elif isinstance(dflt, int):
            v = r.num(sec, n, "safety", dflt, refs=False, positive=True)
            if not isinstance(v, int) or isinstance(v, bool):
                r.err("expected a whole number", _line(sec, n), f"safety.{n}")
                v = dflt
            kw[n] = v
        else:
            kw[n] = r.num(sec, n, "safety", dflt, refs=False, positive=True)
    return SafetyDecl(**kw)


def _platform(doc: LocDict, r: FieldReader) -> dict[str, float]:
    sec = r.section(doc, "platform", "platform")
    r.keys(sec, ("mass_kg", "inertia_kgm2"), "platform")
    out = {}
    for k in ("mass_kg", "inertia_kgm2"):
        v = r.num(sec, k, "platform", refs=False, positive=True)
        if v is not None:
            out[k] = float(v)
    return out


def _end(doc: LocDict, r: FieldReader) -> EndDecl:
    sec = r.section(doc, "end", "end")
    r.keys(sec, ("action", "fields", "settle_s"), "end")
    action = r.text(sec, "action", "end", "hold", choices=END_ACTIONS) or "hold"
    fields = sec.get("fields") or {}
    if not isinstance(fields, dict):
        r.err("fields maps Table I keys to values", _line(sec, "fields"), "end.fields")
        fields = {}
    if action == "config" and not fields:
        r.err("action config needs the fields of the final config", _line(sec), "end.fields")
    if fields:
        from motiontree.motion import MotionConfigError, MotionContribution

        try:
            MotionContribution(
                "end", {k: tuple(v) if isinstance(v, list) else v for k, v in plain(fields).items()}
            )
        except MotionConfigError as e:
            r.err(e.reason, _line(fields, e.field) or _line(sec, "fields"), f"end.fields.{e.field}")
    return EndDecl(
        action, plain(fields), r.num(sec, "settle_s", "end", 0.5, refs=False, minimum=0.0)
    )


def _pair(v: Any) -> tuple[str, str] | None:
    if isinstance(v, list) and len(v) == 2 and all(isinstance(x, str) and x for x in v):
        return (v[0], v[1])
    return None


def _judge(doc: LocDict, r: FieldReader) -> JudgeDecl:
    sec = r.section(doc, "judge", "judge")
    r.keys(
        sec,
        (
            "points",
            "contacts",
            "joints",
            "metrics",
            "success",
            "failure",
            "after_success_s",
            "modes",
            "error",
        ),
        "judge",
    )
    points: dict[str, tuple[str, str]] = {}
    psec = sec.get("points") or {}
    for name, v in psec.items() if isinstance(psec, dict) else []:
        if (
            isinstance(v, dict)
            and len(v) == 1
            and next(iter(v)) in ("site", "body")
            and isinstance(next(iter(v.values())), str)
        ):
            k, ref = next(iter(v.items()))
            points[str(name)] = (str(k), str(ref))
        else:
            r.err(
                "a point is {site: NAME} or {body: NAME}",
                _line(psec, str(name)),
                f"judge.points.{name}",
            )
    contacts: dict[str, tuple[tuple[str, ...], tuple[str, ...] | None]] = {}
    csec = sec.get("contacts") or {}
    for name, v in csec.items() if isinstance(csec, dict) else []:
        fld = f"judge.contacts.{name}"
        if not isinstance(v, dict):
            r.err(
                "a contact probe is {between: [geoms or bodies], and: [...] (default: anything)}",
                _line(csec, str(name)),
                fld,
            )
            continue
        r.keys(v, ("between", "and"), fld)
        a = r.names(v, "between", fld)
        b = r.names(v, "and", fld) if "and" in v else None
        if not a:
            r.err("missing", _line(v), f"{fld}.between")
        contacts[str(name)] = (a, b)
    joints: dict[str, str] = {}
    jsec = sec.get("joints") or {}
    for name, v in jsec.items() if isinstance(jsec, dict) else []:
        if isinstance(v, str) and v:
            joints[str(name)] = v
        else:
            r.err("a joint probe names a joint", _line(jsec, str(name)), f"judge.joints.{name}")
    metrics: list[MetricDecl] = []
    msec = sec.get("metrics") or {}
    for name, v in msec.items() if isinstance(msec, dict) else []:
        fld = f"judge.metrics.{name}"
        if not isinstance(v, dict):
            r.err(
                "a metric is {distance: [a, b, axis]}, {signal: [object, property], ...} "
                "or {truth: PROPERTY, ...}",
                _line(msec, str(name)),
                fld,
            )
            continue
        r.keys(v, ("distance", "signal", "truth", "statistic", "while", "target"), fld)
        dist = v.get("distance")
        sig = _pair(v.get("signal"))
        truth = v.get("truth")
        if sum(x is not None for x in (dist, v.get("signal"), truth)) > 1:
            r.err("give one of distance, signal and truth", _line(v), fld)
            continue
        if v.get("signal") is not None and sig is None:
            r.err("signal is [object, property]", _line(v, "signal"), f"{fld}.signal")
            continue
        if truth is not None and not (isinstance(truth, str) and truth):
            r.err("truth names a probe property", _line(v, "truth"), f"{fld}.truth")
            continue
        if dist is not None:
            if not (isinstance(dist, list) and len(dist) == 3 and dist[2] in ("x", "y", "z")):
                r.err(
                    "distance is [point a, point b, axis x|y|z]",
                    _line(v, "distance"),
                    f"{fld}.distance",
                )
                continue
            metrics.append(
                MetricDecl(str(name), distance=(str(dist[0]), str(dist[1]), str(dist[2])))
            )
        elif sig is not None or truth is not None:
            metrics.append(
                MetricDecl(
                    str(name),
                    signal=sig,
                    truth=truth,
                    statistic=r.text(
                        v, "statistic", fld, "mean", choices=("mean", "std", "rms", "min", "max")
                    )
                    or "mean",
                    while_skill=r.text(v, "while", fld),
                    target=r.num(v, "target", fld),
                )
            )
        else:
            r.err("give distance, signal or truth", _line(v), fld)
    modes = []
    mlist = sec.get("modes") or []
    if not isinstance(mlist, list):
        r.err("modes is a list of {name, when}", _line(sec, "modes"), "judge.modes")
        mlist = []
    for i, m in enumerate(mlist):
        if not (isinstance(m, dict) and isinstance(m.get("name"), str) and "when" in m):
            r.err("a mode is {name, when: conditions}", _line(mlist, None), f"judge.modes[{i}]")
            continue
        modes.append((m["name"], plain(m["when"])))
    err = None
    if sec.get("error") is not None:
        err = _pair(sec.get("error"))
        if err is None:
            r.err(
                "error is [point, point] (the plot's error to the target)",
                _line(sec, "error"),
                "judge.error",
            )
    for key in ("success", "failure"):
        _check_conditions(sec.get(key), _line(sec, key), f"judge.{key}", r)
    for i, m in enumerate(mlist):
        if isinstance(m, dict) and "when" in m:
            _check_conditions(m["when"], _line(m, "when"), f"judge.modes[{i}].when", r)
    return JudgeDecl(
        points,
        contacts,
        joints,
        tuple(metrics),
        _conds(sec.get("success")),
        _conds(sec.get("failure")),
        r.num(sec, "after_success_s", "judge", 0.5, refs=False, minimum=0.0),
        tuple(modes),
        err,
    )


def _check_conditions(v: Any, line: int, fld: str, r: FieldReader) -> None:
    """The judge's conditions parse (refused when loaded, at their line, not when the run
    is built): ``$name`` / ``-$name`` stand for task values resolved later."""
    from motiontree.world.condition_spec import condition_from_spec
    from motiontree.world.errors import ConditionSpecError

    if v is None:
        return
    specs = v if isinstance(v, list) else [v]
    for i, spec in enumerate(specs):
        ln = v.line_of(i) if isinstance(v, LocList) else line
        try:
            condition_from_spec(_refs_as_params(plain(spec)))
        except ConditionSpecError as e:
            where = str(getattr(e, "path", "") or "")
            sep = "." if where and not where.startswith("[") else ""
            r.err(str(getattr(e, "reason", e)), ln, f"{fld}[{i}]{sep}{where}")


def _refs_as_params(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _refs_as_params(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_refs_as_params(x) for x in v]
    if isinstance(v, str) and REF.match(v):
        return v.lstrip("-")
    return v


def _conds(v: Any) -> tuple[Any, ...]:
    if v is None:
        return ()
    return tuple(plain(v)) if isinstance(v, list) else (plain(v),)


def _check_refs(doc: LocDict, r: FieldReader, known: set[str], has_dims: bool) -> None:
    """Every ``$name`` of the file names a task param or a scene param (a scene dimension
    is known only when the run is built, from the dimensions factory)."""

    def walk(v: Any, fld: str, line: int) -> None:
        if isinstance(v, dict):
            for k, x in v.items():
                walk(x, _join(fld, str(k)), _line(v, str(k)) or line)
        elif isinstance(v, list):
            for i, x in enumerate(v):
                walk(x, f"{fld}[{i}]", v.line_of(i) if isinstance(v, LocList) else line)
        elif isinstance(v, str):
            m = REF.match(v)
            if m and m.group(1) not in known and not has_dims:
                r.err(
                    f"${m.group(1)} names no task param or scene param; known: {sorted(known)}",
                    line,
                    fld,
                )

    for key in ("scene", "world", "placement", "start", "judge"):
        if key in doc:
            walk(doc[key], key, _line(doc, key))
    tree = doc.get("tree")
    if isinstance(tree, dict) and isinstance(tree.get("params"), dict):
        walk(tree["params"], "tree.params", _line(tree, "params"))


def _check_labels(
    r: FieldReader, objects: Sequence[ObjectDecl], judge: JudgeDecl, doc: LocDict
) -> None:
    labels = {o.label for o in objects}
    start = doc.get("start") if isinstance(doc.get("start"), dict) else {}
    rel = start.get("relative_to") if isinstance(start, dict) else None
    if isinstance(rel, str) and rel not in labels:
        r.err(
            f"{rel!r} is no object of the world", _line(start, "relative_to"), "start.relative_to"
        )
    pts = set(judge.points)
    if judge.error is not None:
        for p in judge.error:
            if p not in pts:
                r.err(f"{p!r} is no judge point", _line(doc.get("judge"), "error"), "judge.error")
    for m in judge.metrics:
        if m.distance is not None:
            for p in m.distance[:2]:
                if p not in pts:
                    r.err(
                        f"{p!r} is no judge point",
                        _line(doc.get("judge"), "metrics"),
                        f"judge.metrics.{m.name}",
                    )


def resolve(value: Any, env: Mapping[str, Any], *, where: str, file: str) -> Any:
    """``value`` with every ``$name`` replaced from ``env`` (tuples/lists element-wise)."""
    if isinstance(value, str):
        m = REF.match(value)
        if m:
            if m.group(1) not in env:
                raise TaskFileError(
                    f"${m.group(1)} is not known: {sorted(env)}", file=file, field=where
                )
            got = env[m.group(1)]
            if not value.startswith("-"):
                return got
            if isinstance(got, bool) or not isinstance(got, int | float):
                raise TaskFileError(
                    f"{value} negates ${m.group(1)}, which is no number ({got!r})",
                    file=file,
                    field=where,
                )
            return -got
        return value
    if isinstance(value, tuple | list):
        return tuple(resolve(v, env, where=where, file=file) for v in value)
    return value


def import_factory(spec: str, *, where: str, file: str) -> Callable[..., Any]:
    """The function named ``module:function`` (a task file's factory), or a
    :class:`TaskFileError` saying why not."""
    import importlib

    module_name, _, attr = spec.partition(":")
    try:
        module = importlib.import_module(module_name)
    except Exception as e:
        raise TaskFileError(f"cannot import {module_name!r}: {e}", file=file, field=where) from None
    fn = getattr(module, attr, None)
    if not callable(fn):
        raise TaskFileError(f"{module_name} has no function {attr!r}", file=file, field=where)
    return fn
