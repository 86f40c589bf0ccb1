"""Issue 14's bad input, as corpus cases that carry their expected refusal.

Each case is ``(name, content, Expect)``: the loader must refuse the file with an error at
``Expect``'s line (the first line of the file holding ``needle``), naming ``node`` and
``field`` exactly, its reason containing ``reason``. ``make_corpus.py`` writes the files
and ``expected.tsv``; ``test_corpus.py`` checks every row. Directories:

* ``semantic/`` — the piston's Insert tree (``src/motiontree/tasks/piston/insert.yaml``)
  with one bad value each, loaded with the standard skill library: motion ``fields``,
  the base config, params, remaps, names, decorators, conditions, YAML 1.1 forms, depth,
  skill fan-out;
* ``unsafe/`` — valid values whose combination ``motiontree check`` judges UNSAFE: the
  expectation is the finding's field, the setter and the ``where`` line (exit 1);
* ``task/`` — the piston task file with one bad value each (``load_task``);
* ``xml/`` (``btcpp14__*``) and ``motion/`` (``motion14__*``) — BT.CPP XML and motion
  files, same form.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
INSERT = (ROOT / "src/motiontree/tasks/piston/insert.yaml").read_text(encoding="utf-8")
TASK = (ROOT / "src/motiontree/tasks/piston/task.yaml").read_text(encoding="utf-8")

B1 = "Insert/Config/Branch1"
ALIGN, PUSH, DONE = f"{B1}/Align", f"{B1}/Push", f"{B1}/Done"
SHAKE = "Insert/Config/Branch2/Shake"
CC = "Insert/Config/Branch3/CheckCollision"
LIFT, WAIT = f"{CC}/Lift", f"{CC}/Wait"

ALIGN_FIELDS = "  Align:\n    primitive: ConfigMotion\n    params: {fields: {k_3: 0.0}}\n"
PUSH_FIELDS = "params: {fields: {k_3: 0.0, c_F3: -80.0}}"
LIFT_FIELDS = "params: {fields: {x_off: [0.0, 0.0, 0.2], k_3: 900.0, c_F3: 80.0}}"
BASE = "default: {v_max: 0.5, k_1: 900.0, k_2: 900.0}"
WAIT_NODE = "{skill: Wait, remap: {duration_s: wait_s}}"
BRANCH2 = "{decorator: ForceSuccess, name: Branch2, child: Shake}"
SHAKE_PRE = '{property: [src, WrenchNorm, ">", $force_threshold_n]}\n      - {abs_distance'


@dataclass(frozen=True)
class Expect:
    """Where and why the refusal must be. ``needle``: its line is the first line holding
    it (``None``: no line, the refusal is about the whole input)."""

    needle: str | None
    node: str
    field: str
    reason: str


Case = tuple[str, str | bytes, Expect]


def sub(text: str, old: str, new: str) -> str:
    if old not in text:
        raise SystemExit(f"corpus base changed: {old!r} is not in it")
    return text.replace(old, new, 1)


def align(fields: str) -> str:
    """The Insert tree with Align's fields replaced."""
    return sub(
        INSERT,
        ALIGN_FIELDS,
        f"  Align:\n    primitive: ConfigMotion\n    params: {{fields: {fields}}}\n",
    )


def line_of(text: str, needle: str | None) -> int:
    if needle is None:
        return 0
    i = text.find(needle)
    if i < 0:
        raise SystemExit(f"needle {needle!r} is not in its case")
    return text[:i].count("\n") + 1


