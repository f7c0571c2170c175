"""`skilldsl lsp` with a real client over stdio: initialize, diagnostics while typing, completion,
hover, definition, formatting, shutdown."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

pytest.importorskip("pygls")

from lsp_client import Client  # noqa: E402
from pygls.uris import from_fs_path  # noqa: E402

from skilldsl.lang.loader import check_file  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]

BROKEN = """\
task broken
marker drink = 1
marker box = 2

skill reach {
    path: "skills/reach"
}

tree {
    sequence memory {
        set bb.tries = 0
        skill reach(goal = pose(drnk))
    }
}
"""


@pytest.fixture
def project(tmp_path) -> Path:
    shutil.copytree(ROOT / "tasks" / "examples", tmp_path / "examples",
                    ignore=shutil.ignore_patterns("models", "__pycache__"))
    return tmp_path / "examples"


@pytest.fixture
def client(project):
    client = Client(project)
    result = client.request("initialize", {"processId": None, "rootUri": from_fs_path(str(project)),
                                           "capabilities": {}})
    capabilities = result["capabilities"]
    assert capabilities["completionProvider"] and capabilities["hoverProvider"]
    assert capabilities["definitionProvider"] and capabilities["documentFormattingProvider"]
    assert result["serverInfo"]["name"] == "skilldsl"
    client.notify("initialized", {})
    yield client
    assert client.close() == 0


def open_document(client: Client, path: Path, text: str) -> str:
    uri = from_fs_path(str(path))
    client.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "skilldsl", "version": 1,
                                                            "text": text}})
    return uri


def position(text: str, needle: str, offset: int = 0) -> dict:
    """LSP position (0-based) of ``needle`` + ``offset`` characters in ``text``."""
    index = text.index(needle) + offset
    line = text.count("\n", 0, index)
    return {"line": line, "character": index - (text.rfind("\n", 0, index) + 1)}


def test_diagnostics_of_the_editors_text_with_the_range_check_gives(client, project):
    path = project / "broken.task"
    uri = open_document(client, path, BROKEN)  # never saved: the server checks the editor's text
    published = client.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)
    (diagnostic,) = published["diagnostics"]
    assert diagnostic["message"].startswith("unknown parameter or marker 'drnk'") and diagnostic["severity"] == 1
    assert "did you mean 'drink'" in diagnostic["message"]
    drnk = position(BROKEN, "drnk")
    assert diagnostic["range"] == {"start": drnk, "end": {**drnk, "character": drnk["character"] + 4}}
    path.write_text(BROKEN)  # the same problem, the same place, as skilldsl check says
    (checked,) = check_file(path)
    assert (checked.span.line - 1, checked.span.column - 1) == (drnk["line"], drnk["character"])
    fixed = BROKEN.replace("drnk", "drink")
    client.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": 2},
                                             "contentChanges": [{"text": fixed}]})
    cleared = client.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)
    assert cleared["diagnostics"] == []


def labels(result) -> set[str]:
    return {item["label"] for item in (result["items"] if isinstance(result, dict) else result)}


def test_completion_hover_and_definition(client, project):
    path = project / "subtrees.task"
    text = path.read_text()
    uri = open_document(client, path, text)
    client.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)
    document = {"uri": uri}

    # in the tree: node kinds, markers (from the included library), functions
    at_tree = position(text, "        subtree visit(m = box)", 8)
    everything = labels(client.request("textDocument/completion", {"textDocument": document, "position": at_tree}))
    assert {"sequence", "fallback", "retry", "skill", "condition", "box", "drink", "pose", "near"} <= everything
    # after `subtree `: the declared subtrees; inside its parentheses: its parameters
    after = position(text, "subtree visit(m = box)", len("subtree "))
    assert labels(client.request("textDocument/completion", {"textDocument": document, "position": after})) == {
        "see", "visit"}
    inside = position(text, "subtree visit(m = drink, height", len("subtree visit(m = drink, "))
    assert labels(client.request("textDocument/completion", {"textDocument": document, "position": inside})) == {
        "m", "height"}
    # hover on a node kind shows its documentation
    hover = client.request("textDocument/hover", {"textDocument": document,
                                                  "position": position(text, "sequence memory \"visit\"", 2)})
    assert "Ticks children in order until one fails" in hover["contents"]["value"]

    # definition of a subtree call: its declaration, in this file and in the included one
    call = position(text, "subtree visit(m = box)", len("subtree v"))
    location = client.request("textDocument/definition", {"textDocument": document, "position": call})
    assert location["uri"] == uri and location["range"]["start"] == position(text, "visit(m: marker")
    see = position(text, "subtree see(m = m)", len("subtree s"))
    location = client.request("textDocument/definition", {"textDocument": document, "position": see})
    library = (project / "library.task").read_text()
    assert location["uri"] == from_fs_path(str(project / "library.task"))
    assert location["range"]["start"] == position(library, "see(m: marker)")
    # an include path leads to the file, a parameter to its declaration
    include = position(text, '"library.task"', 3)
    location = client.request("textDocument/definition", {"textDocument": document, "position": include})
    assert location["uri"] == from_fs_path(str(project / "library.task"))
    height = position(text, "offset_world(0, 0, height)", len("offset_world(0, 0, h"))
    location = client.request("textDocument/definition", {"textDocument": document, "position": height})
    assert location["range"]["start"] == position(text, "height: number")


def test_skill_folder_definition_blackboard_completion_and_formatting(client, project):
    path = project / "edited.task"
    text = BROKEN.replace("drnk", "drink").replace("set bb.tries = 0\n", "set bb.tries = 0\n        set bb.n = 1\n")
    uri = open_document(client, path, text)
    assert client.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)["diagnostics"] == []
    document = {"uri": uri}
    folder = position(text, '"skills/reach"', 4)
    location = client.request("textDocument/definition", {"textDocument": document, "position": folder})
    assert location["uri"] == from_fs_path(str(project / "skills" / "reach" / "skill.yaml"))
    # while typing `bb.` the text does not parse: completion uses the last version that did
    typing = text.replace("set bb.n = 1", "set bb.n = bb.")
    client.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": 2},
                                             "contentChanges": [{"text": typing}]})
    assert client.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)["diagnostics"]
    blackboard = position(typing, "= bb.\n", len("= bb."))
    assert labels(client.request("textDocument/completion", {"textDocument": document, "position": blackboard})) == {
        "tries", "n"}

    messy = "task   t\ntree {\n  sequence memory {   wait(1 s)\n look }\n}\n"
    uri = open_document(client, project / "messy.task", messy)
    client.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)
    (edit,) = client.request("textDocument/formatting", {"textDocument": {"uri": uri},
                                                         "options": {"tabSize": 4, "insertSpaces": True}})
    formatted = edit["newText"]
    assert formatted.startswith("task t\n") and "wait" in formatted and "look" in formatted
    assert edit["range"]["start"] == {"line": 0, "character": 0}
    commented = open_document(client, project / "commented.task", "# keep me\n" + messy)
    (edit,) = client.request("textDocument/formatting", {"textDocument": {"uri": commented},
                                                         "options": {"tabSize": 4, "insertSpaces": True}})
    assert edit["newText"] == "# keep me\n" + formatted  # formatted, the comment kept


TOO_HIGH = """\
task too_high
marker box = 2

skill reach {
    path: "skills/reach"
    encoder: dmp
    params: { duration: 2 s }
}

tree {
    skill reach(goal = pose(box).offset_world(0, 0, 0.8))
}
"""


def test_the_plan_is_published_when_asked_and_goes_with_the_next_edit(client, project):
    from skilldsl.skills.folder import Skill

    Skill.load(project / "skills" / "reach").encoder("dmp")     # planning never trains
    uri = open_document(client, project / "too_high.task", TOO_HIGH)
    assert client.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)["diagnostics"] == []
    answer = client.request("workspace/executeCommand", {"command": "skilldsl.plan", "arguments": [uri]})
    assert answer == "too_high.task: 1 plan warning(s)"
    (warning,) = client.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)["diagnostics"]
    assert warning["severity"] == 2 and warning["message"].startswith("skill reach with dmp: the path leaves the")
    assert warning["range"]["start"] == position(TOO_HIGH, "skill reach(goal")
    client.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": 2},
                                             "contentChanges": [{"text": TOO_HIGH + "\n"}]})
    assert client.notification("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)["diagnostics"] == []
