"""The ``.task`` front end: Lark parse of ``grammar/skilltask.lark`` -> raw document -> AST.

The transformer maps each declaration and node of the grammar to the mapping the YAML form would have
(``sequence memory { a b }`` -> ``{sequence: memory, children: [a, b]}``), so one builder serves both.
"""

from __future__ import annotations

from lark import Token, v_args
from lark.exceptions import UnexpectedInput, UnexpectedToken, VisitError

from skilldsl.lang import ast, kinds
from skilldsl.lang.brackets import match_brackets
from skilldsl.lang.errors import Diagnostic, Reporter
from skilldsl.lang.raw import RawList, RawMap, RawScalar
from skilldsl.lang.syntax import (
    MAX_NESTING,
    ExpressionTransformer,
    Positions,
    literal_error,
    number_literal,
    parser,
    syntax_diagnostic,
    unescape,
)

_SECTIONS = {
    "param_decl": "params",
    "marker_decl": "markers",
    "skill_decl": "skills",
    "policy_decl": "policies",
    "subtree_decl": "subtrees",
}


class _Kwarg:
    def __init__(self, name: Token, value, span):
        self.name, self.value, self.span = name, value, span


@v_args(meta=True)
class TaskTransformer(ExpressionTransformer):
    """Builds the raw document of a ``.task`` file (expressions become AST nodes right away)."""

    def __init__(self, positions: Positions, reporter: Reporter):
        super().__init__(positions)
        self.reporter = reporter

    def _tok(self, token: Token | None) -> RawScalar | None:
        if token is None:
            return None
        return RawScalar(str(token), self.positions.token_span(token))

    # ----------------------------------------------------------------------------- declarations
    def start(self, meta, items):
        doc = RawMap(span=self._s(meta) or ast.Span(self.positions.path, 1, 1))
        sections: dict[str, RawMap] = {}
        for kind, key, value, span in items:
            if kind in _SECTIONS:
                name = _SECTIONS[kind]
                if name not in sections:
                    sections[name] = RawMap(span=span)
                    doc.add(name, sections[name], span)
                sections[name].add(key, value, span)
            else:
                doc.add(kind, value, span)
        return doc

    def task_decl(self, meta, children):
        return ("task", None, self._tok(children[0]), self._s(meta))

    def include_decl(self, meta, children):
        token = children[0]
        return ("include", None, ast.String(unescape(str(token)), span=self.positions.token_span(token)),
                self._s(meta))

    def import_decl(self, meta, children):
        module = ".".join(str(c) for c in children)
        return ("import", None, RawScalar(module, self._s(meta)), self._s(meta))

    def param_decl(self, meta, children):
        name, value, span = children[0]
        return ("param_decl", name, value, span)

    def param(self, meta, children):
        name, type_name, default = children
        value = RawMap(span=self._s(meta)).add("type", self._tok(type_name), self.positions.token_span(type_name))
        if default is not None:
            value.add("default", default, default.span)
        return (str(name), value, self.positions.token_span(name))

    def marker_decl(self, meta, children):
        name, marker_id = children
        span = self.positions.token_span(marker_id)
        return ("marker_decl", str(name), RawScalar(number_literal(str(marker_id), span), span),
                self.positions.token_span(name))

    def skill_decl(self, meta, children):
        return ("skill_decl", str(children[0]), children[1], self.positions.token_span(children[0]))

    def policy_decl(self, meta, children):
        return ("policy_decl", str(children[0]), children[1], self.positions.token_span(children[0]))

    def blackboard_decl(self, meta, entries):
        declared = RawMap(span=self._s(meta))
        for name, value, span in entries:
            declared.add(name, value, span)
        return ("blackboard", None, declared, self._s(meta))

    def subtree_decl(self, meta, children):
        name, *params, scope, body = children
        value = RawMap(span=self._s(meta))
        declared = RawMap(span=self._s(meta))
        for item in params:
            if item is not None:
                declared.add(item[0], item[1], item[2])
        value.add("params", declared, self._s(meta))
        if scope is not None:
            value.add("scope", self._tok(scope), self.positions.token_span(scope))
        value.add("tree", _single(body), body.span)
        return ("subtree_decl", str(name), value, self.positions.token_span(name))

    def subtree_param(self, meta, children):
        port, (name, value, span) = children
        if port is not None:  # `in obj: marker`: as YAML's `obj: {type: marker, port: in}`
            value.add("port", self._tok(port), self.positions.token_span(port))
        return name, value, span

    def tree_decl(self, meta, children):
        return ("tree", None, _single(children[0]), self._s(meta))

    def block(self, meta, entries):
        block = RawMap(span=self._s(meta))
        for key, value in entries:
            block.add(str(key), value, self.positions.token_span(key))
        return block

    def entry(self, meta, children):
        return (children[0], children[1])

    # ----------------------------------------------------------------------------------- nodes
    def body(self, meta, nodes):
        return RawList(list(nodes), self._s(meta))

    def _node(self, meta, kind: str, value, kind_span=None) -> RawMap:
        span = self._s(meta)
        return RawMap(span=span).add(kind, value, kind_span or span)

    def _args(self, node: RawMap, args, first_positional: bool, what: str):
        """Adds keyword arguments as entries; returns the positional ones."""
        positional = []
        for arg in args or ():
            if isinstance(arg, _Kwarg):
                node.add(str(arg.name), arg.value, self.positions.token_span(arg.name))
            else:
                positional.append(arg)
        if positional and not first_positional:
            self.reporter.error(f"arguments of {what} must be named (name = value)", positional[0].span)
        return positional

    def _children(self, node: RawMap, body: RawList, single: bool) -> RawMap:
        if single and len(body.items) == 1:
            node.add("child", body.items[0], body.span)
        elif single and not body.items:
            pass
        else:
            node.add("children", body, body.span)
        return node

    def composite(self, meta, children):
        kind, mode, label, body = children
        node = self._node(meta, str(kind), self._tok(mode), self.positions.token_span(kind))
        if label is not None:
            node.add("name", self.string(meta, [label]), self.positions.token_span(label))
        return self._children(node, body, single=False)

    def parallel(self, meta, children):
        policy, args, label, body = children
        node = self._node(meta, "parallel", self._tok(policy))
        self._args(node, args, False, "parallel")
        if label is not None:
            node.add("name", self.string(meta, [label]), self.positions.token_span(label))
        return self._children(node, body, single=False)

    def switch(self, meta, children):
        variable, *cases, default = children
        node = self._node(meta, "switch", variable)
        node.add("cases", RawList(list(cases), self._s(meta)), self._s(meta))
        if default is not None:
            node.add("default", default[0], default[1])
        return node

    def case(self, meta, children):
        value, body = children
        return RawMap(span=self._s(meta)).add("case", value, value.span).add("child", _single(body), body.span)

    def default_case(self, meta, children):
        return _single(children[0]), self._s(meta)

    def decorator(self, meta, children):
        kind, args, body = children
        node = RawMap(span=self._s(meta))
        positional = [a for a in (args or ()) if not isinstance(a, _Kwarg)]
        node.add(str(kind), _one(positional, self._s(meta)), self.positions.token_span(kind))
        self._args(node, [a for a in (args or ()) if isinstance(a, _Kwarg)], True, str(kind))
        return self._children(node, body, single=True) if body is not None else node

    def guard(self, meta, children):
        args, body = children
        node = RawMap(span=self._s(meta))
        positional = [a for a in (args or ()) if not isinstance(a, _Kwarg)]
        if args is None and len(body.items) == 2:
            node.add("guard", body.items[0], self._s(meta))
            node.add("child", body.items[1], body.span)
            return node
        node.add("guard", _one(positional, self._s(meta)), self._s(meta))
        self._args(node, [a for a in (args or ()) if isinstance(a, _Kwarg)], True, "guard")
        return self._children(node, body, single=True)

    def learn(self, meta, children):
        policy, args, body = children
        node = self._node(meta, "learn", self._tok(policy))
        self._args(node, args, False, "learn")
        return self._children(node, body, single=True)

    def condition(self, meta, children):
        return self._node(meta, "condition", children[0])

    def _named_leaf(self, meta, kind: str, name, args=None) -> RawMap:
        node = self._node(meta, kind, self._tok(name))
        self._args(node, args, False, kind)
        return node

    def skill_call(self, meta, children):
        return self._named_leaf(meta, "skill", children[0], children[1])

    def gripper(self, meta, children):
        return self._named_leaf(meta, "gripper", children[0])

    def predict(self, meta, children):
        return self._named_leaf(meta, "predict", children[0])

    def action(self, meta, children):
        return self._named_leaf(meta, "action", children[0], children[1])

    def subtree_call(self, meta, children):
        return self._named_leaf(meta, "subtree", children[0], children[1])

    def home(self, meta, children):
        node = self._node(meta, "home", RawScalar(None, self._s(meta)))
        self._args(node, children[0], False, "home")
        return node

    def wait(self, meta, children):
        node = RawMap(span=self._s(meta))
        positional = [a for a in children[0] if not isinstance(a, _Kwarg)]
        node.add("wait", _one(positional, self._s(meta)), self._s(meta))
        self._args(node, [a for a in children[0] if isinstance(a, _Kwarg)], True, "wait")
        return node

    def look(self, meta, children):
        node = RawMap(span=self._s(meta))
        positional = [a for a in (children[0] or ()) if not isinstance(a, _Kwarg)]
        node.add("look", RawList(positional, self._s(meta)) if children[0] else RawScalar(None, self._s(meta)),
                 self._s(meta))
        self._args(node, [a for a in (children[0] or ()) if isinstance(a, _Kwarg)], True, "look")
        return node

    def set(self, meta, children):
        if len(children) == 1:  # set bb.name = value
            name, value = children[0]
            node = self._node(meta, "set", self._tok(name))
            node.add("value", value, value.span)
            return node
        assignments = RawMap(span=self._s(meta))  # set bb.a = 1, bb.b = 2: as YAML's set: {a: 1, b: 2}
        for name, value in children:
            assignments.add(str(name), value, self.positions.token_span(name))
        return self._node(meta, "set", assignments)

    def hooked_node(self, meta, children):
        *hooks, node = children
        if isinstance(node, RawMap):
            for name, value, span in hooks:
                node.add(f"_{name}", value, span)
        return node

    def hook(self, meta, children):
        name, *values = children
        if not values:   # a bare annotation: @break
            return str(name), RawScalar(None, self.positions.token_span(name)), self.positions.token_span(name)
        if isinstance(values[0], tuple):  # assignments: as YAML's `_on_success: {done: true}`
            assignments = RawMap(span=self._s(meta))
            for key, value in values:
                assignments.add(str(key), value, self.positions.token_span(key))
            values = [assignments]
        return str(name), values[0], self.positions.token_span(name)

    def assignment(self, meta, children):
        return children[0], children[1]

    def args(self, meta, children):
        return [c for c in children if c is not None]

    def kwarg(self, meta, children):
        return _Kwarg(children[0], children[1], self._s(meta))


