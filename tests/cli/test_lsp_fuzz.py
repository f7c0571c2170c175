"""Hypothesis-driven requests to the real language server over stdio: whatever the text (mutations of a task
file) and the positions (inside, at the end of or beyond the text), every request gets a result, never an
error, and the server lives on."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

pytest.importorskip("pygls")

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from lsp_client import Client  # noqa: E402
from pygls.uris import from_fs_path  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "reliability"))
from test_fuzz import EXAMPLES, mutations  # noqa: E402

EXAMPLES_PER_RUN = int(os.environ.get("SKILLDSL_FUZZ_EXAMPLES", "40"))
TEXTS = [(EXAMPLES / name).read_text() for name in ("subtrees.task", "bls_policy.task", "sequence.yaml")]
REQUESTS = ["textDocument/completion", "textDocument/hover", "textDocument/definition"]
positions = st.fixed_dictionaries({"line": st.integers(0, 60), "character": st.integers(0, 200)})


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    import shutil

    folder = tmp_path_factory.mktemp("lsp") / "examples"
    shutil.copytree(EXAMPLES, folder, ignore=shutil.ignore_patterns("models"))
    client = Client(folder)
    client.request("initialize", {"processId": None, "rootUri": from_fs_path(str(folder)), "capabilities": {}})
    client.notify("initialized", {})
    client.version = 0
    yield client, folder
    assert client.close() == 0


@settings(max_examples=EXAMPLES_PER_RUN, deadline=None, derandomize=not os.environ.get("SKILLDSL_FUZZ_RANDOM"),
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=st.data(), which=st.integers(0, len(TEXTS) - 1), calls=st.lists(
    st.tuples(st.sampled_from(REQUESTS), positions), min_size=1, max_size=4))
def test_random_text_and_positions_never_break_the_server(server, data, which, calls):
    client, folder = server
    text = data.draw(mutations(TEXTS[which]))
    uri = from_fs_path(str(folder / ("fuzzed.yaml" if which == 2 else "fuzzed.task")))
    client.version += 1
    if client.version == 1 or which == 2:
        client.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "skilldsl",
                                                                "version": client.version, "text": text}})
    else:
        client.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": client.version},
                                                 "contentChanges": [{"text": text}]})
    for method, position in calls:   # Client.request fails on an error response (a crash in a handler)
        client.request(method, {"textDocument": {"uri": uri}, "position": position})
    client.request("textDocument/formatting", {"textDocument": {"uri": uri},
                                               "options": {"tabSize": 4, "insertSpaces": True}})
    assert client.process.poll() is None
