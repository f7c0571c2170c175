"""The node kinds of the task language: each declared once, here, and read by every stage.

A :class:`NodeKind` says what the parser, the builder, the validator, the formatter, the JSON Schema and the
language server need to know about one kind: its keyword, its AST class, its argument, options and children,
whether it takes robot time, its documentation. The compile function (AST -> py_trees) is registered from
:mod:`skilldsl.compiler` (core kinds) or carried by the declaration (plugins), so that this package does not
import py_trees.

Decorator-shaped kinds - ``keyword[(argument)] { child }``, in YAML ``{keyword: argument, child: NODE}`` - need
nothing but their declaration and a compile function: the ``.task`` grammar reads them with one rule, whose
KIND terminal lists the core ones (``python -m skilldsl.lang.parser_tables`` writes it from this table; a
plugin's keyword is turned into KIND by the parser's error handler), and building, checking, printing and the
schema follow from the declaration.
The other core kinds (composites, parallel, switch, guard, learn, the leaves) have their own grammar rules and
functions in each stage, looked up by keyword; their declarations still name their options, children and
documentation. A plugin adds a kind with :func:`add_node_kind`::

    add_node_kind(NodeKind("throttle", Throttle, Argument("seconds", "seconds"), compile=compile_throttle))

Kinds must be added before the tasks that use them are parsed (a plugin registered through its entry point
is; a module named by a task file's ``import`` is imported after its file was parsed, too late for a kind).
"""

from __future__ import annotations

import inspect
import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from skilldsl.lang import ast

#: How many children a kind takes.
CHILDREN = ("none", "one", "many", "cases")
#: Types of a kind's argument: a robot-clock duration, a whole count (optionally ``forever``), any expression.
ARGUMENT_TYPES = ("seconds", "count", "expr")


@dataclass(frozen=True)
class Argument:
    """The value in parentheses after a decorator's keyword (in YAML: the value of its kind key).

    ``field`` is the AST attribute it fills; ``type`` one of :data:`ARGUMENT_TYPES`; ``what`` names it in
    messages (``the delay``); ``positive`` refuses 0 (a duration); ``forever`` accepts the word ``forever``
    instead of a count (the AST's ``forever`` flag is set)."""

    field: str
    type: str = "expr"
    what: str = ""
    positive: bool = False
    forever: bool = False


#: Directions of a blackboard port: read, written, or both.
PORT_DIRECTIONS = ast.PORT_DIRECTIONS


@dataclass(frozen=True)
class Port:
    """A blackboard entry a node of a kind reads (``in``) or writes (``out``), as BehaviorTree.CPP's
    ``providedPorts()`` declares them: ``check`` follows them to find reads of unset entries and mistyped
    writes, and hover shows them.

    ``field`` is the AST attribute naming the entries (a name, or assignments :class:`~skilldsl.lang.ast.Option`
    whose names are the entries and whose values are written); without one, the entries are those of the
    declaration the node names (``of``: ``policy`` outputs, ``subtree`` ports, ``action`` output ports)."""

    name: str
    direction: str
    type: str = "any"
    field: str = ""
    of: str = ""
    doc: str = ""

    def __post_init__(self):
        if self.direction not in PORT_DIRECTIONS:
            raise ValueError(f"direction of port '{self.name}' must be one of {PORT_DIRECTIONS}")

    @property
    def text(self) -> str:
        return f"{self.direction} {self.name}: {self.type}" + (f" ({self.doc})" if self.doc else "")


