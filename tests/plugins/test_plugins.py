"""The plugin mechanism: what ``import`` activates, modules beside a task file, broken plugins, and each kind of
thing a plugin can add (actions, conditions, encoders, node kinds, cells, campaigns).

Plugins here are added from Python (the ``add_plugin`` fixture of conftest.py), each under a name of its own
test and removed after it, so that no test sees another's; tests/plugins/test_example_plugin.py installs a real
one through its entry point.
"""

from __future__ import annotations

import logging
import sys

import numpy as np
import py_trees
import pytest

import skilldsl
from skilldsl import api, plugins
from skilldsl.compiler.tree import compile_task
from skilldsl.encoders import Encoder, Rollout, available_encoders, encoder_class
from skilldsl.errors import UserError
from skilldsl.evaluation import Campaign, campaigns
from skilldsl.lang import ast, kinds
from skilldsl.lang.errors import TaskError
from skilldsl.lang.loader import load_task
from skilldsl.nodes import action_from_function
from skilldsl.robot.kinematic import KinematicRobot
from skilldsl.runtime.loop import run


def write(folder, name: str, text: str):
    path = folder / name
    path.write_text(text)
    return path


def messages(error: TaskError) -> list[tuple[int, int, str]]:
    return [(d.span.line, d.span.column, d.message) for d in error.diagnostics]


def test_a_task_sees_the_names_of_the_plugins_it_imports_and_no_others(add_plugin, tmp_path):
    waved = []

    def register(registry):
        registry.action("scope_wave", {"times": "number"}, factory=action_from_function(
            lambda robot, times: waved.append(times)), long_running=False)
        registry.condition("scope_ready", (), function=lambda env: True)

    add_plugin("scope_plugin", register)
    body = "tree { sequence memory {\n  condition scope_ready()\n  action scope_wave(times = 3)\n} }\n"
    result = skilldsl.run_task(write(tmp_path, "with.task", "task t\nimport scope_plugin\n" + body))
    assert (result.status, waved) == ("SUCCESS", [3])
    with pytest.raises(TaskError) as refused:
        load_task(write(tmp_path, "without.task", "task t\n" + body))
    assert messages(refused.value) == [(3, 13, "unknown function or predicate 'scope_ready'"),
                                       (4, 3, "unknown action 'scope_wave'")]


def test_two_imported_plugins_with_one_action_name_are_an_error_at_the_later_import(add_plugin, tmp_path):
    def register(registry):
        registry.action("shared_wave", {}, factory=action_from_function(lambda robot: None), long_running=False)

    add_plugin("first_waver", register)
    add_plugin("second_waver", register)
    text = "task t\nimport first_waver\nimport second_waver\ntree { action shared_wave() }\n"
    with pytest.raises(TaskError) as refused:
        load_task(write(tmp_path, "both.task", text))
    assert messages(refused.value) == [(3, 1, "action 'shared_wave' is registered by plugin 'first_waver' (line 2) "
                                              "and by 'second_waver': a call of it would be ambiguous")]
    one = skilldsl.run_task(write(tmp_path, "one.task", "task t\nimport second_waver\ntree { action shared_wave() }\n"))
    assert one.status == "SUCCESS"


def test_a_module_beside_the_task_file_is_a_plugin_without_the_python_path(add_plugin, tmp_path):
    write(tmp_path, "beside_plugin_q.py", "def register(registry):\n"
                                          "    registry.condition('beside_ready', (), function=lambda env: True)\n")
    add_plugin.forget("beside_plugin_q")
    path_before = list(sys.path)
    task = load_task(write(tmp_path, "t.task", "task t\nimport beside_plugin_q\ntree { condition beside_ready() }\n"))
    assert task.imports == (ast.Import("beside_plugin_q"),)
    assert sys.path == path_before
    assert skilldsl.run_task(task).status == "SUCCESS"


def test_an_untrusted_task_never_imports_what_lies_beside_it(tmp_path):
    write(tmp_path, "beside_untrusted_q.py", "raise SystemExit('imported')\n")
    with pytest.raises(TaskError) as refused:
        load_task(write(tmp_path, "t.task", "task t\nimport beside_untrusted_q\ntree { wait(1) }\n"), trusted=False)
    assert "not imported (--no-import)" in refused.value.diagnostics[0].message
    assert "beside_untrusted_q" not in sys.modules


