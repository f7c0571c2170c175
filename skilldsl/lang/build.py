"""Raw document (from either front end) -> :class:`skilldsl.lang.ast.Task`, reporting structural errors.

Structural means what the shape of the document decides: unknown sections, node kinds and option names
(never silently ignored), missing or ill-typed values, wrong child counts of decorators. Name resolution
and types are checked afterwards by :mod:`skilldsl.lang.validate`.
"""

from __future__ import annotations

import re
from dataclasses import replace

from skilldsl.lang import ast
from skilldsl.lang import kinds as node_kinds
from skilldsl.lang.build_nodes import build_hooks, build_node
from skilldsl.lang.errors import Reporter
from skilldsl.lang.expressions import parse_expression
from skilldsl.lang.raw import RawList, RawMap, RawScalar, span_of

SECTIONS = ("task", "include", "import", "params", "markers", "blackboard", "skills", "subtrees", "policies",
            "tree")
SKILL_KEYS = ("path", "encoder", "hyperparameters", "params")
POLICY_KEYS = ("inputs", "outputs", "hyperparameters", "data", "predict_with")
#: Deepest tree nesting accepted.
MAX_DEPTH = 100
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_MODULE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*\Z")


class Builder:
    """Converts one raw document into a Task; every problem goes to ``reporter``."""

    def __init__(self, reporter: Reporter, path: str):
        self.r, self.path = reporter, path

    # ---------------------------------------------------------------------------------- values
    def name(self, raw, what: str) -> str | None:
        """An identifier written as a YAML string, a grammar name or a string literal."""
        value = raw.value if isinstance(raw, RawScalar | ast.String) else getattr(raw, "name", None)
        if isinstance(raw, ast.Blackboard | ast.Call | ast.Method):
            value = None
        if isinstance(value, str) and _IDENT.match(value):
            return value
        self.r.error(f"{what} must be a name", span_of(raw))
        return None

    def text(self, raw, what: str) -> str | None:
        if isinstance(raw, RawScalar | ast.String) and isinstance(raw.value, str):
            return raw.value
        self.r.error(f"{what} must be a string", span_of(raw))
        return None

    def integer(self, raw, what: str) -> int | None:
        value = raw.value if isinstance(raw, RawScalar | ast.Number) else None
        if isinstance(value, int) and not isinstance(value, bool) and value >= 0:
            return value
        self.r.error(f"{what} must be a non-negative integer", span_of(raw))
        return None

    def expr(self, raw, what: str) -> ast.Expr | None:
        if isinstance(raw, ast.Expr):
            return raw
        if isinstance(raw, RawList):
            items = [self.expr(item, what) for item in raw.items]
            return ast.ListExpr(tuple(i for i in items if i is not None), span=raw.span)
        if isinstance(raw, RawScalar):
            value = raw.value
            if isinstance(value, bool):
                return ast.Bool(value, span=raw.span)
            if isinstance(value, int | float):
                return ast.Number(value, span=raw.span)
            if isinstance(value, str):
                return parse_expression(value, self.r, raw.span)
        self.r.error(f"{what} must be an expression", span_of(raw))
        return None

    def mapping(self, raw, what: str) -> RawMap | None:
        if isinstance(raw, RawMap):
            return raw
        if isinstance(raw, RawScalar) and raw.value is None:
            return RawMap(span=raw.span)
        self.r.error(f"{what} must be a mapping", span_of(raw))
        return None

    def items(self, raw, what: str) -> list:
        if isinstance(raw, RawList):
            return raw.items
        if isinstance(raw, ast.ListExpr):
            return list(raw.items)
        if isinstance(raw, RawScalar) and raw.value is None:
            return []
        return [raw]

    def options(self, raw, what: str) -> tuple[ast.Option, ...]:
        block = self.mapping(raw, what)
        if block is None:
            return ()
        options = []
        seen: set[str] = set()
        for e in block.entries:
            if e.key in seen:
                self.r.error(f"duplicate {what} '{e.key}'", e.key_span)
            seen.add(e.key)
            if not self.valid_key(e, f"a {what}"):
                continue
            value = self.expr(e.value, f"{what} '{e.key}'")
            if value is not None:
                options.append(ast.Option(e.key, value, span=e.key_span))
        return tuple(options)

    def valid_key(self, entry, what: str) -> bool:
        """Whether a mapping key that declares a name is an identifier (reported when not)."""
        if _IDENT.match(entry.key):
            return True
        self.r.error(f"{entry.key!r} is not a valid name for {what} (letters, digits and _)", entry.key_span)
        return False

    def check_keys(self, block: RawMap, allowed, what: str) -> None:
        seen: set[str] = set()
        for e in block.entries:
            if e.key in seen:
                self.r.error(f"duplicate key '{e.key}' in {what}", e.key_span)
            seen.add(e.key)
            if e.key not in allowed:
                self.r.unknown(f"key of {what}", e.key, e.key_span, allowed)

    # ------------------------------------------------------------------------------- document
    def task(self, doc) -> ast.Task | None:
        if not isinstance(doc, RawMap):
            self.r.error("a task file is a mapping with 'task' and 'tree'", span_of(doc))
            return None
        if not doc.entries:
            self.r.error("empty task file: expected 'task' and 'tree' (or declarations to include)", doc.span)
        sections: dict[str, list] = {}
        for e in doc.entries:
            if e.key not in SECTIONS:
                self.r.unknown("section", e.key, e.key_span, SECTIONS)
                continue
            if e.key in sections and e.key not in ("include", "import"):
                self.r.error(f"duplicate section '{e.key}'", e.key_span)
                continue
            sections.setdefault(e.key, []).append(e)
        name = None
        if "task" in sections:
            name = self.name(sections["task"][0].value, "the task name")
        tree = None
        if "tree" in sections:
            tree = self.node(sections["tree"][0].value, 0)
        return ast.Task(
            name=name or "",
            params=self.params(self._section(sections, "params")),
            markers=self.markers(self._section(sections, "markers")),
            skills=self.declarations(self._section(sections, "skills"), self.skill),
            subtrees=self.declarations(self._section(sections, "subtrees"), self.subtree),
            policies=self.declarations(self._section(sections, "policies"), self.policy),
            includes=self.includes(sections.get("include", [])),
            imports=self.imports(sections.get("import", [])),
            blackboard=self.params(self._section(sections, "blackboard"), "blackboard entry"),
            tree=tree,
            path=self.path,
            span=doc.span,
        )

    def _section(self, sections, key) -> RawMap | None:
        if key not in sections:
            return None
        return self.mapping(sections[key][0].value, f"'{key}'")

    def includes(self, entries) -> tuple[ast.Include, ...]:
        out = []
        for e in entries:
            for item in self.items(e.value, "include"):
                path = self.text(item, "an include")
                if path is not None:
                    out.append(ast.Include(path, span=span_of(item) or e.key_span))
        return tuple(out)

    def imports(self, entries) -> tuple[ast.Import, ...]:
        out = []
        for e in entries:
            for item in self.items(e.value, "import"):
                module = self.text(item, "an import")
                if module is not None and not _MODULE.match(module):
                    self.r.error(f"'{module}' is not a Python module name", span_of(item) or e.key_span)
                elif module is not None:
                    out.append(ast.Import(module, span=span_of(item) or e.key_span))
        return tuple(out)

    def params(self, block: RawMap | None, what: str = "parameter", ports: bool = False) -> tuple[ast.Param, ...]:
        """Typed declarations ``name: type`` or ``name: {type: T, default: EXPR}`` (of a subtree, ``ports``:
        with an optional ``port: in|out|inout``); ``what`` names them in messages."""
        if block is None:
            return ()
        out = []
        for e in block.entries:
            if not self.valid_key(e, f"a {what}"):
                continue
            spec = e.value
            if isinstance(spec, RawScalar) and isinstance(spec.value, str):
                spec = RawMap(span=spec.span).add("type", spec, spec.span)
            spec = self.mapping(spec, f"{what} '{e.key}'")
            if spec is None:
                continue
            self.check_keys(spec, ("type", "default", "port") if ports else ("type", "default"), f"{what} '{e.key}'")
            fields = {f.key: f for f in spec.entries}
            type_name = None
            if "type" not in fields:
                self.r.error(f"{what} '{e.key}' needs a type", e.key_span,
                             "one of: " + ", ".join(ast.PARAM_TYPES))
            else:
                type_name = self.name(fields["type"].value, "a parameter type")
                if type_name is not None and type_name not in ast.PARAM_TYPES:
                    self.r.unknown("parameter type", type_name, span_of(fields["type"].value), ast.PARAM_TYPES)
                    type_name = None
            default = self.expr(fields["default"].value, "a default") if "default" in fields else None
            port = self._port(fields["port"].value) if "port" in fields else None
            out.append(ast.Param(e.key, type_name or "", default, port, span=e.key_span))
        return tuple(out)

    def _port(self, raw) -> str | None:
        direction = self.name(raw, "a port direction")
        if direction is not None and direction not in ast.PORT_DIRECTIONS:
            self.r.unknown("port direction", direction, span_of(raw), ast.PORT_DIRECTIONS)
            return None
        return direction

    def markers(self, block: RawMap | None) -> tuple[ast.Marker, ...]:
        out = []
        for e in block.entries if block else ():
            if not self.valid_key(e, "a marker"):
                continue
            marker_id = self.integer(e.value, f"the id of marker '{e.key}'")
            if marker_id is not None:
                out.append(ast.Marker(e.key, marker_id, span=e.key_span))
        return tuple(out)

    def declarations(self, block: RawMap | None, build) -> tuple:
        out = []
        for e in block.entries if block else ():
            if not self.valid_key(e, "a declaration"):
                continue
            spec = self.mapping(e.value, f"'{e.key}'")
            if spec is not None:
                out.append(build(e.key, spec, e.key_span))
        return tuple(out)

    def skill(self, name: str, spec: RawMap, span) -> ast.Skill:
        self.check_keys(spec, SKILL_KEYS, f"skill '{name}'")
        fields = {f.key: f.value for f in spec.entries}
        path = None
        if "path" in fields:
            path = self.text(fields["path"], "a skill path")
        else:
            self.r.error(f"skill '{name}' needs a path (its skill folder)", span)
        encoder = self.name(fields["encoder"], "an encoder") if "encoder" in fields else None
        return ast.Skill(
            name, path or "", encoder,
            self.options(fields["hyperparameters"], "hyperparameter") if "hyperparameters" in fields else (),
            self.options(fields["params"], "skill parameter") if "params" in fields else (),
            span=span, encoder_span=span_of(fields["encoder"]) if "encoder" in fields else None,
        )

    def subtree(self, name: str, spec: RawMap, span) -> ast.Subtree:
        self.check_keys(spec, ("params", "scope", "tree"), f"subtree '{name}'")
        fields = {f.key: f.value for f in spec.entries}
        params = self.params(self.mapping(fields["params"], "subtree parameters"), ports=True) \
            if "params" in fields else ()
        scope = self.name(fields["scope"], "a subtree scope") if "scope" in fields else None
        if scope is not None and scope not in ast.SUBTREE_SCOPES:
            self.r.unknown("subtree scope", scope, span_of(fields["scope"]), ast.SUBTREE_SCOPES)
            scope = None
        body = self.node(fields["tree"], 0) if "tree" in fields else None
        if body is None and "tree" not in fields:
            self.r.error(f"subtree '{name}' needs a tree", span)
        return ast.Subtree(name, params, body, scope, span=span)

    def policy(self, name: str, spec: RawMap, span) -> ast.Policy:
        self.check_keys(spec, POLICY_KEYS, f"policy '{name}'")
        fields = {f.key: f.value for f in spec.entries}
        inputs = [self.expr(i, "a policy input") for i in self.items(fields.get("inputs"), "inputs")]
        outputs = [self.name(o, "a policy output") for o in self.items(fields.get("outputs"), "outputs")]
        for key in ("inputs", "outputs"):
            if key not in fields:
                self.r.error(f"policy '{name}' needs {key}", span)
        data = self.text(fields["data"], "a data file") if "data" in fields else None
        hyper = self.options(fields["hyperparameters"], "hyperparameter") if "hyperparameters" in fields else ()
        return ast.Policy(name, tuple(i for i in inputs if i is not None),
                          tuple(o for o in outputs if o is not None), hyper, data,
                          self._predict_with(fields.get("predict_with")), span=span)

    def _predict_with(self, raw) -> str:
        if raw is None:
            return "learnt"
        mode = self.name(raw, "predict_with") or "learnt"
        if mode not in ast.PREDICT_WITH:
            self.r.unknown("predict_with mode", mode, span_of(raw), ast.PREDICT_WITH)
            return "learnt"
        return mode

    # ---------------------------------------------------------------------------------- nodes
    def node(self, raw, depth: int) -> ast.TreeNode | None:
        if depth > MAX_DEPTH:
            self.r.error(f"tree nested deeper than {MAX_DEPTH} levels", span_of(raw))
            return None
        if isinstance(raw, RawList):
            self.r.error(f"expected one node here, found {len(raw.items)}", raw.span,
                         "wrap several nodes in a sequence or fallback")
            return None
        if not isinstance(raw, RawMap):
            self.r.error("expected a node (a mapping such as {sequence: memory, children: [...]})", span_of(raw))
            return None
        known = node_kinds.node_kinds()
        kinds = [e for e in raw.entries if e.key in known]
        if not kinds:   # perhaps a plugin's kind, not taken in yet: looking it up takes the plugins' kinds in
            kinds = [e for e in raw.entries if not e.key.startswith("_") and node_kinds.get(e.key) is not None]
        if not kinds:
            first = raw.entries[0] if raw.entries else None
            if first is None:
                self.r.error("empty node", raw.span)
            else:
                self.r.unknown("node kind", first.key, first.key_span, known)
            return None
        if len(kinds) > 1:
            self.r.error(f"a node has one kind, found '{kinds[0].key}' and '{kinds[1].key}'", kinds[1].key_span)
        kind = kinds[0]
        hooks = {e.key: e for e in raw.entries if e is not kind and e.key.startswith("_")}
        options = {e.key: e for e in raw.entries if e is not kind and e.key not in hooks}
        allowed = known[kind.key].options
        if "*" not in allowed:
            for key, e in options.items():
                if key not in allowed:
                    self.r.unknown(f"option of {kind.key}", key, e.key_span, allowed)
        seen: set[str] = set()
        for e in raw.entries:
            if e is not kind and e.key in seen:
                self.r.error(f"duplicate option '{e.key}'", e.key_span)
            seen.add(e.key)
        node = build_node(self, kind, options, raw.span, depth)
        return replace(node, hooks=build_hooks(self, hooks)) if hooks and node is not None else node


def build_task(doc, reporter: Reporter, path: str) -> ast.Task | None:
    """The Task of a raw document (None when it is not a mapping)."""
    return Builder(reporter, path).task(doc)