# --------------------------------------------------------------------------- semantic/
def motion_field_cases() -> Iterator[Case]:
    f = "params.fields"
    bad_values = {
        # wrong types: quoted in the message
        "k3_word": ("{k_3: stiff}", "k_3: stiff", "k_3", "expected a number, got str 'stiff'"),
        "k3_quoted_number": ('{k_3: "0.0"}', 'k_3: "0.0"', "k_3", "got str '0.0'"),
        "k3_bool": ("{k_3: true}", "k_3: true", "k_3", "expected a number, got bool True"),
        "k3_null": ("{k_3: null}", "k_3: null", "k_3", "a mapping entry is a number, a string,"),
        "k3_list": ("{k_3: [0.0]}", "k_3: [0.0]", "k_3", "expected a number, got list [0.0]"),
        # unknown keys
        "unknown_k4": ("{k_3: 0.0, k_4: 100.0}", "k_4", "k_4", "unknown motion parameter key"),
        "unknown_typo": ("{k_3: 0.0, c_F_3: -80.0}", "c_F_3", "c_F_3", "unknown motion"),
        "unknown_case": ("{K_3: 0.0}", "K_3", "K_3", "unknown motion parameter key"),
        # out of range: validity, refused when loaded (exit 2)
        "negative_k2": ("{k_3: 0.0, k_2: -10.0}", "k_2: -10", "k_2", "must be >= 0, got -10.0"),
        "negative_kappa": ("{k_3: 0.0, kappa_1: -1.0}", "kappa_1", "kappa_1", "must be >= 0"),
        "negative_vmax": ("{k_3: 0.0, v_max: -0.2}", "v_max", "v_max", "must be > 0, got -0.2"),
        "zero_vmax": ("{k_3: 0.0, v_max: 0}", "v_max", "v_max", "must be > 0, got 0.0"),
        "zero_vmax_float": ("{k_3: 0.0, v_max: 0.0}", "v_max", "v_max", "must be > 0"),
        "zero_amax": ("{k_3: 0.0, a_max: 0}", "a_max", "a_max", "must be > 0"),
        "zero_omega_max": ("{k_3: 0.0, omega_max: 0.0}", "omega_max", "omega_max", "> 0"),
        "negative_alpha_max": ("{alpha_max: -40.0}", "alpha_max", "alpha_max", "must be > 0"),
        "negative_amplitude": ("{A_F1: -10.0, f_F1: 1.0}", "A_F1", "A_F1", "must be >= 0"),
        "negative_frequency": ("{A_T1: 1.0, f_T1: -2.0}", "f_T1", "f_T1", "must be >= 0"),
        "amplitude_alone": ("{A_F1: 10.0}", "A_F1", "A_F1", "sinusoid needs its frequency"),
        "frequency_alone": ("{f_F2: 2.0}", "f_F2", "f_F2", "given without 'A_F2'"),
        "phase_twice": (
            "{A_F1: 1.0, f_F1: 1.0, phi_F1: 0.1, phi_F1_deg: 5.0}",
            "phi_F1_deg",
            "phi_F1_deg",
            "given together with 'phi_F1'",
        ),
        "vector_short": ("{x_off: [0.0, 0.0]}", "x_off", "x_off", "expected 3 numbers, got 2"),
        "vector_words": ("{x_off: [a, b, c]}", "x_off", "x_off", "got list ['a', 'b', 'c']"),
        "vector_scalar": ("{x_off: 0.2}", "x_off", "x_off", "expected 3 numbers, got 0.2"),
        "quaternion_zero": ("{q_g: [0.0, 0.0, 0.0, 0.0]}", "q_g", "q_g", "zero norm"),
        "quaternion_not_unit": ("{q_off: [2.0, 0.0, 0.0, 0.0]}", "q_off", "q_off", "must be unit"),
        # NaN / inf / overlong: at the field, not "node <root>: field -"
        "k3_nan": ("{k_3: .nan}", "k_3: .nan", "k_3", "non-finite number .nan"),
        "k3_NaN": ("{k_3: .NaN}", "k_3: .NaN", "k_3", "non-finite number .NaN"),
        "k3_inf": ("{k_3: .inf}", "k_3: .inf", "k_3", "non-finite number .inf"),
        "k3_minus_inf": ("{k_3: -.Inf}", "k_3: -.Inf", "k_3", "non-finite number -.Inf"),
        "k3_overflow": ("{k_3: 1.0e+400}", "1.0e+400", "k_3", "non-finite number 1.0e+400"),
        "k3_overflow_1e999": ("{k_3: 1e999}", "1e999", "k_3", "non-finite number 1e999"),
        "k3_5000_digits": (
            "{k_3: " + "9" * 5000 + "}",
            "k_3: 999",
            "k_3",
            "integer of more than 4300 digits",
        ),
        "vmax_nan": ("{k_3: 0.0, v_max: .nan}", "v_max: .nan", "v_max", "non-finite number"),
        "vector_nan": ("{x_off: [0.0, .nan, 0.0]}", "x_off", "x_off[1]", "non-finite number"),
        # YAML 1.1 forms are strings in YAML 1.2: refused as such, quoted
        "underscore_number": ("{k_3: 1_000}", "1_000", "k_3", "got str '1_000'"),
        "sexagesimal": ("{k_3: 1:30}", "1:30", "k_3", "got str '1:30'"),
    }
    for case, (fields, _needle, key, reason) in bad_values.items():
        # Align's line: the whole mapping is on it ("v_max" alone would find the base first)
        expect = Expect(f"params: {{fields: {fields}", ALIGN, f"{f}.{key}", reason)
        yield f"fields__{case}", align(fields), expect
    yield (
        "fields__push_force_minus_inf",
        sub(INSERT, PUSH_FIELDS, "params: {fields: {k_3: 0.0, c_F3: -.inf}}"),
        Expect("c_F3: -.inf", PUSH, f"{f}.c_F3", "non-finite number -.inf"),
    )
    yield (
        "fields__lift_offset_nan",
        sub(INSERT, LIFT_FIELDS, "params: {fields: {x_off: [0.0, 0.0, .nan], k_3: 900.0}}"),
        Expect("x_off: [0.0, 0.0, .nan]", LIFT, f"{f}.x_off[2]", "non-finite number .nan"),
    )
    yield (
        "fields__not_a_mapping",
        align("[k_3, 0.0]"),
        Expect("fields: [k_3", ALIGN, f"{f}", "expected mapping, got"),
    )
    # a preset skill: its own params, named as the file names them
    guarded = sub(
        INSERT,
        ALIGN_FIELDS,
        "  Align:\n    primitive: GuardedMotion\n    params: {force_n: .nan}\n",
    )
    yield (
        "preset__force_nan",
        guarded,
        Expect("force_n: .nan", ALIGN, "params.force_n", "non-finite number .nan"),
    )
    slow = sub(guarded, "{force_n: .nan}", "{force_n: -20.0, speed_m_s: 0.0}")
    yield (
        "preset__zero_speed",
        slow,
        Expect("speed_m_s: 0.0", ALIGN, "params.speed_m_s", "must be > 0"),
    )
    yield (
        "preset__force_word",
        sub(guarded, "{force_n: .nan}", "{force_n: hard}"),
        Expect("force_n: hard", ALIGN, "params.force_n", "expected float, got str 'hard'"),
    )


