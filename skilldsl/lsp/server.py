"""The Language Server Protocol over stdio (pygls): the analyses of this package, in LSP's types.

Positions: LSP counts lines and characters from 0, spans from 1; a span without an end covers the word
that starts there (at least one character).
"""

from __future__ import annotations

from pathlib import Path

from lsprotocol import types as lsp
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path

from skilldsl import __version__
from skilldsl.files.inputs import read_regular_file
from skilldsl.files.limits import MAX_TASK_BYTES
from skilldsl.lang import ast
from skilldsl.lang.errors import Diagnostic
from skilldsl.lsp.analysis import Analysis, analyse
from skilldsl.lsp.completion import complete
from skilldsl.lsp.formatting import formatted
from skilldsl.lsp.navigation import definition
from skilldsl.lsp.planning import PLAN_COMMAND, PlanSettings, plan_document
from skilldsl.lsp.symbols import Symbol, lookup

_KINDS = {"node kind": lsp.CompletionItemKind.Keyword, "function": lsp.CompletionItemKind.Function,
          "condition": lsp.CompletionItemKind.Function, "method": lsp.CompletionItemKind.Method,
          "param": lsp.CompletionItemKind.Variable, "marker": lsp.CompletionItemKind.Constant,
          "skill": lsp.CompletionItemKind.Module, "subtree": lsp.CompletionItemKind.Class,
          "policy": lsp.CompletionItemKind.Class, "blackboard": lsp.CompletionItemKind.Field,
          "argument": lsp.CompletionItemKind.Property, "action": lsp.CompletionItemKind.Function}
_SEVERITIES = {"error": lsp.DiagnosticSeverity.Error, "warning": lsp.DiagnosticSeverity.Warning}


class TaskLanguageServer(LanguageServer):
    """pygls' server with the latest analysis of each open document (the last one that parsed is kept for
    completion while the text is broken).

    ``trusted``: whether the task files' imports may run their modules; off unless the client's
    initialization options say ``{"trust": true}`` (see :mod:`skilldsl.lsp.analysis`)."""

    def __init__(self):
        super().__init__("skilldsl", __version__, text_document_sync_kind=lsp.TextDocumentSyncKind.Full)
        self.analyses: dict[str, Analysis] = {}
        self.published: dict[str, set[str]] = {}
        self.trusted = False
        #: the plan's warnings of each document, until its text changes (:mod:`skilldsl.lsp.planning`)
        self.plans: dict[str, list[Diagnostic]] = {}
        self.plan_settings = PlanSettings()

    def refresh(self, uri: str, plan: bool = False) -> Analysis:
        """Analyse the document again (its plan's warnings go: the text they were found in may have changed);
        ``plan``: plan it too."""
        document = self.workspace.get_text_document(uri)
        analysis = analyse(Path(to_fs_path(uri)), document.source, self.trusted)
        previous = self.analyses.get(uri)
        if analysis.task is None and previous is not None:
            analysis.task = previous.task
        self.analyses[uri] = analysis
        self.plans.pop(uri, None)
        if plan:
            self.plans[uri], summary = plan_document(analysis, self.plan_settings)
            self.window_log_message(lsp.LogMessageParams(lsp.MessageType.Info, f"{analysis.path.name}: {summary}"))
        self.publish(uri, analysis)
        return analysis

    def publish(self, uri: str, analysis: Analysis) -> None:
        """Diagnostics per file (an included file's own problems go to that file); stale files cleared."""
        by_uri: dict[str, list[lsp.Diagnostic]] = {uri: []}
        for diagnostic in [*analysis.diagnostics, *self.plans.get(uri, [])]:
            span = diagnostic.span
            own = span is None or Path(span.path) == analysis.path
            target = uri if own else from_fs_path(str(Path(span.path).resolve()))
            by_uri.setdefault(target, []).append(to_lsp_diagnostic(diagnostic, self._source(target, analysis)))
        for stale in self.published.get(uri, set()) - set(by_uri):
            by_uri[stale] = []
        self.published[uri] = set(by_uri)
        for target, diagnostics in by_uri.items():
            self.text_document_publish_diagnostics(lsp.PublishDiagnosticsParams(uri=target, diagnostics=diagnostics))

    def analysis(self, uri: str) -> Analysis:
        return self.analyses.get(uri) or self.refresh(uri)

    def _source(self, uri: str, analysis: Analysis) -> str:
        if Path(to_fs_path(uri)) == analysis.path:
            return analysis.text
        return _file_text(Path(to_fs_path(uri)))


def to_range(span: ast.Span | None, source: str) -> lsp.Range:
    if span is None:
        return lsp.Range(lsp.Position(0, 0), lsp.Position(0, 1))
    start = lsp.Position(span.line - 1, span.column - 1)
    if span.end_line is not None and span.end_column is not None and (span.end_line, span.end_column) > (
            span.line, span.column):
        return lsp.Range(start, lsp.Position(span.end_line - 1, span.end_column - 1))
    lines = source.splitlines()
    text = lines[span.line - 1] if 0 < span.line <= len(lines) else ""
    word = Analysis(Path(), text).word_at(1, span.column)
    length = len(word[0]) if word and word[1] == span.column else 1
    return lsp.Range(start, lsp.Position(span.line - 1, span.column - 1 + length))


