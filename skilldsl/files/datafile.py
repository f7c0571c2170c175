"""Reading a user's YAML data file (a scene, a robot description) against its JSON Schema, with located errors.

:func:`load_checked` reads the file (regular files only, bounded, no aliases: :mod:`skilldsl.files.inputs`),
validates it against a schema of ``skilldsl/schema`` and returns the data with a :class:`Locator` that knows
the line and column of every key and value, so that later checks (a missing URDF link, a tag used twice) can
point at the offending line too. Every problem is a :class:`~skilldsl.errors.UserError` reading
``path:line:col: error: where: what`` (the CLI prints it and exits with code 2).
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

import numpy as np
import yaml
from scipy.spatial.transform import Rotation

from skilldsl.errors import UserError
from skilldsl.files.inputs import MAX_YAML_BYTES, NoAliasLoader, problem, read_regular_file
from skilldsl.geometry import Pose

SCHEMA_DIR = Path(__file__).parents[1] / "schema"


class Locator:
    """Line and column (1-based) of each node of a YAML document, by its path of keys and indices."""

    def __init__(self, path: str, root: yaml.Node | None):
        self.path = path
        self._marks: dict[tuple, tuple[int, int]] = {}
        self._keys: dict[tuple, tuple[int, int]] = {}
        self._quoted: set[tuple] = set()
        if root is not None:
            self._walk(root, ())

    def _walk(self, node: yaml.Node, where: tuple) -> None:
        self._marks[where] = (node.start_mark.line + 1, node.start_mark.column + 1)
        if isinstance(node, yaml.ScalarNode) and node.style in ("'", '"'):
            self._quoted.add(where)
        if isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                step = str(_key_value(key))     # mapping keys as JSON sees them
                self._keys[(*where, step)] = (key.start_mark.line + 1, key.start_mark.column + 1)
                self._walk(value, (*where, step))
        elif isinstance(node, yaml.SequenceNode):
            for index, item in enumerate(node.value):
                self._walk(item, (*where, index))

    def at(self, where, key: bool = False) -> tuple[int | None, int | None]:
        """Position of the value (or, with ``key``, of the key) at ``where``, else of its nearest parent."""
        where = self._normal(where)
        if key and where in self._keys:
            return self._keys[where]
        while where not in self._marks and where:
            where = where[:-1]
        return self._marks.get(where, (None, None))

    def text_start(self, where) -> tuple[int | None, int | None]:
        """Where the text of the scalar at ``where`` starts (after an opening quote): for positions inside it."""
        line, column = self.at(where)
        return (line, column + 1) if self._normal(where) in self._quoted and column is not None else (line, column)

    def _normal(self, where) -> tuple:
        """``where`` with integer mapping keys (marker ids) as the strings the locator stores."""
        out: tuple = ()
        for step in where:
            if isinstance(step, int) and (*out, step) not in self._marks and (*out, str(step)) in self._marks:
                step = str(step)
            out = (*out, step)
        return out

    def error(self, where, message: str, key: bool = False) -> UserError:
        """A :class:`UserError` at ``where`` reading ``dotted.path: message``."""
        line, column = self.at(where, key)
        label = dotted(where)
        return UserError(f"{label}: {message}" if label else message, self.path, line, column)


def pose_from_data(data: dict | None) -> Pose:
    """A pose as scene and robot files write one: ``position`` [m] and ``rpy_deg`` (roll, pitch, yaw about the
    fixed x, y, z axes) or a ``quaternion`` (x, y, z, w); None or empty: the identity."""
    if not data:
        return Pose(np.zeros(3))
    if data.get("quaternion") is not None:
        return Pose(list(data["position"]), list(data["quaternion"]))
    rpy = data.get("rpy_deg") or (0.0, 0.0, 0.0)
    return Pose(list(data["position"]), Rotation.from_euler("xyz", list(rpy), degrees=True).as_quat())


def dotted(where) -> str:
    """``("objects", 0, "xy")`` -> ``objects[0].xy``."""
    text = ""
    for step in where:
        text += f"[{step}]" if isinstance(step, int) else (f".{step}" if text else str(step))
    return text


def _key_value(node: yaml.Node):
    """A mapping key as the constructed document has it (``3:`` is the int 3)."""
    if isinstance(node, yaml.ScalarNode):
        value = yaml.safe_load(node.value) if node.style is None else node.value
        return value if isinstance(value, (str, int)) and not isinstance(value, bool) else node.value
    return str(node.value)


@cache
def schema(name: str) -> dict:
    """The JSON Schema ``skilldsl/schema/<name>.schema.json``."""
    return json.loads((SCHEMA_DIR / f"{name}.schema.json").read_text(encoding="utf-8"))


def load_checked(path, schema_name: str, what: str, checked: bool = True) -> tuple[object, Locator]:
    """The document of the YAML file ``path``, valid against ``schema_name``, and its locator.

    ``checked=False`` skips the schema (and the import of jsonschema): for the files skilldsl ships, which
    the tests check against it."""
    source = str(path)
    try:
        text = read_regular_file(path, MAX_YAML_BYTES).decode("utf-8-sig")
    except OSError as error:
        raise UserError(problem(error, f"{what} file"), source) from None
    except UnicodeDecodeError as error:
        raise UserError(f"cannot read {what} file: {error}", source) from None
    try:
        root = yaml.compose(text, Loader=NoAliasLoader) if checked else None   # positions: for errors
        data = yaml.load(text, Loader=NoAliasLoader)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark is not None else (None, None)
        raise UserError(f"not valid YAML: {error.problem or error.context}", source, line, column) from None
    except yaml.YAMLError as error:
        raise UserError(f"not valid YAML: {error}", source) from None
    if data is None:     # an empty file: an empty document
        data = {}
    locator = Locator(source, root)
    if checked:
        check(data, schema_name, locator, what)
    return data, locator


def check(data, schema_name: str, locator: Locator, what: str) -> None:
    """Raise the first (in file order) schema violation of ``data`` as a located :class:`UserError`."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema(schema_name))
    errors = list(validator.iter_errors(_jsonable(data)))
    if not errors:
        return
    if not isinstance(data, dict):
        raise UserError(f"a {what} file holds a mapping (see docs); got {type(data).__name__}", locator.path, 1, 1)
    first = min(errors, key=lambda e: tuple(n or 0 for n in locator.at(_deepest(e, what)[0])))
    where, message, on_key = _deepest(first, what)
    raise locator.error(where, message, key=on_key)