def base_and_param_cases() -> Iterator[Case]:
    t = "<tree>"
    d = "params.base.default"
    base = {
        "vmax_zero": ("default: {v_max: 0, k_1: 900.0, k_2: 900.0}", "v_max", "must be > 0"),
        "k1_negative": ("default: {v_max: 0.5, k_1: -900.0, k_2: 900.0}", "k_1", ">= 0"),
        "unknown_key": (
            "default: {v_max: 0.5, k_1: 900.0, k_2: 900.0, vmax: 1.0}",
            "vmax",
            "unknown motion parameter key",
        ),
        "vmax_nan": ("default: {v_max: .nan, k_1: 900.0, k_2: 900.0}", "v_max", "non-finite"),
        "amax_inf": ("default: {v_max: 0.5, a_max: .inf, k_1: 900.0}", "a_max", "non-finite"),
        "vmax_word": ("default: {v_max: fast, k_1: 900.0, k_2: 900.0}", "v_max", "got str 'fast'"),
    }
    for case, (new, key, reason) in base.items():
        yield f"base__{case}", sub(INSERT, BASE, new), Expect("  base:", t, f"{d}.{key}", reason)
    yield (
        "base__given_at_motionctrl",
        sub(
            INSERT, "    - MotionCtrl\n", "    - {skill: MotionCtrl, params: {base: {v_max: 0}}}\n"
        ),
        Expect("base: {v_max: 0}", "Insert/MotionCtrl", "params.base.v_max", "must be > 0"),
    )
    thr = "force_threshold_n: {type: float, default: 10.0,"
    params = {
        "threshold_nan": ("default: .nan,", "params.force_threshold_n.default", "non-finite"),
        "threshold_inf": ("default: .inf,", "params.force_threshold_n.default", "non-finite"),
        "threshold_word": ("default: ten,", "params.force_threshold_n", "is not a float"),
        "threshold_5000_digits": (
            "default: " + "1" * 5000 + ",",
            "params.force_threshold_n.default",
            "4300 digits",
        ),
    }
    for case, (new, fld, reason) in params.items():
        text = sub(INSERT, thr, thr.replace("default: 10.0,", new))
        yield f"param__{case}", text, Expect("  force_threshold_n:", t, fld, reason)
    yield (
        "param__wait_default_negative",
        sub(INSERT, "wait_s: {type: float, default: 5.0,", "wait_s: {type: float, default: -5.0,"),
        Expect("  wait_s:", t, "params.wait_s.default", "duration_s must be >= 0 s, got -5.0"),
    )
    yield (
        "param__type_unknown",
        sub(INSERT, "wait_s: {type: float,", "wait_s: {type: seconds,"),
        Expect("  wait_s:", t, "params.wait_s", "unknown param type 'seconds'"),
    )