def test_a_broken_plugin_is_a_diagnostic_that_names_it_and_the_others_still_load(add_plugin, tmp_path, caplog):
    def register(registry):
        raise RuntimeError("boom")

    add_plugin("broken_q", register)
    add_plugin("working_q", lambda registry: registry.condition("working_ready", ()))
    with pytest.raises(TaskError) as refused:
        load_task(write(tmp_path, "t.task", "task t\nimport broken_q\ntree { wait(1) }\n"))
    ((line, column, message),) = messages(refused.value)
    assert (line, column) == (2, 1)
    assert message.startswith("plugin 'broken_q' (added from Python) failed to load: RuntimeError: boom (at "
                              "test_plugins.py:")
    with caplog.at_level(logging.WARNING, logger="skilldsl.plugins"):
        working = [plugin.name for plugin in plugins.load_all()]
    assert "working_q" in working and "broken_q" not in working
    assert load_task(write(tmp_path, "ok.task", "task t\nimport working_q\ntree { condition working_ready() }\n"))


def test_an_invalid_signature_breaks_only_its_plugin(add_plugin, tmp_path):
    add_plugin("bad_type_q", lambda registry: registry.action("paint", {"colour": "colour"}))
    with pytest.raises(TaskError) as refused:
        load_task(write(tmp_path, "t.task", "task t\nimport bad_type_q\ntree { action paint(colour = 1) }\n"))
    assert messages(refused.value) == [(2, 1, "plugin 'bad_type_q' (added from Python) failed to load: ValueError: "
                                              "paint: unknown type 'colour' (types: number, vector, pose, marker, "
                                              "string, bool)")]


def test_references_are_imported_when_first_used(add_plugin, tmp_path, monkeypatch):
    write(tmp_path, "lazy_leaves_q.py", "from skilldsl.nodes import action_from_function\n"
                                        "make = action_from_function(lambda robot: True)\n")
    monkeypatch.syspath_prepend(str(tmp_path))

    def register(registry):
        registry.action("lazy_go", {}, factory="lazy_leaves_q:make", long_running=False)
        registry.action("lazy_missing", {}, factory="no_such_module_q:make", long_running=False)

    add_plugin("lazy_q", register)
    task = load_task(write(tmp_path, "t.task", "task t\nimport lazy_q\ntree { action lazy_go() }\n"))
    assert "lazy_leaves_q" not in sys.modules
    assert skilldsl.run_task(task).status == "SUCCESS"
    missing = load_task(write(tmp_path, "m.task", "task t\nimport lazy_q\ntree { action lazy_missing() }\n"))
    with pytest.raises(UserError, match="plugin 'lazy_q': no_such_module_q:make cannot be loaded: "
                                        "ModuleNotFoundError: No module named 'no_such_module_q'"):
        api.compile(missing)


class HalfWay(Encoder):
    """Goes half way to the goal and stays there: easy to tell from any real encoder."""

    name = "half_way_q"

    def __init__(self, dt: float = 0.02, smoothing_s: float = 0.0):
        super().__init__(dt=dt, smoothing_s=smoothing_s)

    def _fit(self, states, demos):
        pass

    def _generate(self, start, goal, duration, dt, **params):
        t = np.arange(0.0, (duration or self.mean_duration_) + dt / 2, dt)
        return Rollout(t, np.tile(start + (goal - start) / 2, (len(t), 1)), t / t[-1])


def test_a_plugin_encoder_serves_every_skill_folder(add_plugin):
    add_plugin("encoder_q", lambda registry: registry.encoder(HalfWay))
    assert encoder_class("half_way_q") is HalfWay
    assert "half_way_q" in available_encoders() and available_encoders()[:2] == ["dmp", "rdmp"]
    add_plugin("encoder_again_q", lambda registry: registry.encoder(HalfWay))
    with pytest.raises(plugins.PluginError, match="encoder 'half_way_q' is registered by plugin 'encoder_q'"):
        plugins.load_plugin("encoder_again_q")


class Twice(ast.Decorator):
    """A plugin's decorator: its child must succeed twice."""


class Beacon(ast.Leaf):
    """A plugin's leaf that succeeds at once."""