def _single(body: RawList):
    return body.items[0] if len(body.items) == 1 else body


def _one(positional: list, span):
    if not positional:
        return RawScalar(None, span)
    return positional[0] if len(positional) == 1 else RawList(positional, span)


def parse_task_text(text: str, path: str, reporter: Reporter) -> RawMap | None:
    """The raw document of ``.task`` source ``text``; None (with a diagnostic) on a syntax error."""
    positions = Positions(path)
    brackets = match_brackets(text, MAX_NESTING)
    if brackets.too_deep is not None:
        reporter.error(f"nesting deeper than {MAX_NESTING} levels", ast.Span(path, *brackets.too_deep))
        return None
    for message, line, column in brackets.errors:
        reporter.error(message, ast.Span(path, line, column))
    errors: list[tuple[int, Diagnostic]] = []

    stuck: list[tuple] = [()]

    def recover(error: UnexpectedInput) -> bool:
        """Note the error and go on. An error inside a bracket error's region, on the line of the previous
        one, or where the parser has not moved since the previous one, is a consequence: not reported."""
        if _read_as_kind(error):
            return True
        line, column = getattr(error, "line", 1) or 1, getattr(error, "column", 1) or 1
        interactive = getattr(error, "interactive_parser", None)
        state = tuple(interactive.parser_state.state_stack) if interactive is not None else ()
        consequence = brackets.in_doubt(line, column) or (errors and errors[-1][0] == line) or state == stuck[0]
        stuck[0] = state
        if not consequence:
            errors.append((line, syntax_diagnostic(error, positions, text)))  # now: recovery moves the parser
        if len(errors) >= MAX_SYNTAX_ERRORS or getattr(getattr(error, "token", None), "type", "") == "$END":
            return False
        if isinstance(error, UnexpectedToken):
            _insert_missing(error)
        return True

    try:
        tree = parser().parse(brackets.text, start="start", on_error=recover)
        if not errors and not brackets.errors:
            return TaskTransformer(positions, reporter).transform(tree)
    except UnexpectedInput as error:
        recover(error)
    except RecursionError:
        reporter.error("input too deeply nested", ast.Span(path, 1, 1))
    except VisitError as error:
        if isinstance(error.orig_exc, RecursionError):
            reporter.error("input too deeply nested", ast.Span(path, 1, 1))
        elif literal_error(error) is not None:
            reporter.error(literal_error(error).message, literal_error(error).span)
        else:
            raise
    for _, d in errors:
        reporter.error(d.message, d.span, d.hint)
    return None


