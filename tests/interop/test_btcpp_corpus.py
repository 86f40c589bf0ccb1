"""The corpus harness (benchmarks/btcpp_corpus.py) on a small fixed sample of BT.CPP's and
Nav2's files: each is loaded by BT.CPP itself and imported here, ticks the same under
scripted stubs, and motiontree's export of it ticks the same in BT.CPP. The whole corpus is
the benchmark (``python benchmarks/btcpp_corpus.py``, docs/interop.md "The corpus")."""

from __future__ import annotations

import pytest

pytest.importorskip("behaviortreepy", reason="the real BT.CPP v4 runtime (dev extra)")

from benchmarks.btcpp_corpus import SAMPLE, run


def test_the_sample_ticks_the_same_in_both_runtimes_and_after_the_export() -> None:
    results = run(list(SAMPLE))
    assert [r.file for r in results if not r.btcpp_loads] == []
    bad = {
        r.file: (r.our_error, r.diff)
        for r in results
        if not (r.imports and r.ticks_identical and r.export_identical)
    }
    assert bad == {}
