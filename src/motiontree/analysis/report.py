"""Human table and JSON form of a :class:`~motiontree.analysis.check.CheckReport`."""

from __future__ import annotations

import math
from typing import Any

from motiontree.analysis.check import CheckReport, Combination
from motiontree.motion import MotionConfig


def _num(v: float) -> str:
    return f"{v:.4g}"


def key_parameters(config: MotionConfig, base: MotionConfig) -> dict[str, Any]:
    """The Table I values a combination changes with respect to the base config."""
    out: dict[str, Any] = {}
    for name in ("k", "kappa"):
        for i, (v, b) in enumerate(zip(getattr(config, name), getattr(base, name), strict=True)):
            if v != b:
                out[f"{name}_{i + 1}"] = v
    for name in ("c_F", "c_T"):
        for i, (v, b) in enumerate(zip(getattr(config, name), getattr(base, name), strict=True)):
            if v != b:
                out[f"{name}{i + 1}"] = v
    for name in ("x_g", "q_g", "x_off", "F_w", "q_off"):
        if getattr(config, name) != getattr(base, name):
            out[name] = list(getattr(config, name))
    for name in ("v_max", "omega_max", "a_max", "alpha_max"):
        if getattr(config, name) != getattr(base, name):
            out[name] = getattr(config, name)
    for kind, terms in (("F", config.force_excitation), ("T", config.torque_excitation)):
        for t in terms:
            if t in (base.force_excitation if kind == "F" else base.torque_excitation):
                continue
            key = f"A_{kind}{t.axis}"
            n = 1
            while key in out:
                n += 1
                key = f"A_{kind}{t.axis}#{n}"
            out[key] = {
                "amplitude": t.amplitude,
                "frequency_hz": t.frequency_hz,
                "phase_deg": math.degrees(t.phase_rad),
            }
    return out


def _params_text(params: dict[str, Any], empty: str = "(base)") -> str:
    parts = []
    for k, v in params.items():
        if isinstance(v, dict):
            parts.append(
                f"{k}={_num(v['amplitude'])}@{_num(v['frequency_hz'])}Hz"
                + (f"/{_num(v['phase_deg'])}deg" if v["phase_deg"] else "")
            )
        elif isinstance(v, list):
            parts.append(f"{k}=({','.join(_num(x) for x in v)})")
        else:
            parts.append(f"{k}={_num(v)}")
    return " ".join(parts) or empty


def _verdict_text(c: Combination) -> str:
    if not c.findings:
        return "safe"
    worst = [f for f in c.findings if f.issue.severity == "error"] or list(c.findings)
    head = "UNSAFE" if c.verdict == "unsafe" else "warning"
    return f"{head}: " + "; ".join(f.describe() for f in worst)


def format_table(report: CheckReport) -> str:
    """One row per combination: active primitives, key parameters, verdict."""
    rows = [("#", "active motion primitives", "key parameters", "verdict")]
    for i, c in enumerate(report.combinations, 1):
        label = c.label() + ("" if c.simultaneous else " [1]")
        extra = (
            f" conflicts: {','.join(x.field for x in c.superposition.conflicts)}"
            if c.superposition.conflicts
            else ""
        )
        rows.append(
            (
                str(i),
                label,
                _params_text(key_parameters(c.superposition.config, report.base)) + extra,
                _verdict_text(c),
            )
        )
    widths = [max(len(r[k]) for r in rows) for k in range(3)]
    lines = [f"{r[0]:>{widths[0]}}  {r[1]:<{widths[1]}}  {r[2]:<{widths[2]}}  {r[3]}" for r in rows]
    lines.insert(1, "-" * min(120, sum(widths) + 6 + 8))
    n = len(report.combinations)
    lines.append("")
    lines.append(
        f"base config: {_params_text(key_parameters(report.base, MotionConfig()), 'defaults')} "
        f"(platform {report.platform.name}: m = {report.platform.mass_kg:g} kg, "
        f"I = {report.platform.inertia_kgm2:g} kg m^2)"
    )
    if any(not c.simultaneous for c in report.combinations):
        lines.append(
            "[1] reachable only while a skill keeps running after the tick its "
            "pre-conditions were checked"
        )
    lines.append(
        f"{report.file}: {n} combination(s) of {len(report.motion_primitives)} "
        f"motion primitive(s), {report.unsafe} unsafe "
        f"({report.elapsed_s * 1e3:.1f} ms)"
    )
    if not report.motion_primitives:
        lines.append(
            "no primitive declares motion_contributions(params): nothing moves the "
            "robot (see docs/analysis.md, the motion-primitive contract)"
        )
    return "\n".join(lines)


def to_json(report: CheckReport) -> dict[str, Any]:
    """The ``--json`` object: ``combinations`` (list) and ``unsafe`` (count), plus context."""
    combos = []
    for c in report.combinations:
        sup = c.superposition
        combos.append(
            {
                "primitives": list(c.primitives),
                "names": list(c.names),
                "label": c.label(),
                "simultaneous": c.simultaneous,
                "verdict": c.verdict,
                "key_parameters": key_parameters(sup.config, report.base),
                "config": sup.config.as_dict(),
                "conflicts": [
                    {
                        "field": x.field,
                        "sources": list(x.sources),
                        "values": [list(v) if isinstance(v, tuple) else v for v in x.values],
                        "winner": x.winner,
                        "agrees": x.agrees,
                    }
                    for x in sup.conflicts
                ],
                "issues": [
                    {
                        "severity": f.issue.severity,
                        "code": f.issue.code,
                        "field": f.issue.field,
                        "axis": f.issue.axis,
                        "value": f.issue.value,
                        "bound": f.issue.bound,
                        "message": f.issue.message,
                        "skills": list(f.skills),
                        "where": list(f.where),
                    }
                    for f in c.findings
                ],
                "conditions": list(c.conditions),
            }
        )
    return {
        "file": report.file,
        "combinations": combos,
        "unsafe": report.unsafe,
        "base": key_parameters(report.base, MotionConfig()),
        "motion_primitives": list(report.motion_primitives),
        "elapsed_s": report.elapsed_s,
    }