#: Syntax errors reported before giving up on a file.
MAX_SYNTAX_ERRORS = 20
#: Tokens tried, in order, as the missing one before an unexpected token (a name after `gripper`, ...).
_PLACEHOLDERS = (("NAME", "_"), ("NUMBER", "0"), ("STRING", '""'), ("RPAR", ")"), ("RSQB", "]"),
                 ("COMMA", ","), ("EQUAL", "="))


def _read_as_kind(error: UnexpectedInput) -> bool:
    """Where a node may start, a name that is the keyword of a decorator-shaped node kind (delay, retry, a
    plugin's ...) is fed to the parser as that kind (the grammar's KIND): not an error."""
    token = getattr(error, "token", None)
    if not isinstance(error, UnexpectedToken) or token.type != "NAME":
        return False
    kind = kinds.get(str(token))
    if kind is None or not kind.generic or "KIND" not in error.interactive_parser.choices():
        return False
    try:
        error.interactive_parser.feed_token(Token.new_borrow_pos("KIND", str(token), token))
    except UnexpectedInput:
        return False
    return True


def _insert_missing(error: UnexpectedToken) -> None:
    """Feed the parser one placeholder token that lets the unexpected one through, if there is one; else
    the unexpected token is dropped (Lark's resumption skips it)."""
    parser_now = error.interactive_parser
    accepted = parser_now.accepts()
    for kind, text in _PLACEHOLDERS:
        if kind not in accepted:
            continue
        trial = parser_now.copy()
        placeholder = Token.new_borrow_pos(kind, text, error.token)
        try:
            trial.feed_token(placeholder)
            trial.feed_token(error.token)
        except UnexpectedInput:
            continue
        parser_now.feed_token(placeholder)
        parser_now.feed_token(error.token)
        return
