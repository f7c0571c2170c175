"""The settings of a skill folder, read from its ``skill.yaml`` (see :mod:`skilldsl.skills.folder`).

Reading them needs no numpy: ``skilldsl check`` validates a task's skills from their settings, and every
hyperparameter in ``encoders:`` against :mod:`skilldsl.encoders.params`, at its line and column.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from skilldsl.encoders.params import check_hyperparameter, encoder_spec
from skilldsl.errors import SkillError, UserError
from skilldsl.files.inputs import MAX_YAML_BYTES, NoAliasLoader, exists, is_dir, problem, read_regular_file
from skilldsl.files.limits import DEFAULT_DT

SKILL_FILE = "skill.yaml"
GRIPPER_SCALES = ("unit", "xarm")


class SkillYamlLoader(NoAliasLoader):
    """YAML's safe loader without aliases that also reads ``1e-3`` as a number (YAML 1.2 floats; PyYAML's 1.1
    needs ``1.0e-3``)."""


SkillYamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def yaml_value(text: str) -> Any:
    """``text`` parsed as a YAML value the way skill.yaml is (raises yaml.YAMLError)."""
    return yaml.load(text, Loader=SkillYamlLoader)


_KEYS = ("name", "description", "encoder", "encoders", "gripper_scale", "demos", "duration", "dt", "tolerance",
         "contact")


@dataclass(frozen=True)
class GoalTolerance:
    """How far from its goal a skill's motion may end: ``position`` [m] and ``angle_deg`` [deg] (the TCP the
    robot measures against the goal the skill was given)."""

    position: float
    angle_deg: float

    def describe(self) -> str:
        return f"{self.position * 1000:g} mm / {self.angle_deg:g} deg"


#: a skill.yaml without ``tolerance``: a motion ending farther than this from its goal fails
DEFAULT_TOLERANCE = GoalTolerance(0.01, 5.0)
#: a skill.yaml without ``contact``: an unexpected wrist force above this [N] fails the motion
#: (:mod:`skilldsl.perception.contact`; calibrated in docs/language.md, "Contact")
DEFAULT_CONTACT_FORCE = 5.0


@dataclass
class SkillSettings:
    """What a skill.yaml says, and the folder it is in. ``tolerance`` and ``contact`` are None when off (a
    skill that ends wherever its motion does, or one meant to touch)."""

    folder: Path
    name: str
    description: str = ""
    default_encoder: str = "gmr"
    hyperparameters: dict[str, dict[str, Any]] = field(default_factory=dict)
    gripper_scale: str = "unit"
    demos_folder: str = "demos"
    duration: float | None = None
    dt: float = DEFAULT_DT
    tolerance: GoalTolerance | None = DEFAULT_TOLERANCE
    contact: float | None = DEFAULT_CONTACT_FORCE

    @classmethod
    def load(cls, path):
        """Read ``path`` (a skill folder or its skill.yaml); raises :class:`SkillError` with path:line:col."""
        path = Path(path)
        file = path if path.name == SKILL_FILE or path.suffix in (".yaml", ".yml") else path / SKILL_FILE
        if not is_dir(file.parent):
            raise SkillError("skill folder not found", str(file.parent))
        if not exists(file):
            raise SkillError(f"no {SKILL_FILE} in skill folder", str(file.parent))
        return cls(**_SkillReader(file).read())


class _SkillReader:
    """Parse and validate one skill.yaml, reporting errors at the offending YAML node."""

    def __init__(self, file: Path):
        self.file = file

    def error(self, message: str, node: yaml.Node | None = None) -> SkillError:
        if node is None:
            return SkillError(message, str(self.file))
        mark = node.start_mark
        return SkillError(message, str(self.file), mark.line + 1, mark.column + 1)

    def read(self) -> dict[str, Any]:
        try:
            loader = SkillYamlLoader(read_regular_file(self.file, MAX_YAML_BYTES).decode("utf-8-sig"))
            try:
                root = loader.get_single_node()
                data = loader.construct_document(root) if root is not None else None
            finally:
                loader.dispose()
        except yaml.MarkedYAMLError as exc:
            mark = exc.problem_mark
            line, column = (mark.line + 1, mark.column + 1) if mark else (None, None)
            raise SkillError(f"invalid YAML: {exc.problem}", str(self.file), line, column) from None
        except OSError as exc:
            raise SkillError(problem(exc, "skill file"), str(self.file)) from None
        except (UnicodeDecodeError, yaml.YAMLError) as exc:
            raise SkillError(f"cannot read skill file: {exc}", str(self.file)) from None
        if not isinstance(data, dict) or not isinstance(root, yaml.MappingNode):
            raise self.error("skill.yaml must be a mapping of settings (name, encoder, demos, ...)", root)
        nodes = self.key_nodes(root)
        return self.build(data, nodes)

    def key_nodes(self, mapping: yaml.MappingNode) -> dict[Any, tuple[yaml.Node, yaml.Node]]:
        return {key.value: (key, value) for key, value in mapping.value}

    def build(self, data: dict, nodes: dict) -> dict[str, Any]:
        for key in data:
            if key not in _KEYS:
                raise self.error(f"unknown key {key!r} (expected one of: {', '.join(_KEYS)})", nodes[str(key)][0])
        kwargs: dict[str, Any] = {"folder": self.file.parent, "name": self.file.parent.name}
        for key, target in (("name", "name"), ("description", "description"), ("demos", "demos_folder")):
            if key in data:
                kwargs[target] = self.string(data[key], nodes[key][1], key)
        if "gripper_scale" in data:
            value = data["gripper_scale"]
            if value not in GRIPPER_SCALES:
                raise self.error(f"gripper_scale must be one of {', '.join(GRIPPER_SCALES)}, got {value!r}",
                                 nodes["gripper_scale"][1])
            kwargs["gripper_scale"] = value
        for key in ("duration", "dt"):
            if key in data and data[key] is not None:
                kwargs[key] = self.positive(data[key], nodes[key][1], key)
        if "tolerance" in data:
            kwargs["tolerance"] = self.tolerance(data["tolerance"], nodes["tolerance"][1])
        if "contact" in data:
            kwargs["contact"] = self.contact(data["contact"], nodes["contact"][1])
        if "encoder" in data:
            kwargs["default_encoder"] = self.encoder_name(data["encoder"], nodes["encoder"][1])
        if "encoders" in data:
            kwargs["hyperparameters"] = self.overrides(data["encoders"], nodes["encoders"][1])
        return kwargs

    def string(self, value: Any, node: yaml.Node, key: str) -> str:
        if not isinstance(value, str) or (key != "description" and not value.strip()):
            raise self.error(f"{key} must be a non-empty string, got {value!r}", node)
        return value

    def positive(self, value: Any, node: yaml.Node, key: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise self.error(f"{key} must be a positive number of seconds, got {value!r}", node)
        return float(value)

    def tolerance(self, value: Any, node: yaml.Node) -> GoalTolerance | None:
        if value is False or value is None:
            return None
        if not isinstance(value, dict) or set(value) != {"position", "angle_deg"} or not all(
                _positive(v) for v in value.values()):
            raise self.error("tolerance must be {position: METRES, angle_deg: DEGREES} with two positive numbers "
                             f"(or off), got {value!r}", node)
        return GoalTolerance(float(value["position"]), float(value["angle_deg"]))

    def contact(self, value: Any, node: yaml.Node) -> float | None:
        if value is False or value is None:
            return None
        if not _positive(value):
            raise self.error(f"contact must be a positive force in N (or off), got {value!r}", node)
        return float(value)

    def encoder_name(self, value: Any, node: yaml.Node) -> str:
        try:
            encoder_spec(value if isinstance(value, str) else repr(value))
        except UserError as error:
            raise self.error(error.message, node) from None
        return value

    def overrides(self, value: Any, node: yaml.Node) -> dict[str, dict[str, Any]]:
        if value is None:
            return {}
        if not isinstance(value, dict) or not isinstance(node, yaml.MappingNode):
            raise self.error("encoders must map encoder names to hyperparameter mappings", node)
        result = {}
        for name, (key_node, value_node) in self.key_nodes(node).items():
            self.encoder_name(name, key_node)
            params = value[name] or {}
            if not isinstance(params, dict) or not isinstance(value_node, (yaml.MappingNode, yaml.ScalarNode)):
                raise self.error(f"hyperparameters of {name!r} must be a mapping", value_node)
            param_nodes = self.key_nodes(value_node) if isinstance(value_node, yaml.MappingNode) else {}
            for key, param in params.items():
                key_node, param_node = param_nodes.get(str(key), (value_node, value_node))
                try:
                    check_hyperparameter(name, key, param)
                except UserError as exc:
                    known = key in encoder_spec(name).hyperparameter_names()
                    raise self.error(exc.message, param_node if known else key_node) from None
            result[name] = params
        return result


def _positive(value: Any) -> bool:
    return not isinstance(value, bool) and isinstance(value, int | float) and value > 0 and value != float("inf")
