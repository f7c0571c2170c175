"""The JSON Schema of the YAML form of task files, built from the language's own tables.

``skilldsl/schema/task.schema.json`` is this schema written out (``python -m skilldsl.lang.schema``
regenerates it; a test checks they agree). Editors that understand JSON Schema (e.g. VS Code with the
YAML extension: ``# yaml-language-server: $schema=.../task.schema.json``) then validate task files as they
are typed. The schema checks the shape; names, types of expressions and files are checked by
``skilldsl check``.
"""

from __future__ import annotations

import json
from pathlib import Path

from skilldsl.lang import ast
from skilldsl.lang.build_nodes import HOOK_OPTIONS
from skilldsl.lang.kinds import NodeKind, node_kinds

SCHEMA_PATH = Path(__file__).parents[1] / "schema" / "task.schema.json"
IDENT = "^[A-Za-z_][A-Za-z0-9_]*$"

_EXPR = {"description": "an expression, e.g. pose(box).offset(0.2, 0.08, -0.06) or 10 s",
         "type": ["string", "number", "boolean"]}
_VALUE = {"description": "an expression or a list of values",
          "anyOf": [{"$ref": "#/$defs/expr"}, {"type": "array", "items": {"$ref": "#/$defs/value"}}]}


def _name(description: str) -> dict:
    return {"type": "string", "pattern": IDENT, "description": description}


def _map(values: dict, description: str = "") -> dict:
    return {"type": "object", "propertyNames": {"pattern": IDENT}, "additionalProperties": values,
            **({"description": description} if description else {})}


_NODE = {"$ref": "#/$defs/node"}
#: what the kind key of each core kind that is not decorator-shaped holds
_CORE_VALUES = {
    "sequence": {"enum": ["memory", "reactive"]}, "fallback": {"enum": ["memory", "reactive"]},
    "parallel": {"enum": list(ast.PARALLEL_POLICIES)}, "switch": {"$ref": "#/$defs/expr"},
    "guard": {"anyOf": [{"$ref": "#/$defs/expr"}, _NODE]},
    "learn": _name("a policy"), "condition": {"$ref": "#/$defs/expr"}, "skill": _name("a skill"),
    "gripper": {"enum": list(ast.GRIPPER_COMMANDS)}, "home": {"type": "null"},
    "wait": {"$ref": "#/$defs/expr"},
    "look": {"anyOf": [{"type": "null"}, {"$ref": "#/$defs/expr"},
                       {"type": "array", "items": {"$ref": "#/$defs/expr"}}]},
    "set": {"anyOf": [{"type": "string", "pattern": "^(bb\\.)?[A-Za-z_][A-Za-z0-9_]*$"},
                      _map({"$ref": "#/$defs/expr"}, "several assignments, in order")]},
    "predict": _name("a policy"), "action": _name("a registered action"), "subtree": _name("a subtree"),
}


def _declared_value(kind: NodeKind) -> dict:
    """The kind key's value of a decorator-shaped kind: its argument, else its child (or nothing)."""
    if kind.argument is not None:
        return {"$ref": "#/$defs/expr"}
    return {"anyOf": [_NODE, {"type": "null"}]} if kind.children == "one" else {"type": "null"}


def _node_kind(declared: NodeKind) -> dict:
    """Schema of one node kind: its kind key (with the value it takes) plus its options."""
    kind = declared.keyword
    node = {"$ref": "#/$defs/node"}
    main = _declared_value(declared) if declared.generic else _CORE_VALUES[kind]
    options = {
        "name": {"type": "string"}, "children": {"type": "array", "items": node}, "child": node,
        "success": {"$ref": "#/$defs/expr"}, "failure": {"$ref": "#/$defs/expr"},
        "relabel": {"enum": list(ast.RELABEL_MODES)}, "point": {"$ref": "#/$defs/expr"},
        "duration": {"$ref": "#/$defs/expr"}, "value": {"$ref": "#/$defs/expr"}, "default": node,
        "cases": {"type": "array", "items": {"type": "object", "required": ["case", "child"],
                                             "additionalProperties": False,
                                             "properties": {"case": {"$ref": "#/$defs/expr"}, "child": node}}},
    }
    allowed = declared.options
    properties = {kind: main, **_hooks()}
    if "*" in allowed:  # call arguments: any name, but a leading underscore is for the hooks alone
        hooks = "|".join(HOOK_OPTIONS.values())
        return {"type": "object", "required": [kind], "properties": properties,
                "patternProperties": {f"^_(?!({hooks})$)": False},
                "additionalProperties": {"$ref": "#/$defs/value"}}
    properties.update({o: options[o] for o in allowed})
    return {"type": "object", "required": [kind], "properties": properties, "additionalProperties": False}


