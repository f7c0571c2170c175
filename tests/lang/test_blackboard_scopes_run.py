"""Blackboard scopes at run time on the kinematic robot (issue 12): ports remapped through two subtree levels,
autoremap against an own scope, entry defaults, input ports given expressions, action output ports, and a
mistyped write that only shows at run time failing its node with its location."""

from __future__ import annotations

import numpy as np
import pytest
from lang_helpers import COUNT_SUBTREE, blackboard_writes, run_traced

from skilldsl import nodes
from skilldsl.lang.registry import register_action, unregister


def run(tmp_path, text):
    result, events, path = run_traced(tmp_path, text)
    return result, blackboard_writes(events), path


DEPTH_TWO = """task t

blackboard {
    picks: number = 0
    where: vector
}

""" + COUNT_SUBTREE + """
subtree twice(inout total: number, out at: vector) {
    sequence memory {
        subtree count(n = bb.total, last = bb.at)
        subtree count(n = bb.total, step = 10)
    }
}

tree {
    sequence memory {
        subtree twice(total = bb.picks, at = bb.where)
        condition bb.picks == 11 and bb.where.x == 1
    }
}
"""


def test_ports_remap_through_two_levels_and_other_names_stay_in_the_instance(tmp_path):
    result, writes, _ = run(tmp_path, DEPTH_TWO)
    assert result.status == "SUCCESS"
    assert writes == [
        ("/picks", 0),  # the entry's default, when the run starts
        ("/count@1/mine", 5), ("/picks", 1.0), ("/where", [1.0, 5.0, 0.0]),  # count -> twice -> the task
        ("/count@2/mine", 5), ("/picks", 11.0), ("/count@2/last", [11.0, 5.0, 0.0]),  # `last` unconnected
    ]


SCOPES = """task t

subtree note(out result: number) SCOPE {
    sequence memory {
        set bb.seen = 1
        set bb.result = 2
    }
}

tree {
    sequence memory {
        set bb.seen = 0
        subtree note(result = bb.got)
        condition bb.got == 2
    }
}
"""


@pytest.mark.parametrize("scope, seen_key", [("scoped", "/note@1/seen"), ("autoremap", "/seen")])
def test_autoremap_maps_every_other_name_to_the_callers_entry(tmp_path, scope, seen_key):
    result, writes, _ = run(tmp_path, SCOPES.replace("SCOPE", scope))
    assert result.status == "SUCCESS"
    assert writes == [("/seen", 0), (seen_key, 1), ("/got", 2)]


def test_a_subtree_without_ports_shares_its_callers_blackboard_as_before(tmp_path):
    result, writes, _ = run(tmp_path, SCOPES.replace("(out result: number) SCOPE", "()").replace(
        "subtree note(result = bb.got)", "subtree note()").replace("bb.got == 2", "bb.result == 2"))
    assert result.status == "SUCCESS" and writes == [("/seen", 0), ("/seen", 1), ("/result", 2)]


def test_an_input_port_reads_its_expression_in_the_callers_scope(tmp_path):
    """``m + bb.base`` is read in ``outer``'s scope: its parameter ``m``, and ``bb.base`` autoremapped to the
    task's entry."""
    text = """task t

subtree scaled(in x: number, in k: number = 3, out y: number) {
    set bb.y = bb.x * bb.k
}

subtree outer(m: number, out z: number) autoremap {
    subtree scaled(x = m + bb.base, y = bb.z)
}

tree {
    sequence memory {
        set bb.base = 1
        subtree outer(m = 4, z = bb.out)
        condition bb.out == 15
    }
}
"""
    result, writes, _ = run(tmp_path, text)
    assert result.status == "SUCCESS" and writes[-1] == ("/out", 15)


def test_a_mistyped_write_found_at_run_time_fails_the_node_with_its_location(tmp_path):
    text = """task t

blackboard {
    n: number = 0
}

subtree s(out o: number) {
    sequence memory {
        set bb.tmp = "x"
        set bb.o = bb.tmp
    }
}

tree {
    subtree s(o = bb.n)
}
"""
    result, writes, path = run(tmp_path, text)
    assert result.status == "FAILURE"
    assert result.outcomes[-1].message == f"{path}:10:9: bb.n is a number, but the value written is a string"
    assert ("/n", "x") not in writes


def test_a_post_action_in_a_scoped_subtree_writes_the_connected_entry(tmp_path):
    text = """task t

subtree s(out done: bool) {
    @on_success(bb.done = true)
    condition true
}

tree {
    sequence memory {
        subtree s(done = bb.finished)
        condition bb.finished
    }
}
"""
    result, writes, _ = run(tmp_path, text)
    assert result.status == "SUCCESS" and writes == [("/finished", True)]


@pytest.fixture
def detect():
    def found_it(robot, found, value, near=None):
        offset = near.read() if near is not None else np.zeros(3)
        found.write(np.array([0.1, 0.2, 0.3]) + offset if value == "vector" else "nowhere")
        return True

    register_action("detect", {"value": "string"}, factory=nodes.action_from_function(found_it),
                    outputs={"found": "vector"}, inputs={"near": "vector"}, required=["value"], long_running=False)
    yield
    unregister("detect")


@pytest.mark.parametrize("value, status", [("vector", "SUCCESS"), ("text", "FAILURE")])
def test_an_action_writes_its_output_port_with_the_entrys_type(tmp_path, detect, value, status):
    text = f"""task t

blackboard {{
    spot: vector
}}

tree {{
    sequence memory {{
        action detect(value = "{value}", found = bb.spot)
        condition bb.spot.z > 0.25
    }}
}}
"""
    result, writes, path = run(tmp_path, text)
    assert result.status == status
    if status == "SUCCESS":
        assert writes == [("/spot", [0.1, 0.2, 0.3])]
    else:
        assert result.outcomes[-1].message == f"{path}:9:9: bb.spot is a vector, but the value written is a string"


def test_an_action_output_port_is_checked_against_the_entry(tmp_path, detect):
    from lang_helpers import diagnostics

    text = """task t

blackboard {
    spot: number
}

tree {
    action detect(value = "v", found = bb.spot)
}
"""
    (diagnostic,) = diagnostics(text, "task", tmp_path)
    assert (diagnostic.span.line, diagnostic.span.column, diagnostic.message) == (
        8, 40, "output port 'found' is a vector, but bb.spot is a number")


def test_an_action_input_port_reads_its_expression_when_the_action_runs(tmp_path, detect):
    text = """task t

tree {
    sequence memory {
        set bb.base = (1, 0, 0)
        action detect(value = "vector", near = bb.base * 2, found = bb.spot)
    }
}
"""
    result, writes, _ = run(tmp_path, text)
    assert result.status == "SUCCESS" and writes[-1] == ("/spot", [2.1, 0.2, 0.3])


def test_an_action_input_port_is_typed_and_read_in_order(tmp_path, detect):
    from lang_helpers import diagnostics

    text = """task t

blackboard {
    base: vector
}

tree {
    action detect(value = "v", near = bb.base.x)
}
"""
    found = [(d.span.line, d.span.column, d.message) for d in diagnostics(text, "task", tmp_path)]
    assert found == [(8, 39, "argument 'near' must be a vector, not a number"),
                     (8, 39, "bb.base is read before anything writes it")]
