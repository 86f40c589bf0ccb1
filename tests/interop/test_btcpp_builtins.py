"""Every BT.CPP 4.x built-in node motiontree imports, ticked in BT.CPP itself
(``behaviortreepy``, ``tick_exactly_once``) and in motiontree under the same scripted leaves
(``L0`` ... as in test_btcpp_runtime.py): per tick the root status and the leaves' ticks
and halts must be equal, for every script. Scripts (``Script``, ``ScriptCondition``, the
``_skipIf`` ... attributes) read and write the blackboard on the way.

Not here, and why (docs/interop.md "BT.CPP's own nodes"): ``Sleep``, ``Delay`` and
``Timeout`` count wall time in BT.CPP (only their cases that no clock decides are compared);
``TryCatch`` (BT.CPP 4.10) and the alias ``SequenceStar`` are not in this behaviortreepy;
``ManualSelector`` is refused (interactive)."""

from __future__ import annotations

import itertools

import pytest

from .test_btcpp_runtime import doc, import_ours, run_btcpp, run_ours, short

pytest.importorskip("behaviortreepy", reason="the real BT.CPP v4 runtime (dev extra)")

S, F, R = "SUCCESS", "FAILURE", "RUNNING"
#: scripts of two leaves: every pair of these
SCRIPTS = ([S], [F], [R, S], [R, F], [S, F, R], [F, R, S])


def _both(body: str, scripts: dict[str, list[str]], ticks: int = 6) -> tuple[list[str], list[str]]:
    """Both traces; a run that raises ends with ``ERROR`` (the tick it raised in)."""
    xml = doc(body)
    out = []
    for runner in ("btcpp", "ours"):
        trace: list[str] = []
        for n in range(1, ticks + 1):  # re-run from the start, one tick more each time
            try:
                if runner == "btcpp":
                    got = short(run_btcpp(xml, scripts, n))
                else:
                    tree, log, _ = import_ours(xml, scripts)
                    got = short(run_ours(tree, log, n))
            except Exception:
                trace.append("ERROR")
                break
            trace = got
        out.append(trace)
    return out[0], out[1]