def test_a_plugin_node_kind_compiles_and_runs_from_a_task_file(add_plugin, tmp_path):
    def register(registry):
        registry.node_kind(kinds.NodeKind("twice", Twice, compile=lambda compiler, node: py_trees.decorators.Repeat(
            "twice", compiler.node(node.child), num_success=2)))
        registry.add_node_kind(kinds.NodeKind("beacon", Beacon, children="none", options=(),
                                              compile=lambda compiler, node: py_trees.behaviours.Success("beacon")))

    add_plugin("kinds_q", register)
    compiled = compile_task(load_task(write(tmp_path, "t.task", "task t\ntree {\n    twice { beacon }\n}\n")))
    assert isinstance(compiled.root, py_trees.decorators.Repeat) and compiled.root.children[0].name == "beacon"
    result = run(compiled.tree, compiled.context(KinematicRobot()), tick_hz=50, max_time=1)
    assert (result.status, result.ticks) == ("SUCCESS", 2)
    plugins.remove_plugin("kinds_q")
    with pytest.raises(TaskError, match="twice"):
        load_task(write(tmp_path, "t.task", "task t\ntree {\n    twice { beacon }\n}\n"))


def test_a_plugin_scorer_is_named_by_scenes_with_the_options_it_declares(add_plugin, tmp_path):
    from skilldsl.hyperparameters import Param
    from skilldsl.scenes.file import load_scene_file
    from skilldsl.scenes.fixtures import ComponentSpec

    add_plugin("scorer_q", lambda registry: registry.scorer("ticks_within", "no_module:Nothing",
                                                           options=(Param("limit", ("int",), low=1),)))
    scene = write(tmp_path, "scene.yaml", "scorer: {kind: ticks_within, limit: 5}\n")
    assert load_scene_file(scene).scorer == ComponentSpec("ticks_within", {"limit": 5})
    for text, where, message in (
            ("scorer: {kind: ticks_within, limit: 0}", "1:37", "scorer.limit: must be an integer >= 1, got 0"),
            ("scorer: {kind: ticks_within}", "1:9", "scorer: limit: missing"),
            ("scorer: {kind: ticks_within, limit: 2, top: a}", "1:40", "scorer.top: not an option"),
            ("scorer: nothing", "1:9", "scorer: unknown scorer 'nothing'")):
        with pytest.raises(UserError) as caught:
            load_scene_file(write(tmp_path, "bad.yaml", text + "\n"))
        assert f"bad.yaml:{where}: error: {message}" in str(caught.value), str(caught.value)


def test_a_plugin_campaign_is_offered_by_eval(add_plugin):
    campaign = Campaign("campaign_q", "a plugin's campaign", lambda target, settings: [], lambda spec: {},
                        lambda outcomes: {}, lambda summary: "", applies=lambda target: False)
    add_plugin("campaign_q", lambda registry: registry.campaign(campaign))
    listed = campaigns()
    assert listed["campaign_q"] is campaign
    assert {"generalisation", "task", "reproduction", "peg_ring", "wiping"} <= set(listed)


def test_the_plugin_package_imports_nothing_of_skilldsl_but_its_errors(monkeypatch):
    """What makes it safe for the language, encoders, compiler, api and evaluation to read from it: no cycle."""
    import importlib
    from pathlib import Path

    monkeypatch.syspath_prepend(str(Path(__file__).resolve().parents[1] / "architecture"))
    architecture = importlib.import_module("import_graph")   # tests/architecture/import_graph.py
    edges = architecture.graph(architecture.module_files())
    imported = {target for module, targets in edges.items() if module.startswith("skilldsl.plugins")
                for target in targets if not target.startswith("skilldsl.plugins")}
    assert imported == {"skilldsl.errors"}


def test_a_plugins_action_declares_blackboard_ports(add_plugin, tmp_path):
    def measure(robot, gain, scale, level):
        level.write(gain * scale.read())

    def register(registry):
        registry.action("port_measure", {"gain": "number"}, factory=action_from_function(measure),
                        inputs={"scale": "number"}, outputs={"level": "number"}, long_running=False)

    add_plugin("port_plugin_q", register)
    body = ("task t\nimport port_plugin_q\nblackboard { s: number = 2, level: number }\ntree { sequence memory {\n"
            "  action port_measure(gain = 3, scale = bb.s, level = bb.level)\n  condition bb.level == 6\n} }\n")
    assert skilldsl.run_task(write(tmp_path, "t.task", body)).status == "SUCCESS"
    with pytest.raises(TaskError) as refused:
        load_task(write(tmp_path, "bad.task", body.replace("level = bb.level", "level = 4")))
    assert messages(refused.value) == [(5, 55, "output port 'level' is connected to a blackboard entry, not a value"),
                                       (6, 13, "bb.level is read before anything writes it")]
