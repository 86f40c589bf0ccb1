"""Hypothesis fuzzing of the sweep-spec loader: only :class:`SweepSpecError` escapes it.

The mutations start from the shipped specs (Table II, the regime map); see
tests/fuzz/test_fuzz_loaders.py for the mutator and the opt-in long run.
"""

from __future__ import annotations

import math
import random
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from motiontree.sweep import SweepSpecError
from motiontree.sweep.design import sweep_trials
from motiontree.sweep.loader import parse_sweep
from tests.fuzz.test_fuzz_loaders import FUZZ, YAML_TOKENS, load_or_typed_error, mutate

PISTON = Path(__file__).resolve().parents[2] / "src" / "motiontree" / "tasks" / "piston"
SPECS = [(PISTON / n).read_text(encoding="utf-8") for n in ("table2.yaml", "regime.yaml")]
TOKENS = [*YAML_TOKENS, "strata: ", "uniform: ", "linspace: ", "values: ", "params.", "-1", "0"]


def _load_and_list(text: str) -> None:
    sweep = parse_sweep(text, file=PISTON / "fuzz.yaml")
    cells = math.prod(len(f.levels()) for f in sweep.cell_factors())
    if cells * sweep.trials_per_cell <= 200:  # a few ms
        sweep_trials(sweep)  # a spec the loader took gives its trials, or a typed error


@FUZZ
@given(st.integers(0, 2**32 - 1), st.integers(1, 12), st.sampled_from([0, 1]))
def test_mutated_sweep_specs_never_escape_the_typed_error(seed: int, n: int, which: int) -> None:
    text = mutate(SPECS[which], random.Random(seed), TOKENS, n)
    load_or_typed_error(_load_and_list, text, typed=SweepSpecError)