CASES = {
    "AlwaysSuccess": "<Sequence><AlwaysSuccess/><L0/><AlwaysFailure/></Sequence>",
    "AlwaysFailure": "<Fallback><AlwaysFailure/><L0/><L1/></Fallback>",
    "Sequence": "<Sequence><L0/><L1/></Sequence>",
    "Fallback": "<Fallback><L0/><L1/></Fallback>",
    "ReactiveSequence": "<ReactiveSequence><L0/><L1/></ReactiveSequence>",
    "ReactiveFallback": "<ReactiveFallback><L0/><L1/></ReactiveFallback>",
    "SequenceWithMemory": "<SequenceWithMemory><L0/><L1/></SequenceWithMemory>",
    "AsyncSequence": "<AsyncSequence><L0/><L1/></AsyncSequence>",
    "AsyncFallback": "<AsyncFallback><L0/><L1/></AsyncFallback>",
    "IfThenElse3": "<IfThenElse><L0/><L1/><AlwaysFailure/></IfThenElse>",
    "IfThenElse2": "<IfThenElse><L0/><L1/></IfThenElse>",
    "WhileDoElse3": "<WhileDoElse><L0/><L1/><AlwaysSuccess/></WhileDoElse>",
    "WhileDoElse2": "<WhileDoElse><L0/><L1/></WhileDoElse>",
    "Parallel": '<Parallel success_count="1" failure_count="2"><L0/><L1/></Parallel>',
    "Parallel-1": '<Parallel success_count="-1" failure_count="-1"><L0/><L1/></Parallel>',
    "ParallelAll": '<ParallelAll max_failures="1"><L0/><L1/></ParallelAll>',
    "ParallelAll2": '<ParallelAll max_failures="2"><L0/><L1/></ParallelAll>',
    "Inverter": "<Sequence><Inverter><L0/></Inverter><L1/></Sequence>",
    "ForceSuccess": "<Sequence><ForceSuccess><L0/></ForceSuccess><L1/></Sequence>",
    "ForceFailure": "<Fallback><ForceFailure><L0/></ForceFailure><L1/></Fallback>",
    "KeepRunningUntilFailure": "<KeepRunningUntilFailure><L0/></KeepRunningUntilFailure>",
    "RunOnce": "<Sequence><RunOnce><L0/></RunOnce><L1/></Sequence>",
    "RunOnceNoSkip": '<Sequence><RunOnce then_skip="false"><L0/></RunOnce><L1/></Sequence>',
    "RetryUntilSuccessful": '<RetryUntilSuccessful num_attempts="3"><L0/></RetryUntilSuccessful>',
    "Repeat": '<Repeat num_cycles="3"><L0/></Repeat>',
    "RepeatBlackboard": (
        '<Sequence><Script code="n:=2"/><Repeat num_cycles="{n}"><L0/></Repeat></Sequence>'
    ),
    "Timeout": '<Timeout msec="100000"><L0/></Timeout>',
    "Precondition": (
        '<Sequence><Script code="k:=1"/><Precondition if="k==1" else="FAILURE"><L0/>'
        '</Precondition><Precondition if="k==2" else="SUCCESS"><L1/></Precondition></Sequence>'
    ),
    "PreconditionDefaultElse": (  # no else: BT.CPP's default FAILURE
        '<Sequence><Script code="k:=1"/><Fallback><Precondition if="k==2"><L0/>'
        "</Precondition><L1/></Fallback></Sequence>"
    ),
    "Sleep0": '<Sequence><Sleep msec="0"/><L0/></Sequence>',
    "SetBlackboard": (
        '<Sequence><SetBlackboard output_key="v" value="3"/><ScriptCondition code="v == 3"/>'
        "<L0/></Sequence>"
    ),
    "SetBlackboardCopy": (
        '<Sequence><Script code="v:=1"/><SetBlackboard output_key="w" value="{v}"/>'
        '<ScriptCondition code="w == 1"/><L0/></Sequence>'
    ),
    "UnsetBlackboard": (
        '<Sequence><Script code="v:=1"/><UnsetBlackboard key="v"/><L0/>'
        '<ScriptCondition code="v == 1"/></Sequence>'
    ),
    "ScriptCondition": (
        '<Sequence><Script code="c:=0"/><ReactiveSequence><L0/><Script code="c+=1"/>'
        '<ScriptCondition code="c &lt; 3"/><L1/></ReactiveSequence></Sequence>'
    ),
    "Switch2": (
        '<Sequence><Script code="v:=\'2\'"/><Switch2 variable="{v}" case_1="1" '
        'case_2="2"><L0/><L1/><AlwaysFailure/></Switch2></Sequence>'
    ),
    "Switch3": (
        '<Sequence><Script code="v:=7"/><Switch3 variable="{v}" case_1="1" case_2="2" '
        'case_3="3"><AlwaysFailure/><AlwaysFailure/><AlwaysFailure/><L0/></Switch3></Sequence>'
    ),
    "Switch4": (
        '<Switch4 variable="3" case_1="1" case_2="2" case_3="3.0" case_4="4">'
        "<L1/><L1/><L0/><L1/><L1/></Switch4>"
    ),
    "Switch5": (
        '<Switch5 variable="e" case_1="a" case_2="b" case_3="c" case_4="d" case_5="e">'
        "<L1/><L1/><L1/><L1/><L0/><L1/></Switch5>"
    ),
    "Switch6": (
        '<Switch6 variable="x" case_1="a" case_2="b" case_3="c" case_4="d" case_5="e" '
        'case_6="f"><L1/><L1/><L1/><L1/><L1/><L1/><L0/></Switch6>'
    ),
    "LoopInt": (
        '<Sequence><LoopInt queue="1;2;3" value="{x}"><Sequence><ScriptCondition '
        'code="x != 2"/><L0/></Sequence></LoopInt><L1/></Sequence>'
    ),
    "LoopDouble": (
        '<LoopDouble queue="0.5;1.5" value="{x}"><Sequence><ScriptCondition code="x &gt; 1"/>'
        "<L0/></Sequence></LoopDouble>"
    ),
    "LoopString": (
        '<LoopString queue="a;b;c" value="{x}"><Sequence><ScriptCondition code="x != \'b\'"/>'
        "<L0/></Sequence></LoopString>"
    ),
    "LoopBool": (
        '<LoopBool queue="true;false" value="{x}" if_empty="FAILURE"><Sequence>'
        '<ScriptCondition code="x"/><L0/></Sequence></LoopBool>'
    ),
    "LoopIntBlackboard": (
        '<Sequence><Script code="q:=\'4;5\'"/><LoopInt queue="{q}" value="{x}">'
        "<L0/></LoopInt></Sequence>"
    ),
    "SubTreePorts": (
        '<Sequence><Script code="a:=1"/><SubTree ID="Sub" p="{a}" lit="5"/><L1/>'
        '<ScriptCondition code="a == 6"/></Sequence></BehaviorTree><BehaviorTree ID="Sub">'
        "<Sequence><Script code=\"p := p + 5; r := lit .. 'x'\"/><L0/></Sequence>"
    ),
    "SubTreeLiteralQueue": (  # a SubTree's literal port is a string-typed entry: no queue
        '<Sequence><L1/><SubTree ID="Sub" queue="1;2"/></Sequence></BehaviorTree>'
        '<BehaviorTree ID="Sub"><LoopInt queue="{queue}" value="{x}"><L0/></LoopInt>'
    ),
    "SubTreeAutoremap": (
        '<Sequence><Script code="a:=1"/><SubTree ID="Sub" _autoremap="true"/>'
        '<ScriptCondition code="a == 2"/><L1/></Sequence></BehaviorTree><BehaviorTree ID="Sub">'
        '<Sequence><L0/><Script code="a += 1; own := 3"/></Sequence>'
    ),
    "SubTreeScoped": (
        '<Sequence><Script code="a:=1"/><SubTree ID="Sub"/><ScriptCondition code="a == 1"/>'
        '<L1/></Sequence></BehaviorTree><BehaviorTree ID="Sub">'
        '<Sequence><L0/><Script code="a := 5"/></Sequence>'
    ),
}

