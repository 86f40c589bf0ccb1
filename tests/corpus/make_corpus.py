"""Generate the malformed-input corpus: ``python tests/corpus/make_corpus.py`` (idempotent).

Every file written here must be REFUSED by its loader with a typed error naming the file
(and node / field where there is one); ``tests/corpus/test_corpus.py`` checks that, with a
time and memory bound per file. Directories and their loaders:

* ``tree/*.yaml``      — ``motiontree.tree.load_tree`` (the example registry and world)
* ``scene/*.ttl``      — ``motiontree.world.turtle.load_scene``
* ``ontology/*.ttl``   — ``motiontree.world.turtle.load_ontology``
* ``motion/*.yaml``    — ``motiontree.safety.inputs.load_motion_file`` (ConfigMotion-like
  ``{source, fields}`` mappings, checked by ``MotionContribution`` and ``ensure_safe``)
* ``xml/*.xml``        — ``motiontree.interop.btcpp_import.load_btcpp`` (BT.CPP XML)

File names are ``<category>__<case>.<ext>``; the category is what the case attacks.
"""

from __future__ import annotations

import random
import shutil
from collections.abc import Callable, Iterator
from pathlib import Path

from tests.corpus.cases_issue14 import GENERATORS_14, line_of
from tests.tree.example_tree import EXAMPLE_YAML

HERE = Path(__file__).resolve().parent
SEED = 20260601

# --------------------------------------------------------------------------- tree files
# The valid base every tree case breaks: the tree example's file, cut into its sections.
PARAMS = EXAMPLE_YAML[: EXAMPLE_YAML.index("skills:\n")]
SKILLS = EXAMPLE_YAML[EXAMPLE_YAML.index("skills:\n") : EXAMPLE_YAML.index("tree:\n")]
TREE = EXAMPLE_YAML[EXAMPLE_YAML.index("tree:\n") :]
VALID_TREE = PARAMS + SKILLS + TREE
ALIGN = "skills:\n  Align: {primitive: Contribute, params: {motion: align}}\n"


def tree_with(tree: str, *, params: str = PARAMS, skills: str = SKILLS) -> str:
    return params + skills + "tree:\n" + tree


