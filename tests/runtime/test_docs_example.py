"""The Python examples of docs/library.md run as written and do what they claim."""

import re
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[2] / "docs" / "library.md"


def _blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)


def test_the_document_has_examples():
    assert len(_blocks()) >= 2


@pytest.mark.parametrize("index", range(len(_blocks())))
def test_example_runs(index, monkeypatch, tmp_path, capsys):
    from skilldsl.encoders import base, params
    from skilldsl.lang import registry

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(base, "_REGISTRY", dict(base._REGISTRY))  # registrations stay in this test
    monkeypatch.setattr(params, "_SPECS", dict(params._SPECS))
    monkeypatch.setattr(registry, "_CONDITIONS", dict(registry._CONDITIONS))
    monkeypatch.setattr(registry, "_ACTIONS", dict(registry._ACTIONS))
    exec(compile(_blocks()[index], f"{DOC}:block{index}", "exec"), {"__name__": "__docs__"})
    if index == 0:
        out = capsys.readouterr().out
        assert out.startswith("SUCCESS") and "beep" in out and "reach" in out
