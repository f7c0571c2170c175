"""The YAML front end: ``yaml.safe_load``-compatible values, with the position of every node.

:class:`MarkedLoader` is a :class:`yaml.SafeLoader` that composes the node graph (which carries start marks)
and converts it into the raw document of :mod:`skilldsl.lang.raw`; scalars are constructed by the safe
constructor, so ``3`` is an int, ``true`` a bool and ``pose(box)`` a string (an expression, parsed later).
Anchors and aliases are refused: they buy nothing in a task file and make "billion laughs" documents.
"""

from __future__ import annotations

import math

import yaml
from yaml.events import AliasEvent

from skilldsl.files.limits import MAX_INTEGER_DIGITS
from skilldsl.lang import ast
from skilldsl.lang.errors import Reporter
from skilldsl.lang.raw import RawList, RawMap, RawScalar

#: Deepest YAML nesting accepted (the composer recurses per level).
MAX_DEPTH = 100
_INT_TAG = "tag:yaml.org,2002:int"


class _Refused(Exception):
    def __init__(self, message: str, mark):
        super().__init__(message)
        self.message, self.mark = message, mark


class MarkedLoader(yaml.SafeLoader):
    """SafeLoader that refuses aliases and over-deep nesting, and keeps node marks for positions."""

    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent, index):
        if self.check_event(AliasEvent):
            event = self.peek_event()
            raise _Refused("YAML anchors and aliases are not supported in task files", event.start_mark)
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise _Refused(f"nesting deeper than {MAX_DEPTH} levels", self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _span(path: str, node: yaml.Node) -> ast.Span:
    start, end = node.start_mark, node.end_mark
    return ast.Span(path, start.line + 1, start.column + 1, end.line + 1, end.column + 1)


def expression_start(path: str, node: yaml.ScalarNode) -> ast.Span:
    """Where the text of a scalar starts (after an opening quote), for positions inside expressions."""
    span = _span(path, node)
    if node.style in ("'", '"'):
        return ast.Span(path, span.line, span.column + 1, span.end_line, span.end_column)
    return span


class _Converter:
    def __init__(self, loader: MarkedLoader, path: str, reporter: Reporter):
        self.loader, self.path, self.reporter = loader, path, reporter

    def scalar(self, node: yaml.ScalarNode):
        """The value of a scalar; a number out of range (see :func:`number_literal`) is reported, None."""
        digits = len(node.value.replace("_", "").lstrip("+-"))
        if node.tag == _INT_TAG and digits > MAX_INTEGER_DIGITS:
            return self.out_of_range(f"integer of {digits} digits (at most {MAX_INTEGER_DIGITS})", node)
        value = self.loader.construct_object(node, deep=True)
        if isinstance(value, float) and not math.isfinite(value):
            return self.out_of_range(f"number {node.value[:20]} is not finite", node)
        return value

    def out_of_range(self, message: str, node: yaml.Node) -> None:
        self.reporter.error(message, _span(self.path, node))
        return None

    def convert(self, node: yaml.Node):
        if isinstance(node, yaml.ScalarNode):
            value = self.scalar(node)
            if not isinstance(value, str | int | float | bool | type(None)):
                value = str(node.value)  # timestamps, binary: keep the text, the builder reports the type
            span = expression_start(self.path, node) if isinstance(value, str) else _span(self.path, node)
            return RawScalar(value, span)
        if isinstance(node, yaml.SequenceNode):
            return RawList([self.convert(item) for item in node.value], _span(self.path, node))
        mapping = RawMap(span=_span(self.path, node))
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                self.reporter.error("mapping keys must be plain names", _span(self.path, key_node))
                continue
            key = self.loader.construct_object(key_node)
            if key is None or isinstance(key, bool):
                key = key_node.value  # `null:`/`on:` as a key means the word itself here
            mapping.add(str(key), self.convert(value_node), _span(self.path, key_node))
        return mapping


def parse_yaml_text(text: str, path: str, reporter: Reporter):
    """The raw document of YAML source ``text`` (None with a diagnostic if it is not valid YAML)."""
    try:
        loader = MarkedLoader(text)
    except yaml.reader.ReaderError as error:
        line = text[: error.position].count("\n") + 1
        column = error.position - (text.rfind("\n", 0, error.position) + 1) + 1
        reporter.error(f"character {error.character:#06x} is not allowed in YAML", ast.Span(path, line, column))
        return None
    try:
        node = loader.get_single_node()
        if node is None:
            reporter.error("empty task file: expected a mapping with 'task' and 'tree'", ast.Span(path, 1, 1))
            return None
        return _Converter(loader, path, reporter).convert(node)
    except _Refused as refused:
        reporter.error(refused.message, _mark_span(path, refused.mark))
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        message = error.problem or error.context or "invalid YAML"
        reporter.error(f"YAML syntax error: {message}", _mark_span(path, mark))
    except yaml.YAMLError as error:
        reporter.error(f"YAML error: {error}", ast.Span(path, 1, 1))
    except RecursionError:
        reporter.error("input too deeply nested", ast.Span(path, 1, 1))
    finally:
        loader.dispose()
    return None


def _mark_span(path: str, mark) -> ast.Span:
    if mark is None:
        return ast.Span(path, 1, 1)
    return ast.Span(path, mark.line + 1, mark.column + 1)