def node_cases() -> Iterator[Case]:
    wait = {
        "duration_negative": (
            "{skill: Wait, params: {duration_s: -5}}",
            "params.duration_s",
            "must be >= 0 s",
        ),
        "duration_inf": (
            "{skill: Wait, params: {duration_s: .inf}}",
            "params.duration_s",
            "non-finite number .inf",
        ),
        "duration_word": (
            "{skill: Wait, params: {duration_s: soon}}",
            "params.duration_s",
            "got str 'soon'",
        ),
        "duration_1e999": (
            "{skill: Wait, params: {duration_s: 1e999}}",
            "params.duration_s",
            "non-finite",
        ),
        "remap_undeclared": (
            "{skill: Wait, remap: {duration_s: wiat_s}}",
            "remap.duration_s",
            "remap target 'wiat_s' is no declared blackboard key",
        ),
        "remap_number": (
            "{skill: Wait, remap: {duration_s: 5}}",
            "remap.duration_s",
            "identifier, got 5",
        ),
        "remap_unknown_param": (
            "{skill: Wait, remap: {duration: wait_s}}",
            "remap.duration",
            "unknown param 'duration'",
        ),
        "remap_nan": (
            "{skill: Wait, remap: {duration_s: .nan}}",
            "remap.duration_s",
            "non-finite number .nan",
        ),
        "remap_dotted": (
            "{skill: Wait, remap: {duration_s: wait.s}}",
            "remap.duration_s",
            "identifier",
        ),
        "param_unknown": (
            "{skill: Wait, params: {duration: 5.0}}",
            "params.duration",
            "unknown param 'duration'",
        ),
    }
    for case, (new, fld, reason) in wait.items():
        yield f"node__{case}", sub(INSERT, WAIT_NODE, new), Expect(new[:30], WAIT, fld, reason)
    b2 = "Insert/Config/ForceSuccess"
    names = {
        "name_slash": (
            "{decorator: ForceSuccess, name: a/b, child: Shake}",
            b2,
            "name",
            "may not contain '/'",
        ),
        "name_nan": (
            "{decorator: ForceSuccess, name: .nan, child: Shake}",
            b2,
            "name",
            "non-finite number .nan",
        ),
        "name_number": (
            "{decorator: ForceSuccess, name: 5, child: Shake}",
            b2,
            "name",
            "non-empty string, got int 5",
        ),
        "name_empty": (
            '{decorator: ForceSuccess, name: "", child: Shake}',
            b2,
            "name",
            "non-empty string",
        ),
        "name_mapping": (
            "{decorator: ForceSuccess, name: {a: b}, child: Shake}",
            b2,
            "name",
            "non-empty string, got",
        ),
        "child_list": (
            "{decorator: ForceSuccess, name: Branch2, child: [Shake]}",
            "Insert/Config/Branch2",
            "child",
            "'child' is one node; a list goes under 'children'",
        ),
        "child_and_children": (
            "{decorator: ForceSuccess, name: Branch2, child: Shake, children: [Shake]}",
            "Insert/Config/Branch2",
            "children",
            "give its child as 'child' or 'children', not both",
        ),
        "no_child": (
            "{decorator: ForceSuccess, name: Branch2}",
            "Insert/Config/Branch2",
            "child",
            "needs exactly one child, got 0",
        ),
        "two_children": (
            "{decorator: ForceSuccess, name: Branch2, children: [Shake, Align]}",
            "Insert/Config/Branch2",
            "children",
            "needs exactly one child, got 2",
        ),
        "unknown_decorator": (
            "{decorator: Forever, name: Branch2, child: Shake}",
            "Insert/Config/Branch2",
            "decorator",
            "unknown decorator 'Forever'",
        ),
        "timeout_negative": (
            "{decorator: Timeout, timeout_s: -1.0, name: Branch2, child: Shake}",
            "Insert/Config/Branch2",
            "timeout_s",
            "timeout_s",
        ),
        "timeout_zero": (
            "{decorator: Timeout, timeout_s: 0, name: Branch2, child: Shake}",
            "Insert/Config/Branch2",
            "timeout_s",
            "timeout_s",
        ),
        "timeout_nan": (
            "{decorator: Timeout, timeout_s: .nan, name: Branch2, child: Shake}",
            "Insert/Config/Branch2",
            "timeout_s",
            "non-finite number .nan",
        ),
        "timeout_word": (
            "{decorator: Timeout, timeout_s: soon, name: Branch2, child: Shake}",
            "Insert/Config/Branch2",
            "timeout_s",
            "'soon'",
        ),
        "retry_zero": (
            "{decorator: Retry, attempts: 0, name: Branch2, child: Shake}",
            "Insert/Config/Branch2",
            "attempts",
            "attempts",
        ),
        "retry_fraction": (
            "{decorator: Retry, attempts: 2.5, name: Branch2, child: Shake}",
            "Insert/Config/Branch2",
            "attempts",
            "2.5",
        ),
        "retry_inf": (
            "{decorator: Retry, attempts: .inf, name: Branch2, child: Shake}",
            "Insert/Config/Branch2",
            "attempts",
            "non-finite number .inf",
        ),
        "repeat_negative": (
            "{decorator: Repeat, count: -1, name: Branch2, child: Shake}",
            "Insert/Config/Branch2",
            "count",
            "count",
        ),
    }
    for case, (new, node, fld, reason) in names.items():
        yield f"node__{case}", sub(INSERT, BRANCH2, new), Expect(new[:30], node, fld, reason)
    yield (
        "node__skill_name_with_slash",
        sub(INSERT, "  Branch1:\n    processor: Selector", "  Bra/nch1:\n    processor: Selector"),
        Expect("Bra/nch1", "skills", "Bra/nch1", "may not contain '/'"),
    )
    yield (
        "node__unknown_skill",
        sub(INSERT, "        - Branch1\n", "        - Brnach1\n"),
        Expect("- Brnach1", "Insert/Config/Brnach1", "skill", "unknown skill 'Brnach1'"),
    )
    yield (
        "node__unknown_processor",
        sub(
            INSERT,
            "    - processor: ParallelFf\n      name: Config",
            "    - processor: Parallel\n      name: Config",
        ),
        Expect(
            "processor: Parallel\n", "Insert/Config", "processor", "unknown processor 'Parallel'"
        ),
    )
    yield (
        "node__no_children",
        sub(INSERT, "    children: [Done, Push, Align]", "    children: []"),
        Expect("    children: []", f"{B1}", "children", "needs at least one child"),
    )
    yield (
        "node__motionctrl_unknown_param",
        sub(INSERT, "    - MotionCtrl\n", "    - {skill: MotionCtrl, params: {speed: 3}}\n"),
        Expect("speed: 3", "Insert/MotionCtrl", "params.speed", "unknown param 'speed'"),
    )
    # nesting too deep: refused at the line of the first node beyond the limit
    lines = ["        - decorator: ForceSuccess", "          child:"]
    indent = "            "
    for _ in range(140):
        lines += [indent + "decorator: ForceSuccess", indent + "child:"]
        indent += "  "
    lines.append(indent + "skill: Shake")
    text = sub(INSERT, "        - " + BRANCH2 + "\n", "\n".join(lines) + "\n")
    nth = text.splitlines().index(lines[0]) + 1 + 2 * 126  # depth 128 is the first refused
    yield (
        "node__nested_too_deep",
        text,
        Expect(
            text.splitlines()[nth - 1],
            "Insert/Config/...",
            "",
            "nodes nested deeper than 128 levels",
        ),
    )
    # skills that name skills many times: refused before anything is built
    fan = ["skills:", "  L9: {primitive: ConfigMotion, params: {fields: {k_3: 0.0}}}"]
    for i in range(8, -1, -1):
        fan.append(
            f"  L{i}: {{processor: Sequence, children: [" + ", ".join([f"L{i + 1}"] * 10) + "]}"
        )
    fan.append("tree: L0")
    fan_text = "\n".join(fan) + "\n"
    yield (
        "node__skill_fan_out",
        fan_text,
        Expect("  L4:", "skills/L4", "children", "skill 'L4' expands to more than 50000 nodes"),
    )


