"""``skilldsl lsp``: the language server of task files, speaking LSP over stdin and stdout.

Needs pygls (``pip install 'skilldsl[lsp]'``). Editors start it themselves; see docs/editors.md.
"""

from __future__ import annotations

from skilldsl.errors import UserError

EXAMPLES = """
skilldsl lsp                                         # started by the editor, talks JSON-RPC on stdio
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser("lsp", help="run the language server (LSP over stdio) for editors",
                                   description="The Language Server Protocol over stdin/stdout: diagnostics, "
                                               "completion, hover, go to definition and formatting of task "
                                               "files. Started by an editor (docs/editors.md).")
    parser.set_defaults(handler=run)


def run(args) -> int:
    try:
        from skilldsl.lsp.server import build_server
    except ModuleNotFoundError as error:
        if error.name not in ("pygls", "lsprotocol"):
            raise
        raise UserError(f"the language server needs {error.name}, which is not installed: "
                        "pip install 'skilldsl[lsp]'") from None
    _forget_working_directory()
    build_server().start_io()
    return 0


def _forget_working_directory() -> None:
    """Take the working directory off the module search path (``python -m`` puts it first): an editor starts the
    server in the workspace, whose files must not shadow an installed plugin's modules. Imports beside a task
    file, for a trusted workspace, do not need it (:func:`skilldsl.plugins.import_plugin`)."""
    import os
    import sys

    here = os.getcwd()
    sys.path[:] = [entry for entry in sys.path if entry not in ("", ".") and os.path.abspath(entry) != here]