def _hooks() -> dict:
    """The pre-conditions (an expression), post-actions (assignments) and annotations (``_break``: before,
    after or empty) every node kind accepts."""
    return {key: {"$ref": "#/$defs/expr"} if kind in ast.PRE_CONDITIONS
            else {"enum": [*ast.BREAK_WHEN, None]} if kind in ast.ANNOTATIONS else {"$ref": "#/$defs/assignments"}
            for key, kind in HOOK_OPTIONS.items()}


def task_schema() -> dict:
    """The JSON Schema (draft 2020-12) of a YAML task file."""
    kinds = node_kinds()
    param = {"anyOf": [{"enum": list(ast.PARAM_TYPES)}, {
        "type": "object", "required": ["type"], "additionalProperties": False,
        "properties": {"type": {"enum": list(ast.PARAM_TYPES)}, "default": {"$ref": "#/$defs/expr"}}}]}
    port = {"description": "a parameter, or with 'port' a blackboard port (in, out or inout)",
            "anyOf": [param["anyOf"][0], {**param["anyOf"][1], "properties": {
                **param["anyOf"][1]["properties"], "port": {"enum": list(ast.PORT_DIRECTIONS)}}}]}
    options = _map({"$ref": "#/$defs/value"})
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://skilldsl.dev/schema/task.schema.json",
        "title": "skilldsl task file (YAML form)",
        "description": "A behaviour tree of robot skills learned from demonstration. See docs/language.md.",
        "type": "object",
        "additionalProperties": False,
        "properties": {
            "task": _name("the task's name"),
            "include": {"anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}}],
                        "description": "task files whose declarations are used here (relative paths)"},
            "import": {"anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}}],
                       "description": "Python modules imported first, for the conditions and actions they register"},
            "params": _map({"$ref": "#/$defs/param"}, "typed parameters, overridable with --param name=value"),
            "markers": _map({"type": "integer", "minimum": 0}, "marker name -> ArUco id"),
            "blackboard": _map({"$ref": "#/$defs/param"}, "typed blackboard entries; declaring any makes every "
                               "entry the tree uses one that must be declared"),
            "skills": _map({"type": "object", "required": ["path"], "additionalProperties": False,
                            "properties": {"path": {"type": "string"}, "encoder": _name("an encoder"),
                                           "hyperparameters": options, "params": options}}),
            "subtrees": _map({"type": "object", "required": ["tree"], "additionalProperties": False,
                              "properties": {"params": _map({"$ref": "#/$defs/port_param"}),
                                             "scope": {"enum": list(ast.SUBTREE_SCOPES)},
                                             "tree": {"$ref": "#/$defs/node"}}}),
            "policies": _map({"type": "object", "required": ["inputs", "outputs"], "additionalProperties": False,
                              "properties": {
                                  "inputs": {"type": "array", "items": {"$ref": "#/$defs/expr"}},
                                  "outputs": {"type": "array", "items": _name("a blackboard variable")},
                                  "hyperparameters": options, "data": {"type": "string"},
                                  "predict_with": {"enum": list(ast.PREDICT_WITH)}}}),
            "tree": {"$ref": "#/$defs/node"},
        },
        "$defs": {
            "expr": _EXPR,
            "value": _VALUE,
            "param": param,
            "port_param": port,
            "assignments": _map({"$ref": "#/$defs/expr"}, "blackboard assignments, in order"),
            # Discriminated by the kind key with if/then, so that only the matching kind's schema descends
            # into the children (a oneOf over all kinds would validate every subtree once per kind).
            "node": {"description": "one behaviour-tree node: exactly one of the node kinds",
                     "type": "object",
                     "anyOf": [{"required": [kind]} for kind in kinds],
                     "allOf": [{"if": {"required": [kind]}, "then": {"$ref": f"#/$defs/{kind}"}}
                               for kind in kinds]},
            **{keyword: _node_kind(kind) for keyword, kind in kinds.items()},
        },
    }


def write_schema(path: Path = SCHEMA_PATH) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(task_schema(), indent=2) + "\n", encoding="utf-8")


if __name__ == "__main__":
    write_schema()
