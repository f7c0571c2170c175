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
    build_server().start_io()
    return 0