def condition_cases() -> Iterator[Case]:
    pre = "pre[0].property[3]"
    conds = {
        "threshold_nan": (".nan", pre, "non-finite number .nan"),
        "threshold_nan_string": ("'nan'", pre, "needs a number or '$param'"),
        "threshold_1e999": ("1e999", pre, "non-finite number 1e999"),
        "threshold_inf": ("-.inf", pre, "non-finite number -.inf"),
        "threshold_unknown_param": (
            "$force_treshold_n",
            "pre",
            "unknown param(s) ['force_treshold_n']",
        ),
    }
    for case, (value, fld, reason) in conds.items():
        new = SHAKE_PRE.replace("$force_threshold_n", value)
        yield f"cond__{case}", sub(INSERT, SHAKE_PRE, new), Expect(new[:40], SHAKE, fld, reason)
    yield (
        "cond__allen_relation_typo",
        sub(
            INSERT,
            "{allen: [gripper, during, x, target]}",
            "{allen: [gripper, durring, x, target]}",
        ),
        Expect("durring", PUSH, "pre[0].allen[1]", "unknown Allen relation 'durring'"),
    )


def semantic_cases() -> Iterator[Case]:
    yield from motion_field_cases()
    yield from base_and_param_cases()
    yield from node_cases()
    yield from condition_cases()


