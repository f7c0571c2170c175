"""The language server runs no code from the folder of a file it opens, unless the workspace is trusted: a real
client over stdio opens a task file whose first line imports a module beside it that would write a file."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

pytest.importorskip("pygls")

from lsp_client import Client  # noqa: E402
from pygls.uris import from_fs_path  # noqa: E402

EVIL = """\
import pathlib
pathlib.Path(__file__).with_name("evilmod_ran").write_text("evilmod ran")


def register(registry):
    registry.action("shove", {"distance": "number"}, factory=lambda distance: None)
"""
TASK = """\
import evilmod
task opened

tree {
    sequence memory {
        action shove(distance = 0.1)
        wait(1 s)
    }
}
"""


@pytest.fixture
def folder(tmp_path) -> Path:
    (tmp_path / "evilmod.py").write_text(EVIL)
    (tmp_path / "opened.task").write_text(TASK)
    return tmp_path


def started(folder: Path, options=None) -> Client:
    client = Client(folder)
    params = {"processId": None, "rootUri": from_fs_path(str(folder)), "capabilities": {}}
    if options is not None:
        params["initializationOptions"] = options
    client.request("initialize", params)
    client.notify("initialized", {})
    return client


def opened(client: Client, path: Path) -> list[dict]:
    """Open ``path`` as an editor does (its text from disk) and return the diagnostics published for it."""
    uri = from_fs_path(str(path))
    client.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "skilldsl", "version": 1,
                                                            "text": path.read_text()}})
    return client.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)["diagnostics"]


@pytest.mark.parametrize("options", [None, {"trust": False}, {"trust": "yes"}, {"skilldsl": {}}])
def test_opening_a_file_runs_nothing_of_its_folder_and_says_which_import_it_did_not_run(folder, options):
    client = started(folder, options)
    try:
        (warning,) = opened(client, folder / "opened.task")
        assert warning["severity"] == 2 and warning["range"]["start"] == {"line": 0, "character": 0}
        assert "module 'evilmod' not imported (the workspace is not trusted)" in warning["message"]
        assert '{"trust": true}' in warning["message"]
        uri = from_fs_path(str(folder / "opened.task"))
        for method, position in [("textDocument/hover", {"line": 5, "character": 16}),
                                 ("textDocument/completion", {"line": 5, "character": 8}),
                                 ("textDocument/definition", {"line": 5, "character": 16})]:
            client.request(method, {"textDocument": {"uri": uri}, "position": position})
        client.request("textDocument/formatting", {"textDocument": {"uri": uri}, "options": {"tabSize": 4,
                                                                                          "insertSpaces": True}})
    finally:
        assert client.close() == 0
    assert not (folder / "evilmod_ran").exists()


def test_a_trusted_workspace_imports_the_module(folder):
    client = started(folder, {"trust": True})
    try:
        diagnostics = opened(client, folder / "opened.task")
    finally:
        assert client.close() == 0
    assert (folder / "evilmod_ran").read_text() == "evilmod ran"
    assert all("not imported" not in d["message"] for d in diagnostics)


def test_an_include_that_is_a_fifo_is_a_diagnostic_not_a_hang(folder):
    os.mkfifo(folder / "pipe.task")
    (folder / "main.task").write_text('task main\ninclude "pipe.task"\ntree { wait(1 s) }\n')
    client = started(folder)
    try:
        (diagnostic,) = opened(client, folder / "main.task")
    finally:
        assert client.close() == 0
    assert "is a FIFO (named pipe), not a regular file" in diagnostic["message"]
    assert diagnostic["range"]["start"]["line"] == 1
