"""The language server of task files (``skilldsl lsp``): the diagnostics of ``skilldsl check`` while typing,
completion, hover, go to definition and formatting, for both syntaxes.

The editor-independent parts work on plain text and positions (1-based lines and columns, like every
:class:`~skilldsl.lang.ast.Span`): :mod:`~skilldsl.lsp.analysis` (a document's diagnostics and
declarations), :mod:`~skilldsl.lsp.symbols` (what a word names, with its documentation),
:mod:`~skilldsl.lsp.completion`, :mod:`~skilldsl.lsp.navigation`. :mod:`~skilldsl.lsp.server` is the only
module that knows the protocol (pygls, the optional dependency ``skilldsl[lsp]``).
"""
