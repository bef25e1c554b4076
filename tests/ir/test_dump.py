"""Text and DOT dumps (docs/ir.md, "Text form")."""

from hypothesis import given, settings
from irkit import Builder, random_dags

from apacc.ir import graph as ir
from apacc.ir.dump import dump_dot, dump_text

SPAN = ir.Span("arm.apl", 3, 5, 3, 20, "w[1]")


def golden_graph():
    b = Builder()
    x = b.inp("q[1]")
    c = ir.add_node(b.g, "const", value=0.4318, name="a[2]", span=SPAN)
    m = b.const(17.4, opaque=True, name="m[2]")
    p = ir.add_node(b.g, "mul", (x, c), span=SPAN)
    s = b.add(p, b.neg(m))
    b.out("tau[1]", s)
    b.const(-1.0)
    return b.g


GOLDEN = """\
%0 = input "q[1]"
%1 = const 0.4318 (a[2])                  ; arm.apl:3:5  w[1]
%2 = const 17.4 opaque (m[2])
%3 = mul %0, %1                           ; arm.apl:3:5  w[1]
%4 = neg %2
%5 = add %3, %4
%6 = output "tau[1]" %5
%7 = const -1.0
"""


def test_dump_text_golden():
    assert dump_text(golden_graph()) == GOLDEN


def test_dump_dot_shape():
    dot = dump_dot(golden_graph())
    assert dot.startswith('digraph "apacc_ir" {')
    assert dot.rstrip().endswith("}")
    assert 'n2 [label="m[2]=17.4", shape="box", style="dashed"];' in dot
    assert "n0 -> n3;" in dot and "n5 -> n6;" in dot
    assert dot.count("->") == golden_graph().number_of_edges()
    assert 'tooltip="arm.apl:3:5 w[1]"' in dot


@settings(max_examples=40, deadline=None)
@given(random_dags())
def test_dumps_are_deterministic_and_complete(g):
    text = dump_text(g)
    assert text == dump_text(g.copy())
    assert len(text.splitlines()) == g.number_of_nodes()
    assert dump_dot(g) == dump_dot(g.copy())
