"""Blackboard entries and ports as ``check`` sees them: declared, written before they are read, typed.

The tree is walked in the order it is written, each subtree call expanded where it is (as the compiler
expands it), with one :class:`_Board` per blackboard: the task's, and one per instance of a scoped subtree.
The rules (docs/language.md, "Blackboard entries and ports"):

- a task that declares a ``blackboard`` block declares every entry of its blackboard: reading or writing
  any other there is an error;
- an entry declared without a default, and in a scoped subtree every entry of its own (an output port its
  call leaves unconnected, a name that is no port), must be written before it is read, in the order the
  tree is written: a write in an earlier branch counts, run or not; a node's post-actions come after its
  children;
- a write of a value whose type is known must have the entry's declared type;
- a subtree's input ports are read-only.

A node's own reads and writes come from its expressions and from the ports its kind declares
(:class:`skilldsl.lang.kinds.Port`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from skilldsl.lang import ast
from skilldsl.lang.errors import Reporter
from skilldsl.lang.expressions import ANY, Scope, TypeChecker
from skilldsl.lang.kinds import kind_of_node
from skilldsl.lang.registry import ActionSpec


@dataclass
class _Board:
    """One blackboard: the task's (``subtree`` None) or a scoped subtree instance's, whose ``arguments`` are
    its call's (port name -> expression)."""

    declared: dict[str, ast.Param] | None
    written: set[str] = field(default_factory=set)
    subtree: ast.Subtree | None = None
    arguments: dict[str, ast.Expr] = field(default_factory=dict)
    parent: _Board | None = None

    def port(self, name: str) -> ast.Param | None:
        return next((p for p in self.subtree.ports if p.name == name), None) if self.subtree else None


@dataclass(frozen=True)
class _Entry:
    """Where a ``bb.`` name of some board ends up: entry ``name`` of ``board`` (None: the value of an input
    port's expression), of type ``type`` (None: unknown)."""

    board: _Board | None
    name: str
    type: str | None
    needs_write: bool = False