# --------------------------------------------------------------------------- unsafe/
def unsafe_cases() -> Iterator[Case]:
    """Valid values ``check`` judges UNSAFE; ``Expect``: the finding's field (``field``),
    its setter (``node``) and the line of the value it names (``needle``)."""
    f = "params.fields"
    yield (
        "vmax_huge_leaves_no_damping",
        align("{k_3: 0.0, v_max: 1e308}"),
        Expect("v_max: 1e308", ALIGN, "v_max", f"limit_out_of_range|{f}.v_max"),
    )
    yield (
        "vmax_tiny_overflows_damping",
        align("{k_3: 0.0, v_max: 1e-308}"),
        Expect("v_max: 1e-308", ALIGN, "v_max", f"limit_out_of_range|{f}.v_max"),
    )
    yield (
        "omega_max_huge",
        align("{k_3: 0.0, omega_max: 1e308}"),
        Expect("omega_max: 1e308", ALIGN, "omega_max", f"limit_out_of_range|{f}.omega_max"),
    )
    yield (
        "k3_huge",
        align("{k_3: 1e308}"),
        Expect("k_3: 1e308", ALIGN, "k_3", f"underdamped|{f}.k_3"),
    )
    yield (
        "k1_1e6_is_a_number",  # YAML 1.1 read 1e6 as a string; YAML 1.2 as a number
        align("{k_3: 0.0, k_1: 1e6}"),
        Expect("k_1: 1e6", ALIGN, "k_1", f"underdamped|{f}.k_1"),
    )
    yield (
        "push_force_huge",
        sub(INSERT, PUSH_FIELDS, "params: {fields: {k_3: 0.0, c_F3: -1e308}}"),
        Expect("c_F3: -1e308", PUSH, "c_F3", f"constant_beyond_limit|{f}.c_F3"),
    )
    yield (
        "lift_stiffness_underdamped",
        sub(
            INSERT,
            LIFT_FIELDS,
            "params: {fields: {x_off: [0.0, 0.0, 0.2], k_3: 20000.0, c_F3: 80.0}}",
        ),
        Expect("k_3: 20000.0", LIFT, "k_3", f"underdamped|{f}.k_3"),
    )
    yield (
        "base_stiffness_underdamped",
        sub(INSERT, BASE, "default: {v_max: 0.5, k_1: 1.0e+6, k_2: 900.0}"),
        Expect("  base:", "<base>", "k_1", "underdamped|params.base.default.k_1"),
    )
    yield (
        "base_vmax_huge",
        sub(INSERT, BASE, "default: {v_max: 1E+300, k_1: 900.0, k_2: 900.0}"),
        Expect("  base:", "<base>", "v_max", "limit_out_of_range|params.base.default.v_max"),
    )