@dataclass(frozen=True)
class NodeKind:
    """One node kind of both syntaxes.

    ``children``: one of :data:`CHILDREN`. ``options``: the YAML keys besides the kind key (``"*"``: any name,
    call arguments). ``long_running``: whether the node takes robot time itself (a reactive composite takes
    at most one such child). ``doc``: what hover and completion show (default: the AST class's docstring).
    ``compile``: ``fn(compiler, node) -> py_trees behaviour`` for a plugin's kind; core kinds register theirs
    with :func:`set_compiler`. ``check``: ``fn(validator, node, checker)``, checks beyond the declaration's, made
    when its argument is given (a :class:`~skilldsl.lang.validate_tree.TreeValidator`, whose ``r`` reports, and
    a :class:`~skilldsl.lang.expressions.TypeChecker`)."""

    keyword: str
    node: type[ast.TreeNode]
    argument: Argument | None = None
    children: str = "one"
    options: tuple[str, ...] = ("child", "children")
    long_running: bool = False
    doc: str = ""
    compile: Callable[[Any, ast.TreeNode], Any] | None = None
    check: Callable[[Any, ast.TreeNode, Any], None] | None = None
    #: the blackboard entries its nodes read or write besides the ``bb.`` reads of their expressions
    ports: tuple[Port, ...] = ()
    #: decorator-shaped: the generic grammar rule, builder, checks, printers and schema serve it
    generic: bool = field(default=True, repr=False)

    def __post_init__(self):
        if self.children not in CHILDREN:
            raise ValueError(f"children of node kind '{self.keyword}' must be one of {CHILDREN}")
        if self.argument is not None and self.argument.type not in ARGUMENT_TYPES:
            raise ValueError(f"argument type of node kind '{self.keyword}' must be one of {ARGUMENT_TYPES}")

    @property
    def documentation(self) -> str:
        text = self.doc or inspect.cleandoc(self.node.__doc__ or "")
        ports = "".join(f"\n- `{port.text}`" for port in self.ports)
        return f"{text}\n\nBlackboard ports:{ports}" if ports else text

    @property
    def signature(self) -> str:
        """How it is written in a .task file: ``delay(seconds) { child }``."""
        argument = f"({self.argument.field})" if self.argument is not None else ""
        body = {"none": "", "one": " { child }", "many": " { children }", "cases": " { cases }"}[self.children]
        return f"{self.keyword}{argument}{body}"


def _core(keyword, node, children="none", options=(), long_running=False, ports=()) -> NodeKind:
    return NodeKind(keyword, node, children=children, options=options, long_running=long_running, ports=ports,
                    generic=False)


def _decorator(keyword, node, argument=None) -> NodeKind:
    return NodeKind(keyword, node, argument)


_COUNT = {"type": "count", "forever": True}
_KINDS: dict[str, NodeKind] = {k.keyword: k for k in (
    _core("sequence", ast.Sequence, "many", ("name", "children")),
    _core("fallback", ast.Fallback, "many", ("name", "children")),
    _core("parallel", ast.Parallel, "many", ("name", "children", "success", "failure")),
    _core("switch", ast.Switch, "cases", ("cases", "default")),
    _decorator("retry", ast.Retry, Argument("times", what="the count of retry", **_COUNT)),
    _decorator("repeat", ast.Repeat, Argument("times", what="the count of repeat", **_COUNT)),
    _decorator("timeout", ast.Timeout, Argument("seconds", "seconds", "the timeout", positive=True)),
    _decorator("invert", ast.Invert),
    _decorator("force_success", ast.ForceSuccess),
    _decorator("force_failure", ast.ForceFailure),
    _decorator("delay", ast.Delay, Argument("seconds", "seconds", "the delay")),
    _decorator("run_once", ast.RunOnce),
    _decorator("keep_running_until_failure", ast.KeepRunningUntilFailure),
    _decorator("cooldown", ast.Cooldown, Argument("seconds", "seconds", "the cooldown", positive=True)),
    _core("guard", ast.Guard, "one", ("child", "children")),
    _core("learn", ast.Learn, "one", ("child", "children", "relabel", "point"),
          ports=(Port("outputs", "in", "number", of="policy", doc="with relabel none, read when the child succeeds"),)),
    _core("condition", ast.Condition),
    _core("skill", ast.SkillCall, options=("*",), long_running=True),
    _core("gripper", ast.Gripper, long_running=True),
    _core("home", ast.MoveHome, options=("duration",), long_running=True),
    _core("wait", ast.Wait, long_running=True),
    _core("look", ast.Look),
    NodeKind("look_from", ast.LookFrom, Argument("pose", what="the observation pose"), children="none", options=(),
             long_running=True, check=lambda validator, node, checker: checker.check(node.pose, "pose",
                                                                                     "the pose of look_from")),
    _core("set", ast.SetBlackboard, options=("value",),
          ports=(Port("key", "out", field="key", doc="the entry assigned"),
                 Port("more", "out", field="more", doc="the further entries assigned, in order"))),
    _core("predict", ast.Predict, ports=(Port("outputs", "out", "number", of="policy", doc="one entry each"),)),
    # long-running unless registered otherwise
    _core("action", ast.ActionCall, options=("*",),
          ports=(Port("inputs", "in", of="action", doc="the action's input ports, any expression, read at run time"),
                 Port("outputs", "out", of="action", doc="the action's output ports, `port = bb.entry`"))),
    # as long-running as its body
    _core("subtree", ast.SubtreeCall, options=("*",),
          ports=(Port("ports", "inout", of="subtree", doc="the subtree's ports, `port = bb.entry`"),)),
)}
_VIEW = MappingProxyType(_KINDS)
_BY_TYPE: dict[type, NodeKind] = {k.node: k for k in _KINDS.values()}
#: compile functions of the core kinds, keyword -> fn(compiler, node) (filled by skilldsl.compiler)
_COMPILERS: dict[str, Callable] = {}