def tree_cases() -> Iterator[tuple[str, str | bytes]]:
    valid = VALID_TREE
    # truncated: cut inside a token / a flow mapping / a quoted string
    cuts = [
        valid.index("{motion: stop") + 9,
        valid.index('"<="') + 2,
        valid.index("[Done, Push") + 6,
        valid.index("remap: {step_m") + 10,
        valid.index("{allen: [gripper, during") + 15,
    ]
    for i, at in enumerate(cuts):
        yield f"truncated__mid_token_{i}", valid[:at]
    yield "truncated__no_tree", PARAMS + SKILLS
    yield "truncated__tree_key_only", PARAMS + SKILLS + "tree:\n"
    yield "truncated__half_file", valid[: len(valid) // 2]
    yield "truncated__open_quote", PARAMS + SKILLS + 'tree: "Branch1\n'
    yield (
        "truncated__open_flow_seq",
        PARAMS + SKILLS + "tree: {processor: Sequence, children: [Align",
    )
    # wrong types
    wrong = {
        "children_is_mapping": "  processor: Sequence\n  children: {a: Align}\n",
        "children_is_string": "  processor: Sequence\n  children: Align\n",
        "processor_is_number": "  processor: 42\n  children: [Align]\n",
        "processor_is_list": "  processor: [Sequence]\n  children: [Align]\n",
        "node_is_number": "  3.14\n",
        "node_is_bool": "  true\n",
        "node_is_null": "  null\n",
        "child_is_number": "  processor: Sequence\n  children: [1, 2]\n",
        "child_is_list": "  processor: Sequence\n  children: [[Align]]\n",
        "param_str_for_bool": "  {skill: Done, params: {finish: 'yes please'}}\n",
        "param_list_for_str": "  {skill: Align, params: {motion: [a, b]}}\n",
        "param_mapping_for_str": "  {skill: Align, params: {motion: {a: 1}}}\n",
        "remap_not_mapping": "  {skill: MotionCtrl, remap: [step_m]}\n",
        "remap_to_number": "  {skill: MotionCtrl, remap: {step_m: 3}}\n",
        "params_is_list": "  {skill: Align, params: [motion, align]}\n",
        "pre_is_number": "  {skill: Align, pre: 5}\n",
        "hold_is_string": "  {skill: Align, hold: always}\n",
        "retry_attempts_str": "  {decorator: Retry, attempts: three, child: Align}\n",
        "retry_attempts_float": "  {decorator: Retry, attempts: 2.5, child: Align}\n",
        "retry_attempts_zero": "  {decorator: Retry, attempts: 0, child: Align}\n",
        "retry_attempts_negative": "  {decorator: Retry, attempts: -3, child: Align}\n",
        "repeat_count_list": "  {decorator: Repeat, count: [2], child: Align}\n",
        "timeout_str": "  {decorator: Timeout, timeout_s: soon, child: Align}\n",
        "timeout_negative": "  {decorator: Timeout, timeout_s: -1.0, child: Align}\n",
        "decorator_child_list": "  {decorator: Inverter, child: [Align, Push]}\n",
        "name_is_mapping": "  {skill: Align, name: {a: b}}\n",
        "skill_is_list": "  {skill: [Align]}\n",
    }
    for case, body in wrong.items():
        yield f"wrong_type__{case}", tree_with(body)
    yield "wrong_type__skills_is_list", PARAMS + "skills: [Align, Push]\n" + TREE
    yield "wrong_type__params_is_string", "params: lots\n" + SKILLS + TREE
    yield "wrong_type__param_decl_is_number", "params: {t: 5}\n" + SKILLS + TREE
    yield (
        "wrong_type__param_default_mismatch",
        "params: {t: {type: float, default: fast}}\n" + SKILLS + TREE,
    )
    yield (
        "wrong_type__vector_default_strings",
        "params: {v: {type: 'vector[3]', default: [a, b, c]}}\n" + SKILLS + TREE,
    )
    yield (
        "wrong_type__vector_wrong_length",
        "params: {v: {type: 'vector[3]', default: [1, 2]}}\n" + SKILLS + TREE,
    )
    yield "wrong_type__param_decl_number_keys", "params: {t: {1.5: x, 2: y}}\n" + SKILLS + TREE
    yield "wrong_type__unknown_param_type", "params: {v: {type: quaternion}}\n" + SKILLS + TREE
    yield "wrong_type__vector_length_zero", "params: {v: {type: 'vector[0]'}}\n" + SKILLS + TREE
    yield "wrong_type__vector_length_word", "params: {v: {type: 'vector[three]'}}\n" + SKILLS + TREE
    yield "wrong_type__top_level_list", "- tree: Align\n"
    yield "wrong_type__top_level_scalar", "just a sentence\n"
    yield (
        "wrong_type__conflicting_blackboard_types",
        ("params: {align_step_m: {type: str, default: far}}\n" + SKILLS + TREE),
    )
    # unknown names
    unknown = {
        "skill": "  Branch9\n",
        "skill_typo": "  {processor: Sequence, children: [Allign]}\n",
        "processor": "  {processor: Parallel, children: [Align]}\n",
        "processor_lowercase": "  {processor: sequence, children: [Align]}\n",
        "decorator": "  {decorator: Forever, child: Align}\n",
        "procedure_type": "  {procedure: Teleport}\n",
        "node_key": "  {skill: Align, colour: blue}\n",
        "param": "  {skill: Align, params: {speed: 3}}\n",
        "remap_param": "  {skill: Align, remap: {speed: fast}}\n",
        "condition_kind": "  {skill: Align, pre: {telepathy: [gripper]}}\n",
        "condition_param": "  {skill: Align, pre: {allen: [ghost, during, target, x]}}\n",
        "allen_relation": ("  {skill: Branch1, pre: {allen: [gripper, hugs, target, x]}}\n"),
        "allen_axis": "  {skill: Branch1, pre: {allen: [gripper, during, target, w]}}\n",
        "comparison_op": ("  {skill: Branch1, pre: {distance: [gripper, target, z, '=~', 0.0]}}\n"),
        "threshold_param": (
            "  {skill: Branch1, pre: {distance: [gripper, target, z, '<=', '$nowhere']}}\n"
        ),
    }
    for case, body in unknown.items():
        yield f"unknown__{case}", tree_with(body)
    yield "unknown__top_level_key", VALID_TREE + "extras: {a: 1}\n"
    yield "unknown__primitive", PARAMS + "skills:\n  Zap: {primitive: LaserBeam}\n" + TREE
    yield (
        "unknown__definition_key",
        PARAMS + SKILLS + "  Extra: {primitive: Contribute, "
        "params: {motion: x}, colour: red}\n" + TREE,
    )
    yield (
        "unknown__default_object",
        (PARAMS + SKILLS.replace("default: hole", "default: unicorn") + TREE),
    )
    # cyclic skill references
    yield "cycle__self", PARAMS + "skills:\n  A: {processor: Sequence, children: [A]}\ntree: A\n"
    yield (
        "cycle__two",
        PARAMS
        + (
            "skills:\n  A: {processor: Sequence, children: [B]}\n"
            "  B: {processor: Selector, children: [A]}\ntree: A\n"
        ),
    )
    yield (
        "cycle__three_through_decorator",
        PARAMS
        + (
            "skills:\n  A: {processor: Sequence, children: [B]}\n"
            "  B: {processor: Sequence, children: [{decorator: Inverter, child: C}]}\n"
            "  C: {processor: Sequence, children: [A]}\ntree: A\n"
        ),
    )
    yield (
        "cycle__unused_definitions",
        PARAMS
        + SKILLS
        + ("  P: {processor: Sequence, children: [Q]}\n  Q: {processor: Sequence, children: [P]}\n")
        + TREE,
    )
    yield (
        "cycle__long_chain",
        PARAMS
        + "skills:\n"
        + "".join(
            f"  S{i}: {{processor: Sequence, children: [S{(i + 1) % 30}]}}\n" for i in range(30)
        )
        + "tree: S0\n",
    )
    # huge numbers
    yield (
        "huge__float_overflow_default",
        "params: {t: {type: float, default: 1.0e+400}}\n" + SKILLS + TREE,
    )
    yield (
        "huge__int_5000_digits",
        "params: {t: {type: int, default: " + "9" * 5000 + "}}\n" + SKILLS + TREE,
    )
    yield (
        "huge__negative_overflow",
        "params: {t: {type: float, default: -1.0e+999}}\n" + SKILLS + TREE,
    )
    yield (
        "huge__timeout_overflow",
        tree_with("  {decorator: Timeout, timeout_s: 1.0e+309, child: Align}\n"),
    )
    yield (
        "huge__threshold_overflow",
        tree_with("  {skill: Branch1, pre: {distance: [gripper, target, z, '<=', 1.0e+500]}}\n"),
    )
    yield "huge__step_overflow", tree_with("  {skill: MotionCtrl, params: {step_m: 2.0e+308e2}}\n")
    yield (
        "huge__vector_overflow",
        "params: {v: {type: 'vector[3]', default: [1.0, 1.0e+400, 0.0]}}\n" + SKILLS + TREE,
    )
    yield (
        "huge__int_digits_in_attempts",
        tree_with("  {decorator: Retry, attempts: " + "1" * 4400 + ", child: Align}\n"),
    )
    # NaN / inf
    for i, bad in enumerate([".nan", ".NaN", ".inf", "-.inf", "+.INF"]):
        yield (
            f"nonfinite__param_default_{i}",
            (f"params: {{align_step_m: {{type: float, default: {bad}}}}}\n" + SKILLS + TREE),
        )
    yield (
        "nonfinite__threshold",
        tree_with("  {skill: Branch1, pre: {distance: [gripper, target, z, '<=', .nan]}}\n"),
    )
    yield "nonfinite__timeout", tree_with("  {decorator: Timeout, timeout_s: .inf, child: Align}\n")
    yield "nonfinite__step_value", tree_with("  {skill: MotionCtrl, params: {step_m: .nan}}\n")
    yield "nonfinite__vector", "params: {v: {type: vector, default: [0.0, .nan]}}\n" + SKILLS + TREE
    yield (
        "nonfinite__mapping",
        "params: {m: {type: mapping, default: {k_3: .inf}}}\n" + SKILLS + TREE,
    )
    yield (
        "nonfinite__nan_threshold_string",
        tree_with("  {skill: Branch1, pre: {distance: [gripper, target, z, '<=', 'nan']}}\n"),
    )
    # missing fields
    missing = {
        "decorator_child": "  {decorator: Inverter}\n",
        "retry_attempts": "  {decorator: Retry, child: Align}\n",
        "repeat_count": "  {decorator: Repeat, child: Align}\n",
        "timeout_seconds": "  {decorator: Timeout, child: Align}\n",
        "processor_children": "  {processor: Sequence}\n",
        "empty_children": "  {processor: Sequence, children: []}\n",
        "node_form": "  {name: Lonely}\n",
        "required_param": "  {skill: Contribute}\n",
        "allen_arguments": "  {skill: Branch1, pre: {allen: [gripper, during]}}\n",
    }
    for case, body in missing.items():
        yield f"missing__{case}", tree_with(body)
    yield "missing__definition_kind", PARAMS + "skills:\n  Lost: {params: {a: 1}}\n" + TREE
    yield (
        "missing__primitive_and_processor_mix",
        PARAMS
        + ("skills:\n  Both: {primitive: Contribute, processor: Sequence, children: [Align]}\n")
        + TREE,
    )
    yield "missing__everything", "{}\n"
    yield "missing__empty_file", ""
    yield "missing__only_comments", "# a tree file with nothing in it\n# really nothing\n"
    yield "missing__only_params", PARAMS
    # encodings
    yield "encoding__utf16le_bom", VALID_TREE.encode("utf-16")
    yield "encoding__utf16be_bom", b"\xfe\xff" + VALID_TREE.encode("utf-16-be")
    yield "encoding__utf32_bom", VALID_TREE.encode("utf-32")
    yield "encoding__latin1_umlaut", ("# Gr\xfc\xdfe\n" + VALID_TREE).encode("latin-1")
    yield "encoding__invalid_continuation", VALID_TREE.encode() + b"# \xc3\x28\n"
    yield "encoding__overlong_slash", b"tree: \xc0\xafAlign\n" + ALIGN.encode()
    yield "encoding__surrogate_bytes", b"tree: \xed\xa0\x80\n" + ALIGN.encode()
    yield "encoding__lone_continuation", b"\x80\x80tree: Align\n"
    yield "encoding__truncated_multibyte", b"tree: Align # \xe2\x82"
    yield "encoding__binary_noise", bytes(random.Random(SEED).randrange(256) for _ in range(512))
    yield "encoding__nul_bytes", b"tree: Al\x00ign\n" + ALIGN.encode()
    yield "encoding__bom_in_the_middle", "tree: Align\n\ufeffskills: {}\n"
    yield "encoding__control_chars", "tree: \x07\x08Align\n" + ALIGN
    yield "encoding__utf8_bom_then_garbage", b"\xef\xbb\xbf\xff\xfetree: Align\n"
    yield "encoding__cp1252_quotes", ("tree: \u201cAlign\u201d\n" + ALIGN).encode("cp1252")
    # deep nesting
    yield "deep__flow_sequences", "tree: " + "[" * 5000 + "]" * 5000 + "\n"
    yield "deep__flow_mappings", "tree: " + "{a: " * 3000 + "1" + "}" * 3000 + "\n"
    deco = "Align"
    for _ in range(600):
        deco = "{decorator: Inverter, child: " + deco + "}"
    yield "deep__decorators_600", "tree: " + deco + "\n" + ALIGN
    block = ["tree:"]
    indent = "  "
    for _ in range(400):
        block += [indent + "decorator: ForceSuccess", indent + "child:"]
        indent += "  "
    block.append(indent + "skill: Align")
    yield "deep__block_decorators_400", "\n".join(block) + "\n" + ALIGN
    seq = "Align"
    for _ in range(1200):
        seq = "{processor: Sequence, children: [" + seq + "]}"
    yield "deep__sequences_1200", "tree: " + seq + "\n" + ALIGN
    yield (
        "deep__condition_lists",
        tree_with("  {skill: Align, pre: " + "[" * 2000 + "]" * 2000 + "}\n"),
    )
    yield (
        "deep__param_default",
        "params: {l: {type: list, default: " + "[" * 3000 + "]" * 3000 + "}}\n" + SKILLS + TREE,
    )
    # alias bombs and recursive aliases
    for levels, fan in ((9, 9), (12, 5), (20, 2)):
        bomb = "params:\n  l0: {type: list, default: &a0 [lol, lol, lol]}\n"
        for i in range(1, levels + 1):
            bomb += (
                f"  l{i}: {{type: list, default: &a{i} [" + ", ".join([f"*a{i - 1}"] * fan) + "]}\n"
            )
        yield f"alias__billion_laughs_{levels}x{fan}", bomb + SKILLS + TREE
    bomb = ALIGN + "  L0: &n0 {processor: Sequence, children: [Align, Align]}\n"
    for i in range(1, 25):
        bomb += f"  L{i}: &n{i} {{processor: Sequence, children: [*n{i - 1}, *n{i - 1}]}}\n"
    yield "alias__node_bomb_in_skills", bomb + "tree: L24\n"
    yield (
        "alias__merge_key_bomb",
        "base0: &b0 {a: 1}\n"
        + "".join(
            f"base{i}: &b{i} {{<<: [*b{i - 1}], x{i}: [" + ", ".join([f"*b{i - 1}"] * 4) + "]}\n"
            for i in range(1, 16)
        )
        + "tree: Align\n"
        + ALIGN,
    )
    yield "alias__recursive_sequence", "tree: &t [*t]\n"
    yield "alias__recursive_node", "tree: &t {processor: Sequence, children: [*t]}\n" + ALIGN
    yield "alias__recursive_mapping_value", "params: &p {x: *p}\ntree: Align\n" + ALIGN
    yield "alias__undefined_alias", "tree: *nowhere\n" + ALIGN
    yield "alias__anchor_on_key_alias_as_key", "tree: Align\n" + ALIGN + "? *k\n: 1\n"
    # python / custom tags (nothing from a file is executed)
    tags = {
        "python_object_apply": "!!python/object/apply:os.system ['touch /tmp/pwned']",
        "python_object_new": "!!python/object/new:subprocess.Popen [['true']]",
        "python_name": "!!python/name:os.system",
        "python_module": "!!python/module:os",
        "python_object": "!!python/object:collections.OrderedDict {}",
        "python_tuple": "!!python/tuple [Align]",
        "python_bytes": "!!python/bytes aGVsbG8=",
        "custom_local_tag": "!Align {}",
        "verbatim_tag": "!<tag:evil.example,2024:run> Align",
        "set_tag": "!!set {Align: null}",
        "binary_tag": "!!binary QWxpZ24=",
        "timestamp_tag": "!!timestamp 2001-12-14",
        "omap_tag": "!!omap [{skill: Align}]",
    }
    for case, tag in tags.items():
        yield f"tag__{case}", "tree: " + tag + "\n" + ALIGN
    yield (
        "tag__python_in_param_default",
        "params: {t: {type: any, default: !!python/object/apply:os.getcwd []}}\ntree: Align\n"
        + ALIGN,
    )
    yield "tag__tag_directive", "%TAG !e! tag:evil.example,2024:\n---\ntree: !e!run Align\n" + ALIGN
    # YAML-level malformations
    yield "yaml__duplicate_top_key", "tree: Align\ntree: Push\n" + ALIGN
    yield (
        "yaml__duplicate_skill",
        "skills:\n  Align: {primitive: Contribute, params: {motion: a}}\n"
        "  Align: {primitive: Contribute, params: {motion: b}}\ntree: Align\n",
    )
    yield (
        "yaml__duplicate_param_key",
        tree_with("  {skill: Align, params: {motion: a, motion: b}}\n"),
    )
    yield "yaml__two_documents", "tree: Align\n" + ALIGN + "---\ntree: Align\n"
    yield "yaml__tab_indentation", "tree:\n\tprocessor: Sequence\n\tchildren: [Align]\n" + ALIGN
    yield "yaml__bad_indent", "tree:\n  processor: Sequence\n children: [Align]\n" + ALIGN
    yield "yaml__complex_key", "? [a, b]\n: 1\ntree: Align\n" + ALIGN
    yield "yaml__null_key", "~: 1\ntree: Align\n" + ALIGN
    yield "yaml__unclosed_block_scalar", 'tree: "Align\n  more\n'
    yield "yaml__stray_colon", "tree: : Align\n" + ALIGN
    yield "yaml__directive_garbage", "%YAML 9.9\n---\ntree: Align\n" + ALIGN


# --------------------------------------------------------------------------- scene files
PREFIX = """@prefix mt: <https://motiontree.dev/ns#> .
@prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
@prefix xsd: <http://www.w3.org/2001/XMLSchema#> .
"""
ONTO = """mt:Object a owl:Class ; rdfs:subClassOf owl:Thing .
mt:Gripper a owl:Class ; rdfs:subClassOf mt:Object .
mt:Workpiece a owl:Class ; rdfs:subClassOf mt:Object .
mt:Piston a owl:Class ; rdfs:subClassOf mt:Workpiece .
mt:Location a owl:Class ; rdfs:subClassOf mt:Object .
mt:Cylinder a owl:Class ; rdfs:subClassOf mt:Location .
"""
GRIPPER = """mt:Gripper-1 a owl:NamedIndividual, mt:Gripper ; rdfs:label "gripper" ; mt:objectId 1 ;
    mt:PositionX 0.6 ; mt:PositionY 0.0 ; mt:PositionZ 1.12 ;
    mt:SizeX 0.07 ; mt:SizeY 0.07 ; mt:SizeZ 0.1 ;
    mt:contain mt:Piston-3 .
"""


def piston(**over: str) -> str:
    f = {
        "id": "3",
        "label": '"piston"',
        "x": "0.0",
        "y": "0.0",
        "z": "-0.08",
        "sx": "0.074",
        "sy": "0.074",
        "sz": "0.06",
        "type": "mt:Piston",
        "extra": "",
    }
    f.update(over)
    return (
        f"mt:Piston-3 a owl:NamedIndividual, {f['type']} ; rdfs:label {f['label']} ; "
        f"mt:objectId {f['id']} ;\n    mt:PositionX {f['x']} ; mt:PositionY {f['y']} ; "
        f"mt:PositionZ {f['z']} ;\n    mt:SizeX {f['sx']} ; mt:SizeY {f['sy']} ; "
        f"mt:SizeZ {f['sz']}{f['extra']} .\n"
    )


CYLINDER = """mt:Cylinder-7 a owl:NamedIndividual, mt:Cylinder ; rdfs:label "target" ;
    mt:objectId 7 ;
    mt:PositionX 0.6 ; mt:PositionY 0.0 ; mt:PositionZ 0.49 .
"""
VALID_SCENE = PREFIX + ONTO + GRIPPER + piston() + CYLINDER


def scene_cases() -> Iterator[tuple[str, str | bytes]]:
    v = VALID_SCENE
    for frac in (0.3, 0.55, 0.8, 0.97):
        yield f"truncated__at_{int(frac * 100)}pct", v[: int(len(v) * frac)]
    yield "truncated__missing_final_dot", v.rstrip().rstrip(".")
    yield "truncated__open_string", PREFIX + ONTO + GRIPPER + 'mt:Piston-3 rdfs:label "pist'
    yield "truncated__prefix_only", PREFIX[:-30]
    literals = {
        "position_string": {"x": '"left"'},
        "position_bool": {"y": "true"},
        "position_nan": {"x": '"NaN"^^xsd:double'},
        "position_inf": {"z": '"INF"^^xsd:double'},
        "position_neg_inf": {"z": '"-INF"^^xsd:float'},
        "position_overflow": {"x": "1e999"},
        "position_huge_decimal": {"y": "1" + "0" * 400 + ".0"},
        "position_lang_tag": {"x": '"1.0"@en'},
        "position_bad_double": {"x": '"one"^^xsd:double'},
        "position_uri": {"x": "mt:Zero"},
        "size_negative": {"sx": "-0.07"},
        "size_string": {"sz": '"tall"'},
        "object_id_string": {"id": '"three"'},
        "object_id_float": {"id": "3.5"},
        "object_id_bool": {"id": "true"},
        "object_id_bad_integer": {"id": '"x3"^^xsd:integer'},
        "object_id_huge": {"id": "9" * 5000},
        "label_two": {"label": '"piston", "rod"'},
        "property_nan_double": {"extra": ' ; mt:WrenchNorm "NaN"^^xsd:double'},
        "property_inf_decimal": {"extra": ' ; mt:WrenchNorm "INF"^^xsd:double'},
        "json_invalid": {"extra": ' ; mt:Notes "{not json"^^mt:json'},
        "json_nan": {"extra": ' ; mt:Notes "[1, NaN]"^^mt:json'},
        "json_infinity": {"extra": ' ; mt:Notes "{\\"a\\": -Infinity}"^^mt:json'},
        "json_deep": {"extra": ' ; mt:Notes "' + "[" * 50000 + "]" * 50000 + '"^^mt:json'},
        "geometry_incomplete": {"extra": " ; mt:OrientationW 1.0"},
        "quaternion_zero": {
            "extra": " ; mt:OrientationW 0.0 ; mt:OrientationX 0.0 ; "
            "mt:OrientationY 0.0 ; mt:OrientationZ 0.0"
        },
        "two_positions": {"extra": " ; mt:PositionX 0.5"},
    }
    for case, over in literals.items():
        yield f"literal__{case}", PREFIX + ONTO + GRIPPER + piston(**over) + CYLINDER
    yield (
        "literal__missing_object_id",
        PREFIX + ONTO + GRIPPER + piston().replace(" mt:objectId 3 ;", "") + CYLINDER,
    )
    yield (
        "literal__missing_label",
        PREFIX + ONTO + GRIPPER + piston().replace(' rdfs:label "piston" ;', "") + CYLINDER,
    )
    yield "literal__duplicate_object_id", PREFIX + ONTO + GRIPPER + piston(id="1") + CYLINDER
    yield "literal__duplicate_label", PREFIX + ONTO + GRIPPER + piston(label='"gripper"') + CYLINDER
    # cycles in contain / hasA, two parents, dangling links
    yield "cycle__contain_two", v + "mt:Piston-3 mt:contain mt:Gripper-1 .\n"
    yield "cycle__contain_self", v + "mt:Cylinder-7 mt:contain mt:Cylinder-7 .\n"
    yield (
        "cycle__contain_three",
        v + ("mt:Piston-3 mt:contain mt:Cylinder-7 .\nmt:Cylinder-7 mt:contain mt:Gripper-1 .\n"),
    )
    yield "cycle__hasA_two", v + "mt:Piston-3 mt:hasA mt:Gripper-1 .\n"
    yield (
        "cycle__mixed_contain_hasA",
        v + ("mt:Piston-3 mt:hasA mt:Cylinder-7 .\nmt:Cylinder-7 mt:contain mt:Gripper-1 .\n"),
    )
    yield "cycle__two_parents", v + "mt:Cylinder-7 mt:contain mt:Piston-3 .\n"
    yield "cycle__link_to_nothing", v + "mt:Gripper-1 mt:contain mt:Ghost-9 .\n"
    yield "cycle__relation_to_nothing", v + "mt:Gripper-1 mt:near mt:Ghost-9 .\n"
    # unknown types / class problems
    yield "type__not_in_ontology", PREFIX + ONTO + GRIPPER + piston(type="mt:Spaceship") + CYLINDER
    yield (
        "type__two_classes",
        PREFIX + ONTO + GRIPPER + piston(type="mt:Piston, mt:Gripper") + CYLINDER,
    )
    yield (
        "type__only_named_individual",
        PREFIX + ONTO + GRIPPER + piston(type="owl:NamedIndividual") + CYLINDER,
    )
    yield (
        "type__literal_parent_class",
        PREFIX
        + ONTO
        + 'mt:Rod a owl:Class ; rdfs:subClassOf "Object" .\n'
        + GRIPPER
        + piston()
        + CYLINDER,
    )
    yield (
        "type__class_cycle",
        PREFIX
        + ONTO
        + ("mt:A a owl:Class ; rdfs:subClassOf mt:B .\nmt:B a owl:Class ; rdfs:subClassOf mt:A .\n")
        + GRIPPER
        + piston()
        + CYLINDER,
    )
    # syntax and encodings
    yield (
        "syntax__undefined_prefix",
        v.replace("@prefix xsd:", "@prefix xsdd:") + "mt:X mt:y xsd:z .\n",
    )
    yield "syntax__garbage_line", v + "this is not turtle at all\n"
    yield "syntax__deep_collection", v + "mt:Gripper-1 mt:Stack " + "(" * 4000 + ")" * 4000 + " .\n"
    yield (
        "syntax__deep_blank_nodes",
        v + "mt:Gripper-1 mt:Nest " + "[ mt:n " * 3000 + "1" + " ]" * 3000 + " .\n",
    )
    yield "syntax__unterminated_iri", v + "mt:Gripper-1 mt:see <http://example.org/ .\n"
    yield "syntax__bad_escape", v + 'mt:Gripper-1 mt:Note "bad \\q escape" .\n'
    yield "encoding__utf16", v.encode("utf-16")
    yield "encoding__latin1", (v + 'mt:Gripper-1 mt:Note "Gr\xfc\xdfe" .\n').encode("latin-1")
    yield "encoding__binary", bytes(random.Random(SEED + 1).randrange(256) for _ in range(700))
    yield "encoding__nul", v.encode() + b"\x00\x00"
    yield (
        "encoding__utf8_bom_then_latin1",
        b"\xef\xbb\xbf" + ("# Gr\xfc\xdfe\n" + v).encode("latin-1"),
    )
    yield from scene_cases_issue14(v)


def scene_cases_issue14(v: str) -> Iterator[tuple[str, str | bytes]]:
    """Issue 14 item 4: a refusal says the line and what was expected, with no rdflib
    repr or Python internals in the message; the ontology root takes no parent."""
    # truncated inside every kind of token (rdflib says "string index out of range" or
    # "Quote expected" for most of these)
    cuts = {
        "in_prefixed_name": v.index("mt:PositionZ 1.12") + 7,
        "in_number": v.index("0.074 ;") + 3,
        "after_semicolon": v.index("mt:objectId 1 ;") + 15,
        "after_comma": v.index("owl:NamedIndividual, mt:Gripper") + 20,
        "in_label": v.index('"gripper"') + 4,
        "in_iri": v.index("<http://www.w3.org/2002") + 12,
        "after_predicate": v.index("mt:contain mt:Piston-3") + 11,
        "in_keyword_a": v.index("mt:Cylinder-7 a") + 14,
    }
    for case, at in cuts.items():
        yield f"truncated__{case}", v[:at]
    literals = {
        "property_ill_typed_double": ' ; mt:WrenchNorm "ten"^^xsd:double',
        "property_ill_typed_boolean": ' ; mt:Inspected "tru"^^xsd:boolean',
        "property_ill_typed_integer": ' ; mt:Serial "12a"^^xsd:integer',
        "property_given_twice": ' ; mt:Batch "A-17", "A-18"',
        "property_huge_integer": " ; mt:Serial " + "7" * 5000,
        "position_huge_double": "",
        "label_is_iri": "",
    }
    for case, extra in literals.items():
        body = piston(extra=extra)
        if case == "label_is_iri":
            body = piston(label="mt:Label")
        if case == "position_huge_double":
            body = piston(sx='"1e400"^^xsd:double')
        yield f"literal__{case}", PREFIX + ONTO + GRIPPER + body + CYLINDER
    yield (
        "type__root_subclass_of_gripper",
        PREFIX + ONTO + "owl:Thing rdfs:subClassOf mt:Gripper .\n" + GRIPPER + piston() + CYLINDER,
    )
    yield (
        "type__local_thing_subclass",
        PREFIX
        + ONTO
        + "mt:Thing a owl:Class ; rdfs:subClassOf mt:Object .\n"
        + GRIPPER
        + piston()
        + CYLINDER,
    )
    syntax = {
        "lang_tag_empty": 'mt:Gripper-1 mt:Note "x"@ .\n',
        "datatype_missing": 'mt:Gripper-1 mt:Note "x"^^ .\n',
        "stray_brace": "mt:Gripper-1 mt:near mt:Cylinder-7 . }\n",
        "base_without_iri": "@base .\n",
        "prefix_without_colon": "@prefix zz <urn:x> .\n",
        "long_string_open": 'mt:Gripper-1 mt:Note """never closed\n',
        "nbsp_as_space": "mt:Gripper-1\u00a0mt:near mt:Cylinder-7 .\n",
        "utf8_bom_mid_file": "\ufeffmt:Gripper-1 mt:near mt:Cylinder-7 .\n",
        "object_missing": "mt:Gripper-1 mt:near .\n",
        "predicate_is_literal": 'mt:Gripper-1 "near" mt:Cylinder-7 .\n',
        "subject_is_literal": '"gripper" mt:near mt:Cylinder-7 .\n',
        "two_dots": "mt:Gripper-1 mt:near mt:Cylinder-7 . .\n",
        "comma_after_semicolon": "mt:Gripper-1 mt:near mt:Cylinder-7 ; , mt:Piston-3 .\n",
    }
    for case, tail in syntax.items():
        yield f"syntax__{case}", v + tail


def ontology_cases() -> Iterator[tuple[str, str | bytes]]:
    yield "ontology__empty", ""
    yield "ontology__prefixes_only", PREFIX
    yield "ontology__no_class", PREFIX + 'mt:Thing1 rdfs:label "not a class" .\n'
    yield (
        "ontology__subclass_cycle",
        PREFIX
        + (
            "mt:A a owl:Class ; rdfs:subClassOf mt:B .\nmt:B a owl:Class ; rdfs:subClassOf mt:A .\n"
        ),
    )
    yield "ontology__self_subclass", PREFIX + "mt:A a owl:Class ; rdfs:subClassOf mt:A .\n"
    yield (
        "ontology__three_cycle",
        PREFIX
        + (
            "mt:A a owl:Class ; rdfs:subClassOf mt:B .\nmt:B a owl:Class ; rdfs:subClassOf mt:C .\n"
            "mt:C a owl:Class ; rdfs:subClassOf mt:A .\n"
        ),
    )
    yield (
        "ontology__cycle_beside_a_root",
        PREFIX
        + (
            "mt:A a owl:Class ; rdfs:subClassOf owl:Thing, mt:B .\n"
            "mt:B a owl:Class ; rdfs:subClassOf mt:A .\n"
        ),
    )
    yield (
        "ontology__shared_local_name",
        PREFIX
        + (
            "mt:A a owl:Class .\n<http://other.example/ns#A> a owl:Class ; rdfs:subClassOf mt:A .\n"
        ),
    )
    yield "ontology__truncated", (PREFIX + ONTO)[: len(PREFIX) + 60]
    yield "ontology__literal_parent", PREFIX + 'mt:A a owl:Class ; rdfs:subClassOf "Object" .\n'
    yield "ontology__utf16", (PREFIX + ONTO).encode("utf-16")
    yield "ontology__invalid_utf8", (PREFIX + ONTO).encode() + b"# \xff\xfe\n"
    yield "ontology__garbage", "class Piston(Workpiece): pass\n"
    # issue 14 item 4: the root takes no parent; errors say line and what was expected
    yield (
        "ontology__root_subclass_of_gripper",
        PREFIX + ONTO + "owl:Thing rdfs:subClassOf mt:Gripper .\n",
    )
    yield (
        "ontology__root_subclass_of_itself",
        PREFIX + ONTO + "owl:Thing rdfs:subClassOf owl:Thing .\n",
    )
    yield (
        "ontology__root_declared_with_parent",
        PREFIX + "owl:Thing a owl:Class ; rdfs:subClassOf mt:Object .\n" + ONTO,
    )
    yield (
        "ontology__local_thing_subclass",
        PREFIX + "mt:Thing a owl:Class ; rdfs:subClassOf mt:A .\n",
    )
    o = PREFIX + ONTO
    cuts = {
        "in_prefixed_name": o.index("mt:Workpiece a") + 6,
        "after_semicolon": o.index("owl:Class ; rdfs:subClassOf mt:Object") + 11,
        "after_subclass_of": o.index("rdfs:subClassOf mt:Workpiece") + 16,
        "in_prefix_iri": o.index("<http://www.w3.org/2002") + 10,
        "in_keyword_a": o.index("mt:Piston a") + 10,
    }
    for case, at in cuts.items():
        yield f"ontology__truncated_{case}", o[:at]
    yield (
        "ontology__typed_literal_parent",
        PREFIX + 'mt:A a owl:Class ; rdfs:subClassOf "abc"^^xsd:integer .\n',
    )
    yield "ontology__huge_integer", o + "mt:Piston mt:rank " + "1" * 5000 + " .\n"
    yield "ontology__undefined_prefix", o + "mt:Rod a owl:Class ; rdfs:subClassOf ex:Part .\n"
    yield (
        "ontology__deep_blank_nodes",
        o + "mt:Rod rdfs:subClassOf " + "[ mt:n " * 2000 + "1" + " ]" * 2000 + " .\n",
    )
    yield "ontology__two_parents_one_cycle", o + "mt:Object rdfs:subClassOf mt:Piston .\n"


# --------------------------------------------------------------------------- motion files
def motion_cases() -> Iterator[tuple[str, str | bytes]]:
    bad_fields = {
        "unsafe_stiffness_k3": "{k_3: 20000.0}",
        "unsafe_stiffness_all_axes": "{k_1: 15000.0, k_2: 15000.0, k_3: 15000.0}",
        "unsafe_stiffness_huge": "{k_1: 1.0e+300}",
        "unsafe_rotational_stiffness": "{kappa_2: 500.0}",
        "underdamped_by_high_vmax": "{v_max: 50.0, k_1: 2000.0}",
        "underdamped_by_high_omega": "{omega_max: 100.0}",
        "negative_stiffness": "{k_2: -10.0}",
        "negative_kappa": "{kappa_1: -1.0}",
        "negative_vmax": "{v_max: -0.2}",
        "zero_vmax": "{v_max: 0.0}",
        "zero_amax": "{a_max: 0}",
        "negative_alpha": "{alpha_max: -40.0}",
        "constant_force_beyond_fmax": "{k_3: 0.0, c_F3: -500.0}",
        "constant_torque_beyond_tmax": "{c_T3: 50.0}",
        "nan_via_yaml": "{c_F3: .nan}",
        "inf_via_yaml": "{k_3: .inf}",
        "overflow_via_yaml": "{k_3: 1.0e+400}",
        "string_value": "{k_3: stiff}",
        "bool_value": "{k_3: true}",
        "null_value": "{k_3: null}",
        "list_for_scalar": "{k_3: [0.0]}",
        "vector_wrong_length": "{x_g: [0.5, 0.0]}",
        "vector_of_strings": "{x_off: [a, b, c]}",
        "quaternion_zero": "{q_g: [0.0, 0.0, 0.0, 0.0]}",
        "quaternion_not_unit": "{q_off: [2.0, 0.0, 0.0, 0.0]}",
        "quaternion_three": "{q_g: [1.0, 0.0, 0.0]}",
        "unknown_key": "{k_4: 100.0}",
        "unknown_key_typo": "{c_F_3: -80.0}",
        "amplitude_without_frequency": "{A_F1: 10.0}",
        "frequency_without_amplitude": "{f_F2: 2.0}",
        "negative_amplitude": "{A_F1: -10.0, f_F1: 1.0}",
        "negative_frequency": "{A_T1: 1.0, f_T1: -2.0}",
        "phase_and_degree_alias": "{A_F1: 1.0, f_F1: 1.0, phi_F1: 0.1, phi_F1_deg: 5.0}",
        "fields_is_list": "[k_3, 0.0]",
        "fields_is_string": "push hard",
    }
    for case, fields in bad_fields.items():
        yield f"param__{case}", f"source: Push\nfields: {fields}\n"
    yield "param__int_beyond_float_range", "source: Push\nfields: {k_3: 1" + "0" * 400 + "}\n"
    yield "param__missing_fields", "source: Push\n"
    yield "param__missing_source", "fields: {k_3: 0.0}\n"
    yield "param__source_not_string", "source: [Push]\nfields: {k_3: 0.0}\n"
    yield "param__extra_key", "source: Push\nfields: {k_3: 0.0}\nexecute: rm -rf /\n"
    yield "param__python_tag", "source: Push\nfields: !!python/object/apply:os.system ['true']\n"
    yield (
        "param__alias_bomb",
        "a: &a [1,1,1,1,1,1,1,1]\n"
        + "".join(
            f"b{i}: &b{i} [" + ",".join([f"*{'a' if i == 0 else 'b' + str(i - 1)}"] * 8) + "]\n"
            for i in range(8)
        )
        + "source: Push\nfields: {}\n",
    )
    yield "param__not_utf8", b"source: Push\nfields: {k_3: 0.0} # \xff\n"
    yield "param__truncated", "source: Push\nfields: {k_3: 0.0, c_F3: -8"
    yield "param__scalar_document", "42\n"


# --------------------------------------------------------------------------- BT.CPP XML
XML_OK = """<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="Insert">
      <Contribute motion="align"/>
    </Sequence>
  </BehaviorTree>
</root>
"""


def xml_cases() -> Iterator[tuple[str, str | bytes]]:
    laughs = (
        '<?xml version="1.0"?>\n<!DOCTYPE root [\n<!ENTITY lol "lol">\n'
        + "".join(
            f'<!ENTITY lol{i} "' + f"&lol{i - 1 if i > 1 else ''};" * 10 + '">\n'
            for i in range(1, 10)
        )
        + ']>\n<root BTCPP_format="4"><BehaviorTree ID="Main">'
        + '<Contribute motion="&lol9;"/></BehaviorTree></root>\n'
    )
    yield "xml__billion_laughs", laughs
    yield (
        "xml__external_entity_file",
        (
            '<?xml version="1.0"?>\n<!DOCTYPE root [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>\n'
            '<root BTCPP_format="4"><BehaviorTree ID="Main"><Contribute motion="&xxe;"/>'
            "</BehaviorTree></root>\n"
        ),
    )
    yield (
        "xml__external_entity_http",
        (
            '<?xml version="1.0"?>\n<!DOCTYPE root [<!ENTITY xxe SYSTEM "http://127.0.0.1:9/x">]>\n'
            '<root BTCPP_format="4"><BehaviorTree ID="Main"><Contribute motion="&xxe;"/>'
            "</BehaviorTree></root>\n"
        ),
    )
    yield (
        "xml__parameter_entity",
        (
            '<?xml version="1.0"?>\n'
            '<!DOCTYPE root [<!ENTITY % p SYSTEM "file:///etc/hostname"> %p;]>\n' + XML_OK
        ),
    )
    yield (
        "xml__dtd_only_entity",
        '<?xml version="1.0"?>\n<!DOCTYPE root [<!ENTITY a "b">]>\n' + XML_OK,
    )
    yield "xml__truncated", XML_OK[: len(XML_OK) // 2]
    yield "xml__not_xml", "tree: Align\n"
    yield "xml__wrong_root", XML_OK.replace("<root", "<tree").replace("</root>", "</tree>")
    yield "xml__no_behavior_tree", '<root BTCPP_format="4"></root>\n'
    yield "xml__unknown_node", XML_OK.replace("Contribute", "Teleport")
    yield (
        "xml__two_roots_in_tree",
        XML_OK.replace("    <Sequence", '    <Contribute motion="x"/>\n    <Sequence'),
    )
    yield (
        "xml__include",
        XML_OK.replace("<BehaviorTree", '<include path="other.xml"/>\n  <BehaviorTree'),
    )
    yield "xml__utf16_declared_utf8", XML_OK.encode("utf-16")
    yield "xml__invalid_utf8", XML_OK.encode() + b"<!-- \xff -->"
    deep = "<Sequence>" * 3000 + '<Contribute motion="a"/>' + "</Sequence>" * 3000
    yield (
        "xml__deep_nesting",
        f'<root BTCPP_format="4"><BehaviorTree ID="Main">{deep}</BehaviorTree></root>',
    )


GENERATORS: dict[str, tuple[str, Callable[[], Iterator[tuple[str, str | bytes]]]]] = {
    "tree": ("yaml", tree_cases),
    "scene": ("ttl", scene_cases),
    "ontology": ("ttl", ontology_cases),
    "motion": ("yaml", motion_cases),
    "xml": ("xml", xml_cases),
}


def main() -> None:
    total = 0
    names: dict[str, set[str]] = {}

    def write(directory: str, ext: str, name: str, content: str | bytes) -> str:
        seen = names.setdefault(directory, set())
        if name in seen:
            raise SystemExit(f"duplicate corpus case {directory}/{name}")
        seen.add(name)
        data = content.encode("utf-8") if isinstance(content, str) else content
        (HERE / directory / f"{name}.{ext}").write_bytes(data)
        return f"{directory}/{name}.{ext}"

    for directory in {*GENERATORS, *GENERATORS_14}:
        out = HERE / directory
        if out.exists():
            shutil.rmtree(out)
        out.mkdir()
    for directory, (ext, gen) in GENERATORS.items():
        for name, content in gen():
            write(directory, ext, name, content)
    # issue 14: each case with its expected refusal (file, line, node, field, reason)
    rows = ["# path\tline\tnode\tfield\treason (written by make_corpus.py)"]
    for directory, (ext, gen14) in GENERATORS_14.items():
        for name, content, expect in gen14():
            path = write(directory, ext, name, content)
            text = content if isinstance(content, str) else content.decode("utf-8", "replace")
            line = line_of(text, expect.needle)
            rows.append("\t".join([path, str(line), expect.node, expect.field, expect.reason]))
    (HERE / "expected.tsv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    for directory in sorted(names):
        print(f"{directory}: {len(names[directory])} files")
        total += len(names[directory])
    print(f"total: {total} files, {len(rows) - 1} with an expected refusal")


if __name__ == "__main__":
    main()