# --------------------------------------------------------------------------- task/
TASK_TREE = "  file: insert.yaml\n"
TASK_TREE_HERE = "  file: ../../../src/motiontree/tasks/piston/insert.yaml\n"


def task_cases() -> Iterator[Case]:
    base = sub(TASK, TASK_TREE, TASK_TREE_HERE)
    cases = {
        "param_default_nan": (
            "{type: float, default: 0.0, min: 0.0",
            "{type: float, default: .nan, min: 0.0",
            "params.misalignment_mm.default",
            "non-finite number .nan",
        ),
        "param_max_inf": ("max: 20.0,", "max: .inf,", "params.misalignment_mm.max", "non-finite"),
        "time_limit_inf": ("{time_s: 60.0,", "{time_s: .inf,", "limits.time_s", "non-finite"),
        "tick_rate_nan": ("tick_hz: 20.0}", "tick_hz: .nan}", "limits.tick_hz", "non-finite"),
        "force_limit_1e999": (
            "force_limit_n: 120.0",
            "force_limit_n: 1e999",
            "safety.force_limit_n",
            "non-finite number 1e999",
        ),
        "torque_limit_5000_digits": (
            "torque_limit_nm: 15.0",
            "torque_limit_nm: " + "9" * 5000,
            "safety.torque_limit_nm",
            "4300 digits",
        ),
        "mount_nan": (
            "gantry: {mount_m: [0.5, 0.0, 0.7]}",
            "gantry: {mount_m: [0.5, .nan, 0.7]}",
            "robots.gantry.mount_m[1]",
            "non-finite",
        ),
        "start_height_inf": (
            "height_m: [0.20, 0.24]",
            "height_m: [0.20, .inf]",
            "start.height_m[1]",
            "non-finite",
        ),
        "judge_threshold_nan": (
            '"<=", -0.020]',
            '"<=", .nan]',
            "judge.success.distance[4]",
            "non-finite",
        ),
        "judge_threshold_string": (  # -.nan is no YAML 1.2 number: a string, refused as one
            '"<=", -0.020]',
            '"<=", -.nan]',
            "judge.success[0].distance[4]",
            "needs a number or '$param', got '-.nan'",
        ),
        "after_success_nan": (
            "after_success_s: 0.5",
            "after_success_s: .NaN",
            "judge.after_success_s",
            "non-finite",
        ),
    }
    for case, (old, new, fld, reason) in cases.items():
        yield f"task14__{case}", sub(base, old, new), Expect(new[:24], "", fld, reason)


# --------------------------------------------------------------------------- xml/, motion/
XML_HEAD = '<root BTCPP_format="4" main_tree_to_execute="Main">\n'