class BlackboardChecker:
    """Checks the blackboard accesses of a task's tree (see the module doc); reports to ``reporter``."""

    def __init__(self, task: ast.Task, scope: Scope, reporter: Reporter, registered: dict[str, ActionSpec]):
        self.task, self.scope, self.r, self.actions = task, scope, reporter, registered
        self._silent = Reporter()  # types are inferred here; their errors are the validator's
        self._unknown: set[tuple[int, str]] = set()  # (board, name) of the undeclared entries reported

    def check(self) -> None:
        if self.task.tree is None:
            return
        declared = {e.name: e for e in self.task.blackboard} if self.task.blackboard else None
        board = _Board(declared, {e.name for e in self.task.blackboard if e.default is not None})
        self._node(self.task.tree, board, self.scope, frozenset())

    # ------------------------------------------------------------------------------------- entries
    def _resolve(self, board: _Board, name: str) -> _Entry:
        port = board.port(name)
        if port is not None:
            argument = board.arguments.get(name)
            if isinstance(argument, ast.Blackboard):
                outer = self._resolve(board.parent, argument.name)
                return _Entry(outer.board, outer.name, port.type or outer.type, outer.needs_write)
            if argument is not None or port.port == "in":
                return _Entry(None, name, port.type or None)
            return _Entry(board, name, port.type or None, needs_write=True)  # unconnected: the instance's own
        if board.subtree is not None and board.subtree.scope == "autoremap":
            return self._resolve(board.parent, name)
        if board.subtree is not None:  # the instance's own entry: its blackboard starts empty
            return _Entry(board, name, None, needs_write=True)
        entry = board.declared.get(name) if board.declared is not None else None
        return _Entry(board, name, entry.type if entry is not None else None,
                      needs_write=entry is not None and entry.default is None)

    def _undeclared(self, entry: _Entry, span) -> bool:
        board = entry.board
        if board is None or board.declared is None or entry.name in board.declared:
            return False
        if (id(board), entry.name) not in self._unknown:  # once, where it is first named
            self._unknown.add((id(board), entry.name))
            self.r.unknown("blackboard entry", f"bb.{entry.name}", span, [f"bb.{n}" for n in board.declared])
        return True

    def _read(self, board: _Board, name: str, span) -> None:
        entry = self._resolve(board, name)
        if self._undeclared(entry, span):
            return
        if entry.needs_write and entry.name not in entry.board.written:
            self.r.error(f"bb.{name}{_remapped(name, entry)} is read before anything writes it", span,
                         "give it a default, or write it (set, a post-action, an output port) earlier in the tree")

    def _write(self, board: _Board, name: str, value_type: str | None, span) -> None:
        port = board.port(name)
        if port is not None and port.port == "in":
            self.r.error(f"bb.{name} is an input port of subtree '{board.subtree.name}': it cannot be written",
                         span, f"declare it 'inout {name}' or 'out {name}'")
            return
        entry = self._resolve(board, name)
        if self._undeclared(entry, span):
            return
        if entry.type and value_type not in (None, ANY, entry.type):
            self.r.error(f"bb.{name} is a {entry.type}, not a {value_type}", span)
        if entry.board is not None:
            entry.board.written.add(entry.name)

    # --------------------------------------------------------------------------------------- nodes
    def _reads(self, expr: ast.Node | None, board: _Board) -> None:
        for node in expr.walk() if expr is not None else ():
            if isinstance(node, ast.Blackboard):
                self._read(board, node.name, node.span)

    def _type(self, expr: ast.Expr, scope: Scope) -> str | None:
        return TypeChecker(scope, self._silent).infer(expr)

    def _node(self, node: ast.TreeNode | None, board: _Board, scope: Scope, calling: frozenset[str]) -> None:
        if node is None:
            return
        for hook in node.hooks:
            self._reads(hook.condition, board)
        if isinstance(node, ast.SubtreeCall):
            self._call(node, board, scope, calling)
        elif isinstance(node, ast.Learn):
            self._reads(node.point, board)
            self._node(node.child, board, scope, calling)
        else:
            for expr in self._expressions(node):
                self._reads(expr, board)
            for child in node.children_nodes():
                if isinstance(child, ast.TreeNode):
                    self._node(child, board, scope, calling)
        self._ports(node, board, scope)
        for hook in node.hooks:
            for option in hook.assignments:
                self._reads(option.value, board)
                self._write(board, option.name, self._type(option.value, scope), option.span)

    def _expressions(self, node: ast.TreeNode) -> list[ast.Node]:
        """What ``node`` reads itself: the expressions of its fields, but not of the fields its kind declares
        as ports, nor an action's output ports (the ports read and write them, in :meth:`_ports`)."""
        kind = kind_of_node(node)
        ports = {p.field for p in kind.ports if p.field} if kind is not None else set()
        spec = self.actions.get(node.action) if isinstance(node, ast.ActionCall) else None
        outputs = spec.outputs if spec is not None else {}
        found = []
        for item in dataclasses.fields(node):
            value = getattr(node, item.name)
            if item.name in ports or item.name == "hooks":
                continue
            found += [v for v in (value if isinstance(value, tuple) else (value,)) if isinstance(v, ast.Node)
                      and not isinstance(v, ast.TreeNode) and not (isinstance(v, ast.Option) and v.name in outputs)]
        return found

    def _ports(self, node: ast.TreeNode, board: _Board, scope: Scope) -> None:
        """The reads and writes of the ports ``node``'s kind declares (a subtree call's are its body's)."""
        kind = kind_of_node(node)
        for port in kind.ports if kind is not None else ():
            if port.field:
                for option in _named_entries(node, port.field):
                    self._reads(option.value, board)
                    if port.direction != "out":
                        self._read(board, option.name, option.span)
                    if port.direction != "in":
                        written = self._type(option.value, scope) if option.value is not None else None
                        self._write(board, option.name, written or (port.type if port.type != "any" else None),
                                    option.span)
            elif port.of == "policy":
                self._policy_port(node, port.direction, board)
            elif port.of == "action" and port.direction == "out":
                self._action_outputs(node, board)

    def _policy_port(self, node, direction: str, board: _Board) -> None:
        policy = self.task.policy(node.policy)
        if policy is None:
            return
        if direction == "out":  # predict: its inputs are read first
            for expr in policy.inputs:
                self._reads(expr, board)
            for name in policy.outputs:
                self._write(board, name, "number", node.span)
        elif node.relabel == "none":
            for name in policy.outputs:
                self._read(board, name, node.span)

    def _action_outputs(self, node: ast.ActionCall, board: _Board) -> None:
        spec = self.actions.get(node.action)
        outputs = spec.outputs if spec is not None else {}
        for option in node.args:
            if option.name in outputs and isinstance(option.value, ast.Blackboard):  # its type: the validator's
                self._write(board, option.value.name, None, option.value.span)

    def _call(self, node: ast.SubtreeCall, board: _Board, scope: Scope, calling: frozenset[str]) -> None:
        subtree = self.task.subtree(node.subtree)
        arguments = {option.name: option.value for option in node.args}
        for param in subtree.params if subtree is not None else ():
            argument = arguments.get(param.name)
            if param.port and isinstance(argument, ast.Blackboard):  # an alias: read or written in the body
                self._connect(board, param, argument)
            elif argument is not None:
                self._reads(argument, board)
        if subtree is None or subtree.body is None or node.subtree in calling:
            return  # unknown, or a cycle: reported by the validator
        entries = {p.name: p.type for p in subtree.ports if p.type} if subtree.scoped else scope.entries
        inner = Scope({**self.scope.params, **{p.name: p.type for p in subtree.params if p.port is None}},
                      self.scope.markers, self.scope.predicates, registry_complete=self.scope.registry_complete,
                      entries=entries)
        if subtree.scoped:
            ports = {p.name for p in subtree.ports}
            board = _Board(None, subtree=subtree, parent=board,
                           arguments={name: value for name, value in arguments.items() if name in ports})
        self._node(subtree.body, board, inner, calling | {node.subtree})

    def _connect(self, board: _Board, port: ast.Param, argument: ast.Blackboard) -> None:
        """A port connected to ``argument`` of the caller's ``board``: declared there, and writable if the
        port writes."""
        outer = board.port(argument.name)
        if port.port != "in" and outer is not None and outer.port == "in":
            self.r.error(f"{port.port} port '{port.name}' is connected to bb.{argument.name}, an input port of "
                         f"subtree '{board.subtree.name}': it cannot be written", argument.span)
            return
        self._undeclared(self._resolve(board, argument.name), argument.span)


def _named_entries(node: ast.TreeNode, field: str) -> list[ast.Option]:
    """The entries a port's field names: ``(name, value written or None)`` as Options, spans at the node."""
    value = getattr(node, field, None)
    if isinstance(node, ast.SetBlackboard) and field == "key":  # the first assignment: key and value apart
        return [ast.Option(node.key, node.value, span=node.span)]
    if isinstance(value, str | ast.Blackboard):  # an entry's name, or written as bb.name
        return [ast.Option(getattr(value, "name", value), None, span=getattr(value, "span", None) or node.span)]
    return [v for v in value if isinstance(v, ast.Option)] if isinstance(value, tuple) else []


def _remapped(name: str, entry: _Entry) -> str:
    return f" (remapped to bb.{entry.name})" if entry.name != name else ""