#: BT.CPP's pre/post-condition attributes, with the leaves' scripts deciding
SCRIPTED = {
    "_skipIf": (
        '<Sequence><Script code="s:=0"/><L0 _skipIf="s == 1"/><Script code="s:=1"/><L1/></Sequence>'
    ),
    "_skipIf_every": '<Sequence><L0 _skipIf="true"/><L1 _skipIf="true"/></Sequence>',
    "_successIf": '<Sequence><Script code="s:=1"/><L0 _successIf="s == 1"/><L1/></Sequence>',
    "_failureIf": '<Fallback><Script code="s:=1" _failureIf="false"/><L0 _failureIf="s==1"/>'
    "<L1/></Fallback>",
    "_while": (
        '<Sequence><Script code="w:=0"/><ReactiveSequence><L1/><Script code="w+=1"/>'
        '<L0 _while="w &lt; 3"/></ReactiveSequence></Sequence>'
    ),
    "_onSuccess_onFailure_post": (
        '<Sequence><Script code="ok:=0; ko:=0; n:=0"/><Fallback><L0 _onSuccess="ok+=1" '
        '_onFailure="ko+=1" _post="n+=1"/><ScriptCondition code="ko == n"/></Fallback>'
        '<L1 _post="n+=1"/><ScriptCondition code="ok + ko + 1 == n"/></Sequence>'
    ),
    "_onHalted": (
        '<Sequence><Script code="h:=0"/><ReactiveFallback><L1/><L0 _onHalted="h+=1"/>'
        '</ReactiveFallback><ScriptCondition code="h == 0"/></Sequence>'
    ),
    "_skipIf_on_control": (
        '<Sequence><Script code="k:=0"/><Sequence _skipIf="k == 1"><L0/><Script code="k:=1"/>'
        "</Sequence><L1/></Sequence>"
    ),
    "_while_on_control": (
        '<Sequence><Script code="w:=0"/><ReactiveSequence><Script code="w+=1"/>'
        '<Sequence _while="w &lt; 4"><L0/><L1/></Sequence></ReactiveSequence></Sequence>'
    ),
}


@pytest.mark.parametrize("name", sorted({**CASES, **SCRIPTED}))
def test_a_builtin_ticks_as_in_btcpp(name: str) -> None:
    body = {**CASES, **SCRIPTED}[name]
    for s0, s1 in itertools.product(SCRIPTS, repeat=2):
        theirs, ours = _both(body, {"L0": s0, "L1": s1})
        assert ours == theirs, (s0, s1)