def to_lsp_diagnostic(diagnostic: Diagnostic, source: str) -> lsp.Diagnostic:
    message = diagnostic.message + (f"\nhint: {diagnostic.hint}" if diagnostic.hint else "")
    return lsp.Diagnostic(range=to_range(diagnostic.span, source), message=message, source="skilldsl",
                          severity=_SEVERITIES.get(diagnostic.severity, lsp.DiagnosticSeverity.Error))


def _completion_item(symbol: Symbol) -> lsp.CompletionItem:
    documentation = lsp.MarkupContent(lsp.MarkupKind.Markdown, symbol.doc) if symbol.doc else None
    return lsp.CompletionItem(label=symbol.name.removeprefix("bb."), kind=_KINDS.get(symbol.kind),
                              detail=symbol.detail, documentation=documentation)


def _file_text(path: Path) -> str:
    """The text of a file the server quotes (an include, a skill.yaml), read like any input; "" if it cannot be."""
    try:
        return read_regular_file(path, MAX_TASK_BYTES).decode("utf-8", errors="replace")
    except OSError:
        return ""


def _location(target) -> lsp.Location:
    source = _file_text(target.path)
    span_range = to_range(target.span, source) if target.span else lsp.Range(lsp.Position(0, 0), lsp.Position(0, 0))
    return lsp.Location(uri=from_fs_path(str(target.path.resolve())), range=span_range)


def trusted_by(options) -> bool:
    """Whether initialization options trust the workspace: ``{"trust": true}`` (or ``{"skilldsl": {"trust":
    true}}``, as clients that pass their settings section send it); only the JSON value true does."""
    if isinstance(options, dict) and isinstance(options.get("skilldsl"), dict):
        options = options["skilldsl"]
    return isinstance(options, dict) and options.get("trust") is True


def build_server() -> TaskLanguageServer:
    """The server with every feature registered (started by ``skilldsl lsp`` with ``start_io()``)."""
    server = TaskLanguageServer()

    @server.feature(lsp.INITIALIZE)
    def initialize(params: lsp.InitializeParams):
        server.trusted = trusted_by(params.initialization_options)
        server.plan_settings = PlanSettings.from_options(params.initialization_options)

    @server.command(PLAN_COMMAND)
    def plan(*arguments):
        """Plan the document whose URI is the first argument; returns how many warnings it has."""
        uri = arguments[0] if arguments and isinstance(arguments[0], str) else None
        if uri is None:
            return "skilldsl.plan takes the document's URI"
        analysis = server.refresh(uri, plan=True)
        return f"{analysis.path.name}: {len(server.plans.get(uri, []))} plan warning(s)"

    @server.feature(lsp.TEXT_DOCUMENT_DID_OPEN)
    def did_open(params: lsp.DidOpenTextDocumentParams):
        server.refresh(params.text_document.uri)

    @server.feature(lsp.TEXT_DOCUMENT_DID_CHANGE)
    def did_change(params: lsp.DidChangeTextDocumentParams):
        server.refresh(params.text_document.uri)

    @server.feature(lsp.TEXT_DOCUMENT_DID_SAVE)
    def did_save(params: lsp.DidSaveTextDocumentParams):
        server.refresh(params.text_document.uri, plan=server.plan_settings.on_save)

    @server.feature(lsp.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(params: lsp.DidCloseTextDocumentParams):
        uri = params.text_document.uri
        for target in server.published.pop(uri, {uri}):
            server.text_document_publish_diagnostics(lsp.PublishDiagnosticsParams(uri=target, diagnostics=[]))
        server.analyses.pop(uri, None)
        server.plans.pop(uri, None)

    @server.feature(lsp.TEXT_DOCUMENT_COMPLETION, lsp.CompletionOptions(trigger_characters=[".", " ", "("]))
    def completion(params: lsp.CompletionParams):
        analysis = server.analysis(params.text_document.uri)
        line, column = params.position.line + 1, params.position.character + 1
        return lsp.CompletionList(is_incomplete=False,
                                  items=[_completion_item(s) for s in complete(analysis, line, column)])

    @server.feature(lsp.TEXT_DOCUMENT_HOVER)
    def hover(params: lsp.HoverParams):
        analysis = server.analysis(params.text_document.uri)
        found = analysis.word_at(params.position.line + 1, params.position.character + 1)
        symbol = lookup(found[0], analysis.task) if found else None
        if symbol is None:
            return None
        start = lsp.Position(params.position.line, found[1] - 1)
        end = lsp.Position(params.position.line, found[1] - 1 + len(found[0]))
        text = f"```\n{symbol.detail}\n```" + (f"\n\n{symbol.doc}" if symbol.doc else "")
        return lsp.Hover(contents=lsp.MarkupContent(lsp.MarkupKind.Markdown, text), range=lsp.Range(start, end))

    @server.feature(lsp.TEXT_DOCUMENT_DEFINITION)
    def goto_definition(params: lsp.DefinitionParams):
        analysis = server.analysis(params.text_document.uri)
        target = definition(analysis, params.position.line + 1, params.position.character + 1)
        return _location(target) if target else None

    @server.feature(lsp.TEXT_DOCUMENT_FORMATTING)
    def formatting(params: lsp.DocumentFormattingParams):
        analysis = server.analysis(params.text_document.uri)
        text, reason = formatted(analysis)
        if text is None:
            server.window_show_message(lsp.ShowMessageParams(lsp.MessageType.Info, reason))
            return []
        if text == analysis.text:
            return []
        end = lsp.Position(len(analysis.text.splitlines()) + 1, 0)
        return [lsp.TextEdit(range=lsp.Range(lsp.Position(0, 0), end), new_text=text)]

    return server