def add_node_kind(kind: NodeKind) -> None:
    """Add ``kind`` to the language (a plugin's decorator). Its keyword must be new, its AST class a
    :class:`~skilldsl.lang.ast.Decorator` (or a leaf, with ``children="none"``) with a ``compile`` function.
    Tasks parsed afterwards may use it in both syntaxes."""
    if not isinstance(kind, NodeKind):
        raise TypeError(f"add_node_kind takes a NodeKind, not {type(kind).__name__}")
    if kind.keyword in _KINDS or not kind.keyword.isidentifier() or kind.keyword.startswith("_"):
        raise ValueError(f"node kind '{kind.keyword}' already exists or is not a plain name")
    if not kind.generic or kind.children not in ("none", "one") or kind.compile is None:
        raise ValueError(f"node kind '{kind.keyword}' must be decorator-shaped (children none or one) with a "
                         "compile function")
    if not set(kind.options) <= {"child", "children"} or (kind.children == "none" and kind.options):
        raise ValueError(f"node kind '{kind.keyword}': a decorator-shaped kind takes its child (options child, "
                         "children) and one argument, no other options")
    if kind.node in _BY_TYPE:
        raise ValueError(f"AST class {kind.node.__name__} already belongs to node kind "
                         f"'{_BY_TYPE[kind.node].keyword}'")
    _KINDS[kind.keyword] = kind
    _BY_TYPE[kind.node] = kind


def remove_node_kind(keyword: str) -> None:
    """Take a kind added by :func:`add_node_kind` out again (for tests and plugin unloading)."""
    kind = _KINDS.get(keyword)
    if kind is None or kind.compile is None:
        raise ValueError(f"'{keyword}' is not a node kind added by a plugin")
    del _KINDS[keyword], _BY_TYPE[kind.node]


def set_compiler(keyword: str, function: Callable) -> None:
    """Register the compile function of core kind ``keyword`` (called by :mod:`skilldsl.compiler`)."""
    if keyword not in _KINDS:
        raise KeyError(f"no node kind '{keyword}'")
    _COMPILERS[keyword] = function


def compiler_of(kind: NodeKind) -> Callable | None:
    return kind.compile or _COMPILERS.get(kind.keyword)


def node_kinds() -> MappingProxyType[str, NodeKind]:
    """Every node kind, keyword -> declaration (a read-only view), core kinds first in the documented order."""
    return _VIEW


def keywords() -> tuple[str, ...]:
    return tuple(_KINDS)


def get(keyword: str) -> NodeKind | None:
    """The kind of ``keyword``; an unknown one (or a plugin's) is looked for among the plugins' kinds first."""
    kind = _KINDS.get(keyword)
    if kind is None or keyword in _FROM_PLUGINS:
        _adopt_plugin_kinds()
        kind = _KINDS.get(keyword)
    return kind


def kind_of_node(node: ast.TreeNode) -> NodeKind | None:
    """The declaration of ``node``'s kind (None for a class that belongs to none, a plugin's included)."""
    kind = _BY_TYPE.get(type(node))
    if kind is None or kind.keyword in _FROM_PLUGINS:
        _adopt_plugin_kinds()
        kind = _BY_TYPE.get(type(node))
    return kind


#: keywords of the kinds taken in from plugins (:func:`_adopt_plugin_kinds`)
_FROM_PLUGINS: set[str] = set()


def _adopt_plugin_kinds() -> None:
    """Take in the node kinds the installed plugins bring (:mod:`skilldsl.plugins` loads them once), and
    drop those of plugins removed since. A kind that cannot be one is left out with a warning naming it."""
    from skilldsl import plugins

    offered = plugins.node_kinds()
    for keyword in _FROM_PLUGINS - offered.keys():
        remove_node_kind(keyword)
        _FROM_PLUGINS.discard(keyword)
    for keyword, kind in offered.items():
        if keyword in _FROM_PLUGINS:
            continue
        try:
            add_node_kind(kind)
        except (TypeError, ValueError) as error:
            logging.getLogger("skilldsl.plugins").warning("node kind '%s' of a plugin left out: %s", keyword, error)
            continue
        _FROM_PLUGINS.add(keyword)


def kind_of(node: ast.TreeNode) -> str:
    """The keyword of a node (``sequence``, ``retry``, ``skill`` ...)."""
    kind = _BY_TYPE.get(type(node))
    return kind.keyword if kind is not None else type(node).__name__.lower()