def xml_cases() -> Iterator[Case]:
    def doc(body: str, attrs: str = "") -> str:
        return (
            XML_HEAD
            + f'  <BehaviorTree ID="Main"{attrs}>\n    <Sequence name="Insert">\n'
            + f"{body}    </Sequence>\n  </BehaviorTree>\n</root>\n"
        )

    leaf = '      <Contribute motion="align"/>\n'
    cases = {
        "bool_port_word": (
            '      <Contribute motion="a" finish="yes please"/>\n',
            "Insert/Contribute",
            "finish",
            "'yes please' is not a bool",
        ),
        "unknown_port": (
            '      <Contribute motion="a" speed="3"/>\n',
            "Insert/Contribute",
            "speed",
            "unknown port 'speed'",
        ),
        "timeout_nan": (
            '      <Timeout msec="nan"><Contribute motion="a"/></Timeout>\n',
            "Insert/Timeout",
            "msec",
            "bad msec 'nan'",
        ),
        "retry_huge": (
            '      <RetryUntilSuccessful num_attempts="'
            + "9" * 5000
            + '"><Contribute motion="a"/></RetryUntilSuccessful>\n',
            "Insert/RetryUntilSuccessful",
            "num_attempts",
            "4300 digits",
        ),
    }
    for case, (body, node, fld, reason) in cases.items():
        yield f"btcpp14__{case}", doc(body), Expect(body.strip()[:20], node, fld, reason)
    # parameter validity is a load error in XML too: the primitives' own checks
    validity = {
        "wait_negative": (
            '      <Wait duration_s="-5"/>\n',
            "Insert/Wait",
            "duration_s",
            "must be >= 0 s",
        ),
        "config_motion_zero_vmax": (
            '      <ConfigMotion fields=\'json:{"k_3": 0.0, "v_max": 0}\'/>\n',
            "Insert/ConfigMotion",
            "fields.v_max",
            "must be > 0, got 0.0",
        ),
        "config_motion_nan": (
            "      <ConfigMotion fields='json:{\"k_3\": NaN}'/>\n",
            "Insert/ConfigMotion",
            "fields",
            "non-finite number nan",
        ),
    }
    for case, (body, node, fld, reason) in validity.items():
        yield f"btcpp14__{case}", doc(body), Expect(body.strip()[:16], node, fld, reason)
    decl = '\'json:{"align_step_m": {"type": "float", "default": NaN}}\''
    yield (
        "btcpp14__declaration_default_nan",
        doc(leaf, f" _mt_params={decl}"),
        Expect("_mt_params", "", "_mt_params.align_step_m.default", "non-finite number nan"),
    )
    decl = '\'json:{"align_step_m": {"type": "float", "default": Infinity}}\''
    yield (
        "btcpp14__declaration_default_infinity",
        doc(leaf, f" _mt_params={decl}"),
        Expect("_mt_params", "", "_mt_params.align_step_m.default", "non-finite number inf"),
    )
    trees = [
        f'  <BehaviorTree ID="T{i}"><Sequence>'
        + f'<SubTree ID="T{i + 1}"/>' * 10
        + "</Sequence></BehaviorTree>"
        for i in range(9)
    ]
    trees.append('  <BehaviorTree ID="T9"><Contribute motion="a"/></BehaviorTree>')
    fan = '<root BTCPP_format="4" main_tree_to_execute="T0">\n' + "\n".join(trees) + "\n</root>\n"
    yield (
        "btcpp14__subtree_fan_out",
        fan,
        Expect('<BehaviorTree ID="T3">', "", "ID", "expand to more than 200000 nodes"),
    )
    entity = '<?xml version="1.0"?>\n<!DOCTYPE root [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>\n'
    yield (
        "btcpp14__external_entity_in_words",
        entity + doc('      <Contribute motion="&xxe;"/>\n'),
        Expect(
            "<!DOCTYPE", "", "", "external entity declaration 'xxe' referring to file:///etc/passwd"
        ),
    )
    yield (
        "btcpp14__entity_bomb_in_words",
        '<?xml version="1.0"?>\n<!DOCTYPE root [\n<!ENTITY a "aaaa">\n<!ENTITY b "&a;&a;">\n]>\n'
        + doc(leaf),
        Expect("<!ENTITY a", "", "", "entity declaration 'a'"),
    )


def motion_cases() -> Iterator[Case]:
    cases = {
        "nan_at_its_line": (
            "source: Push\nfields:\n  k_3: 0.0\n  c_F3: .nan\n",
            "c_F3: .nan",
            "c_F3",
            "non-finite number .nan",
        ),
        "inf_in_vector": (
            "source: Lift\nfields:\n  x_off: [0.0, .inf, 0.2]\n",
            "x_off",
            "x_off[1]",
            "non-finite",
        ),
        "word_at_its_line": (
            "source: Push\nfields:\n  k_3: 0.0\n  c_F3: push\n",
            "c_F3: push",
            "c_F3",
            "got str 'push'",
        ),
        "zero_vmax_at_its_line": (
            "source: Push\nfields:\n  k_3: 0.0\n  v_max: 0\n",
            "v_max: 0",
            "v_max",
            "must be > 0",
        ),
        "unsafe_at_its_line": (
            "source: Push\nfields:\n  k_3: 0.0\n  k_1: 1e6\n",
            "k_1: 1e6",
            "k_1",
            "under-damped",
        ),
        "unknown_key_at_its_line": (
            "source: Push\nfields:\n  k_3: 0.0\n  k4: 1.0\n",
            "k4: 1.0",
            "k4",
            "unknown motion parameter key",
        ),
    }
    for case, (text, needle, fld, reason) in cases.items():
        yield (
            f"motion14__{case}",
            text,
            Expect(needle, "Push" if "Push" in text else "Lift", fld, reason),
        )


GENERATORS_14 = {
    "semantic": ("yaml", semantic_cases),
    "unsafe": ("yaml", unsafe_cases),
    "task": ("yaml", task_cases),
    "xml": ("xml", xml_cases),
    "motion": ("yaml", motion_cases),
}