def _deepest(error, what: str = "") -> tuple[tuple, str, bool]:
    """Where an error is and what it says; for anyOf/oneOf the most specific sub-error; for an unknown key,
    the key itself."""
    while error.context:
        error = max(error.context, key=lambda e: len(e.absolute_path))
    where = tuple(error.absolute_path)
    if error.validator == "additionalProperties" and isinstance(error.instance, dict):
        allowed = set(error.schema.get("properties", {}))
        extra = sorted(str(k) for k in error.instance if k not in allowed)
        if extra:
            known = ", ".join(sorted(allowed))
            label = f"unknown {what} key" if what else "unknown key"
            return (*where, _same_key(error.instance, extra[0])), f"{label} (known: {known})", True
    if "propertyNames" in error.relative_schema_path:     # a key's name: point at the key
        rule = error.schema.get("description", error.message)
        return (*where, error.instance), rule, True
    if error.validator == "const" and "description" in error.schema:
        return where, error.schema["description"], False
    if error.validator == "required":
        return where, error.message.replace("is a required property", "is missing"), False
    return where, error.message, False


def _same_key(mapping: dict, text: str):
    return next((k for k in mapping if str(k) == text), text)


def _jsonable(data):
    """YAML data as JSON sees it: mapping keys become strings (``3:`` -> ``"3"``)."""
    if isinstance(data, dict):
        return {str(k): _jsonable(v) for k, v in data.items()}
    if isinstance(data, list):
        return [_jsonable(v) for v in data]
    return data
