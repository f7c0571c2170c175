"""The packaged JSON Schema is current and accepts every YAML task file of the repository."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from skilldsl.lang.schema import SCHEMA_PATH, task_schema

jsonschema = pytest.importorskip("jsonschema")
TASKS = Path(__file__).parents[2] / "tasks"


def test_packaged_schema_is_current():
    assert json.loads(SCHEMA_PATH.read_text()) == task_schema()


@pytest.mark.parametrize("path", sorted(p for p in TASKS.rglob("*.yaml") if not {"skills", "scenes"} & set(p.parts)),
                         ids=lambda p: p.name)
def test_yaml_tasks_match_the_schema(path):
    jsonschema.Draft202012Validator.check_schema(task_schema())
    jsonschema.validate(yaml.safe_load(path.read_text()), task_schema())


@pytest.mark.parametrize("document, fragment", [
    ({"task": "t", "tree": {"sequence": "sometimes", "children": []}}, "is not one of ['memory', 'reactive']"),
    ({"task": "t", "tree": {"wiat": 1}}, "is not valid"),
    ({"task": "t", "skills": {"pick": {"encoder": "gmr"}}}, "'path' is a required property"),
    ({"task": "t", "markers": {"box": -1}}, "less than the minimum"),
    ({"task": "t", "tsk": 1}, "Additional properties are not allowed"),
])
def test_schema_rejects_invalid_documents(document, fragment):
    with pytest.raises(jsonschema.ValidationError) as info:
        jsonschema.validate(document, task_schema())
    assert fragment in str(info.value)
